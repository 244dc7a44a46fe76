"""Field data on the hierarchy and the ghost fill every operator relies on.

``data`` (:class:`FaceField`, :class:`CellField`: padded patch arrays that know their
staggered location), ``ghosts`` (the same-level copy schedule, periodic images included),
``boundary`` (physical boundary rules per side kind).
"""

from ib_solver.fields.boundary import ScalarBC, VelocityBC
from ib_solver.fields.data import CellField, FaceField, G, PatchArrays

__all__ = ["G", "CellField", "FaceField", "PatchArrays", "ScalarBC", "VelocityBC"]
