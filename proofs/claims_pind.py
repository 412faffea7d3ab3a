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

from typing import Any

from geometry.named import convex_polygon
from polytopes.classify import classify_facet, edge_context
from polytopes.edge import P_ind, edge_graph
from polytopes.facet_orbits import antiblocking_facet_orbits
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q
from proofs.result import ClaimResult, Verdict

#: The polygons the catalog's check covers (n = 8 is measured by benchmarks/bench_facets.py).
SIZES = (6, 7)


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


@claim(
    "KITT-pind-facets",
    "KITT §3.1, §5; issue #11",
    "the facets of P_ind of the convex n-gon by dihedral orbit, each classified (bound, crossing, "
    "clique, odd-cycle, convex-polygon or new)",
    paper="open",
)
def pind_facets() -> ClaimResult:
    """The facet orbits of P_ind for the convex 6- and 7-gon (:data:`SIZES`)."""
    configs, instances = [], []
    numbers: dict[str, Any] = {
        "sizes": list(SIZES),
        "n_facets": [],
        "n_orbits": [],
        "new_orbits": [],
    }
    for n in SIZES:
        inst = pind_facet_orbits(n, cddlib=True)
        configs.append(config_from(convex_polygon(n)))
        instances.append({"edges": inst["edges"], "orbits": inst["orbits"]})
        numbers["n_facets"].append(inst["n_facets"])
        numbers["n_orbits"].append(len(inst["orbits"]))
        numbers["new_orbits"].append(inst["new_orbits"])
        numbers[f"n{n}"] = {
            "facets": inst["n_facets"],
            "orbits": len(inst["orbits"]),
            "group_order": inst["group_order"],
            "families": inst["families"],
            "new_orbits": inst["new_orbits"],
            "equals_cddlib": inst["equals_cddlib"],
        }
    complete = all(numbers[f"n{n}"]["equals_cddlib"] for n in SIZES)
    verdict: Verdict = "verified" if complete else "inconclusive"
    cert = make_certificate("KITT-pind-facets", verdict, configs, {"instances": instances}, numbers)
    names = [f"convex:{n}" for n in SIZES]
    return ClaimResult("KITT-pind-facets", "", verdict, numbers, names, cert)
