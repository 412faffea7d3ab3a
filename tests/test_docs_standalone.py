"""The project's documentation stands alone (issue #16.7): claims stated in docs/claims.md,
no reference to files users do not have."""

from __future__ import annotations

from pathlib import Path

from proofs.catalog import CLAIM_IDS
from proofs.docs import claims_page
from proofs.result import ClaimResult
from proofs.statements import STATEMENTS

ROOT = Path(__file__).parents[1]


def test_every_claim_is_stated_in_docs_claims_md() -> None:
    page = (ROOT / "docs" / "claims.md").read_text()
    assert sorted(STATEMENTS) == sorted(CLAIM_IDS)
    for cid in CLAIM_IDS:
        section = page.split(f"\n## {cid}\n", 1)[1].split("\n## ", 1)[0]
        assert f"*Statement*: {STATEMENTS[cid]['statement']}" in section, cid
        assert f"*Checked on*: {STATEMENTS[cid]['instances']}." in section, cid
    assert "## Conventions" in page and "*General position*: no d+1 points on a hyperplane" in page


def test_the_generator_writes_the_statements() -> None:
    page = claims_page([ClaimResult("TI-prop3", "TI §2.4.1 Prop. 3", "verified", {"lps": 3})])
    assert STATEMENTS["TI-prop3"]["statement"] in page and "- lps: 3" in page


def test_no_reference_to_files_outside_the_repository() -> None:
    files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    files += sorted(
        p
        for d in ("geometry", "polytopes", "formulations", "proofs", "tripoly")
        for p in (ROOT / d).rglob("*.py")
    )
    bad = [
        str(p.relative_to(ROOT)) for p in files if "CLAIMS.md" in p.read_text() or "shared/" in p.read_text()
    ]
    assert bad == []
