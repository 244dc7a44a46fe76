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
        self.sigma = []
        for d in range(dim):
            x = level.face_coords(d, 0)
            xi = (x - fringe.x0) / (fringe.x1 - fringe.x0)
            s = np.where((xi >= 0) & (xi <= 1), fringe.sigma_max * np.sin(np.pi * xi) ** 2, 0.0)
            self.sigma.append(s.reshape((x.size,) + (1,) * (dim - 1)))

    def force(self, u, target, out: FaceField | None = None) -> FaceField:
        """``rho sigma(x) (target_d - u_d)`` [N/m^3] on the owned faces of every patch.

        ``u`` is the velocity FaceField, ``target`` the (dim,) velocity the band relaxes to
        (m/s); ``out`` a FaceField without ghosts to overwrite (default a new one).
        """
        lev = self.level
        if out is None:
            out = FaceField(lev, 0)
        for d in range(lev.dim):
            comp = u[d]
            for k in range(len(lev.patches)):
                sl = comp.global_slices(k)
                out[d].owned(k)[...] = self.rho * self.sigma[d][sl[0]] * (target[d]
                                                                          - comp.owned(k))
        return out
