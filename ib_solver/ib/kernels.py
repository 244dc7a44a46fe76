"""Regularised delta-function kernels of the immersed boundary method.

The discrete delta function is the tensor product of a one-dimensional kernel,
``delta_h(x) = prod_a phi((x_a) / h) / h``, with ``phi`` dimensionless and of
compact support of ``width`` grid cells.  Two kernels are provided:

``IB_4``
    Peskin's four-point kernel (Peskin 2002, Acta Numerica 11:479, eq. 6.27)::

        phi(r) = (3 - 2|r| + sqrt(1 + 4|r| - 4 r^2)) / 8        0 <= |r| < 1
               = (5 - 2|r| - sqrt(-7 + 12|r| - 4 r^2)) / 8      1 <= |r| < 2
               = 0                                               otherwise

    It satisfies, for every shift ``s``: the even/odd partition of unity
    ``sum_{j even} phi(s - j) = sum_{j odd} phi(s - j) = 1/2``, the first
    moment ``sum_j (s - j) phi(s - j) = 0`` and the sum of squares
    ``sum_j phi(s - j)^2 = 3/8``.

``IB_3``
    Roma, Peskin & Berger (1999, J. Comput. Phys. 153:509) three-point
    kernel::

        phi(r) = (1 + sqrt(1 - 3 r^2)) / 3                     0 <= |r| < 1/2
               = (5 - 3|r| - sqrt(-2 + 6|r| - 3 r^2)) / 6     1/2 <= |r| < 3/2
               = 0                                              otherwise

    It satisfies the partition of unity, the first moment condition and
    ``sum_j phi(s - j)^2 = 1/2``.

The stencil of a point at grid coordinate ``s`` (position measured in grid
spacings from the array's origin) is the ``width`` consecutive indices
starting at ``ceil(s - width / 2)``; indices whose kernel weight vanishes are
harmless.  The kernels are selected by an integer id in the Numba code
(:data:`KERNEL_ID`) so that the transfer loops need no function pointers.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from undulate_shared.validation import require_choice

#: Kernel name -> integer id used inside the Numba loops.
KERNEL_ID = {"IB_4": 4, "IB_3": 3}
#: Kernel name -> support width in grid cells.
KERNEL_WIDTH = {"IB_4": 4, "IB_3": 3}


@numba.njit(cache=True)
def phi(kind, r):
    """One-dimensional kernel ``phi(r)`` (dimensionless) for kernel id ``kind``."""
    a = abs(r)
    if kind == 4:
        if a < 1.0:
            return (3.0 - 2.0 * a + math.sqrt(max(1.0 + 4.0 * a - 4.0 * a * a, 0.0))) * 0.125
        if a < 2.0:
            return (5.0 - 2.0 * a - math.sqrt(max(-7.0 + 12.0 * a - 4.0 * a * a, 0.0))) * 0.125
        return 0.0
    # kind == 3
    if a < 0.5:
        return (1.0 + math.sqrt(max(1.0 - 3.0 * a * a, 0.0))) / 3.0
    if a < 1.5:
        return (5.0 - 3.0 * a - math.sqrt(max(-2.0 + 6.0 * a - 3.0 * a * a, 0.0))) / 6.0
    return 0.0


@numba.njit(cache=True)
def stencil_start(s, width):
    """First index of the ``width``-point stencil of grid coordinate ``s``."""
    return int(math.ceil(s - 0.5 * width))


@numba.njit(cache=True)
def weights_1d(kind, width, s, out):
    """Fill ``out[:width]`` with ``phi(s - j)`` for the stencil of ``s``; return its start ``j0``."""
    j0 = stencil_start(s, width)
    for k in range(width):
        out[k] = phi(kind, s - (j0 + k))
    return j0


def kernel_id(name: str) -> int:
    """Integer id of a kernel name (``"IB_4"`` or ``"IB_3"``), validated."""
    require_choice("kernel", name, KERNEL_ID)
    return KERNEL_ID[name]


def evaluate(name: str, r: np.ndarray) -> np.ndarray:
    """Vectorised ``phi(r)`` for kernel ``name``; ``r`` in grid spacings, any shape."""
    kind = kernel_id(name)
    r = np.asarray(r, dtype=float)
    out = np.empty(r.size)
    for i, v in enumerate(r.ravel()):
        out[i] = phi(kind, float(v))
    return out.reshape(r.shape)
