"""The independent orbit-list checker (proofs.verify_polygon_orbits) on the heptagon.

Reference values: the heptagon with all cuts has 13,449 vertices in 994 dihedral orbits
(docs/polytopes.md, the KITT-heptagon certificate) and 197 dissections (little Schroeder
number); a corrupted list (a non-vertex, a non-canonical representative, a missing
dissection orbit) is refused.
"""

from __future__ import annotations

import os
import shutil
import sqlite3
from fractions import Fraction

import pytest

from geometry.named import by_name
from polytopes.orbit_bulk import bulk_vertex_orbits
from proofs.verify_polygon_orbits import Failure, main, verify
from tripoly.commands.polytope import build_polytope

ALL = ["clique", "odd-cycle", "convex-polygon"]


@pytest.fixture(scope="module")
def heptagon_store(tmp_path_factory: pytest.TempPathFactory) -> str:
    P = build_polytope("P_rel", by_name("convex:7"), None, ALL)
    path = str(tmp_path_factory.mktemp("hept") / "c.sqlite")
    assert bulk_vertex_orbits(P.constraints, P.ambient_dimension, path, workers=2)["finished"]
    return path


def points() -> list[tuple[Fraction, Fraction]]:
    return [(Fraction(x), Fraction(y)) for x, y in by_name("convex:7").points]


def test_verifier_counts_the_heptagon(heptagon_store: str) -> None:
    out = verify(points(), heptagon_store)
    assert (out["orbits"], out["vertices"], out["integral_vertices"]) == (994, 13449, 197)
    assert out["group_order"] == 14 and out["on_face_orbits"] == 701
    assert out["by_sum"]["4"] == [701, 9590]
    assert main(["--store", heptagon_store, "--config", "convex:7", "--json"]) == 0


def corrupted(src: str, tmp: str, sql: str, args: tuple[object, ...] = ()) -> str:
    path = os.path.join(tmp, "bad.sqlite")
    db = sqlite3.connect(src)
    db.execute(f"VACUUM INTO '{path}'")
    db.close()
    db = sqlite3.connect(path)
    db.execute(sql, args)
    db.commit()
    db.close()
    return path


@pytest.mark.parametrize(
    ("sql", "args", "message"),
    [
        ("INSERT INTO orbits VALUES (?, 0)", ("2|" + ",".join(["1"] + ["0"] * 13),), "not a vertex"),
        ("INSERT INTO orbits VALUES (?, 0)", ("1|" + ",".join(["1"] + ["0"] * 13),), "lexicographic minimum"),
        ("INSERT INTO orbits VALUES (?, 0)", ("1|" + ",".join(["1"] * 14),), "violates a row"),
        ("DELETE FROM orbits WHERE rep = ?", ("1|" + ",".join(["0"] * 13 + ["0"]),), "dissections"),
    ],
)
def test_verifier_refuses_a_corrupted_list(
    heptagon_store: str, tmp_path: object, sql: str, args: tuple[object, ...], message: str
) -> None:
    bad = corrupted(heptagon_store, str(tmp_path), sql, args)
    with pytest.raises(Failure, match=message):
        verify(points(), bad)
    assert main(["--store", bad, "--config", "convex:7"]) == 1
    shutil.rmtree(str(tmp_path), ignore_errors=True)


def test_verifier_is_independent(heptagon_store: str) -> None:
    """Checking the heptagon's store loads no polytope, formulation or tripoly code."""
    import subprocess
    import sys

    code = (
        "import sys, proofs.verify_polygon_orbits as v; "
        f"assert v.main(['--store', {heptagon_store!r}, '--config', 'convex:7']) == 0; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('polytopes', 'formulations', 'tripoly')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"
