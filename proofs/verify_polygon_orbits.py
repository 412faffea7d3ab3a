"""Independent check of an orbit list of P_rel + clique + odd-cycle + convex polygon cuts of a
convex k-gon, read from a SQLite checkpoint (issue #11 item 6; the octagon).

The orbit search (:mod:`polytopes.orbit_bulk`) writes one representative per dihedral orbit
of vertices into a SQLite file (table ``orbits(rep TEXT, done INTEGER)``, ``rep`` =
``"D|p1,...,pN"`` for the point ``p / D``, coordinates in the order ``coordinates``).  This
script imports nothing from ``polytopes/`` or ``formulations/``: the cut system is
regenerated from the points by :func:`proofs.verify_kitt.cut_system` (brute force: maximal
cliques, chordless odd cycles, sub-polygons), the dihedral action by
:func:`proofs.verify_pind.dihedral_action` (checked to map the rows onto themselves), and

1. every representative satisfies every row exactly (integer slacks ``D b - a.p >= 0``);
2. its tight rows have rank N (modulo a prime, :func:`proofs.exact.rank_mod_p`, which
   never exceeds the rank over Q; python-flint's exact rank when installed): a vertex;
3. it is the lexicographic minimum of its orbit, and the representatives are distinct, so
   the orbits are pairwise disjoint; the orbit size is the number of distinct images;
4. the integral vertices (all orbits expanded) are exactly the dissections: the independent
   sets of the crossing graph (:func:`proofs.verify_kitt.independent_sets`).

What it does **not** re-prove is completeness (that no vertex is missing): for the heptagon
:func:`proofs.verify_kitt_orbits.check_complete` enumerates the increasing edges of every
representative off the face ``sum x = k - 3``; for the octagon that is the search itself
(10^6 tangent cones, some with 10^5 rays) and is out of reach of the pure-Python checker.

    .venv/bin/python -m proofs.verify_polygon_orbits --store FILE --config convex:8 [--json]

Examples
--------
>>> _parse("3|1,0,2")
(3, (1, 0, 2))
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import sys
from collections.abc import Iterator, Sequence
from fractions import Fraction
from typing import Any
from urllib.parse import quote

from proofs.exact import rank_mod_p
from proofs.verify_kitt import Plane, cut_system, independent_sets
from proofs.verify_pind import dihedral_action

Key = tuple[int, tuple[int, ...]]


def _parse(text: str) -> Key:
    D, p = text.split("|")
    return int(D), tuple(int(x) for x in p.split(","))


def _image(perm: Sequence[int], p: Sequence[int]) -> tuple[int, ...]:
    out = [0] * len(p)
    for j, x in enumerate(p):
        out[perm[j]] = x
    return tuple(out)


def _rank(rows: list[tuple[int, ...]]) -> int:
    try:
        import flint
    except ImportError:  # pragma: no cover - flint is a dependency of tripoly
        return rank_mod_p(rows)
    return int(flint.fmpz_mat([list(r) for r in rows]).rank())


def _rows(path: str, batch: int = 100_000) -> Iterator[tuple[str, int]]:
    db = sqlite3.connect(f"file:{quote(os.path.abspath(path))}?mode=ro", uri=True)
    try:
        cur = db.execute("SELECT rep, done FROM orbits")
        while got := cur.fetchmany(batch):
            yield from got
    finally:
        db.close()


class Failure(Exception):
    """A representative or the list fails a check."""


def verify(
    points: Sequence[tuple[Fraction, Fraction]],
    path: str,
    coordinates: Sequence[tuple[int, int]] | None = None,
) -> dict[str, Any]:
    """Run checks 1-4 of the module docstring on the checkpoint ``path``; returns the counts
    (orbits, vertices, integral, by denominator / support size / ``sum x``).  The store's
    ``coordinates`` (pairs of point indices) default to the diagonals in lexicographic order
    (the order of ``tripoly polytope P_rel``).  Raises :class:`Failure` on the first failed
    check."""
    import numpy as np

    G = Plane(list(points))
    if len(G.hull) != G.n:
        raise Failure("the points are not in convex position")
    N = G.N
    rows, counts = cut_system(G, True)
    ints: list[tuple[tuple[int, ...], int]] = []
    for a, b in rows:
        if any(x.denominator != 1 for x in a) or b.denominator != 1:
            raise Failure("a cut row is not integral")
        ints.append((tuple(int(x) for x in a), int(b)))
    group = dihedral_action(G)
    row_set = set(ints)
    for g in group:
        if not all((_image(g, a), b) in row_set for a, b in ints):
            raise Failure("a dihedral symmetry does not map the cut system onto itself")
    # the store's coordinate order -> the verifier's
    if coordinates is None:
        coordinates = [(e[0], e[1]) for e in G.edges]
    try:
        pos = [G.index[tuple(sorted(e))] for e in coordinates]  # type: ignore[index]
    except KeyError as exc:
        raise Failure(f"the coordinate {exc} is not a diagonal") from None
    if sorted(pos) != list(range(N)):
        raise Failure("the coordinates are not the diagonals, each once")
    Arr = np.array([a for a, _ in ints], dtype=np.int64)
    rhs = np.array([c for _, c in ints], dtype=np.int64)
    top = ints.index(((1,) * N, G.M))  # sum x <= k - 3: the cut of the whole polygon
    seen: set[Key] = set()
    integral: set[tuple[int, ...]] = set()
    tot = {"orbits": 0, "vertices": 0, "integral_orbits": 0, "integral_vertices": 0, "on_face_orbits": 0}
    by: dict[str, dict[str, list[int]]] = {"denominator": {}, "support": {}, "sum": {}}
    chunk: list[Key] = []

    def check(keys: list[Key]) -> None:
        if not keys:
            return
        Dv = np.array([D for D, _ in keys], dtype=np.int64)
        Pm = np.array([p for _, p in keys], dtype=np.int64)
        if int(Dv.max()) >= 2**31 or int(np.abs(Pm).max()) >= 2**31:
            raise Failure("numbers too large for the int64 check")
        slack = rhs[None, :] * Dv[:, None] - Pm @ Arr.T  # exact: |entries| < 2^40
        bad = np.nonzero((slack < 0).any(axis=1))[0]
        if len(bad):
            raise Failure(f"{_show(keys[int(bad[0])])} violates a row of the cut polytope")
        for k, (D, p) in enumerate(keys):
            tight = [ints[i][0] for i in np.nonzero(slack[k] == 0)[0].tolist()]
            if len(tight) < N or _rank(tight) != N:
                raise Failure(f"{_show((D, p))} is not a vertex (its tight rows have rank < {N})")
            images = {_image(g, p) for g in group}
            if min(images) != p:
                raise Failure(f"{_show((D, p))} is not the lexicographic minimum of its orbit")
            if (D, p) in seen:
                raise Failure(f"{_show((D, p))} is listed twice")
            seen.add((D, p))
            z = len(images)
            tot["orbits"] += 1
            tot["vertices"] += z
            if D == 1:
                tot["integral_orbits"] += 1
                tot["integral_vertices"] += z
                integral.update(images)
            if slack[k, top] == 0:
                tot["on_face_orbits"] += 1
            for name, value in (
                ("denominator", str(D)),
                ("support", str(sum(1 for x in p if x))),
                ("sum", str(Fraction(sum(p), D))),
            ):
                cell = by[name].setdefault(value, [0, 0])
                cell[0] += 1
                cell[1] += z

    for text, _ in _rows(path):
        D, q = _parse(text)
        if len(q) != N:
            raise Failure(f"a representative has {len(q)} coordinates, not {N}")
        p = [0] * N
        for j, x in enumerate(q):
            p[pos[j]] = x
        chunk.append((D, tuple(p)))
        if len(chunk) >= 20_000:
            check(chunk)
            chunk = []
    check(chunk)
    dissections = {tuple(m >> j & 1 for j in range(N)) for m in independent_sets(G.cross, (1 << N) - 1)}
    if integral != dissections:
        raise Failure(
            f"the integral vertices listed ({len(integral)}) are not exactly the {len(dissections)} dissections"
        )
    out: dict[str, Any] = {
        "group_order": len({tuple(g) for g in group}),
        "rows": len(ints),
        "row_counts": counts,
    }
    out.update(tot)
    out["fractional_orbits"] = tot["orbits"] - tot["integral_orbits"]
    out["fractional_vertices"] = tot["vertices"] - tot["integral_vertices"]
    out["dissections"] = len(dissections)
    for name, table in by.items():
        key = (lambda s: Fraction(s)) if name == "sum" else int
        out[f"by_{name}"] = {k: table[k] for k in sorted(table, key=key)}
    out["complete"] = "not re-proved (see the module docstring)"
    return out


def _show(key: Key) -> str:
    D, p = key
    return "(" + ", ".join(str(Fraction(x, D)) for x in p) + ")"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--store", required=True, help="the SQLite checkpoint of the orbit search")
    ap.add_argument("--config", default="convex:8", help="the convex polygon (a named configuration)")
    ap.add_argument("--json", action="store_true", help="print the counts as one line of JSON")
    args = ap.parse_args(argv)
    from geometry.named import by_name

    A = by_name(args.config)
    pts = [(Fraction(x), Fraction(y)) for x, y in A.points]
    try:
        out = verify(pts, args.store)
    except Failure as exc:
        print(f"verify_polygon_orbits: FAILED: {exc}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(out, separators=(",", ":")))
    else:
        print(
            f"{args.config}: {out['vertices']} vertices in {out['orbits']} orbits checked "
            f"({out['fractional_vertices']} fractional; the integral ones exactly the {out['dissections']} "
            f"dissections); completeness not re-proved"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
