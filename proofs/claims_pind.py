"""The facet classes of P_ind of the convex n-gon (claim ``KITT-pind-facets``, issue #11).

``P_ind`` (KITT §5) is the convex hull of the dissections of the convex n-gon (the
non-crossing sets of diagonals), the stable-set polytope of the crossing graph.  Its facets
are enumerated up to the dihedral group by :func:`polytopes.facet_orbits.antiblocking_facet_orbits`
(the walk on the polar about 0) and each orbit is classified by
:func:`polytopes.classify.classify_facet` against the cut families of KITT (bound, crossing,
clique, odd-cycle, convex-polygon; ``new`` when none gives it: the missing cuts).  The
certificate lists the orbit representatives; :func:`proofs.verify_pind.verify_pind_facets`
re-checks them from the points.

References
----------
.. [KITT] Y. Kyoda, K. Imai, F. Takeuchi, A. Tajima, A branch-and-cut approach for minimum
   weight triangulation, ISAAC 1997, LNCS 1350, 384-393, §3.1 and §5.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from typing import Any

from geometry.errors import MalformedCertificate
from geometry.named import convex_polygon
from polytopes.classify import classify_facet, edge_context
from polytopes.constraint import Constraint
from polytopes.edge import P_ind, edge_graph
from polytopes.facet_orbits import antiblocking_facet_orbits
from polytopes.facet_reserve import reserve_is_safe
from polytopes.symmetry import v_symmetry_group
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q
from proofs.result import ClaimResult, Verdict

#: The polygons whose enumeration the catalog's check runs (seconds each).
SIZES = (6, 7)

#: The polygons whose orbits come from a stored enumeration (minutes each:
#: ``benchmarks/bench_facets.py`` wrote the certificate), re-checked by the claim.
STORED = {8: Path(__file__).resolve().parent.parent / "docs" / "pind_facets8.cert.json"}

#: The stored 8-gon enumeration left two D8-invariant orbits unexpanded (the reserve of
#: :mod:`polytopes.facet_reserve`), recognized by their numbers of tight dissections: the
#: clique of the four long diagonals (484) and ``sum x <= 5`` (the 132 triangulations).
RESERVED_TIGHT = {8: (484, 132)}


def pind_facet_orbits(n: int, cddlib: bool = False) -> dict[str, Any]:
    """The facet orbits of P_ind(convex n-gon) as a certificate instance: ``edges`` and
    ``orbits`` (``coeffs``, ``rhs``, ``size``, ``family``), with the totals; with ``cddlib``
    the expanded orbits are compared with cddlib's complete facet list (``equals_cddlib``).

    >>> inst = pind_facet_orbits(5)
    >>> [(o["size"], o["family"]) for o in inst["orbits"]], inst["n_facets"]
    ([(5, 'bound'), (5, 'crossing'), (1, 'odd-cycle')], 11)
    """
    A = convex_polygon(n)
    G = edge_graph(A)
    P = P_ind(A)
    R = antiblocking_facet_orbits(P.vertices)
    ctx = edge_context(A)
    orbits: list[dict[str, Any]] = []
    for o in R.orbits:
        r = o.representative
        orbits.append(
            {
                "coeffs": [q(x) for x in r.coeffs],
                "rhs": q(r.rhs),
                "size": o.size,
                "family": classify_facet(r, ctx),
            }
        )
    fams: dict[str, int] = {}
    for row in orbits:
        fams[row["family"]] = fams.get(row["family"], 0) + row["size"]
    return {
        "edges": [list(e) for e in G.labels],
        "orbits": orbits,
        "n_facets": R.n_total,
        "group_order": R.group.order,
        "families": dict(sorted(fams.items())),
        "new_orbits": sum(1 for row in orbits if row["family"] == "new"),
        "seconds": R.stats.get("seconds"),
        "equals_cddlib": R.expand() == P.facet_inequalities if cddlib else None,
    }


def stored_pind_facet_orbits(n: int) -> dict[str, Any]:
    """The facet orbits of P_ind(convex n-gon) from the stored certificate of
    :data:`STORED`, re-checked on tripoly's main path: the configuration is
    ``convex_polygon(n)``, the diagonals are those of :func:`polytopes.edge.edge_graph`, each
    row is valid on every dissection with ``N`` affinely independent tight ones (exact rank,
    python-flint), its orbit under the group of the point set (nauty) has the listed size,
    its family is :func:`polytopes.classify.classify_facet`'s, and the reserve rule of
    :mod:`polytopes.facet_reserve` holds for the final lists (every orbit expanded but the
    :data:`RESERVED_TIGHT` ones; ``reserve_safe`` is its reason).  Completeness itself rests
    on the enumeration (the walk reached every neighbour of every expanded orbit).

    Raises
    ------
    MalformedCertificate
        When the stored file is not the n-gon's or a row fails a check.
    """
    import flint
    import numpy as np

    A = convex_polygon(n)
    cert = json.loads(STORED[n].read_text())
    (conf,) = cert["configurations"]
    (inst,) = cert["witness"]["instances"]
    if conf["points"] != config_from(A)["points"]:
        raise MalformedCertificate(f"{STORED[n]}: not the convex {n}-gon of geometry.named")
    G = edge_graph(A)
    if [tuple(e) for e in inst["edges"]] != [tuple(e) for e in G.labels]:
        raise MalformedCertificate(f"{STORED[n]}: the diagonals are not edge_graph's")
    X = sorted({tuple(int(x) for x in v) for v in P_ind(A).vertices})
    M = np.array(X, dtype=np.int64)
    N = M.shape[1]
    group = v_symmetry_group([tuple(map(Fraction, v)) for v in X])
    ctx = edge_context(A)
    fams: dict[str, int] = {}
    nontrivial: list[tuple[tuple[int, ...], int, int]] = []  # (a, b, tight points; -1 unless one facet)
    total = 0
    for t, o in enumerate(inst["orbits"]):
        a = tuple(int(x) for x in o["coeffs"])
        b = int(o["rhs"])
        vals = M @ np.array(a, dtype=np.int64)
        tight = M[vals == b]
        ok = int(vals.max()) <= b
        ok = ok and flint.fmpz_mat([[*map(int, r), 1] for r in tight.tolist()]).rank() == N
        ok = ok and group.orbit_size(a) == o["size"]
        fam = classify_facet(Constraint(tuple(map(Fraction, a)), Fraction(b)), ctx)
        if not ok or fam != o["family"]:
            raise MalformedCertificate(f"{STORED[n]}: orbit {t} fails the main-path check")
        fams[fam] = fams.get(fam, 0) + o["size"]
        total += o["size"]
        if b > 0:
            nontrivial.append((a, b, len(tight) if o["size"] == 1 else -1))

    def every(rows: list[tuple[tuple[int, ...], int, int]]) -> list[tuple[tuple[int, ...], int]]:
        return [(tuple(int(x) for x in g), b) for a, b, _ in rows for g in group.orbit(a)]

    res = [r for r in nontrivial if r[2] in RESERVED_TIGHT.get(n, ())]
    safe, why = reserve_is_safe(X, every([r for r in nontrivial if r not in res]), every(res))
    return {
        "edges": inst["edges"],
        "orbits": inst["orbits"],
        "config": conf,
        "n_facets": total,
        "group_order": group.order,
        "families": dict(sorted(fams.items())),
        "new_orbits": sum(1 for o in inst["orbits"] if o["family"] == "new"),
        "reserve_safe": why if safe else None,
    }


@claim(
    "KITT-pind-facets",
    "KITT §3.1, §5; issue #11",
    "the facets of P_ind of the convex n-gon by dihedral orbit, each classified (bound, crossing, "
    "clique, odd-cycle, convex-polygon or new)",
    paper="open",
)
def pind_facets() -> ClaimResult:
    """The facet orbits of P_ind for the convex 6- and 7-gon (:data:`SIZES`, enumerated and
    compared with cddlib) and the 8-gon (:data:`STORED`, re-checked by
    :func:`stored_pind_facet_orbits`)."""
    configs, instances, checks = [], [], []
    numbers: dict[str, Any] = {
        "sizes": [*SIZES, *STORED],
        "n_facets": [],
        "n_orbits": [],
        "new_orbits": [],
    }

    def add(n: int, inst: dict[str, Any], config: dict[str, Any], check: str) -> None:
        """Record one n: its certificate instance and its summary (``check`` names the
        key that says the orbit list is complete: cddlib's set, or the reserve rule)."""
        configs.append(config)
        instances.append({"edges": inst["edges"], "orbits": inst["orbits"]})
        summary = {
            "facets": inst["n_facets"],
            "orbits": len(inst["orbits"]),
            "group_order": inst["group_order"],
            "families": inst["families"],
            "new_orbits": inst["new_orbits"],
            check: inst[check],
        }
        numbers[f"n{n}"] = summary
        numbers["n_facets"].append(summary["facets"])
        numbers["n_orbits"].append(summary["orbits"])
        numbers["new_orbits"].append(summary["new_orbits"])
        checks.append(bool(inst[check]))

    for n in SIZES:
        add(n, pind_facet_orbits(n, cddlib=True), config_from(convex_polygon(n)), "equals_cddlib")
    for n in STORED:
        st = stored_pind_facet_orbits(n)
        add(n, st, st["config"], "reserve_safe")
    complete = all(checks)
    verdict: Verdict = "verified" if complete else "inconclusive"
    cert = make_certificate("KITT-pind-facets", verdict, configs, {"instances": instances}, numbers)
    names = [f"convex:{n}" for n in (*SIZES, *STORED)]
    return ClaimResult("KITT-pind-facets", "", verdict, numbers, names, cert)
