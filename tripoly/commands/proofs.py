"""Commands ``tripoly reproduce``, ``tripoly verify`` and ``tripoly check``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from geometry.errors import CertificateRejected, InvalidConfiguration
from proofs import catalog
from proofs.certificate import read_certificate, write_certificate
from proofs.result import ClaimResult


def register(sub: Any) -> None:
    """Add the proofs subcommands to the ``tripoly`` parser."""
    p = sub.add_parser("reproduce", help="check every claim of the papers, write certificates")
    p.add_argument("--only", help="comma-separated claim ids (default: all)")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--certificates", metavar="DIR", help="write DIR/ID.json per claim")
    p.add_argument("--docs", metavar="FILE", help="also write the claims page (docs/claims.md)")
    p.set_defaults(func=cmd_reproduce)

    v = sub.add_parser(
        "verify", help="re-check a certificate independently (exit 0 valid, 1 rejected, 2 malformed)"
    )
    v.add_argument("certificate", nargs="+")
    v.add_argument("--json", action="store_true")
    v.set_defaults(func=cmd_verify)

    c = sub.add_parser("check", help="run one instance-level check on your own configuration")
    c.add_argument("claim", help="one of: " + ", ".join(instance_checks()))
    c.add_argument("config")
    c.add_argument("--fine", action="store_true")
    c.add_argument("--cuts", default="", help="cut families (for integral-with-cuts)")
    c.add_argument(
        "--inequality",
        help='for \'facet\': JSON object {label: coeff} and rhs, e.g. \'{"coeffs": {"0,2": 1}, "rhs": 1}\'',
    )
    c.add_argument("--polytope", default="P2", help="polytope for integral-with-cuts / facet")
    c.add_argument("--json", action="store_true")
    c.add_argument("--certificate", metavar="FILE", help="write the certificate")
    c.set_defaults(func=cmd_check)


def instance_checks() -> list[str]:
    """Names accepted by ``tripoly check``."""
    try:
        from proofs.instance import INSTANCE_CHECKS
    except ModuleNotFoundError:
        return []
    return sorted(INSTANCE_CHECKS)


def _ids(only: str | None) -> list[str]:
    if not only:
        return list(catalog.CLAIM_IDS)
    ids = [s.strip() for s in only.split(",") if s.strip()]
    bad = [i for i in ids if i not in catalog.CLAIM_IDS]
    if bad:
        raise InvalidConfiguration(
            f"unknown claim id(s) {', '.join(bad)}; known: {', '.join(catalog.CLAIM_IDS)}"
        )
    return ids


def cmd_reproduce(args: argparse.Namespace) -> int:
    from tripoly.progress import progress_bar

    ids = _ids(args.only)
    results: list[ClaimResult] = []
    outdir = Path(args.certificates) if args.certificates else None
    if outdir:
        outdir.mkdir(parents=True, exist_ok=True)
    with progress_bar(total=len(ids), desc="claims", enabled=None if not args.json else False) as bar:
        for cid in ids:
            if hasattr(bar, "set_postfix_str"):
                bar.set_postfix_str(cid)
            r = catalog.run(cid)
            results.append(r)
            if outdir and r.certificate:
                write_certificate(r.certificate, outdir / f"{cid}.json")
            bar.update(1)
    if args.docs:
        from proofs.docs import write_claims_page

        write_claims_page(results, args.docs)
    if args.json:
        print(json.dumps([r.to_json() for r in results], indent=1))
    else:
        print(format_table(results))
        total = sum(r.seconds for r in results)
        counts: dict[str, int] = {}
        for r in results:
            counts[r.verdict] = counts.get(r.verdict, 0) + 1
        print(
            f"\n{len(results)} claims in {total:.1f} s: " + ", ".join(f"{v} {k}" for k, v in counts.items())
        )
    return 0


def format_table(results: list[ClaimResult]) -> str:
    """The reproduce table: id, source, verdict, key numbers, seconds."""
    rows = [("id", "source", "verdict", "key numbers", "s")]
    for r in results:
        nums = r.key_numbers(70) if r.verdict != "inconclusive" else (r.reason[:70])
        rows.append((r.claim, r.source, r.verdict, nums, f"{r.seconds:.1f}"))
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    out = []
    for k, row in enumerate(rows):
        out.append("  ".join(row[i].ljust(widths[i]) for i in range(4)) + "  " + row[4].rjust(6))
        if k == 0:
            out.append("-" * (sum(widths) + 16))
    return "\n".join(out)


def cmd_verify(args: argparse.Namespace) -> int:
    """Verify each certificate: the verdict its witness proves, the witness parts read, the
    ``numbers`` entries recomputed (checked) or not (unchecked).  A malformed file ends the
    run with exit 2 (one line, via the CLI framework); a rejected one gives exit 1."""
    from proofs.verifier import check

    status = 0
    report = []
    for path in args.certificate:
        cert = read_certificate(path)  # MalformedCertificate -> exit 2 via the CLI framework
        try:
            r = check(cert)
            report.append({"certificate": path, "valid": True, **r.to_json()})
            if not args.json:
                print(f"{path}: VALID ({r.verdict}) -- {r.summary}")
                print(
                    f"  witness: {len(r.witness_checked)} parts checked; numbers: "
                    f"{len(r.numbers_checked)} recomputed and equal, {len(r.numbers_unchecked)} unchecked"
                    + (f" ({_few(r.numbers_unchecked)})" if r.numbers_unchecked else "")
                )
        except CertificateRejected as e:
            status = 1
            report.append({"certificate": path, "valid": False, "reason": str(e)})
            if not args.json:
                print(f"{path}: REJECTED -- {e}")
    if args.json:
        print(json.dumps(report, separators=(",", ":")))
    return status


def _few(items: list[str], k: int = 4) -> str:
    return ", ".join(items[:k]) + (f", ... {len(items) - k} more" if len(items) > k else "")


def cmd_check(args: argparse.Namespace) -> int:
    from proofs.instance import INSTANCE_CHECKS
    from tripoly.io import load_configuration

    if args.claim not in INSTANCE_CHECKS:
        raise InvalidConfiguration(
            f"unknown check {args.claim!r}; choose one of {', '.join(sorted(INSTANCE_CHECKS))}"
        )
    A = load_configuration(args.config)
    r = INSTANCE_CHECKS[args.claim](A, args)
    if args.certificate and r.certificate:
        write_certificate(r.certificate, args.certificate)
    if args.json:
        print(json.dumps(r.to_json(), indent=1))
    else:
        print(f"{r.claim}: {r.verdict}  {r.key_numbers(200)}")
        if r.reason:
            print(r.reason)
    return 0 if r.verdict != "refuted" else 1


def main_verify(argv: list[str] | None = None) -> int:  # pragma: no cover - convenience
    from tripoly.cli import main

    return main(["verify", *(argv or sys.argv[1:])])
