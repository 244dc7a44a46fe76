"""Linear maps between level buffers, kept as compressed sparse rows and applied by small
Numba kernels (the SciPy ``@`` costs more in dispatch than these maps cost to apply: they
run hundreds of times a step on the adaptive grid, each touching a few thousand entries).

A :class:`RowMap` holds ``rows`` (the entries of the destination buffer it writes, or None
for all of them in order) and one or two CSR matrices; :meth:`RowMap.set` writes
``dst[rows] = A @ x (+ B @ y)``, :meth:`RowMap.add` adds it.  The destination may be the
buffer ``x`` or ``y`` itself when no written entry is read (the coarse–fine ghosts are
never inputs of their own interpolation).
"""

from __future__ import annotations

import numba
import numpy as np
from scipy import sparse


@numba.njit(cache=True)
def _apply(rows, ip1, ix1, v1, x1, ip2, ix2, v2, x2, two, dst, add):
    n = ip1.size - 1
    for i in range(n):
        s = 0.0
        for j in range(ip1[i], ip1[i + 1]):
            s += v1[j] * x1[ix1[j]]
        if two:
            for j in range(ip2[i], ip2[i + 1]):
                s += v2[j] * x2[ix2[j]]
        r = rows[i] if rows.size else i
        if add:
            dst[r] += s
        else:
            dst[r] = s


_NONE_I = np.zeros(0, dtype=np.int64)
_NONE_F = np.zeros(0)


class RowMap:
    """``dst[rows] (+)= A @ x (+ B @ y)`` (module docstring)."""

    def __init__(self, rows, A, B=None):
        self.rows = _NONE_I if rows is None else np.ascontiguousarray(rows, dtype=np.int64)
        A = sparse.csr_matrix(A)
        self.A, self.B = A, None if B is None else sparse.csr_matrix(B)
        self.n = A.shape[0]
        self._a = (A.indptr.astype(np.int64), A.indices.astype(np.int64), A.data.astype(float))
        if B is not None:
            B = sparse.csr_matrix(B)
            self._b = (B.indptr.astype(np.int64), B.indices.astype(np.int64),
                       B.data.astype(float))
        else:
            self._b = (np.zeros(1, dtype=np.int64), _NONE_I, _NONE_F)
        self.two = B is not None

    def _run(self, dst, x, y, add):
        if self.n == 0:
            return
        _apply(self.rows, *self._a, x, *self._b, x if y is None else y, self.two, dst, add)

    def set(self, dst, x, y=None) -> None:
        self._run(dst, x, y, False)

    def add(self, dst, x, y=None) -> None:
        self._run(dst, x, y, True)
