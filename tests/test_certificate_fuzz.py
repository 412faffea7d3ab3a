"""Tampered certificates are rejected (issue #15): mutation classes over the catalog's
certificates and the search certificates, see :mod:`fuzz_certs`.

Each mutant must be rejected or malformed, unless :func:`fuzz_certs.still_true` proves by
recomputation that the mutation leaves the stated claim true; any other exception, or a
verification taking longer than the limit, is a bug.  The default run takes a seeded subset
of cheap certificates; the ``slow`` run every certificate the catalog writes.
"""

from __future__ import annotations

import collections
import json
import random
from typing import Any

import pytest
from certs import result, roundtrip
from fuzz_certs import CLASSES, mutants, outcome, still_true

FAST = (
    "TI-pentagon",
    "TI-prop2",
    "KITT-hexagon",
    "KITT-ellipse",
    "YY-kirsanov",
    "KITT-cor3",
    "KITT-pind-facets",
)


def _search_certificates() -> dict[str, dict[str, Any]]:
    from geometry.named import ellipse_points, pentagon_center, polygon_center
    from proofs.claims_kitt_lp import ELLIPSE_RATIO, ELLIPSE_T
    from tripoly.search.claims import get_claim

    out = {}
    for claim, A in (
        ("lp-integral-mwt", polygon_center(13)),
        ("p2-integral", pentagon_center()),
        ("edge-cuts-integral", ellipse_points(list(ELLIPSE_T), ELLIPSE_RATIO)),
    ):
        o = get_claim(claim).evaluate(A)
        assert o.holds is False and o.certificate
        out["search:" + claim] = roundtrip(o.certificate)
    return out


def fuzz(certs: dict[str, dict[str, Any]], per_class: int, seed: int) -> dict[str, Any]:
    """Run the mutants; return the counts per class and the failures."""
    accepted: collections.Counter[str] = collections.Counter()
    total: collections.Counter[str] = collections.Counter()
    failures: list[str] = []
    for cid, cert in certs.items():
        kind, _ = outcome(json.dumps(cert), seconds=120)
        assert kind == "accepted", f"{cid}: the original certificate is {kind}"
        rng = random.Random(f"{seed}:{cid}")
        for m in mutants(cert, rng, per_class):
            kind, report = outcome(m.text, seconds=60)
            total[m.cls] += 1
            if kind == "accepted":
                why = still_true(m, report, cert)
                if why is None:
                    accepted[m.cls] += 1
                    failures.append(f"{cid}: {m.cls} mutant accepted: {m.what}")
            elif kind not in ("rejected", "malformed"):
                failures.append(f"{cid}: {m.cls} mutant gave {kind}: {m.what} ({report})")
    counts = {c: f"{accepted[c]}/{total[c]}" for c in CLASSES}
    print("accepted (not provably true) per class:", json.dumps(counts))
    return {"counts": counts, "failures": failures, "total": sum(total.values())}


def test_fuzz_fast_subset() -> None:
    certs = {cid: roundtrip(result(cid).certificate) for cid in FAST}
    search = _search_certificates()
    certs["search:lp-integral-mwt"] = search["search:lp-integral-mwt"]
    certs["search:p2-integral"] = search["search:p2-integral"]
    got = fuzz(certs, per_class=1, seed=15)
    assert got["total"] >= 7 * len(certs) - 10
    assert not got["failures"], "\n".join(got["failures"][:20])


@pytest.mark.slow
def test_fuzz_every_catalog_certificate() -> None:
    from proofs import catalog

    certs = {}
    for cid in catalog.CLAIM_IDS:
        r = result(cid)
        if r.certificate:
            certs[cid] = roundtrip(r.certificate)
    assert len(certs) == len(catalog.CLAIM_IDS)
    certs.update(_search_certificates())
    got = fuzz(certs, per_class=3, seed=1)
    assert not got["failures"], "\n".join(got["failures"][:40])
