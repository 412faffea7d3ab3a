"""Faces of the plane graph of the edges proved in every MWT.

The edges fixed in (:mod:`formulations.mwt.skeleton`) form a plane graph containing the
hull.  Its bounded faces are triangulated independently (Yousefi-Young §4: "the remaining
edges in the MWT can be found by triangulating each remaining face independently").  A
face is *simple* when its boundary is one counter-clockwise cycle without repeated
vertices and no other component of the graph (and no isolated point) lies inside it: then
the O(k^3) dynamic program of :mod:`formulations.mwt.dp` applies.  Otherwise (holes,
dangling edges, isolated points) the face goes to the LP/IP of :mod:`formulations.mwt.lp`.

Half-edges are ordered around each vertex by exact angle (float ``atan2`` proposes, the
exact half-plane/cross-product comparator verifies and repairs; with the compiled kernels
an exact insertion sort per vertex, :func:`formulations.mwt.kernels_par.vertex_fans`).  Face cycles are the
cycles of the permutation ``next(u->v) = v->w`` with ``w`` the clockwise neighbour of ``u``
around ``v``.  Holes are located by an exact leftward ray from their leftmost vertex.
From :data:`formulations.mwt.kernels.AUTO_MIN_WORK` edges on (and where the integer
kernels may run) the links, the cycles' area signs, the location of directions and the
repeated-vertex test run compiled and in parallel (:mod:`formulations.mwt.kernels_faces`:
the same exact predicates, the same results).

Examples
--------
>>> import numpy as np
>>> P = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [2, 1]])
>>> F = build_faces(P, np.array([[0, 1], [1, 2], [2, 3], [0, 3], [0, 2]]))
>>> sorted(len(c) for c in F.simple_polygons())
[3]
>>> F.n_holed
1
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import cmp_to_key

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from formulations.mwt import kernels, kernels_faces
from formulations.mwt.exact import cross, dot

__all__ = ["Faces", "build_faces"]


def _half(dx: int, dy: int) -> int:
    return 0 if (dy > 0 or (dy == 0 and dx > 0)) else 1


def _ccw_cmp(a: tuple[int, int], b: tuple[int, int]) -> int:
    ha, hb = _half(*a), _half(*b)
    if ha != hb:
        return -1 if ha < hb else 1
    c = a[0] * b[1] - a[1] * b[0]
    return -1 if c > 0 else (1 if c < 0 else 0)


@dataclass
class Faces:
    """The faces of a plane graph on the points ``P``.

    Attributes
    ----------
    hu, hv : half-edge tails and heads (half-edge ``2i`` is ``edges[i]``, ``2i+1`` its twin)
    nxt : next half-edge along the face on the left
    cycle : cycle id of each half-edge; ``cycle_area_sign`` per cycle (+1 ccw, -1 cw, 0 flat)
    face_of_cycle : bounded face id of each cycle (``-1`` for the outer face)
    out_ptr, out_he : CSR of the half-edges leaving each vertex, counter-clockwise
    isolated_face : face id of each point with no edge (``-1`` otherwise)
    face_outer : outer (ccw) cycle of each face
    face_holes, face_points : the hole cycles and the isolated points of the faces that
        have any (sparse: ``face_holes.get(f, [])``; no Python list per face)
    compiled : the exact parallel kernels of :mod:`formulations.mwt.kernels_faces` serve
        :meth:`locate` and :meth:`simple_mask` (else the numpy twins)
    """

    P: np.ndarray
    edges: np.ndarray
    hu: np.ndarray
    hv: np.ndarray
    nxt: np.ndarray
    cycle: np.ndarray
    cycle_sign: np.ndarray
    face_of_cycle: np.ndarray
    out_ptr: np.ndarray
    out_he: np.ndarray
    isolated_face: np.ndarray
    face_outer: np.ndarray
    face_holes: dict[int, list[int]] = field(default_factory=dict)
    face_points: dict[int, list[int]] = field(default_factory=dict)
    cyc_ptr: np.ndarray = field(default_factory=lambda: np.zeros(1, dtype=np.int64))
    cyc_he: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    compiled: bool = False

    def cycle_halfedges(self, c: int) -> np.ndarray:
        """Half-edges of cycle ``c`` in order."""
        return self.cyc_he[self.cyc_ptr[c] : self.cyc_ptr[c + 1]]

    def simple_mask(self, allow_repeated: bool = False) -> np.ndarray:
        """Boolean mask of the simple faces (vectorized :meth:`is_simple`).

        With ``allow_repeated`` also the *weakly simple* faces: no hole and no isolated
        point, but a vertex repeated along the boundary (an antenna -- an edge with the
        face on both sides -- or a pinch vertex); the dynamic program solves them on the
        boundary walk (:func:`formulations.mwt.solver`), as the peer's simple-face DP does.
        """
        nf = self.n_faces
        ok = np.ones(nf, dtype=bool)
        holed = [f for f, h in self.face_holes.items() if h]
        holed += [f for f, p in self.face_points.items() if p]
        ok[np.array(holed, dtype=np.int64)] = False
        if allow_repeated:
            return ok
        if self.compiled:
            return ok & ~kernels_faces.repeated_boundary(self.hu, self.cyc_ptr, self.cyc_he, self.face_outer)
        oc = self.face_outer
        sz = self.cyc_ptr[oc + 1] - self.cyc_ptr[oc]
        fid = np.repeat(np.arange(nf), sz)
        start = np.repeat(self.cyc_ptr[oc], sz)
        pos = np.arange(fid.size) - np.repeat(np.cumsum(sz) - sz, sz)
        verts = self.hu[self.cyc_he[start + pos]]
        key = np.sort(fid.astype(np.int64) * (self.P.shape[0] + 1) + verts)
        dup = key[1:] == key[:-1]
        ok[(key[1:][dup] // (self.P.shape[0] + 1)).astype(np.int64)] = False
        return ok

    @property
    def n_faces(self) -> int:
        return int(self.face_outer.size)

    def cycle_vertices(self, c: int) -> np.ndarray:
        """Vertices of cycle ``c`` in order (the face on the left)."""
        return self.hu[self.cycle_halfedges(c)]

    def is_simple(self, f: int) -> bool:
        """Face ``f`` is a simple polygon with no holes and no isolated points inside."""
        if self.face_holes.get(f) or self.face_points.get(f):
            return False
        v = self.cycle_vertices(int(self.face_outer[f]))
        return bool(np.unique(v).size == v.size)

    @property
    def n_simple(self) -> int:
        return int(self.simple_mask().sum())

    @property
    def n_holed(self) -> int:
        return self.n_faces - self.n_simple

    def simple_polygons(self) -> list[np.ndarray]:
        return [
            self.cycle_vertices(int(self.face_outer[f])) for f in range(self.n_faces) if self.is_simple(f)
        ]

    def locate(self, u: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Face containing the directions ``u -> w`` just counter-clockwise of them.

        For each query, the face on the left of the last half-edge leaving ``u`` at or
        clockwise-before the direction ``u -> w``; for a point without edges, its face.
        Queries go in chunks of ``2^18`` (the block search's temporaries are ~8 entries a
        query).  With :attr:`compiled` one exact bisection per query in the fan, in parallel
        (:func:`formulations.mwt.kernels_faces.locate_directions`: the same faces).
        """
        if self.compiled:
            return kernels_faces.locate_directions(
                self.P,
                self.out_ptr,
                self.out_he,
                self.hv,
                self.cycle,
                self.face_of_cycle,
                self.isolated_face,
                np.asarray(u, dtype=np.int64),
                np.asarray(w, dtype=np.int64),
            )
        if self._ang.size != self.out_he.size:  # the float angles of the numpy search
            self._ang = _angles(self.P, self.hu[self.out_he], self.hv[self.out_he])
        step = 1 << 18
        if u.size > step:
            return np.concatenate(
                [self.locate(u[s : s + step], w[s : s + step]) for s in range(0, u.size, step)]
            )
        res = np.full(u.size, -1, dtype=np.int64)
        deg = self.out_ptr[u + 1] - self.out_ptr[u]
        iso = deg == 0
        res[iso] = self.isolated_face[u[iso]]
        q = np.flatnonzero(~iso)
        if not q.size:
            return res
        uu, ww = u[q], w[q]
        P = self.P
        ang = _angles(P, uu, ww)
        start = self.out_ptr[uu]
        d = deg[q]
        # searchsorted inside each vertex block, on the stored float angles
        k = _block_search(self._ang, start, d, ang)
        he = self.out_he[start + k]
        he2 = self.out_he[start + (k + 1) % d]
        ok = _in_sector(P, uu, self.hv[he], self.hv[he2], ww, d)
        bad = np.flatnonzero(~ok)
        for i in bad.tolist():
            he[i] = self._exact_sector(int(uu[i]), int(ww[i]))
        res[q] = self.face_of_cycle[self.cycle[he]]
        return res

    def _exact_sector(self, u: int, w: int) -> int:
        P = self.P
        hs = self.out_he[self.out_ptr[u] : self.out_ptr[u + 1]].tolist()
        dirs = [(int(P[self.hv[h], 0] - P[u, 0]), int(P[self.hv[h], 1] - P[u, 1])) for h in hs]
        dw = (int(P[w, 0] - P[u, 0]), int(P[w, 1] - P[u, 1]))
        best = None
        for h, dd in zip(hs, dirs, strict=True):
            if _ccw_cmp(dd, dw) <= 0 and (best is None or _ccw_cmp(dirs[hs.index(best)], dd) < 0):
                best = h
        if best is None:  # wrap: the largest direction
            best = hs[-1]
        return best

    _ang: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _angles(P: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    dx = (P[v, 0] - P[u, 0]).astype(float)
    dy = (P[v, 1] - P[u, 1]).astype(float)
    return np.mod(np.arctan2(dy, dx), 2 * np.pi)


def _block_search(ang: np.ndarray, start: np.ndarray, deg: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Index (within the block) of the last stored angle <= x, cyclically."""
    # global searchsorted on (block id, angle) pairs via an offset trick
    blk = np.repeat(np.arange(start.size), deg)
    base = np.repeat(start, deg) + (np.arange(blk.size) - np.repeat(np.cumsum(deg) - deg, deg))
    vals = ang[base] + 8.0 * blk
    k = np.searchsorted(vals, x + 8.0 * np.arange(start.size), side="right")
    off = np.cumsum(deg) - deg
    k = k - off - 1
    return np.where(k < 0, deg - 1, k)


def _in_sector(
    P: np.ndarray, u: np.ndarray, a: np.ndarray, b: np.ndarray, w: np.ndarray, deg: np.ndarray
) -> np.ndarray:
    """Exact: the direction ``u -> w`` lies in the half-open ccw sector ``[u->a, u->b)``.

    Angles are measured counter-clockwise from ``u -> a``: ``x`` precedes ``y`` iff it lies
    in an earlier half-turn, or in the same one and ``cross(x, y) > 0``.
    """
    ax, ay = P[a, 0] - P[u, 0], P[a, 1] - P[u, 1]
    bx, by = P[b, 0] - P[u, 0], P[b, 1] - P[u, 1]
    wx, wy = P[w, 0] - P[u, 0], P[w, 1] - P[u, 1]

    def half(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        c = np.sign(cross(ax, ay, x, y))
        d = np.sign(dot(ax, ay, x, y)).astype(np.int64)  # exact: int64 or Python ints
        return ~((c > 0) | ((c == 0) & (d > 0)))

    hw, hb = half(wx, wy), half(bx, by)
    cwb = np.sign(cross(wx, wy, bx, by))
    before = (hw < hb) | ((hw == hb) & (cwb > 0))
    return before | (deg == 1)


def build_faces(P: np.ndarray, edges: np.ndarray) -> Faces:
    """The faces of the plane graph with vertex set ``range(len(P))`` and ``edges``."""
    n = P.shape[0]
    E = np.asarray(edges, dtype=np.intp).reshape(-1, 2)
    k = E.shape[0]
    hu = np.empty(2 * k, dtype=np.intp)
    hv = np.empty(2 * k, dtype=np.intp)
    hu[0::2], hv[0::2] = E[:, 0], E[:, 1]
    hu[1::2], hv[1::2] = E[:, 1], E[:, 0]
    compiled = k >= kernels.AUTO_MIN_WORK and kernels.usable(P)
    if compiled:
        # the same exact counter-clockwise fans, compiled and in parallel (no lexsort)
        out_ptr, out_he = kernels.vertex_fans(P, hu, hv, n)
        badv: np.ndarray = np.zeros(0, dtype=np.intp)
    else:
        ang = _angles(P, hu, hv)
        order = np.lexsort((ang, hu))
        badv = _misordered_vertices(P, hu, hv, order)
        out_ptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(hu, minlength=n), out=out_ptr[1:])
        out_he = order.astype(np.intp, copy=False)  # order is not read again
        del order
    for v in badv.tolist():
        a, b = int(out_ptr[v]), int(out_ptr[v + 1])
        hs = out_he[a:b].tolist()
        dirs = {x: (int(P[hv[x], 0] - P[v, 0]), int(P[hv[x], 1] - P[v, 1])) for x in hs}

        def cmp(x: int, y: int, d: dict[int, tuple[int, int]] = dirs) -> int:
            return _ccw_cmp(d[x], d[y])

        out_he[a:b] = sorted(hs, key=cmp_to_key(cmp))
    if compiled:
        nxt = kernels_faces.next_halfedges(out_ptr, out_he, hv)
    else:
        pos = np.empty(2 * k, dtype=np.int64)
        pos[out_he] = np.arange(2 * k)
        twin = np.arange(2 * k) ^ 1
        # next(u->v) = the half-edge leaving v just clockwise of v->u
        tp = pos[twin]
        prev = np.where(tp == out_ptr[hv], out_ptr[hv + 1] - 1, tp - 1)
        nxt = out_he[prev]
        del pos, twin, tp, prev
    kern = kernels.enabled() and k >= kernels.AUTO_MIN_WORK
    if kern:  # one pass along nxt: the same labels and order, no sparse matrix
        cyc, cyc_ptr, cyc_he = kernels.cycles(np.ascontiguousarray(nxt, dtype=np.int64))
        ncyc = cyc_ptr.size - 1
        sizes = np.diff(cyc_ptr)
    else:
        G = coo_matrix((np.ones(2 * k), (np.arange(2 * k), nxt)), shape=(2 * k, 2 * k))
        ncyc, cyc = connected_components(G, directed=True, connection="weak")
        del G
        # cycle half-edges in order: walk all cycles in lock step (total work 2k)
        sizes = np.bincount(cyc, minlength=ncyc)
        first = np.full(ncyc, -1)
        first[cyc[::-1]] = np.arange(2 * k)[::-1]
        cyc_ptr = np.zeros(ncyc + 1, dtype=np.int64)
        np.cumsum(sizes, out=cyc_ptr[1:])
        cyc_he = np.empty(2 * k, dtype=np.intp)
        active = np.arange(ncyc)
        cur = first.copy()
        step = 0
        while active.size:
            cyc_he[cyc_ptr[active] + step] = cur[active]
            cur[active] = nxt[cur[active]]
            step += 1
            active = active[sizes[active] > step]
    if compiled:
        sign = kernels_faces.cycle_signs(P, hu, hv, cyc_ptr, cyc_he)
    else:
        sign = _cycle_signs(P, hu, hv, cyc_he, cyc_ptr, sizes)
    ccw = np.flatnonzero(sign > 0)
    face_of_cycle = np.full(ncyc, -1, dtype=np.int64)
    face_of_cycle[ccw] = np.arange(ccw.size)
    F = Faces(
        P=P,
        edges=E,
        hu=hu,
        hv=hv,
        nxt=nxt,
        cycle=cyc,
        cycle_sign=sign,
        face_of_cycle=face_of_cycle,
        out_ptr=out_ptr,
        out_he=out_he,
        isolated_face=np.full(n, -1, dtype=np.int64),
        face_outer=ccw,
        face_holes={},
        face_points={},
        cyc_ptr=cyc_ptr,
        cyc_he=cyc_he,
        compiled=compiled,
    )
    if not compiled:
        F._ang = ang[out_he] if k else np.zeros(0)
    # components that are not the outer one: locate them
    if k and kern:
        ncomp, comp = kernels.components(n, np.ascontiguousarray(E, dtype=np.int64))
    elif k:
        Gc = coo_matrix((np.ones(k), (E[:, 0], E[:, 1])), shape=(n, n))
        ncomp, comp = connected_components(Gc, directed=False)
    else:
        ncomp, comp = n, np.arange(n)
    _locate_holes(F, comp, ncomp)
    return F


def _misordered_vertices(P: np.ndarray, hu: np.ndarray, hv: np.ndarray, order: np.ndarray) -> np.ndarray:
    """Exact verification of the float angular order inside each vertex block: the
    vertices where two consecutive half-edges are out of counter-clockwise order (a
    function so that its temporaries are released on return)."""
    su, sv = hu[order], hv[order]
    same = su[1:] == su[:-1]
    dx0, dy0 = P[sv[:-1], 0] - P[su[:-1], 0], P[sv[:-1], 1] - P[su[:-1], 1]
    dx1, dy1 = P[sv[1:], 0] - P[su[1:], 0], P[sv[1:], 1] - P[su[1:], 1]
    h0 = ~((dy0 > 0) | ((dy0 == 0) & (dx0 > 0)))
    h1 = ~((dy1 > 0) | ((dy1 == 0) & (dx1 > 0)))
    c = np.sign(cross(dx0, dy0, dx1, dy1))
    good = (h0 < h1) | ((h0 == h1) & (c > 0))
    return np.unique(su[1:][same & ~good])


def _cycle_signs(
    P: np.ndarray, hu: np.ndarray, hv: np.ndarray, cyc_he: np.ndarray, cyc_ptr: np.ndarray, sizes: np.ndarray
) -> np.ndarray:
    """Exact sign of the area of every cycle (shoelace about the cycle's first vertex)."""
    ncyc = sizes.size
    if not ncyc:
        return np.zeros(0, dtype=np.int64)
    cid = np.repeat(np.arange(ncyc), sizes)
    ref = hu[cyc_he[cyc_ptr[:-1]]][cid]
    u, v = hu[cyc_he], hv[cyc_he]
    c = cross(P[u, 0] - P[ref, 0], P[u, 1] - P[ref, 1], P[v, 0] - P[ref, 0], P[v, 1] - P[ref, 1])
    if c.dtype != object and (int(np.abs(c).max(initial=0)) + 1) * (int(sizes.max()) + 1) < 2**62:
        sums = np.zeros(ncyc, dtype=np.int64)
        np.add.at(sums, cid, c)
        return np.sign(sums)
    out = np.zeros(ncyc, dtype=np.int64)
    for k in range(ncyc):
        t = sum(int(x) for x in c[cyc_ptr[k] : cyc_ptr[k + 1]].tolist())
        out[k] = (t > 0) - (t < 0)
    return out


def _locate_holes(F: Faces, comp: np.ndarray, ncomp: int) -> None:
    """Assign every component without the outer cycle (and every isolated point) to a face."""
    P = F.P
    outer_cycles = np.flatnonzero(F.cycle_sign < 0)
    # the component of the hull: the one whose cw cycle has the most negative area -- the
    # unbounded face's cycle is the unique cw cycle of the component holding the leftmost point
    leftmost = int(np.lexsort((P[:, 1], P[:, 0]))[0])
    main = comp[leftmost]
    verts_of: dict[int, list[int]] = {}
    others = np.flatnonzero(comp != main)
    if others.size:
        oc = comp[others]
        o = np.argsort(oc, kind="stable")
        oc, ov = oc[o], others[o]
        cut = np.flatnonzero(np.r_[True, oc[1:] != oc[:-1]])
        for s, e in zip(cut.tolist(), [*cut[1:].tolist(), oc.size], strict=True):
            verts_of[int(oc[s])] = ov[s:e].tolist()
    if not verts_of:
        return
    edge_comp = comp[F.edges[:, 0]] if F.edges.size else np.zeros(0, dtype=np.intp)
    # per component: its leftmost vertex and its outer (cw or flat) cycle
    pending: dict[int, tuple[int, int]] = {}
    for c, vs in verts_of.items():
        v = min(vs, key=lambda i: (int(P[i, 0]), int(P[i, 1])))
        deg = int(F.out_ptr[v + 1] - F.out_ptr[v])
        cyc = -1
        if deg:
            # the cycle through v facing left (-x): the half-edge sector containing (-1, 0)
            cyc = _outer_cycle_at(F, v)
        pending[c] = (v, cyc)
    resolved_cycle_face: dict[int, int] = {}
    hole_target: dict[int, tuple[str, int]] = {}
    for c, (v, _cyc) in pending.items():
        hole_target[c] = _ray_hit(F, v, comp, edge_comp)
    # resolve targets (a hit on another hole's outer cycle means: the same face as that hole)
    comp_of_cycle = {}
    for c, (_v, cyc) in pending.items():
        if cyc >= 0:
            comp_of_cycle[cyc] = c

    def face_of(c: int, depth: int = 0) -> int:
        kind, x = hole_target[c]
        if kind == "face":
            return x
        # x is a cycle id of another component
        if F.face_of_cycle[x] >= 0:
            return int(F.face_of_cycle[x])
        if x in resolved_cycle_face:
            return resolved_cycle_face[x]
        other = comp_of_cycle.get(x)
        if other is None or depth > len(pending):
            raise RuntimeError("hole location failed")
        f = face_of(other, depth + 1)
        resolved_cycle_face[x] = f
        return f

    for c, (v, cyc) in pending.items():
        f = face_of(c)
        if cyc >= 0:
            F.face_holes.setdefault(f, []).append(cyc)
            F.face_of_cycle[cyc] = f
        else:
            F.face_points.setdefault(f, []).append(v)
            F.isolated_face[v] = f
    del outer_cycles


def _outer_cycle_at(F: Faces, v: int) -> int:
    """The cycle through ``v`` whose face contains the direction (-1, 0) at ``v``."""
    P = F.P
    hs = F.out_he[F.out_ptr[v] : F.out_ptr[v + 1]].tolist()
    dirs = [(int(P[F.hv[h], 0] - P[v, 0]), int(P[F.hv[h], 1] - P[v, 1])) for h in hs]
    target = (-1, 0)
    best = None
    for h, d in zip(hs, dirs, strict=True):
        if _ccw_cmp(d, target) <= 0 and (best is None or _ccw_cmp(dirs[hs.index(best)], d) < 0):
            best = h
    if best is None:
        best = hs[-1]
    return int(F.cycle[best])


def _ray_hit(F: Faces, v: int, comp: np.ndarray, edge_comp: np.ndarray) -> tuple[str, int]:
    """The first skeleton element hit by the ray from ``v`` towards ``-x`` (other components).

    Returns ``("face", f)`` when the face is known directly, or ``("cycle", c)`` for the
    cycle on whose left side the ray point lies.
    """
    P = F.P
    vx, vy = int(P[v, 0]), int(P[v, 1])
    E = F.edges
    other = edge_comp != comp[v]
    a, b = E[:, 0], E[:, 1]
    ay, by_ = P[a, 1], P[b, 1]
    lo = np.minimum(ay, by_)
    hi = np.maximum(ay, by_)
    cand = np.flatnonzero(other & (lo <= vy) & (hi >= vy) & (np.minimum(P[a, 0], P[b, 0]) < vx))
    best: tuple[Fraction, int, int] | None = None  # (x, edge, vertex or -1)
    for e in cand.tolist():
        x1, y1 = int(P[a[e], 0]), int(P[a[e], 1])
        x2, y2 = int(P[b[e], 0]), int(P[b[e], 1])
        if y1 == y2:
            for xe, w0 in ((x1, int(a[e])), (x2, int(b[e]))):
                if xe < vx and (best is None or xe > best[0]):
                    best = (Fraction(xe), e, w0)
            continue
        xh = Fraction(x1) + Fraction((vy - y1) * (x2 - x1), y2 - y1)
        if xh < vx and (best is None or xh > best[0]):
            w1 = int(a[e]) if y1 == vy else (int(b[e]) if y2 == vy else -1)
            best = (xh, e, w1)
    if best is None:
        raise RuntimeError(f"no skeleton edge left of point {v}")
    _, e, w = best
    if w >= 0:
        cw = int(F.cycle[_sector_he(F, w, v)])
        fw = int(F.face_of_cycle[cw])
        return ("face", fw) if fw >= 0 else ("cycle", cw)
    h = 2 * e
    o = (int(P[b[e], 0]) - int(P[a[e], 0])) * (vy - int(P[a[e], 1])) - (int(P[b[e], 1]) - int(P[a[e], 1])) * (
        vx - int(P[a[e], 0])
    )
    if o < 0:
        h += 1
    cyc = int(F.cycle[h])
    f = int(F.face_of_cycle[cyc])
    return ("face", f) if f >= 0 else ("cycle", cyc)


def _sector_he(F: Faces, u: int, w: int) -> int:
    return F._exact_sector(u, w)
