"""Load another commit's ``ib_solver`` (and the ``kinematics`` and ``undulate_shared`` it was
written against) into this process under other names, so that a benchmark times the baseline
and the candidate in the same process.

``load(rev)`` extracts ``ib_solver/``, ``kinematics/`` and, from the commits that have it,
``undulate_shared/`` of commit ``rev`` (``git archive``) into ``benchmarks/.baseline/<rev>/``
as the packages ``ib_solver_base``, ``kinematics_base`` and ``undulate_shared_base`` (every
such module path in their sources renamed), puts that folder first on ``sys.path`` and
returns the renamed ``ib_solver`` package.  :func:`extract` does the same for any package
(``benchmarks/bench_reduced_figures.py`` loads ``reduced_model`` with it).  Numba caches the
baseline's kernels by their own file paths, apart from the candidate's.
"""

from __future__ import annotations

import importlib
import io
import re
import subprocess
import sys
import tarfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the packages whose module paths a baseline's sources use under their ``_base`` names
RENAMED = ("ib_solver", "kinematics", "undulate_shared")
#: what a package of a baseline imports besides itself, where the commit has it
DEPENDENCIES = ("kinematics", "undulate_shared")
_RENAME = re.compile(rf"\b({'|'.join(RENAMED)})\b(?=[.\s,;)]|$)", re.M)


def _rename(text: str) -> str:
    return _RENAME.sub(lambda m: m.group(1) + "_base", text)


def resolve(rev: str) -> str:
    """The full hash of ``rev`` in this repository (an error naming ``rev`` if unknown)."""
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--verify", f"{rev}^{{commit}}"],
                             check=True, capture_output=True, text=True)
    except subprocess.CalledProcessError:
        raise SystemExit(f"--baseline: {rev!r} is not a commit of {ROOT}") from None
    return out.stdout.strip()


def extract(full: str, packages) -> Path:
    """Write the ``.py`` files of ``packages`` (and of :data:`DEPENDENCIES`) at commit ``full``
    into ``benchmarks/.baseline/<rev>/<package>_base/``, the module paths of :data:`RENAMED`
    renamed, and return that folder.

    Packages the commit does not have are skipped.  A file is rewritten only when its text
    changed, so the baseline's Numba caches stay valid and a folder written by an older
    loader is brought up to date.
    """
    dest = ROOT / "benchmarks" / ".baseline" / full[:12]
    wanted = list(dict.fromkeys([*packages, *DEPENDENCIES]))
    present = subprocess.run(["git", "-C", str(ROOT), "ls-tree", "--name-only", full, *wanted],
                             check=True, capture_output=True, text=True).stdout.split()
    blob = subprocess.run(["git", "-C", str(ROOT), "archive", full, *present],
                          check=True, capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        for m in tar.getmembers():
            if not m.isfile() or not m.name.endswith(".py"):
                continue
            top, rest = m.name.split("/", 1)
            path = dest / f"{top}_base" / rest
            text = _rename(tar.extractfile(m).read().decode())
            if not path.exists() or path.read_text() != text:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text)
    return dest


def load(rev: str):
    """The ``ib_solver`` package of commit ``rev``, imported as ``ib_solver_base``."""
    full = resolve(rev)
    dest = extract(full, ["ib_solver"])
    if str(dest) not in sys.path:
        sys.path.insert(0, str(dest))
    return importlib.import_module("ib_solver_base")
