"""Verifier of ``KITT-pind-facets``: the facet orbits of P_ind of convex polygons
(independent exact path: :mod:`proofs.exact`, :mod:`proofs.strict`, :mod:`proofs.verify_kitt`'s
edge intersection graph and :func:`proofs.verify_lp.vertices_dd`; no tripoly polytope code).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs.exact import rank_mod_p
from proofs.strict import count, rational
from proofs.verifier import note_all, require, verifies
from proofs.verify_kitt import (
    Plane,
    _instances,
    bits,
    convex_polygon_cut,
    convex_position_subsets,
    independent_sets,
)
from proofs.verify_lp import vertices_dd

#: Completeness (the listed system has exactly the dissections as vertices) is re-checked
#: by double description up to this many coordinates (the hexagon has 9; the pure-Python
#: double description of the 7-gon's 283 rows in R^14 takes minutes).
DD_LIMIT = 9

FAMILIES = ("bound", "crossing", "clique", "odd-cycle", "convex-polygon", "new")


def dihedral_action(G: Plane) -> list[list[int]]:
    """The 2n symmetries of the convex n-gon as permutations of the diagonals, recomputed from
    the hull order; each is checked to preserve the crossing relation."""
    h, n = G.hull, G.n
    pos = {v: t for t, v in enumerate(h)}
    out = []
    for r in range(n):
        for flip in (False, True):
            perm = []
            for i, j in G.edges:
                a = h[((-pos[i] if flip else pos[i]) + r) % n]
                b = h[((-pos[j] if flip else pos[j]) + r) % n]
                e = (min(a, b), max(a, b))
                require(e in G.index, "a symmetry of the polygon maps a diagonal to a hull edge")
                perm.append(G.index[e])
            for k in range(G.N):
                img = 0
                for m in bits(G.cross[k]):
                    img |= 1 << perm[m]
                require(img == G.cross[perm[k]], "a dihedral symmetry does not preserve the crossings")
            out.append(perm)
    return out


def _maximal_clique(G: Plane, sup: int) -> bool:
    if any((G.cross[k] | 1 << k) & sup != sup for k in bits(sup)):
        return False  # not pairwise crossing
    return not any(G.cross[k] & sup == sup for k in range(G.N) if not sup >> k & 1)


def _chordless_odd_cycle(G: Plane, sup: int) -> bool:
    s = sup.bit_count()
    if s < 5 or s % 2 == 0 or any((G.cross[k] & sup).bit_count() != 2 for k in bits(sup)):
        return False
    start = next(bits(sup))
    seen, todo = 1 << start, [start]
    while todo:
        k = todo.pop()
        for m in bits(G.cross[k] & sup & ~seen):
            seen |= 1 << m
            todo.append(m)
    return seen == sup  # connected and 2-regular: one cycle, chordless as it is induced


def family(G: Plane, a: list[int], b: int, polygon_cuts: set[tuple[int, int]]) -> str:
    """The cut family of the primitive integer row ``a.x <= b``, recomputed (precedence as in
    :data:`polytopes.classify.FAMILY_ORDER`)."""
    nz = [k for k, x in enumerate(a) if x]
    if len(nz) == 1 and ((a[nz[0]] == -1 and b == 0) or (a[nz[0]] == 1 and b == 1)):
        return "bound"
    if any(x not in (0, 1) for x in a):
        return "new"
    sup = sum(1 << k for k in nz)
    if len(nz) == 2 and b == 1 and G.cross[nz[0]] >> nz[1] & 1:
        return "crossing"
    if len(nz) >= 3 and b == 1 and _maximal_clique(G, sup):
        return "clique"
    if 2 * b + 1 == len(nz) and _chordless_odd_cycle(G, sup):
        return "odd-cycle"
    if (sup, b) in polygon_cuts:
        return "convex-polygon"
    return "new"


def _row(o: Any, N: int, where: str) -> tuple[list[int], int]:
    coeffs = o["coeffs"]
    if not isinstance(coeffs, list) or len(coeffs) != N:
        raise MalformedCertificate(f"{where}: expected {N} coefficients")
    vec = [rational(x, where) for x in coeffs] + [rational(o["rhs"], where)]
    L = math.lcm(*(x.denominator for x in vec))
    ints = [int(x * L) for x in vec]
    g = math.gcd(*ints)
    require(g != 0, f"{where}: the zero row")
    return [x // g for x in ints[:-1]], ints[-1] // g


@verifies("KITT-pind-facets", proves="verified")
def verify_pind_facets(cert: dict[str, Any]) -> str:
    """Witness per instance (a convex polygon): ``edges`` and ``orbits`` (``coeffs``, ``rhs``,
    ``size``, ``family``).

    From the points: the diagonals, the crossings, every dissection (independent set), the
    dihedral action (:func:`dihedral_action`).  Per orbit: the row is valid on every
    dissection (then on the orbit, which the group maps onto itself), its tight dissections
    with a 1 appended have rank N mod a prime (so N affinely independent tight points: a
    facet), the orbit is expanded and its size compared, the orbits are disjoint, and the
    family is recomputed (:func:`family`).  Completeness: for at most :data:`DD_LIMIT`
    coordinates (the 6-gon) the system of all listed facets is enumerated by double
    description and must have exactly the dissections as vertices (so no facet is missing);
    above it (the 7- and 8-gon) completeness is not re-proved here and rests on the
    enumeration of the claim (``equals_cddlib``, ``reserve_safe``).  The totals and
    per-family counts are recomputed into ``numbers``.
    """
    done = []
    tops: dict[str, list[int]] = {"sizes": [], "n_facets": [], "n_orbits": [], "new_orbits": []}
    for k, (P, w) in enumerate(_instances(cert)):
        where = f"instance {k}"
        G = Plane(P, where)
        require(len(G.hull) == G.n >= 4, f"{where}: the configuration is not a convex polygon")
        G.check_edges(w["edges"], where)
        N = G.N
        X = independent_sets(G.cross, (1 << N) - 1)
        X_vec = [[m >> j & 1 for j in range(N)] for m in X]
        group = dihedral_action(G)
        cuts = set()
        for poly in convex_position_subsets(P, 3):
            sup, m, _ = convex_polygon_cut(G, poly)
            if sup.bit_count() > m:
                cuts.add((sup, m))
        orbits = w["orbits"]
        if not isinstance(orbits, list) or not orbits:
            raise MalformedCertificate(f"{where}: orbits must be a non-empty list")
        seen: set[tuple[tuple[int, ...], int]] = set()
        fams: dict[str, int] = {}
        total = 0
        for t, o in enumerate(orbits):
            ow = f"{where} orbit {t}"
            if not isinstance(o, dict):
                raise MalformedCertificate(f"{ow}: an orbit is an object")
            a, b = _row(o, N, ow)
            vals = [sum(c for c, x in zip(a, v, strict=True) if x) for v in X_vec]
            require(max(vals) <= b, f"{ow}: the row is violated by a dissection")
            tight = [[*v, 1] for v, s in zip(X_vec, vals, strict=True) if s == b]
            require(rank_mod_p(tight) == N, f"{ow}: fewer than {N} affinely independent tight dissections")
            images = {(tuple(a[i] for i in _inverse(g)), b) for g in group}
            require(not (images & seen), f"{ow}: the orbit repeats another listed orbit")
            seen |= images
            size = count(o["size"], ow)
            require(size == len(images), f"{ow}: the orbit has {len(images)} facets, not {size}")
            fam = family(G, a, b, cuts)
            require(o["family"] == fam, f"{ow}: the family is {fam}, not {o['family']!r}")
            fams[fam] = fams.get(fam, 0) + size
            total += size
        complete = N <= DD_LIMIT
        if complete:
            rows = [(tuple(Fraction(x) for x in a), Fraction(b)) for a, b in sorted(seen)]
            rows += [(tuple(Fraction(-(i == j)) for i in range(N)), Fraction(0)) for j in range(N)]
            V = vertices_dd(rows, N, Fraction(N))
            require(
                sorted(V) == sorted(tuple(Fraction(x) for x in v) for v in X_vec),
                f"{where}: the listed facets do not describe P_ind (a facet is missing)",
            )
        note_all(
            f"n{G.n}",
            {
                "facets": total,
                "orbits": len(orbits),
                "group_order": len({tuple(g) for g in group}),
                "new_orbits": sum(1 for o in orbits if o["family"] == "new"),
            },
        )
        note_all(f"n{G.n}.families", fams)
        for key, val in (
            ("sizes", G.n),
            ("n_facets", total),
            ("n_orbits", len(orbits)),
            ("new_orbits", sum(1 for o in orbits if o["family"] == "new")),
        ):
            tops[key].append(val)
        done.append(f"{G.n}-gon {total} facets in {len(orbits)} orbits" + (" (complete)" if complete else ""))
    note_all("", tops)
    return "P_ind facets: " + "; ".join(done)


def _inverse(p: list[int]) -> list[int]:
    inv = [0] * len(p)
    for i, j in enumerate(p):
        inv[j] = i
    return inv
