"""Load another commit's ``ib_solver`` (and the ``kinematics`` it was written against) into
this process under other names, so that a benchmark times the baseline and the candidate in
the same process.

``load(rev)`` extracts ``ib_solver/`` and ``kinematics/`` of commit ``rev`` (``git archive``)
into ``benchmarks/.baseline/<rev>/`` as the packages ``ib_solver_base`` and
``kinematics_base`` (every ``ib_solver``/``kinematics`` module path in their sources renamed),
puts that folder first on ``sys.path`` and returns the renamed ``ib_solver`` package.  Numba
caches the baseline's kernels by their own file paths, apart from the candidate's.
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
_RENAME = re.compile(r"\b(ib_solver|kinematics)\b(?=[.\s,;)]|$)", re.M)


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


def load(rev: str):
    """The ``ib_solver`` package of commit ``rev``, imported as ``ib_solver_base``."""
    full = resolve(rev)
    dest = ROOT / "benchmarks" / ".baseline" / full[:12]
    if not (dest / "ib_solver_base" / "__init__.py").exists():
        blob = subprocess.run(["git", "-C", str(ROOT), "archive", full, "ib_solver", "kinematics"],
                              check=True, capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
            for m in tar.getmembers():
                if not m.isfile() or not m.name.endswith(".py"):
                    continue
                top, rest = m.name.split("/", 1)
                path = dest / f"{top}_base" / rest
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(_rename(tar.extractfile(m).read().decode()))
    if str(dest) not in sys.path:
        sys.path.insert(0, str(dest))
    return importlib.import_module("ib_solver_base")
