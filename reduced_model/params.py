"""Physical parameters of the chain-link swimmer (Bhalla, Griffith & Patankar 2013, §2.1).

A body of length ``L`` is cut into ``N`` rigid cylindrical links of length
``h = L/N``. Link ``i`` (0-based here, 1-based in the paper) has radius
``a_i``, mass ``m_i = rho_body * pi * a_i**2 * h`` and rotational inertia
``I_i = m_i (h**2/12 + a_i**2/4)`` (a solid cylinder about a transverse axis
through its centre). Joint ``i`` joins link ``i`` and link ``i+1``
(``i = 0 .. N-2``); its muscle moment (Eq. 6) uses the bending stiffness
``E_i J_i`` and damping ``delta_i`` of link ``i`` with ``J_i = pi a_i**4/4``.

Parameters the paper does not state are *our* defaults and are marked so:
body density, the inertia formula, J, K, delta, and the Fig. 3 amplitude B.
All values are SI.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
)

DRAG_LAWS = ("taylor", "lighthill")
LIGHTHILL_LENGTHS = ("body", "link")


def _per_link(name: str, value: Any, n: int, positive: bool = True) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ParameterError(f"{name} must be a scalar or have one value per link ({n}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite")
    if positive and np.any(arr <= 0):
        raise ParameterError(f"{name} must be in (0, inf) for every link, got min {arr.min():g}")
    if not positive and np.any(arr < 0):
        raise ParameterError(f"{name} must be in [0, inf) for every link, got min {arr.min():g}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class ChainParams:
    """A chain-link swimmer and its fluid.

    Attributes
    ----------
    N : number of links (>= 2).
    L : body length (m).
    radius : link radius a_i (m), scalar or shape (N,).
    E : Young's modulus (Pa), scalar or shape (N,).
    delta : viscoelastic damping coefficient delta_i (N m^2 s), scalar or (N,).
        *Ours*: 7.6e-6 for the Table 1 body, 1.65e-12 for the Table 2 body.
    K : joint penalty spring stiffness (N/m). *Ours*: 5000 (the paper's value
        for the Table 1 body, used for both).
    rho_body : body density (kg/m^3). *Ours*: 1000.
    rho_f : fluid density (kg/m^3).
    mu : fluid dynamic viscosity (Pa s).
    f : actuation frequency (Hz).
    drag : ``"taylor"`` (Eqs. 7-8, high Re) or ``"lighthill"`` (Eqs. 9-10).
    C_N : Taylor's normal drag coefficient (Eq. 7), default 1.
    lighthill_length : the length that multiplies Eq. 9's coefficients:
        ``"body"`` (L, as printed; default) or ``"link"`` (h).
    wavelength : undulation wavelength lambda (m) in Lighthill's q = 0.09 lambda;
        ``None`` means L.
    B : preferred travelling-wave amplitude (m), Eq. 11.
    """

    N: int = 40
    L: float = 0.2
    radius: Any = 0.01
    E: Any = 0.7e6
    delta: Any = 7.6e-6
    K: float = 5000.0
    rho_body: float = 1000.0
    rho_f: float = 1000.0
    mu: float = 1e-3
    f: float = 2.0
    drag: str = "taylor"
    C_N: float = 1.0
    lighthill_length: str = "body"
    wavelength: float | None = None
    B: float = 0.025
    # derived, per link
    a: np.ndarray = field(init=False, repr=False, compare=False)
    E_arr: np.ndarray = field(init=False, repr=False, compare=False)
    delta_arr: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = require_int("N", self.N, 2, None)
        object.__setattr__(self, "N", n)
        for name in ("L", "K", "rho_body", "rho_f", "f", "B"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        object.__setattr__(self, "mu", require_nonnegative("mu", self.mu))
        object.__setattr__(self, "C_N", require_nonnegative("C_N", self.C_N))
        require_choice("drag", self.drag, DRAG_LAWS)
        require_choice("lighthill_length", self.lighthill_length, LIGHTHILL_LENGTHS)
        if self.wavelength is not None:
            object.__setattr__(self, "wavelength", require_positive("wavelength", self.wavelength))
        object.__setattr__(self, "a", _per_link("radius", self.radius, n))
        object.__setattr__(self, "E_arr", _per_link("E", self.E, n, positive=False))
        object.__setattr__(self, "delta_arr", _per_link("delta", self.delta, n, positive=False))
        if self.drag == "lighthill":
            q = 0.09 * self.lam
            if np.any(2 * q / self.a <= 1.0):
                raise ParameterError(
                    "wavelength too short for Lighthill's drag: need ln(2q/r) > 0 with q = 0.09*wavelength"
                )

    # ----- derived quantities (arrays of shape (N,)) -----
    @property
    def h(self) -> float:
        """Link length L/N (m)."""
        return self.L / self.N

    @property
    def lam(self) -> float:
        """Undulation wavelength (m); L unless given."""
        return self.L if self.wavelength is None else self.wavelength

    @property
    def m(self) -> np.ndarray:
        """Link masses rho_body * pi a^2 h (kg)."""
        return self.rho_body * np.pi * self.a**2 * self.h

    @property
    def I(self) -> np.ndarray:  # noqa: E743
        """Link rotational inertia m (h^2/12 + a^2/4) (kg m^2), solid cylinder (ours)."""
        return self.m * (self.h**2 / 12.0 + self.a**2 / 4.0)

    @property
    def J(self) -> np.ndarray:
        """Second moment of area pi a^4 / 4 (m^4) (ours)."""
        return np.pi * self.a**4 / 4.0

    @property
    def EJ(self) -> np.ndarray:
        """Bending stiffness E_i J_i (N m^2), shape (N,); joint i uses entry i."""
        return self.E_arr * self.J

    @property
    def U_w(self) -> float:
        """Wave speed L f (m/s) used to normalise speeds."""
        return self.L * self.f

    def lighthill_coefficients(self) -> tuple[np.ndarray, np.ndarray]:
        """(b_perp, b_par) of Eq. 9 per link (N s/m), with the documented length switch."""
        q = 0.09 * self.lam
        ell = self.L if self.lighthill_length == "body" else self.h
        b_perp = ell * 4 * np.pi * self.mu / (np.log(2 * q / self.a) + 0.5)
        b_par = ell * 2 * np.pi * self.mu / np.log(2 * q / self.a)
        return b_perp, b_par

    def replace(self, **changes: Any) -> ChainParams:
        """A copy with some fields changed (validated again)."""
        reject_unknown_keys("ChainParams", changes, self.field_names())
        return dataclasses.replace(self, **changes)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls) if f.init)

    @classmethod
    def from_dict(cls, values: dict[str, Any], base: ChainParams | None = None) -> ChainParams:
        reject_unknown_keys("ChainParams", values, cls.field_names())
        return dataclasses.replace(base, **values) if base is not None else cls(**values)

    def to_dict(self) -> dict[str, Any]:
        out = {}
        for name in self.field_names():
            v = getattr(self, name)
            out[name] = v.tolist() if isinstance(v, np.ndarray) else v
        return out


#: Table 1 of the paper: 20 cm eel-like rod, Taylor drag (Fig. 2, Table 3, Figs. 8, 9, 12).
TABLE1 = ChainParams(N=40, L=0.20, radius=0.01, E=0.7e6, delta=7.6e-6, K=5000.0,
                     mu=1e-3, rho_f=1000.0, f=2.0, drag="taylor", B=0.025)
#: Table 2 of the paper: 1 cm juvenile zebrafish, Lighthill drag (Figs. 3, 7). B = 0.123 cm is ours.
TABLE2 = ChainParams(N=40, L=0.01, radius=0.0005, E=0.7e6, delta=1.65e-12, K=5000.0,
                     mu=1e-3, rho_f=1000.0, f=20.0, drag="lighthill", B=0.00123)

PRESETS = {"table1": TABLE1, "table2": TABLE2}
