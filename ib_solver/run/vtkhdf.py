"""Field and point output as VTKHDF (with :mod:`ib_solver.run.io`, the modules of ib_solver
that open files).

* :class:`FieldSeriesWriter`: the fields of a level (velocity and vorticity at cell centres,
  pressure) as an append-only VTKHDF ImageData time series, in the same layout as
  :func:`undulate_shared.vtkhdf.write_imagedata_series` (arrays in VTK's ``[z, y, x]`` order,
  2-vectors padded to 3, the size-1 z axis dropped in 2D);
* :class:`AMRSeriesWriter`: the fields of a patch hierarchy as a VTKHDF OverlappingAMR time
  series (boxes may change from step to step);
* :func:`write_points`: Lagrangian points as a VTKHDF PolyData series of vertices, with their
  point data (:meth:`ib_solver.run.simulation.Simulation.point_data`); :func:`read_points`
  reads it back with h5py (:func:`undulate_shared.vtkhdf.read_polydata_series`).

Every file is written to ``<name>.part`` and renamed when complete
(:func:`undulate_shared.files.part_path`, :func:`undulate_shared.files.finish`), so an
aborted run leaves nothing that looks complete.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence
from pathlib import Path

import h5py
import numpy as np

from ib_solver.mesh.box import Box
from undulate_shared.files import finish, part_path
from undulate_shared.validation import ParameterError, require_finite
from undulate_shared.vtkhdf import (
    annotate,
    read_polydata_series,
    set_header,
    write_polydata_series,
)


class FieldSeriesWriter:
    """Append-only VTKHDF ImageData time series (written to ``path.part``).

    Parameters
    ----------
    path : final file name. origin, spacing : length dim (m).
    shape : grid shape (nx, ny[, nz]). names : {name: n_components (1 or dim)}.
    resume_steps : when not None, reopen an existing ``path.part`` and keep its
        first ``resume_steps`` steps (restart from a checkpoint).
    """

    def __init__(self, path, origin, spacing, shape, names, resume_steps=None):
        self.path = Path(path)
        self.dim = len(shape)
        self.names = dict(names)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = part_path(self.path)
        vshape = tuple(reversed(shape))
        if resume_steps is not None and tmp.exists():
            self.f = h5py.File(tmp, "a")
            root = self.f["VTKHDF"]
            for name in self.names:
                root["PointData"][name].resize(resume_steps, axis=0)
                root["Steps"]["PointDataOffsets"][name].resize(resume_steps, axis=0)
            root["Steps"]["Values"].resize(resume_steps, axis=0)
            root["Steps"].attrs["NSteps"] = resume_steps
            self.n = resume_steps
            return
        self.f = h5py.File(tmp, "w")
        root = self.f.create_group("VTKHDF")
        set_header(root, "ImageData")
        ext = []
        for n in shape:
            ext += [0, n - 1]
        if self.dim == 2:
            ext += [0, 0]
        root.attrs["WholeExtent"] = np.array(ext, dtype="i8")
        root.attrs["Origin"] = np.array(list(origin) + [0.0] * (3 - self.dim), dtype=float)
        root.attrs["Spacing"] = np.array(list(spacing) + [1.0] * (3 - self.dim), dtype=float)
        root.attrs["Direction"] = np.eye(3).ravel()
        pd = root.create_group("PointData")
        steps = root.create_group("Steps")
        steps.attrs["NSteps"] = 0
        steps.create_dataset("Values", shape=(0,), maxshape=(None,), dtype=float)
        pdo = steps.create_group("PointDataOffsets")
        for name, nc in self.names.items():
            tail = (3,) if nc > 1 else ()
            pd.create_dataset(name, shape=(0,) + vshape + tail, maxshape=(None,) + vshape + tail,
                              dtype=float, chunks=(1,) + vshape + tail)
            pdo.create_dataset(name, shape=(0,), maxshape=(None,), dtype="i8")
        self.n = 0

    def append(self, t: float, fields: dict) -> None:
        """Append one step: ``fields[name]`` of shape (nx, ny[, nz]) or (nx, ny[, nz], dim)."""
        root = self.f["VTKHDF"]
        k = self.n
        for name in self.names:
            a = np.asarray(fields[name], dtype=float)
            if a.ndim == self.dim + 1:
                if a.shape[-1] == 2:
                    a = np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)
                a = np.transpose(a, tuple(range(self.dim - 1, -1, -1)) + (self.dim,))
            else:
                a = np.transpose(a)
            ds = root["PointData"][name]
            ds.resize(k + 1, axis=0)
            ds[k] = a
            off = root["Steps"]["PointDataOffsets"][name]
            off.resize(k + 1, axis=0)
            off[k] = k
        v = root["Steps"]["Values"]
        v.resize(k + 1, axis=0)
        v[k] = t
        self.n = k + 1
        root["Steps"].attrs["NSteps"] = self.n
        self.f.flush()

    def close(self, complete: bool = True) -> None:
        """Close the file (its datasets' ``units`` and ``description`` set,
        :func:`undulate_shared.vtkhdf.annotate`); rename it to its final name when ``complete``."""
        annotate(self.f["VTKHDF"])
        self.f.close()
        if complete:
            finish(self.path)


#: VTKHDF version of :class:`AMRSeriesWriter`'s files: 2.3 is the first version whose
#: temporal OverlappingAMR datasets have the plural names written here (``AMRBoxOffsets``,
#: ``NumberOfAMRBoxes``, ``CellDataOffsets``); VTK reads the singular names of 2.2 only
#: when ``Version`` is exactly 2.2.
AMR_VTKHDF_VERSION = (2, 3)
#: The group outside ``/VTKHDF`` (outside the scope of the VTKHDF specification) where
#: :class:`AMRSeriesWriter` keeps what a resumed writer checks: ``dim`` and ``ratios``.
_AMR_META = "undulate_amr"


class AMRSeriesWriter:
    """Append-only VTKHDF ``OverlappingAMR`` time series of a patch hierarchy.

    Written to ``path.part`` and renamed to ``path`` by :meth:`close`; every step holds its
    own levels and boxes (the boxes may change from step to step, as after a regrid).

    Parameters
    ----------
    path : str or Path
        Final file name (``.vtkhdf``).
    origin : sequence of float
        The domain's lower corner, ``dim`` entries (m): the corner of cell ``(0, 0[, 0])``
        of every level.
    spacing0 : float
        Level-0 cell size (m, the same on every axis); level ``l`` has
        ``spacing0 / (ratios[0] * ... * ratios[l-1])``.
    ratios : sequence of int
        Refinement ratio (>= 2) of each level to the one below: ``len(ratios) + 1`` levels
        at most.
    names : mapping of str to int
        The cell arrays, ``{name: number of components}``, 1 or ``dim``; 2-vectors are
        stored padded to 3 (z = 0).
    dim : int
        2 or 3.
    resume_steps : int, optional
        When not None, reopen an existing ``path.part`` and keep its first ``resume_steps``
        steps (a restart from a checkpoint); with 0 and no ``path.part``, start a new file
        (a positive ``resume_steps`` without ``path.part`` raises FileNotFoundError).

    Notes
    -----
    The layout follows the VTKHDF specification, version 2.3, "Overlapping AMR" and
    "Temporal OverlappingAMR" (VTK's ``Documentation/docs/vtk_file_formats/vtkhdf_file_format/``
    ``vtkhdf_specifications.md``, https://docs.vtk.org/en/latest/vtk_file_formats/vtkhdf_file_format/):

    * ``/VTKHDF``: attributes ``Version`` ``[2, 3]``, ``Type`` ``"OverlappingAMR"``,
      ``GridDescription`` ``"XYZ"``, ``Origin`` (3 doubles).
    * ``/VTKHDF/Level<l>`` for every level ``l`` in ``0..len(ratios)``: attribute ``Spacing``
      (3 doubles); ``AMRBox`` ``(boxes of all steps, 6)`` int, one row
      ``ilo, ihi, jlo, jhi, klo, khi`` per box (cells, inclusive) appended step after step;
      ``CellData/<name>`` ``(cells of all steps[, 3])`` double, each box's cells x fastest,
      in the order of its rows of ``AMRBox``.
    * ``/VTKHDF/Steps``: attribute ``NSteps``; ``Values`` (the times); and per level
      ``Level<l>/NumberOfAMRBoxes``, ``Level<l>/AMRBoxOffsets`` (counted in boxes, rows of
      ``AMRBox``) and ``Level<l>/CellDataOffsets/<name>`` (counted in cells, rows of
      ``CellData/<name>``), one entry per step.
    * ``/undulate_amr`` (outside ``/VTKHDF``, which the specification leaves to writers):
      attributes ``dim`` and ``ratios``, checked when a series is resumed.

    The plural names of ``Steps/Level<l>`` are those of VTKHDF 2.3; VTK readers before
    ParaView 5.13.2 (VTK merge request 11701) looked for the singular names of 2.2.

    Every level group exists from the first step on, since VTK's reader stops at the first
    missing ``Steps/Level<l>``: a step with fewer levels writes the levels it lacks with
    zero boxes (``NumberOfAMRBoxes`` 0), and VTK gives them as levels without blocks.

    2D: VTK (9.7.2) reads every OverlappingAMR of a VTKHDF file as an ``XYZ`` grid and refuses
    blocks whose z extent is collapsed (``klo = 0, khi = -1``: "Inconsistent types of
    vtkCartesianGrid"), whatever ``GridDescription`` says; and it finds no children (so it
    blanks no covered coarse cell) when every box is one cell thick in z. A 2D hierarchy is
    therefore written as a thin 3D one: level-0 boxes span the z cell 0 (``0 <= z - origin_z
    <= spacing0``), finer levels' boxes the z cells 0 and 1 of their own spacing, each layer
    with the 2D values (:func:`_layers_2d`).  Every level then starts at ``z = origin_z``, and
    VTK marks in ``vtkGhostType`` the coarse cells under a finer level where that level's two
    layers reach (the bottom layer of each level: ``z - origin_z < 2 h_{l+1}``); a finer
    level costs twice its 2D storage (extruding each level over a whole level-0 cell, which
    VTK would blank everywhere, costs the product of the ratios below it: 64 times on the
    finest of IBAMR's 2D eel hierarchy).  So slice a 2D file at ``z - origin_z`` below the
    finest spacing (ParaView: Slice, normal z) to see every level with the covered cells
    hidden.  ``GridDescription``
    is ``"XYZ"``, what the blocks are.
    """

    def __init__(self, path, origin, spacing0, ratios, names, dim, resume_steps=None):
        if dim not in (2, 3):
            raise ParameterError(f"dim must be 2 or 3, got {dim!r}")
        self.dim = int(dim)
        origin = [require_finite(f"origin[{a}]", v) for a, v in enumerate(origin)]
        if len(origin) != self.dim:
            raise ParameterError(f"origin must have {self.dim} entries, got {len(origin)}")
        self.origin = np.array(origin + [0.0] * (3 - self.dim))
        spacing0 = require_finite("spacing0", spacing0)
        if spacing0 <= 0:
            raise ParameterError(f"spacing0 must be > 0, got {spacing0!r}")
        self.ratios = []
        for k, r in enumerate(ratios):
            if isinstance(r, bool) or not isinstance(r, int | np.integer) or r < 2:
                raise ParameterError(f"ratios[{k}] must be an integer >= 2, got {r!r}")
            self.ratios.append(int(r))
        self.n_levels = len(self.ratios) + 1
        #: cells of level l per level-0 cell along an axis
        self.factor = [int(np.prod(self.ratios[:l], dtype=np.int64)) for l in range(self.n_levels)]
        self.spacing = [spacing0 / f for f in self.factor]
        self.names = {}
        for name, nc in dict(names).items():
            if not isinstance(name, str) or not name or "/" in name or "." in name:
                raise ParameterError(f"array name {name!r}: must be a non-empty string "
                                     "without '/' or '.' (a VTKHDF limitation)")
            if name == "vtkGhostType":
                raise ParameterError("array name 'vtkGhostType' is VTK's, set by its reader")
            if nc not in (1, self.dim):
                raise ParameterError(f"names[{name!r}] must be 1 or dim = {self.dim} "
                                     f"components, got {nc!r}")
            self.names[name] = int(nc)
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = part_path(self.path)
        if resume_steps is not None:
            if isinstance(resume_steps, bool) or not isinstance(resume_steps, int | np.integer) \
                    or resume_steps < 0:
                raise ParameterError(f"resume_steps must be an integer >= 0, got "
                                     f"{resume_steps!r}")
            if tmp.exists():
                self._reopen(tmp, int(resume_steps))
                return
            if resume_steps > 0:
                raise FileNotFoundError(f"cannot resume {resume_steps} steps: no {tmp}")
        self._create(tmp)

    # -- file structure -----------------------------------------------------------------

    def _create(self, tmp: Path) -> None:
        self.f = h5py.File(tmp, "w")
        meta = self.f.create_group(_AMR_META)
        meta.attrs["dim"] = self.dim
        meta.attrs["ratios"] = np.array(self.ratios, dtype="i8")
        root = self.f.create_group("VTKHDF")
        set_header(root, "OverlappingAMR")
        root.attrs["Version"] = np.array(AMR_VTKHDF_VERSION, dtype="i8")
        root.attrs.create("GridDescription", np.bytes_("XYZ"),
                          dtype=h5py.string_dtype("ascii", 3))
        root.attrs["Origin"] = self.origin
        steps = root.create_group("Steps")
        steps.attrs["NSteps"] = 0
        steps.create_dataset("Values", shape=(0,), maxshape=(None,), dtype=float)
        for l in range(self.n_levels):
            lev = root.create_group(f"Level{l}")
            lev.attrs["Spacing"] = np.full(3, self.spacing[l])
            lev.create_dataset("AMRBox", shape=(0, 6), maxshape=(None, 6), dtype="i4",
                               chunks=(256, 6))
            cd = lev.create_group("CellData")
            sl = steps.create_group(f"Level{l}")
            sl.create_dataset("NumberOfAMRBoxes", shape=(0,), maxshape=(None,), dtype="i8")
            sl.create_dataset("AMRBoxOffsets", shape=(0,), maxshape=(None,), dtype="i8")
            cdo = sl.create_group("CellDataOffsets")
            for name, nc in self.names.items():
                tail = (3,) if nc > 1 else ()
                cd.create_dataset(name, shape=(0,) + tail, maxshape=(None,) + tail,
                                  dtype=float, chunks=(8192,) + tail)
                cdo.create_dataset(name, shape=(0,), maxshape=(None,), dtype="i8")
        self.n = 0
        self.t_last = None

    def _reopen(self, tmp: Path, keep: int) -> None:
        self.f = h5py.File(tmp, "a")
        try:
            self._check_matches(tmp)
            root = self.f["VTKHDF"]
            steps = root["Steps"]
            n_old = int(steps.attrs["NSteps"])
            if keep > n_old:
                raise ValueError(f"resume_steps = {keep}, but {tmp} holds {n_old} steps")
            for l in range(self.n_levels):
                lev, sl = root[f"Level{l}"], steps[f"Level{l}"]
                if keep > 0:
                    b0 = int(sl["AMRBoxOffsets"][keep - 1])
                    b1 = b0 + int(sl["NumberOfAMRBoxes"][keep - 1])
                    rows = lev["AMRBox"][b0:b1]
                    cells = int(np.sum(np.prod(rows[:, 1::2] - rows[:, 0::2] + 1, axis=1)))
                else:
                    b1 = cells = 0
                lev["AMRBox"].resize(b1, axis=0)
                sl["NumberOfAMRBoxes"].resize(keep, axis=0)
                sl["AMRBoxOffsets"].resize(keep, axis=0)
                for name in self.names:
                    off = sl["CellDataOffsets"][name]
                    end = int(off[keep - 1]) + cells if keep > 0 else 0
                    lev["CellData"][name].resize(end, axis=0)
                    off.resize(keep, axis=0)
            steps["Values"].resize(keep, axis=0)
            steps.attrs["NSteps"] = keep
            self.f.flush()
        except BaseException:
            self.f.close()
            raise
        self.n = keep
        self.t_last = float(steps["Values"][keep - 1]) if keep > 0 else None

    def _check_matches(self, tmp: Path) -> None:
        """Refuse to resume a file written for another hierarchy or other arrays."""
        f = self.f
        if _AMR_META not in f or "VTKHDF" not in f:
            raise ValueError(f"{tmp} is not an AMRSeriesWriter file (no /{_AMR_META})")
        meta, root = f[_AMR_META], f["VTKHDF"]
        found = {"dim": int(meta.attrs["dim"]),
                 "ratios": [int(r) for r in meta.attrs["ratios"]],
                 "origin": [float(v) for v in root.attrs["Origin"]],
                 "spacing0": float(root["Level0"].attrs["Spacing"][0]),
                 "names": {k: (3 if v.ndim == 2 else 1) for k, v in
                           root["Level0"]["CellData"].items()}}
        want = {"dim": self.dim, "ratios": self.ratios, "origin": list(self.origin),
                "spacing0": self.spacing[0],
                "names": {k: (3 if nc > 1 else 1) for k, nc in self.names.items()}}
        for key, v in want.items():
            w = found[key]
            same = (np.allclose(v, w, rtol=1e-12, atol=0) if key in ("origin", "spacing0")
                    else v == w)
            if not same:
                raise ValueError(f"cannot resume {tmp}: it was written with {key} = {w!r}, "
                                 f"this writer has {key} = {v!r}")

    # -- appending ----------------------------------------------------------------------

    def _patch_rows(self, l: int, p: int, patch):
        """Validate one patch ``(lo, hi, arrays)``: its AMRBox row and its cell arrays."""
        where = f"levels[{l}][{p}]"
        if not isinstance(patch, tuple | list) or len(patch) != 3:
            raise ParameterError(f"{where} must be a tuple (lo, hi, {{name: array}})")
        lo, hi, arrays = patch
        try:
            lo = tuple(operator.index(v) for v in lo)
            hi = tuple(operator.index(v) for v in hi)
        except TypeError:
            raise ParameterError(f"{where}: lo and hi must be integer cell indices, got "
                                 f"{patch[0]!r}, {patch[1]!r}") from None
        if len(lo) != self.dim or len(hi) != self.dim:
            raise ParameterError(f"{where}: lo and hi must have {self.dim} entries, got "
                                 f"{lo!r}, {hi!r}")
        box = Box(lo, hi)
        if box.empty:
            raise ParameterError(f"{where}: the box {lo}..{hi} holds no cell (hi < lo)")
        if not isinstance(arrays, Mapping) or set(arrays) != set(self.names):
            got = sorted(arrays) if isinstance(arrays, Mapping) else type(arrays).__name__
            raise ParameterError(f"{where}: arrays must be a mapping with exactly the names "
                                 f"{sorted(self.names)}, got {got}")
        reps = _layers_2d(l) if self.dim == 2 else 1
        row = [lo[0], hi[0], lo[1], hi[1]] + ([0, reps - 1] if self.dim == 2
                                                else [lo[2], hi[2]])
        cells = {}
        for name, nc in self.names.items():
            a = np.asarray(arrays[name])
            want = box.shape + ((nc,) if nc > 1 else ())
            if a.shape != want:
                raise ParameterError(f"{where}[{name!r}] must have shape {want} (box "
                                     f"{lo}..{hi}), got {a.shape}")
            if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
                raise ParameterError(f"{where}[{name!r}] must hold real numbers, got dtype "
                                     f"{a.dtype}")
            cells[name] = _vtk_cell_order(a.astype(float, copy=False), nc > 1, self.dim, reps)
        return row, cells

    def append(self, t: float, levels) -> None:
        """Append one step.

        Parameters
        ----------
        t : float
            Time of the step (s), greater than the previous step's.
        levels : sequence of sequences
            ``levels[l]`` (``l < len(ratios) + 1``) is the list of the patches of level
            ``l``, each ``(lo, hi, {name: array})``: ``lo``, ``hi`` the inclusive cell box
            in the level's index space, the arrays of shape ``(hi - lo + 1)`` per axis
            (``+ (dim,)`` for a vector) in ``[x, y(, z)]`` index order. Level 0 needs at
            least one patch; the levels after the last given, or after an empty one, must
            be empty (they are written with zero boxes).

        Raises
        ------
        ParameterError
            Naming the offending argument; the file is left as it was.
        """
        t = require_finite("t", t)
        if self.t_last is not None and not t > self.t_last:
            raise ParameterError(f"t = {t!r} must be greater than the previous step's "
                                 f"{self.t_last!r}")
        if not isinstance(levels, Sequence) or not 1 <= len(levels) <= self.n_levels:
            n = len(levels) if isinstance(levels, Sequence) else type(levels).__name__
            raise ParameterError(f"levels must be a list of 1 to {self.n_levels} levels "
                                 f"(len(ratios) + 1), got {n}")
        rows, cells = [], []
        for l in range(self.n_levels):
            patches = levels[l] if l < len(levels) else []
            if not isinstance(patches, Sequence):
                raise ParameterError(f"levels[{l}] must be a list of patches, got "
                                     f"{type(patches).__name__}")
            if l == 0 and not patches:
                raise ParameterError("levels[0] must hold at least one patch")
            if patches and l > 0 and not rows[l - 1]:
                raise ParameterError(f"levels[{l}] has patches but levels[{l - 1}] is empty")
            got = [self._patch_rows(l, p, patch) for p, patch in enumerate(patches)]
            rows.append([r for r, _ in got])
            cells.append({name: [c[name] for _, c in got] for name in self.names})
        # data first, then the offsets, then the time and NSteps: the step exists (for VTK
        # and for a resume) only once complete
        root = self.f["VTKHDF"]
        steps = root["Steps"]
        k = self.n
        for l in range(self.n_levels):
            lev, sl = root[f"Level{l}"], steps[f"Level{l}"]
            box_ds = lev["AMRBox"]
            b0 = box_ds.shape[0]
            if rows[l]:
                box_ds.resize(b0 + len(rows[l]), axis=0)
                box_ds[b0:] = np.array(rows[l], dtype="i4")
            for name in self.names:
                ds = lev["CellData"][name]
                c0 = ds.shape[0]
                if cells[l][name]:
                    new = np.concatenate(cells[l][name], axis=0)
                    ds.resize(c0 + new.shape[0], axis=0)
                    ds[c0:] = new
                _append_value(sl["CellDataOffsets"][name], k, c0)
            _append_value(sl["NumberOfAMRBoxes"], k, len(rows[l]))
            _append_value(sl["AMRBoxOffsets"], k, b0)
        _append_value(steps["Values"], k, t)
        self.n = k + 1
        self.t_last = t
        steps.attrs["NSteps"] = self.n
        self.f.flush()

    def close(self, complete: bool = True) -> None:
        """Close the file (its datasets' ``units`` and ``description`` set,
        :func:`undulate_shared.vtkhdf.annotate`); rename ``path.part`` to ``path`` when
        ``complete``."""
        annotate(self.f["VTKHDF"])
        self.f.close()
        if complete:
            finish(self.path)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        self.close(complete=exc_type is None)
        return False


def _append_value(ds: h5py.Dataset, k: int, value) -> None:
    ds.resize(k + 1, axis=0)
    ds[k] = value


def _layers_2d(level: int) -> int:
    """z layers of a 2D hierarchy's level in the file: 1 on level 0, 2 on finer levels (VTK
    links a box to its parent only when it has some thickness in z)."""
    return 1 if level == 0 else 2


def _vtk_cell_order(a: np.ndarray, vector: bool, dim: int, reps: int) -> np.ndarray:
    """A patch array in ``[x, y(, z)]`` index order as VTK's flat cell array, x fastest:
    ``(cells,)`` or ``(cells, 3)`` (2-vectors padded with z = 0); a 2D array is repeated on
    ``reps`` z layers (see :class:`AMRSeriesWriter`)."""
    if vector and a.shape[-1] == 2:
        a = np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)
    axes = tuple(range(dim - 1, -1, -1)) + ((dim,) if vector else ())
    a = np.transpose(a, axes)
    if dim == 2:
        a = np.broadcast_to(a, (reps,) + a.shape)
    return np.ascontiguousarray(a).reshape((-1, 3) if vector else (-1,))


def write_points(path, times, points, point_data=None, point_data_attrs=None) -> Path:
    """Lagrangian points (n_steps, n_pts, dim) as a VTKHDF PolyData series of vertices, with
    ``point_data`` (name -> ``(n_steps, n_pts[, dim])``) and its HDF5 attributes."""
    return write_polydata_series(path, times, points, point_data, connect="vertex",
                                 point_data_attrs=point_data_attrs)


def read_points(path) -> dict:
    """Read a :func:`write_points` series with h5py: ``{"t": (n_steps,), "X": (n_steps,
    n_pts, 3), "point_data": {name: (n_steps, n_pts[, 3])}, "attrs": {name: {...}}}`` (every
    step has the same points, as :class:`~ib_solver.run.simulation.Simulation` writes them;
    :func:`undulate_shared.vtkhdf.read_polydata_series`)."""
    return read_polydata_series(path)
