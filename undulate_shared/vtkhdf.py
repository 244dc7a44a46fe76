"""VTKHDF (version 2) for ParaView: PolyData and ImageData time-series writers, a reader.

This is the one place in ``undulate`` that knows the VTKHDF layout; the I/O
modules of each package call it (:mod:`ib_solver.run.vtkhdf` adds its append-only
ImageData and OverlappingAMR series on :func:`set_header` and :func:`annotate`).  Files
are written with h5py (atomically, :func:`undulate_shared.files.atomic_path`) and read
back in the tests with VTK's ``vtkHDFReader`` (``SetStep`` selects a time step);
:func:`read_polydata_series` reads a PolyData series back with h5py.

Layout (VTKHDF 2.x specification):

* PolyData: ``/VTKHDF`` with ``NumberOfPoints`` (one entry per step),
  ``Points`` (all steps stacked, shape ``(sum n_p, 3)``), the topology groups
  ``Vertices``, ``Lines``, ``Polygons``, ``Strips`` (each with
  ``NumberOfConnectivityIds``, ``NumberOfCells``, ``Offsets``,
  ``Connectivity``), ``PointData/<name>``, and ``Steps`` holding
  ``Values`` (times), ``PointOffsets``, ``CellOffsets`` and
  ``ConnectivityIdOffsets`` (``(n_steps, 4)``, one column per topology),
  ``PartOffsets``, ``NumberOfParts`` and ``PointDataOffsets/<name>``.
  The topology (lines joining consecutive points, or bare vertices) is written
  once per step so every step is self-contained.
* ImageData: attributes ``WholeExtent``, ``Origin``, ``Spacing``,
  ``Direction``; ``PointData/<name>`` shaped ``(n_steps, nz, ny, nx[, 3])``;
  for a 2D grid the size-1 z axis is dropped (VTK 9.7 rejects it otherwise).
  ``Steps/PointDataOffsets/<name>`` count *steps*, not values.

Every dataset carries ``units`` and a one-line ``description`` attribute (:func:`annotate`;
VTK's ``vtkHDFReader`` ignores attributes on datasets): the layout's own arrays from
:data:`STRUCTURE_METADATA`, the data arrays from the writer's ``point_data_attrs`` or, for the
names the packages share, :data:`DATA_METADATA`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import h5py
import numpy as np

from undulate_shared.catalogue import Catalogue
from undulate_shared.files import atomic_path

_TOPOLOGIES = ("Vertices", "Lines", "Polygons", "Strips")

#: ``(units, description)`` of the VTKHDF layout's own datasets, by name
STRUCTURE_METADATA = Catalogue("undulate_shared.vtkhdf.STRUCTURE_METADATA", {
    "NumberOfPoints": ("1", "number of points of each step"),
    "Points": ("m", "point coordinates (x, y, z) of every step, stacked"),
    "NumberOfConnectivityIds": ("1", "number of connectivity ids of this cell kind, per step"),
    "NumberOfCells": ("1", "number of cells of this kind, per step"),
    "Offsets": ("1", "start of each cell in Connectivity, per step (with the end)"),
    "Connectivity": ("1", "point ids of the cells, per step"),
    "Values": ("s", "time of each step"),
    "PartOffsets": ("1", "first part of each step"),
    "NumberOfParts": ("1", "number of parts of each step"),
    "PointOffsets": ("1", "first point of each step in Points"),
    "CellOffsets": ("1", "first cell of each step, per cell kind (Vertices, Lines, Polygons, "
                         "Strips)"),
    "ConnectivityIdOffsets": ("1", "first connectivity id of each step, per cell kind"),
    "AMRBox": ("1", "cell-index box (i0, i1, j0, j1, k0, k1) of each patch of the level, "
                    "every step stacked"),
    "NumberOfAMRBoxes": ("1", "number of patches of the level, per step"),
    "AMRBoxOffsets": ("1", "first patch of each step in AMRBox"),
})
#: ``(units, description)`` of data arrays whose names the packages share
DATA_METADATA = Catalogue("undulate_shared.vtkhdf.DATA_METADATA", {
    "velocity": ("m/s", "velocity (x, y, z)"),
    "vorticity": ("1/s", "vorticity: omega_z in 2D, (omega_x, omega_y, omega_z) in 3D"),
    "pressure": ("Pa", "pressure (up to a constant)"),
})


def annotate(root: h5py.Group, data: Mapping[str, Mapping[str, str]] | None = None) -> None:
    """Give every dataset under ``root`` that lacks them ``units`` and ``description``
    attributes: the layout's arrays from :data:`STRUCTURE_METADATA`, offsets of data arrays
    by their array's name, data arrays (``PointData``, ``CellData``) from ``data`` (name ->
    attributes) or :data:`DATA_METADATA`.  Attributes already set are kept."""
    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        parts = name.split("/")
        leaf, parent = parts[-1], (parts[-2] if len(parts) > 1 else "")
        if parent in ("PointDataOffsets", "CellDataOffsets"):
            meta = {"units": "1", "description": f"offset of {leaf}'s first value (image data: "
                                                 "its step) of each step"}
        elif parent in ("PointData", "CellData", "FieldData"):
            given = (data or {}).get(leaf)
            meta = dict(given) if given else DATA_METADATA.attrs(leaf)
        else:
            meta = STRUCTURE_METADATA.attrs(leaf)
        for key, value in meta.items():
            if key not in obj.attrs:
                obj.attrs[key] = value

    root.visititems(visit)


def set_header(root: h5py.Group, kind: str) -> None:
    """Write the ``/VTKHDF`` group's header: ``Version`` ``[2, 2]`` and ``Type`` ``kind``
    (``"PolyData"``, ``"ImageData"``, ``"OverlappingAMR"``; a writer of a later version
    overwrites ``Version``)."""
    root.attrs["Version"] = np.array([2, 2], dtype="i8")
    # VTK expects a fixed-length ASCII string attribute.
    root.attrs.create("Type", np.bytes_(kind), dtype=h5py.string_dtype("ascii", len(kind)))


def write_polydata_series(
    path: str | Path,
    times: Sequence[float],
    points: np.ndarray,
    point_data: Mapping[str, np.ndarray] | None = None,
    connect: str = "line",
    point_data_attrs: Mapping[str, Mapping[str, str]] | None = None,
) -> Path:
    """Write a time series of point sets (optionally joined as one polyline).

    Parameters
    ----------
    path : output file (``.vtkhdf``).
    times : shape ``(n_steps,)``, the time of each step (s).
    points : shape ``(n_steps, n_points, 2 or 3)``; 2D points get ``z = 0``.
    point_data : name -> array of shape ``(n_steps, n_points)`` or
        ``(n_steps, n_points, k)``, k in 1..3 (2-vectors padded to 3).
    connect : ``"line"`` joins the points of each step in order as one
        polyline (a backbone or a chain of links); ``"vertex"`` writes one
        vertex cell per point (a cloud of Lagrangian points).
    point_data_attrs : name -> HDF5 attributes (e.g. ``units``, ``description``) of that
        ``PointData`` array (VTK ignores them; h5py readers see them).
    """
    times = np.asarray(times, dtype=float)
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 3 or pts.shape[0] != times.size or pts.shape[2] not in (2, 3):
        raise ValueError(
            f"points must have shape (n_steps={times.size}, n_points, 2|3), got {pts.shape}"
        )
    if connect not in ("line", "vertex"):
        raise ValueError(f"connect must be 'line' or 'vertex', got {connect!r}")
    n_steps, n_pts, dim = pts.shape
    if dim == 2:
        pts = np.concatenate([pts, np.zeros((n_steps, n_pts, 1))], axis=2)

    if connect == "line":
        kind_index = 1
        conn_one = np.arange(n_pts, dtype="i8")
        offs_one = np.array([0, n_pts], dtype="i8")
    else:
        kind_index = 0
        conn_one = np.arange(n_pts, dtype="i8")
        offs_one = np.arange(n_pts + 1, dtype="i8")
    n_cells_one = offs_one.size - 1

    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        root = f.create_group("VTKHDF")
        set_header(root, "PolyData")
        root.create_dataset("NumberOfPoints", data=np.full(n_steps, n_pts, dtype="i8"))
        root.create_dataset("Points", data=pts.reshape(-1, 3))
        for k, name in enumerate(_TOPOLOGIES):
            g = root.create_group(name)
            if k == kind_index:
                g.create_dataset("NumberOfConnectivityIds", data=np.full(n_steps, conn_one.size, "i8"))
                g.create_dataset("NumberOfCells", data=np.full(n_steps, n_cells_one, "i8"))
                g.create_dataset("Offsets", data=np.tile(offs_one, n_steps))
                g.create_dataset("Connectivity", data=np.tile(conn_one, n_steps))
            else:
                g.create_dataset("NumberOfConnectivityIds", data=np.zeros(n_steps, "i8"))
                g.create_dataset("NumberOfCells", data=np.zeros(n_steps, "i8"))
                g.create_dataset("Offsets", data=np.zeros(n_steps, "i8"))
                g.create_dataset("Connectivity", data=np.zeros(0, "i8"))
        pd = root.create_group("PointData")
        steps = root.create_group("Steps")
        steps.attrs["NSteps"] = n_steps
        steps.create_dataset("Values", data=times)
        steps.create_dataset("PartOffsets", data=np.arange(n_steps, dtype="i8"))
        steps.create_dataset("NumberOfParts", data=np.ones(n_steps, dtype="i8"))
        steps.create_dataset("PointOffsets", data=np.arange(n_steps, dtype="i8") * n_pts)
        cell_offs = np.zeros((n_steps, 4), dtype="i8")
        conn_offs = np.zeros((n_steps, 4), dtype="i8")
        cell_offs[:, kind_index] = np.arange(n_steps) * n_cells_one
        conn_offs[:, kind_index] = np.arange(n_steps) * conn_one.size
        steps.create_dataset("CellOffsets", data=cell_offs)
        steps.create_dataset("ConnectivityIdOffsets", data=conn_offs)
        pdo = steps.create_group("PointDataOffsets")
        for name, arr in (point_data or {}).items():
            a = np.asarray(arr, dtype=float)
            if a.shape[:2] != (n_steps, n_pts):
                raise ValueError(
                    f"point_data[{name!r}] must start with shape ({n_steps}, {n_pts}), got {a.shape}"
                )
            if a.ndim == 3 and a.shape[2] == 2:
                a = np.concatenate([a, np.zeros((n_steps, n_pts, 1))], axis=2)
            ds = pd.create_dataset(name, data=a.reshape((n_steps * n_pts,) + a.shape[2:]))
            for key, value in ((point_data_attrs or {}).get(name) or {}).items():
                ds.attrs[key] = value
            pdo.create_dataset(name, data=np.arange(n_steps, dtype="i8") * n_pts)
        annotate(root, point_data_attrs)
    return path


def write_imagedata_series(
    path: str | Path,
    times: Sequence[float],
    origin: Sequence[float],
    spacing: Sequence[float],
    point_data: Mapping[str, np.ndarray],
    point_data_attrs: Mapping[str, Mapping[str, str]] | None = None,
) -> Path:
    """Write a time series of fields sampled on a uniform grid (as VTK points).

    Parameters
    ----------
    times : shape ``(n_steps,)``.
    origin, spacing : length 2 or 3, the position of sample ``[0, 0(, 0)]`` and
        the grid spacing (m).
    point_data : name -> array of shape ``(n_steps, nx, ny[, nz])`` (scalar) or
        ``(n_steps, nx, ny[, nz], d)`` with ``d == dim`` (vector; 2-vectors are
        padded to 3). Arrays are given in ``[x, y, z]`` index order and stored
        in VTK's ``[z, y, x]`` order.
    point_data_attrs : name -> HDF5 attributes (``units``, ``description``) of that array
        (:func:`annotate`).
    """
    times = np.asarray(times, dtype=float)
    n_steps = times.size
    dim = len(origin)
    if dim not in (2, 3) or len(spacing) != dim:
        raise ValueError("origin and spacing must both have length 2 or 3")
    if not point_data:
        raise ValueError("point_data must hold at least one array")
    shape = None
    arrays = {}
    for name, arr in point_data.items():
        a = np.asarray(arr, dtype=float)
        if a.shape[0] != n_steps or a.ndim not in (dim + 1, dim + 2):
            raise ValueError(f"point_data[{name!r}] has shape {a.shape}, expected (n_steps, *grid[, d])")
        grid = a.shape[1 : dim + 1]
        if shape is None:
            shape = grid
        elif grid != shape:
            raise ValueError(f"point_data[{name!r}] grid {grid} differs from {shape}")
        if a.ndim == dim + 2:
            if a.shape[-1] == 2:
                a = np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)
            axes = (0,) + tuple(range(dim, 0, -1)) + (dim + 1,)
        else:
            axes = (0,) + tuple(range(dim, 0, -1))
        arrays[name] = np.ascontiguousarray(np.transpose(a, axes))
    extent = []
    for n in shape:
        extent += [0, n - 1]
    if dim == 2:
        extent += [0, 0]
    origin3 = list(origin) + [0.0] * (3 - dim)
    spacing3 = list(spacing) + [1.0] * (3 - dim)

    path = Path(path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as f:
        root = f.create_group("VTKHDF")
        set_header(root, "ImageData")
        root.attrs["WholeExtent"] = np.array(extent, dtype="i8")
        root.attrs["Origin"] = np.array(origin3, dtype=float)
        root.attrs["Spacing"] = np.array(spacing3, dtype=float)
        root.attrs["Direction"] = np.eye(3).ravel()
        pd = root.create_group("PointData")
        steps = root.create_group("Steps")
        steps.attrs["NSteps"] = n_steps
        steps.create_dataset("Values", data=times)
        pdo = steps.create_group("PointDataOffsets")
        for name, a in arrays.items():
            pd.create_dataset(name, data=a)
            pdo.create_dataset(name, data=np.arange(n_steps, dtype="i8"))
        annotate(root, point_data_attrs)
    return path


def read_polydata_series(path: str | Path) -> dict:
    """Read a PolyData series whose every step has the same number of points (as
    :func:`write_polydata_series` writes a backbone, a chain or a cloud of Lagrangian
    points) with h5py.

    Returns
    -------
    dict with ``t`` (n_steps,) the times (s), ``X`` (n_steps, n_pts, 3) the points (m),
    ``point_data`` ``{name: (n_steps, n_pts[, 3])}`` and ``attrs`` ``{name: {attribute:
    text}}`` (each array's HDF5 attributes, e.g. ``units`` and ``description``).

    Raises
    ------
    ValueError
        When the number of points changes between steps.
    """
    with h5py.File(path, "r") as f:
        root = f["VTKHDF"]
        t = np.asarray(root["Steps/Values"][()], float)
        n = np.asarray(root["NumberOfPoints"][()])
        if n.size and np.any(n != n[0]):
            raise ValueError(f"{path}: the number of points changes between steps")
        n_pts = int(n[0]) if n.size else 0
        X = np.asarray(root["Points"][()], float).reshape(t.size, n_pts, 3)
        data, attrs = {}, {}
        for name, ds in root["PointData"].items():
            a = np.asarray(ds[()], float)
            data[name] = a.reshape((t.size, n_pts) + a.shape[1:])
            attrs[name] = {k: (v.decode() if isinstance(v, bytes) else str(v))
                           for k, v in ds.attrs.items()}
    return {"t": t, "X": X, "point_data": data, "attrs": attrs}
