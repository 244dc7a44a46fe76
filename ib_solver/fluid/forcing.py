"""Body forces on the fluid: the fringe (sponge) band.

Fringe forcing (our choice for uniform flow past a body in a periodic box, Nordström, Nordin
& Henningson 1999, SIAM J. Sci. Comput. 20:1365): in a band ``x in [x_0, x_1]`` the force
density ``rho sigma(x) (U_target - u)`` with
``sigma = sigma_max sin^2(pi (x - x_0) / (x_1 - x_0))`` relaxes the wake back to the free
stream before it re-enters the box.  It is evaluated from ``u^n`` (explicit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.fields import FaceField


@dataclass(frozen=True)
class Fringe:
    """Fringe (sponge) band relaxing the flow to the free stream ``U_inf``.

    x0, x1 : band limits along x (m); sigma_max : peak relaxation rate (1/s);
    U_inf : (dim,) free-stream velocity (m/s).
    """

    x0: float
    x1: float
    sigma_max: float
    U_inf: tuple


class FringeForce:
    """The fringe's force density on a level's faces.

    Parameters
    ----------
    level : Level
    fringe : Fringe
    rho : float
        Density [kg/m^3].
    """

    def __init__(self, level, fringe: Fringe, rho: float):
        self.level, self.fringe, self.rho = level, fringe, float(rho)
        dim = level.dim
        # sigma per component and patch, over the x extent of the patch's faces (data box)
        self.sigma = []
        for d in range(dim):
            per = []
            for p in level.patches:
                fb = p.box.faces(d)
                x = level.face_origin(d)[0] + np.arange(fb.lo[0], fb.hi[0] + 1) * level.dx
                xi = (x - fringe.x0) / (fringe.x1 - fringe.x0)
                s = np.where((xi >= 0) & (xi <= 1), fringe.sigma_max * np.sin(np.pi * xi) ** 2,
                             0.0)
                per.append(s.reshape((x.size,) + (1,) * (dim - 1)))
            self.sigma.append(per)

    def force(self, u, target, out: FaceField | None = None) -> FaceField:
        """``rho sigma(x) (target_d - u_d)`` [N/m^3] on every face of every patch (its data
        box).

        ``u`` is the velocity FaceField, ``target`` the (dim,) velocity the band relaxes to
        (m/s); ``out`` a FaceField without ghosts to overwrite (default a new one).
        """
        lev = self.level
        if out is None:
            out = FaceField(lev, 0)
        for d in range(lev.dim):
            comp = u[d]
            for k in range(len(lev.patches)):
                out[d].interior(k)[...] = self.rho * self.sigma[d][k] * (target[d]
                                                                         - comp.interior(k))
        return out
