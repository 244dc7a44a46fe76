"""Atomic file writes: the one convention of every package's I/O module.

A file is written under its in-progress name ``<name>.part`` in the directory of its
target and renamed over the target (:meth:`pathlib.Path.replace`, atomic within a file
system) only when it is complete.  An interrupted or failed write therefore never leaves a
file under the target's name that looks complete, and a workflow manager that checks for
its outputs sees either the whole file or none.

* :func:`atomic_path` -- a context manager for a file written in one go: it yields the
  ``.part`` path, renames it over the target on success and removes it on failure.
* :func:`part_path` and :func:`finish` -- the two halves of :func:`atomic_path`, for files
  that stay open across calls and must survive the process that started them (the append-
  only VTKHDF series of :mod:`ib_solver.run.vtkhdf`, which a resumed run reopens as
  ``<name>.part``).
* :func:`write_text` -- a whole text file (JSON, CSV text, a report) written atomically.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

#: suffix of the in-progress name of a file being written
PART_SUFFIX = ".part"


def part_path(path: str | Path) -> Path:
    """The in-progress name ``<path>.part`` of ``path``, in the same directory."""
    path = Path(path)
    return path.with_name(path.name + PART_SUFFIX)


def finish(path: str | Path) -> Path:
    """Rename ``<path>.part`` over ``path`` (atomically) and return ``path``."""
    path = Path(path)
    part_path(path).replace(path)
    return path


@contextmanager
def atomic_path(path: str | Path, *, mkdir: bool = True) -> Iterator[Path]:
    """Write ``path`` atomically: yield its ``.part`` path, rename it over ``path`` when
    the block ends normally, remove it when the block raises.

    Parameters
    ----------
    path : str or Path
        The target file.
    mkdir : bool
        Create the target's directory (and its parents) first.

    Examples
    --------
    >>> with atomic_path("out/data.h5") as tmp:            # doctest: +SKIP
    ...     with h5py.File(tmp, "w") as f:
    ...         f["x"] = x

    Close whatever writes ``tmp`` inside the block (as above), so the file is complete
    when it is renamed.  Blocks nest: ``with atomic_path(a) as ta, atomic_path(b) as tb``
    renames ``b`` first, then ``a``, and removes both ``.part`` files if either write fails.
    """
    path = Path(path)
    if mkdir:
        path.parent.mkdir(parents=True, exist_ok=True)
    tmp = part_path(path)
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` whole (:func:`atomic_path`) and return ``path``."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path
