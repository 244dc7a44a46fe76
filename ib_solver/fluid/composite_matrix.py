"""The composite operators assembled as sparse matrices.

Every step of a composite operator is linear in the level buffers
(:class:`~ib_solver.fields.data.PatchArrays`): averaging down or synchronising, the
same-level copies, the homogeneous physical boundary rules on a bounded domain (each ghost
beyond a side is plus or minus one entry of its patch, or zero: :func:`boundary_map`), the
coarse–fine interpolation (:mod:`ib_solver.fields.rowmaps`), the five/seven-point stencil on
each patch and the refluxing.  Composing them, in the order the
matrix-free operators apply them, on the vector ``z`` of all levels' buffers gives the
operator on the valid cells (or faces) as one sparse matrix:

    A = E (K + R) T_m ... T_1 S

with ``S`` scattering the unknowns into ``z``, each ``T_i`` the identity except on the
entries a fill step overwrites, ``K`` the level stencils, ``R`` the refluxing and ``E`` the
extraction of the valid entries.  The tests check ``A x`` against the matrix-free operator on
random vectors.  With the matrix, a two-dimensional composite Poisson problem is solved
directly (SuperLU, factorised once per hierarchy) and a viscous matrix-vector product is one
sparse product instead of a ghost fill.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse

from ib_solver.fields.face_restriction import covered_point_matrix, synchronise_component


class _Z:
    """The concatenation of per-level buffers and the fill steps on it: ``T`` is the map from
    the unknowns to ``z`` so far (``S`` first, then every step applied)."""

    def __init__(self, fields):
        self.bases = [0]
        for f in fields:
            self.bases.append(self.bases[-1] + f.buffer.size)
        self.n = self.bases[-1]
        self.T = None

    def scatter(self, rows) -> None:
        """Start from the unknowns scattered into ``z`` at ``rows``."""
        self.T = sparse.csr_matrix((np.ones(rows.size), (rows, np.arange(rows.size))),
                                   shape=(self.n, rows.size))

    def replace(self, rows, cols, vals, written) -> None:
        """Apply the step ``z[written] = M z`` (``M`` given by its entries) after the
        previous ones."""
        keep = np.ones(self.n)
        keep[written] = 0.0
        step = sparse.diags(keep, format="csr") + sparse.csr_matrix(
            (vals, (rows, cols)), shape=(self.n, self.n))
        self.T = (step @ self.T).tocsr()

    def rowmap(self, m, dst_level, x_level, y_level=None) -> None:
        """A :class:`~ib_solver.fields.rowmaps.RowMap` from level buffers to one."""
        A = m.A.tocoo()
        rows = m.rows if m.rows.size else np.arange(m.n)
        r, c, v = [rows[A.row]], [A.col + self.bases[x_level]], [A.data]
        if m.B is not None:
            B = m.B.tocoo()
            r.append(rows[B.row])
            c.append(B.col + self.bases[y_level])
            v.append(B.data)
        base = self.bases[dst_level]
        self.replace(np.concatenate(r) + base, np.concatenate(c), np.concatenate(v),
                     rows + base)

    def copies(self, field, level) -> None:
        sch = field.schedule
        if sch.dst.size:
            base = self.bases[level]
            self.replace(sch.dst + base, sch.src + base, np.ones(sch.dst.size), sch.dst + base)

    def boundary(self, field, level) -> None:
        """The physical rules of ``field`` (after its copies, as ``fill_ghosts``)."""
        if field.bc is None or field.level.all_periodic:
            return
        rows, cols, vals, written = boundary_map(field)
        base = self.bases[level]
        self.replace(rows + base, cols + base, vals, written + base)


def boundary_map(field):
    """The homogeneous physical boundary rules of a PatchArrays with ``bc`` as a linear map
    of its level buffer: ``(rows, cols, vals, written)``, the rules setting
    ``buffer[written] = 0`` and then ``buffer[rows] = vals * buffer[cols]`` (every rule of
    :mod:`ib_solver.fields.boundary` with zero boundary values writes one entry of its patch
    with a sign, or zero; edges and corners, filled axis after axis, compose to the same
    form).  Found by filling a buffer that holds ``1 + index`` in every entry: a written
    entry then holds ``+-(1 + source)`` or 0.  Raises ``ValueError`` for inhomogeneous rules."""
    buf = field.buffer
    saved = buf.copy()
    tag = np.arange(1, buf.size + 1, dtype=float)
    buf[...] = tag
    for p, a in zip(field.level.patches, field.arrays, strict=True):
        field.bc.fill(field.level, p, field.d, a, field.ghosts)
    written = np.nonzero(buf != tag)[0]
    v = buf[written].copy()
    buf[...] = saved
    nz = v != 0.0
    mag = np.abs(v[nz])
    src = mag.astype(np.int64) - 1
    if np.any(mag != src + 1) or np.any(src < 0) or np.any(src >= buf.size):
        raise ValueError("boundary_map: the physical rules are not homogeneous (a ghost is "
                         "not plus or minus one entry)")
    return written[nz], src, np.sign(v[nz]), written


def stencil(field, level_index, z: _Z, alpha: float, beta: float, out_base: int, box_of):
    """``alpha q - beta L q`` on the entries ``box_of(patch)`` of every patch (rows in an
    output space from ``out_base``, patch after patch in C order); columns in ``z``."""
    lev = field.level
    dim = lev.dim
    h2 = lev.dx**2
    rows, cols, vals = [], [], []
    o = out_base
    for k, p in enumerate(lev.patches):
        arr = field.arrays[k]
        base = z.bases[level_index] + field.offsets[k] + np.arange(arr.size).reshape(arr.shape)
        sl = box_of(p).slices(field.origins[k])
        centre = base[sl]
        r = o + np.arange(centre.size)
        rows.append(r)
        cols.append(centre.ravel())
        vals.append(np.full(r.size, alpha + 2 * dim * beta / h2))
        for a in range(dim):
            for s in (-1, 1):
                nsl = list(sl)
                nsl[a] = slice(sl[a].start + s, sl[a].stop + s)
                rows.append(r)
                cols.append(base[tuple(nsl)].ravel())
                vals.append(np.full(r.size, -beta / h2))
        o += centre.size
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals), o


def cell_operator(solver) -> sparse.csr_matrix:
    """The operator of a :class:`~ib_solver.fluid.composite.CompositeSolver` on its valid
    cells (the order of ``to_vector``)."""
    fields = solver._q
    z = _Z(fields)
    L = len(solver.levels)
    # S: the unknowns into z
    idx, _ = solver._valid_index(fields)
    z.scatter(np.concatenate([i + z.bases[l] for l, i in enumerate(idx)]))
    # fill: average down (finest first), then per level coarse-fine and copies
    for l in range(L - 1, 0, -1):
        cf = solver.cf[l]
        cf.average_down(fields[l], fields[l - 1])          # builds (and caches) its map
        z.rowmap(cf._plans[("average", fields[l].ghosts, fields[l - 1].ghosts)], l - 1, l)
    for l in range(L):
        if l > 0:
            cf = solver.cf[l]
            cf.interpolate(fields[l], fields[l - 1])
            z.rowmap(cf._plans[(None, fields[l].ghosts, fields[l - 1].ghosts)], l, l - 1, l)
        z.copies(fields[l], l)
        z.boundary(fields[l], l)
    # K and R in the output space of apply() (per level, the patches' cells)
    out_base, o = [], 0
    rows, cols, vals = [], [], []
    for l in range(L):
        out_base.append(o)
        r, c, v, o = stencil(fields[l], l, z, solver.alpha, solver.beta, o, lambda p: p.box)
        rows.append(r)
        cols.append(c)
        vals.append(v)
    for l in range(1, L):
        key = (l, fields[l].ghosts, fields[l - 1].ghosts)
        if key not in solver._reflux_plans:
            solver.apply(fields)
        R = solver._reflux_plans[key]
        for M, src in ((R.A, l), (R.B, l - 1)):
            M = M.tocoo()
            rows.append(M.row + out_base[l - 1])
            cols.append(M.col + z.bases[src])
            vals.append(M.data)
    KR = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(o, z.n))
    # E: the valid cells of the output space
    e = []
    for l, lev in enumerate(solver.levels):
        off = out_base[l]
        for k, p in enumerate(lev.patches):
            e.append(off + np.nonzero(solver.masks[l][k].ravel())[0])
            off += p.box.size
    e = np.concatenate(e)
    return (KR[e] @ z.T).tocsr()


def face_operator(helm, d: int) -> sparse.csr_matrix:
    """``-L^c`` of component ``d`` of a
    :class:`~ib_solver.fluid.composite_face.CompositeFaceHelmholtz` on its valid faces (the
    order of ``to_vector``): the viscous operator is ``alpha I + beta`` times it."""
    fields = helm._q[d]
    z = _Z(fields)
    L = len(helm.levels)
    s_rows = []
    for l, f in enumerate(fields):
        for k in range(len(f.arrays)):
            base = f.offsets[k] + np.arange(f.arrays[k].size).reshape(f.arrays[k].shape)
            s_rows.append(base[f._interior[k]][helm.masks[d][l][k]] + z.bases[l])
    z.scatter(np.concatenate(s_rows))
    for l in range(L - 1, 0, -1):
        synchronise_component(fields[l], fields[l - 1])
        plan = fields[l]._sync_plans[(id(fields[l - 1].level), fields[l - 1].ghosts)][1]
        z.rowmap(plan, l - 1, l)
    for l in range(L):
        if l > 0:
            z.copies(fields[l], l)
            z.boundary(fields[l], l)
            cf = helm.cf[l]
            cf.interpolate(fields[l], fields[l - 1])
            z.rowmap(cf._plans[(d, fields[l].ghosts, fields[l - 1].ghosts)], l, l - 1, l)
        z.copies(fields[l], l)
        z.boundary(fields[l], l)
        if helm.point_values and l + 1 < L:
            rows, A = covered_point_matrix(fields[l], fields[l + 1].level)
            A = A.tocoo()
            base = z.bases[l]
            z.replace(rows[A.row] + base, A.col + base, A.data, rows + base)
            z.copies(fields[l], l)
            z.boundary(fields[l], l)
    rows, cols, vals, o = [], [], [], 0
    for l in range(L):
        r, c, v, o = stencil(fields[l], l, z, 0.0, 1.0, o, lambda p: p.box.faces(d))
        rows.append(r)
        cols.append(c)
        vals.append(v)
    K = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(o, z.n))
    e, off = [], 0
    for l, lev in enumerate(helm.levels):
        for k, p in enumerate(lev.patches):
            e.append(off + np.nonzero(helm.masks[d][l][k].ravel())[0])
            off += p.box.faces(d).size
    e = np.concatenate(e)
    return (K[e] @ z.T).tocsr()
