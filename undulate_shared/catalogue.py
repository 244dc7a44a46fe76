"""Catalogues of ``(units, description)``: what every dataset and table column means.

Every HDF5 dataset and VTKHDF array ``undulate`` writes carries a ``units`` and a one-line
``description`` attribute (``tests/test_hdf5_attrs.py`` walks the outputs for them).  A
package keeps the meanings of its outputs in one :class:`Catalogue` beside the writer that
uses it, e.g. ``reduced_model.io.ANALYSIS_DATASETS``, ``comparison.io.COLUMNS``,
``comparison.thrust.SLIP_COLUMNS`` and the layout arrays of :mod:`undulate_shared.vtkhdf`.

A key is a bare name (``"residual"``) or a slash-separated path suffix
(``"periodic/residual"``); a dataset at ``/a/periodic/residual`` is looked up from its
longest suffix to its bare name (``a/periodic/residual``, ``periodic/residual``,
``residual``), so a specific entry overrides a general one.  Units are SI strings
(``"m/s"``, ``"1"`` for a dimensionless number, ``"none"`` for text).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping


class Catalogue(Mapping[str, tuple[str, str]]):
    """An ordered, read-only mapping ``key -> (units, description)``.

    Parameters
    ----------
    name : str
        Where the catalogue lives (e.g. ``"reduced_model.io.ANALYSIS_DATASETS"``), named in
        the error for a key it lacks.
    entries : mapping of str to (str, str)
        ``{key: (units, description)}``, in the order the columns or datasets are written.

    Raises
    ------
    ValueError
        For an entry that is not a pair of strings, or a description that is empty or
        longer than one line.
    """

    def __init__(self, name: str, entries: Mapping[str, tuple[str, str]]):
        self.name = str(name)
        checked: dict[str, tuple[str, str]] = {}
        for key, value in entries.items():
            if not isinstance(value, tuple | list) or len(value) != 2 \
                    or not all(isinstance(v, str) for v in value):
                raise ValueError(f"{self.name}[{key!r}] must be (units, description), "
                                 f"got {value!r}")
            units, description = value
            if not description.strip() or "\n" in description:
                raise ValueError(f"{self.name}[{key!r}]: the description must be one "
                                 f"non-empty line, got {description!r}")
            checked[str(key)] = (units, description)
        self._entries = checked

    def __getitem__(self, key: str) -> tuple[str, str]:
        return self._entries[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Catalogue({self.name!r}, {len(self)} entries)"

    def lookup(self, path: str) -> tuple[str, str] | None:
        """``(units, description)`` of the dataset or column at ``path``, its longest
        suffix first, or None when no suffix is in the catalogue."""
        parts = str(path).strip("/").split("/")
        for k in range(len(parts)):
            found = self._entries.get("/".join(parts[k:]))
            if found is not None:
                return found
        return None

    def describe(self, path: str) -> tuple[str, str]:
        """:meth:`lookup`, raising KeyError (naming the catalogue) for a ``path`` it does
        not describe: a new output must be described when it is added."""
        found = self.lookup(path)
        if found is None:
            raise KeyError(f"{path}: no units and description in {self.name}")
        return found

    def attrs(self, path: str) -> dict[str, str]:
        """``{"units": ..., "description": ...}`` for ``path`` (:meth:`lookup`), or ``{}``."""
        found = self.lookup(path)
        return {} if found is None else {"units": found[0], "description": found[1]}
