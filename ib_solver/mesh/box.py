"""Integer index boxes: the index space of a patch hierarchy, apart from any data.

A :class:`Box` is a rectangle of cell indices ``lo[a] <= i[a] <= hi[a]`` (both ends
inclusive, as in SAMRAI and AMReX) in the index space of one level.  Boxes know nothing
of spacing, coordinates, boundary conditions or arrays; those belong to
:mod:`ib_solver.mesh.domain`, :mod:`ib_solver.mesh.hierarchy` and :mod:`ib_solver.fields`.

Face-centred data of component ``d`` on a cell box ``B`` live on the face box
:meth:`Box.faces`: ``B`` with ``hi[d] + 1``, the lower face of every cell plus the upper
face of the last one (so neighbouring patches both hold the face between them).
"""

from __future__ import annotations

from dataclasses import dataclass

from undulate_shared.validation import ParameterError


@dataclass(frozen=True)
class Box:
    """Cell indices ``lo <= i <= hi`` per axis (inclusive); empty if ``hi < lo`` on an axis.

    Parameters
    ----------
    lo, hi : tuple of int
        Lower and upper corner, 2 or 3 entries each.
    """

    lo: tuple[int, ...]
    hi: tuple[int, ...]

    def __post_init__(self):
        lo, hi = tuple(int(v) for v in self.lo), tuple(int(v) for v in self.hi)
        if len(lo) != len(hi) or len(lo) not in (1, 2, 3):
            raise ParameterError(f"Box lo and hi must have the same 1-3 entries, got {self.lo!r}, "
                                 f"{self.hi!r}")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @classmethod
    def from_shape(cls, shape, lo=None) -> Box:
        """The box of ``shape`` cells whose first cell is ``lo`` (default the origin)."""
        lo = (0,) * len(shape) if lo is None else tuple(lo)
        return cls(lo, tuple(a + m - 1 for a, m in zip(lo, shape, strict=True)))

    @property
    def dim(self) -> int:
        """Number of axes."""
        return len(self.lo)

    @property
    def shape(self) -> tuple[int, ...]:
        """Cells per axis (0 on an empty axis)."""
        return tuple(max(h - a + 1, 0) for a, h in zip(self.lo, self.hi, strict=True))

    @property
    def size(self) -> int:
        """Number of cells."""
        s = 1
        for m in self.shape:
            s *= m
        return s

    @property
    def empty(self) -> bool:
        """True when the box holds no cell."""
        return self.size == 0

    def grow(self, g) -> Box:
        """The box grown by ``g`` cells on both sides (an int, or one per axis)."""
        g = (g,) * self.dim if isinstance(g, int) else tuple(g)
        return Box(tuple(a - w for a, w in zip(self.lo, g, strict=True)),
                   tuple(h + w for h, w in zip(self.hi, g, strict=True)))

    def shift(self, offset) -> Box:
        """The box moved by the integer vector ``offset``."""
        return Box(tuple(a + o for a, o in zip(self.lo, offset, strict=True)),
                   tuple(h + o for h, o in zip(self.hi, offset, strict=True)))

    def intersection(self, other: Box) -> Box:
        """The common cells of two boxes (possibly empty)."""
        return Box(tuple(max(a, b) for a, b in zip(self.lo, other.lo, strict=True)),
                   tuple(min(a, b) for a, b in zip(self.hi, other.hi, strict=True)))

    def contains(self, other: Box) -> bool:
        """True when every cell of ``other`` is in this box (an empty box is contained)."""
        return other.empty or all(a <= b and h >= k for a, b, h, k in
                                  zip(self.lo, other.lo, self.hi, other.hi, strict=True))

    def contains_index(self, idx) -> bool:
        """True when the cell ``idx`` is in the box."""
        return all(a <= i <= h for a, i, h in zip(self.lo, idx, self.hi, strict=True))

    def faces(self, d: int) -> Box:
        """The face box of component ``d``: ``hi[d] + 1`` (both end faces)."""
        hi = list(self.hi)
        hi[d] += 1
        return Box(self.lo, tuple(hi))

    def refine(self, ratio) -> Box:
        """The box covering the same region at ``ratio`` times the resolution."""
        r = (ratio,) * self.dim if isinstance(ratio, int) else tuple(ratio)
        return Box(tuple(a * q for a, q in zip(self.lo, r, strict=True)),
                   tuple((h + 1) * q - 1 for h, q in zip(self.hi, r, strict=True)))

    def coarsen(self, ratio) -> Box:
        """The smallest box at ``1/ratio`` the resolution covering this one."""
        r = (ratio,) * self.dim if isinstance(ratio, int) else tuple(ratio)
        return Box(tuple(a // q for a, q in zip(self.lo, r, strict=True)),
                   tuple(h // q for h, q in zip(self.hi, r, strict=True)))

    def slices(self, origin) -> tuple[slice, ...]:
        """The slices selecting this box in an array whose entry 0 is the index ``origin``."""
        return tuple(slice(a - o, h - o + 1) for a, h, o in zip(self.lo, self.hi, origin,
                                                                strict=True))

    def split(self, parts) -> list[Box]:
        """The box cut into ``parts[a]`` nearly equal pieces along each axis, in C order
        (the first pieces take the extra cells)."""
        parts = tuple(int(p) for p in parts)
        if len(parts) != self.dim:
            raise ParameterError(f"parts must have {self.dim} entries, got {parts!r}")
        cuts = []
        for a, p in enumerate(parts):
            m = self.shape[a]
            if not 1 <= p <= m:
                raise ParameterError(f"parts[{a}] must be in [1, {m}] (cells along axis {a}), "
                                     f"got {p}")
            q, r = divmod(m, p)
            edges = [self.lo[a]]
            for k in range(p):
                edges.append(edges[-1] + q + (1 if k < r else 0))
            cuts.append([(edges[k], edges[k + 1] - 1) for k in range(p)])
        out = [()]
        for ax in cuts:
            out = [prev + (c,) for prev in out for c in ax]
        return [Box(tuple(c[0] for c in b), tuple(c[1] for c in b)) for b in out]


@dataclass(frozen=True)
class BoxList:
    """An ordered collection of boxes of one level (the patches' index space)."""

    boxes: tuple[Box, ...]

    def __post_init__(self):
        boxes = tuple(self.boxes)
        if not boxes:
            raise ParameterError("a BoxList needs at least one box")
        dims = {b.dim for b in boxes}
        if len(dims) != 1:
            raise ParameterError(f"boxes of one BoxList must have one dimension, got {dims}")
        object.__setattr__(self, "boxes", boxes)

    def __iter__(self):
        return iter(self.boxes)

    def __len__(self):
        return len(self.boxes)

    def __getitem__(self, k):
        return self.boxes[k]

    @property
    def size(self) -> int:
        """Cells in all boxes (counted once each if they are disjoint)."""
        return sum(b.size for b in self.boxes)

    def bounding_box(self) -> Box:
        """The smallest box containing every box."""
        return Box(tuple(min(b.lo[a] for b in self.boxes) for a in range(self.boxes[0].dim)),
                   tuple(max(b.hi[a] for b in self.boxes) for a in range(self.boxes[0].dim)))

    def disjoint(self) -> bool:
        """True when no two boxes share a cell."""
        bs = self.boxes
        return all(bs[i].intersection(bs[j]).empty for i in range(len(bs))
                   for j in range(i + 1, len(bs)))

    def covers(self, box: Box) -> bool:
        """True when the (disjoint) boxes together hold exactly the cells of ``box``."""
        return (self.disjoint() and all(box.contains(b) for b in self.boxes)
                and self.size == box.size)
