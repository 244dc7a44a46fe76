"""The mutable state of one immersed body between steps."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class BodyState:
    """Mutable state of one body between steps (frame-relative, SI).

    centre : (dim,) m; V : (dim,) m/s; angle : rad (2D rotation angle);
    R : (dim, dim) rotation matrix; omega : (1,) or (3,) rad/s;
    F : (dim,) hydrodynamic force (N, per unit span in 2D); T : (1,) or (3,) torque (N m).
    """

    centre: np.ndarray
    V: np.ndarray
    angle: float
    R: np.ndarray
    omega: np.ndarray
    F: np.ndarray
    T: np.ndarray

    KEYS = ("centre", "V", "angle", "R", "omega", "F", "T")

    def as_dict(self) -> dict:
        return {k: np.array(getattr(self, k), dtype=float) for k in self.KEYS}

    @classmethod
    def from_dict(cls, d) -> BodyState:
        return cls(centre=np.array(d["centre"]), V=np.array(d["V"]), angle=float(d["angle"]),
                   R=np.array(d["R"]), omega=np.array(d["omega"]), F=np.array(d["F"]),
                   T=np.array(d["T"]))
