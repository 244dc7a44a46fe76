"""Index space and geometry: boxes, the domain, patches, levels and the hierarchy.

``box`` (integer boxes and box lists), ``domain`` (physical extent, periodicity, per-side
boundary conditions), ``hierarchy`` (patches, levels, the hierarchy of levels), ``cluster``
(tag buffering, Berger–Rigoutsos clustering of tagged cells into boxes, proper nesting; import
it from :mod:`ib_solver.mesh.cluster`).  Nothing here holds field data: that is
:mod:`ib_solver.fields`.
"""

from ib_solver.mesh.box import Box, BoxList
from ib_solver.mesh.domain import Domain
from ib_solver.mesh.hierarchy import Hierarchy, Level, Patch


def uniform_level(n, lower, upper, bc, inflow: float = 0.0, inflow_profile: str = "uniform",
                  patches=None) -> Level:
    """The single level of a uniform hierarchy on the domain ``[lower, upper]`` with ``n``
    cells per axis (``patches[a]`` patches along axis ``a``, default one patch)."""
    dom = Domain(n=tuple(n), lower=tuple(lower), upper=tuple(upper), bc=tuple(bc),
                 inflow=inflow, inflow_profile=inflow_profile)
    return Hierarchy.uniform(dom, patches).finest


__all__ = ["Box", "BoxList", "Domain", "Hierarchy", "Level", "Patch", "uniform_level"]
