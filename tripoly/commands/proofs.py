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

    register_check(sub)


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
        print(json.dumps([r.to_json() for r in results]))  # one line, as every --json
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


CHECK_DESCRIPTION = """\
Settle one claim of the papers on your own configuration, exactly, with a certificate that
'tripoly verify' re-checks from the points alone.

  p0-equals-p1        TI Prop. 2: P0 = P1 (face-pair proof; needs general position)
  p2-in-p0            TI Prop. 3: P2 in P0, strictly for n >= d+3 (exact LP duals)
  convex-polygon-cut  TI Conj. 1: every convex polygon cut is valid for P2 (--fine: empty triangles)
  integral-with-cuts  whether --polytope with the cut families --cuts is integral
  facet               whether --inequality defines a facet of --polytope

exit codes: 0 verified / holds (or inconclusive: the reason is printed); 1 refuted (a
counterexample, in the certificate); 2 bad input (a file, an option, a configuration that
is not full-dimensional); 3 --max-seconds reached"""


def register_check(sub: Any) -> None:
    """Add ``tripoly check``."""
    from tripoly.cli import add_config_argument, add_limit_argument
    from tripoly.timelimit import add_max_seconds_argument

    c = sub.add_parser(
        "check",
        help="run one instance-level check on your own configuration (exit 1 when refuted)",
        description=CHECK_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    c.add_argument("claim", metavar="CHECK", help="one of: " + ", ".join(instance_checks()))
    add_config_argument(c)
    c.add_argument("--fine", action="store_true", help="empty simplices only (spanning triangulations)")
    c.add_argument(
        "--cuts",
        default="",
        help="comma-separated cut families for integral-with-cuts, e.g. clique,odd-cycle,convex-polygon",
    )
    c.add_argument(
        "--inequality",
        help='for facet: JSON {"coeffs": {"i,j": a, ...}, "rhs": b} meaning a.x <= b, '
        'e.g. \'{"coeffs": {"0,2": 1}, "rhs": 1}\'',
    )
    c.add_argument(
        "--polytope",
        default="P2",
        help="the polytope of integral-with-cuts and facet (default P2; P_rel, P_ind, ...)",
    )
    c.add_argument("--json", action="store_true", help="print the result as one line of JSON")
    c.add_argument("--certificate", metavar="FILE", help="write the certificate to FILE (for tripoly verify)")
    add_limit_argument(c)
    add_max_seconds_argument(c)
    c.set_defaults(func=cmd_check)


def _number_lines(numbers: dict[str, Any]) -> list[str]:
    lines = []
    for k, v in numbers.items():
        text = json.dumps(v, default=str) if isinstance(v, list | dict) else str(v)
        lines.append(f"  {k}: {text if len(text) <= 200 else text[:199] + '…'}")
    return lines


def _few(items: list[str], k: int = 4) -> str:
    return ", ".join(items[:k]) + (f", ... {len(items) - k} more" if len(items) > k else "")


def cmd_check(args: argparse.Namespace) -> int:
    import time

    from proofs.instance import INSTANCE_CHECKS
    from tripoly.cli import config_from_args, print_items, print_json
    from tripoly.commands._limits import bounded

    if args.claim not in INSTANCE_CHECKS:
        raise InvalidConfiguration(
            f"unknown check {args.claim!r}; choose one of {', '.join(sorted(INSTANCE_CHECKS))}"
        )
    A = config_from_args(args)
    A.require_full_dimension(f"tripoly check {args.claim}")
    t0 = time.perf_counter()
    r = bounded(lambda: INSTANCE_CHECKS[args.claim](A, args), args.max_seconds, f"check {args.claim}")
    r.seconds = time.perf_counter() - t0
    written = None
    if args.certificate:
        if r.certificate:
            write_certificate(r.certificate, args.certificate)
            written = args.certificate
        else:
            why = r.reason or f"the verdict is {r.verdict}"
            print(f"tripoly: no certificate written to {args.certificate}: {why}", file=sys.stderr)
    if args.json:
        print_json({**r.to_json(), "certificate_file": written})
    else:
        print(f"{r.claim}: {r.verdict} ({r.seconds:.2f} s)")
        print_items(_number_lines(r.numbers), args.limit, "numbers")
        if r.reason:
            print(r.reason)
        if written:
            print(f"certificate written to {written} (tripoly verify {written})")
    return 0 if r.verdict != "refuted" else 1


def main_verify(argv: list[str] | None = None) -> int:  # pragma: no cover - convenience
    from tripoly.cli import main

    return main(["verify", *(argv or sys.argv[1:])])
