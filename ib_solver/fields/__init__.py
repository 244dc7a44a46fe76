"""Field data on the hierarchy and the ghost fill every operator relies on.

``data`` (:class:`FaceField`, :class:`CellField`: padded patch arrays that know their
staggered location, views into one buffer per level), ``ghosts`` (the same-level copy
schedule, periodic images included), ``boundary`` (physical boundary rules per side kind),
``coarse_fine`` (coarse–fine ghosts of cell and face data, averaging down),
``face_restriction`` (synchronisation of face data), ``rowmaps`` (the sparse maps those are
applied by), ``layout`` (per-patch state layout).
"""

from ib_solver.fields.boundary import ScalarBC, VelocityBC
from ib_solver.fields.data import CellField, FaceField, G, PatchArrays

__all__ = ["G", "CellField", "FaceField", "PatchArrays", "ScalarBC", "VelocityBC"]
