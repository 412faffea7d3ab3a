"""Certificates: the JSON a user re-checks without trusting the code that found it.

Schema (every rational is a string ``"p/q"`` or ``"p"``)::

    {
      "format": "tripoly-certificate/1",
      "claim": "TI-pentagon",
      "verdict": "verified" | "refuted" | "holds-on-instances" | "inconclusive",
      "configuration": {"name": ..., "points": [["0", "0"], ...], "sha256": ...},
        -- or "configurations": [{...}, ...] for claims checked on several instances
      "witness": {...}          -- claim specific, documented by each verifier function
      "numbers": {...}          -- compared where the verifier recomputes them, else
                                   reported as unchecked; never trusted
    }

``sha256`` is the digest of the canonical point list (:func:`proofs.exact.canonical_digest`).
It is an integrity check only -- a certificate whose points were edited is rejected before
anything else -- while every verifier also recomputes from the points all it uses and
compares the configuration-dependent numbers the witness states (counts of simplices,
pairs, triangulations...), so a changed configuration fails even with a matching digest.

The contract of a certificate type
----------------------------------
Every certificate type -- the catalog's, ``tripoly check``'s, the search's, and the new
ones (orbit-wise facets, regularity heights and Farkas certificates, MWT gap records) --
follows these rules (issue #15).  ``tests/test_certificate_fuzz.py`` holds each type to
them by tampering.

1. **The witness decides the verdict.**  Register the verifier function with
   ``@verifies(claim_id, proves=VERDICT)`` when its witness can prove only one verdict, or
   return :func:`proofs.verifier.proved` ``(verdict, summary)`` when the witness decides.
   ``verified`` needs a proof of the (existential or instance-level) statement itself,
   ``holds-on-instances`` the list of instances a universal statement was checked on,
   ``refuted`` a checked counterexample.  Never read ``cert["verdict"]``:
   :func:`proofs.verifier.check` compares and rejects a different stated verdict.
2. **Parse with** :mod:`proofs.strict` **only.**  Rationals by
   :func:`proofs.strict.rational` (integers and ``"p/q"`` in lowest terms, bounded digits;
   no exponent, decimal or float forms); point indices by :func:`proofs.strict.index`
   (``0 <= i < n``, no negative wrap-around); simplex and edge labels by
   :func:`simplex_key` / :func:`proofs.strict.label` with ``n`` and the size of the
   dimension (strictly increasing: sorted, no repeats); ordered point lists (polygons,
   cycles) by :func:`proofs.strict.indices`; labels written as text (``"0,2,5"``) by
   :func:`proofs.strict.label_text`; integers and flags by :func:`proofs.strict.integer`,
   :func:`proofs.strict.count`, :func:`proofs.strict.flag`; sparse vectors by
   :func:`vector_from` (no repeated coordinate).  Never ``int(v)``, ``Fraction(v)``,
   ``sorted(...)`` on witness data: they accept ``"1e5"``, ``True``, ``3.7`` and aliases.
   Constraint names are looked up in the verifier's own canonically keyed rows, so a
   non-canonical or invented name is no row.
3. **Every witness part is read.**  :func:`proofs.verifier.check` tracks the keys the
   verifier reads; an unread part is malformed (nothing vouches for it).  Informational
   values belong in ``numbers``.
4. **Recompute, never read, what the claim states.**  Counts, values, vertex-ness (the
   rank of the tight rows), facet-ness (affinely independent tight points or the
   verifier's own maximum) and the instance itself: a claim about a named instance checks
   it (order type of the pentagon + center, convexity of a polygon, the axis ratio of the
   ellipse).  Record each recomputed ``numbers`` entry with
   :func:`proofs.verifier.note` (dotted path, ``"instances.2.fixed_out"``): it is then
   compared; the others are listed as unchecked by ``tripoly verify``.
5. **Hostile input is malformed, fast.**  Files go through :func:`parse_certificate`
   (:func:`proofs.strict.load_json`: size, nesting depth, list and string lengths, digits);
   a verifier that loops over witness data should bound it by the recomputed sizes.

Examples
--------
>>> cert = make_certificate("X", "verified", {"points": [["0", "0"], ["1", "0"]]}, {})
>>> points_of(cert["configuration"])[1]
(Fraction(1, 1), Fraction(0, 1))
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from geometry.errors import MalformedCertificate
from proofs.exact import Point, canonical_digest, fstr, points_from_strings
from proofs.strict import MAX_BYTES, label, load_json

FORMAT = "tripoly-certificate/1"


def q(x: Fraction | int) -> str:
    """A rational as a certificate string."""
    return fstr(Fraction(x))


def config_entry(points: Sequence[Sequence[Any]], name: str = "") -> dict[str, Any]:
    """A configuration block with its digest, from Fractions or strings."""
    strs = [[q(Fraction(x)) if not isinstance(x, str) else x for x in p] for p in points]
    pts = points_from_strings(strs)
    return {"name": name, "points": strs, "sha256": canonical_digest(pts)}


def config_from(A: Any) -> dict[str, Any]:
    """A configuration block from a :class:`geometry.PointConfiguration`."""
    return config_entry(A.points, A.name)


def make_certificate(
    claim: str,
    verdict: str,
    configuration: dict[str, Any] | list[dict[str, Any]] | None,
    witness: dict[str, Any],
    numbers: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Assemble a certificate dict (adding digests where missing)."""
    cert: dict[str, Any] = {"format": FORMAT, "claim": claim, "verdict": verdict}
    if isinstance(configuration, list):
        cert["configurations"] = [_with_digest(c) for c in configuration]
    elif configuration is not None:
        cert["configuration"] = _with_digest(configuration)
    cert["witness"] = witness
    if numbers:
        cert["numbers"] = numbers
    return cert


def _with_digest(c: dict[str, Any]) -> dict[str, Any]:
    if "sha256" in c:
        return c
    return config_entry(c["points"], c.get("name", ""))


def points_of(entry: Any) -> list[Point]:
    """Parse a configuration block and check its digest."""
    if not isinstance(entry, dict) or "points" not in entry:
        raise MalformedCertificate("a configuration block must be an object with 'points'")
    pts = points_from_strings(entry["points"])
    digest = entry.get("sha256")
    if digest is not None and digest != canonical_digest(pts):
        from geometry.errors import CertificateRejected

        raise CertificateRejected(
            f"configuration {entry.get('name', '')!r} was changed after the certificate was made "
            "(sha256 mismatch)"
        )
    return pts


def write_certificate(cert: dict[str, Any], path: str | Path) -> None:
    """Write a certificate as indented JSON."""
    Path(path).write_text(json.dumps(cert, indent=1, sort_keys=False) + "\n")


def read_certificate(path: str | Path) -> dict[str, Any]:
    """Read and structurally validate a certificate file (:func:`parse_certificate`)."""
    try:
        size = Path(path).stat().st_size
        if size > MAX_BYTES:
            raise MalformedCertificate(f"{path}: {size} bytes, more than the limit of {MAX_BYTES}")
        data = Path(path).read_bytes()
    except OSError as e:
        raise MalformedCertificate(f"cannot read {path}: {e.strerror}") from None
    return parse_certificate(data, str(path))


def parse_certificate(text: str | bytes, where: str = "certificate") -> dict[str, Any]:
    """Parse certificate text within the limits of :mod:`proofs.strict` and check its
    top-level structure; every failure is a one-line :class:`MalformedCertificate`."""
    path = where
    cert = load_json(text, where)
    if not isinstance(cert, dict):
        raise MalformedCertificate(f"{path}: a certificate is a JSON object")
    for key in ("claim", "verdict", "witness"):
        if key not in cert:
            raise MalformedCertificate(f"{path}: missing key {key!r}")
    if "configuration" not in cert and "configurations" not in cert:
        raise MalformedCertificate(f"{path}: missing 'configuration' or 'configurations'")
    return cert


def simplex_key(
    s: Any, where: str = "simplex", n: int | None = None, size: int | None = None
) -> tuple[int, ...]:
    """A simplex from a JSON list of point indices, which must be canonical: strictly
    increasing (sorted, no repeats), each ``0 <= i < n`` (``i >= 0`` when ``n`` is not
    given), ``size`` of them when given (:func:`proofs.strict.label`)."""
    return label(s, n, where, size)


def vector_from(
    entries: Any, where: str = "point", n: int | None = None, size: int | None = None
) -> dict[tuple[int, ...], Fraction]:
    """A sparse vector ``[[simplex, "p/q"], ...]`` → dict; labels canonical
    (:func:`simplex_key`), none repeated, no zero entries."""
    from proofs.exact import parse_rational

    if not isinstance(entries, list):
        raise MalformedCertificate(f"{where}: expected a list of [simplex, value] pairs")
    out: dict[tuple[int, ...], Fraction] = {}
    for e in entries:
        if not isinstance(e, list) or len(e) != 2:
            raise MalformedCertificate(f"{where}: entries are [simplex, value] pairs, got {str(e)[:60]}")
        key = simplex_key(e[0], where, n, size)
        if key in out:
            raise MalformedCertificate(f"{where}: the coordinate {list(key)} is given twice")
        out[key] = parse_rational(e[1], where)
    return out


def vector_to(x: dict[tuple[int, ...], Fraction]) -> list[list[Any]]:
    """dict → ``[[simplex, "p/q"], ...]`` (nonzeros, sorted)."""
    return [[list(k), q(v)] for k, v in sorted(x.items()) if v != 0]
