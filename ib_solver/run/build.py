"""Builders: the hierarchy, the fluid, the bodies and the coupled integrator of a configuration.

Each takes a validated configuration (:func:`ib_solver.run.config.validate`) and returns one
part; :class:`ib_solver.run.simulation.Simulation` puts them together.
"""

from __future__ import annotations

import numpy as np

from ib_solver.fluid.composite_ns import CompositeINSSolver
from ib_solver.fluid.forcing import Fringe
from ib_solver.fluid.navier_stokes import INSSolver
from ib_solver.ib.adaptive import AdaptiveGrid, AMRParameters
from ib_solver.ib.bodies import (
    EelBody,
    OscillatingCylinder,
    check_inside,
    cylinder,
    free_cylinder,
)
from ib_solver.ib.bodies import sphere as make_sphere
from ib_solver.ib.frame import FollowingFrame
from ib_solver.ib.integrator import IBIntegrator
from ib_solver.ib.kernels import KERNEL_WIDTH
from ib_solver.ib.lagrangian import rotation_matrix
from ib_solver.mesh import Domain, Hierarchy
from ib_solver.mesh.gridding import GriddingParameters


def build_domain(cfg: dict) -> Domain:
    """The domain of a validated configuration (its coarsest cells from ``resolution``)."""
    dom = cfg["domain"]
    return Domain(n=tuple(cfg["_n"]), lower=tuple(map(float, dom["lower"])),
                  upper=tuple(map(float, dom["upper"])), bc=tuple(dom["bc"]),
                  inflow=float(dom["inflow"]), inflow_profile=dom["inflow_profile"])


def build_adaptive(cfg: dict) -> AdaptiveGrid | None:
    """The adaptive grid of ``cfg['amr']``, or None for a uniform run (``amr.levels`` 1)."""
    am = cfg["amr"]
    if am["levels"] == 1:
        return None
    th = am["vorticity_thresholds"]
    return AdaptiveGrid(AMRParameters(
        GriddingParameters(ratios=tuple(cfg["_ratios"]), tag_buffer=am["tag_buffer"],
                           nesting_buffer=am["nesting_buffer"], efficiency=am["efficiency"],
                           combine=am["combine"], min_size=am["min_patch"],
                           max_size=am["max_patch"]),
        regrid_interval=float(am["regrid_interval"]),
        vorticity_thresholds=None if th is None else tuple(map(float, th)),
        regrid_projection=am["regrid_projection"], tag_bodies=am["tag_bodies"],
        reuse_tolerance=(None if am["reuse_tolerance"] is None
                         else float(am["reuse_tolerance"])),
        reuse_buffer=am["reuse_buffer"]))


def build_hierarchy(cfg: dict, adaptive: AdaptiveGrid | None = None, bodies=()) -> Hierarchy:
    """One level covering the domain, cut into ``mesh.patches`` patches per axis; or, for an
    adaptive run, the hierarchy that the bodies' points at ``t = 0`` tag."""
    domain = build_domain(cfg)
    if adaptive is None:
        return Hierarchy.uniform(domain, cfg["mesh"]["patches"])
    points = []
    for b in bodies:
        c, _, ang, _ = b.prescribed(0.0)
        R = rotation_matrix(ang) if b.dim == 2 else np.eye(3)
        points.append(c + b.shape(0.0)[0] @ R.T)
    return adaptive.hierarchy(domain, points)


def build_fluid(cfg: dict, hierarchy: Hierarchy):
    """The Navier–Stokes solver of ``cfg['fluid']`` on the hierarchy: the uniform solver
    (:class:`INSSolver`) on one level, the composite one on several."""
    fl = cfg["fluid"]
    if hierarchy.n_levels > 1 or cfg["amr"]["levels"] > 1:
        return CompositeINSSolver(hierarchy, fl["rho"], fl["mu"], advection=fl["advection"],
                                  cfl=fl["cfl"], viscous_number=fl["viscous_number"],
                                  tol=cfg["amr"]["tol"],
                                  point_values=cfg["amr"]["point_values"])
    return INSSolver(hierarchy, fl["rho"], fl["mu"], advection=fl["advection"], cfl=fl["cfl"],
                     viscous_number=fl["viscous_number"], workers=fl["workers"])


def build_body(cfg: dict, h: float):
    """The body described by ``cfg['body']`` on a lattice of spacing ``h`` (or None)."""
    b = cfg["body"]
    c = [float(x) for x in b["centre"]]
    kind = b["type"]
    if kind == "none":
        return None
    if kind == "cylinder":
        return cylinder(c, b["diameter"], h)
    if kind == "sphere":
        return make_sphere(c, b["diameter"], h)
    if kind == "free_cylinder":
        return free_cylinder(c, b["diameter"], h)
    if kind == "oscillating_cylinder":
        return OscillatingCylinder(c, b["diameter"], h, b["amplitude"], b["frequency"])
    if b["kinematics"] != "curvature":          # the Carling midline (IBAMR eel2d example)
        from kinematics.carling import BODY_KINEMATICS, CarlingKinematics

        kin = CarlingKinematics(L=b["length"], f=b["tail_beat_frequency"], ramp=b["ramp"],
                                midline_kind=BODY_KINEMATICS[b["kinematics"]])
        return EelBody(kin, h, cfg["dim"], c, profile=b["profile"])
    from kinematics.curvature_law import CurvatureLaw
    from kinematics.gaits import resolve

    gait = resolve(b["gait"], results=b["gait_results"])
    law = CurvatureLaw(gait, L=b["length"], f=b["tail_beat_frequency"], ramp=b["ramp"])
    return EelBody(law, h, cfg["dim"], c, profile=b["profile"])


def build_integrator(cfg: dict, fluid: INSSolver, bodies) -> IBIntegrator:
    """The constraint-IB integrator of ``cfg['ib']``, the fringe and the following frame."""
    fl, fr, fm = cfg["fluid"], cfg["fringe"], cfg["frame"]
    for b in bodies:
        check_inside(b, fluid.level, KERNEL_WIDTH[cfg["ib"]["kernel"]])
    fringe = (Fringe(float(fr["x0"]), float(fr["x1"]), float(fr["sigma_max"]),
                     tuple(map(float, fl["U_inf"]))) if fr["enabled"] else None)
    frame = (FollowingFrame(target=float(cfg["body"]["centre"][0]), tau=float(fm["tau"]))
             if fm["enabled"] else None)
    return IBIntegrator(fluid, bodies, kernel=cfg["ib"]["kernel"],
                        projection=cfg["ib"]["projection"], fringe=fringe,
                        cfl_hard=cfg["time"]["cfl_hard"], frame=frame,
                        deformation_velocity_time=cfg["ib"]["deformation_velocity_time"])


def initial_velocity_function(cfg: dict):
    """:func:`initial_velocity` as a function ``u0(d, x)`` of the face coordinates (for a
    composite grid)."""
    fl = cfg["fluid"]
    U = [float(v) for v in fl["U_inf"]]
    A = float(fl["perturbation"])
    lo, hi = cfg["domain"]["lower"], cfg["domain"]["upper"]
    L = float(hi[0]) - float(lo[0])

    def u0(d, x):
        v = np.full(x[0].shape, U[d])
        if d == 1 and A > 0:
            v += A * np.sin(2 * np.pi * (x[0] - float(lo[0])) / L)
        return v
    return u0


def initial_velocity(cfg: dict, level) -> list[np.ndarray]:
    """The uniform ``fluid.U_inf`` plus, if ``fluid.perturbation`` > 0, the divergence-free
    cross-flow ``u_y += A sin(2 pi (x - x_lo) / L_x)`` (owned layout)."""
    fl = cfg["fluid"]
    U = fl["U_inf"]
    u0 = [np.full(level.face_shape(d), float(U[d])) for d in range(level.dim)]
    A = float(fl["perturbation"])
    if A > 0:
        # u_y depends on x only: discretely divergence-free.
        o, L = level.face_origin(1), level.upper[0] - level.lower[0]
        x = o[0] + level.dx * np.arange(u0[1].shape[0]) - level.lower[0]
        u0[1] += (A * np.sin(2 * np.pi * x / L)).reshape((-1,) + (1,) * (level.dim - 1))
    return u0
