"""Fast exact readers and array input of the at-scale MWT solver (issue #13 item 3).

The references: the exact general reader of :mod:`tripoly.io` (Fractions) and
``solve_mwt`` on a :class:`PointConfiguration` of the same points.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formulations.mwt import solve_mwt
from formulations.mwt.exact import reduced_array
from formulations.mwt.points_io import read_integer_points
from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from tripoly.cli import main
from tripoly.io import load_configuration


def _pts(n: int, seed: int, lo: int = -(10**9), hi: int = 10**9) -> np.ndarray:
    rng = np.random.default_rng(seed)
    p = np.unique(rng.integers(lo, hi, size=(n + 10, 2)), axis=0)[:n]
    return p[rng.permutation(n)]


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-(10**18) + 1, 10**18 - 1), st.integers(-(10**18) + 1, 10**18 - 1)),
        min_size=3,
        max_size=12,
        unique=True,
    ),
    st.sampled_from(["json", "bare", "text", "npy"]),
)
def test_property_fast_reader_equals_exact_reader(pts: list[tuple[int, int]], kind: str) -> None:
    import tempfile

    d = Path(tempfile.mkdtemp())
    if kind == "npy":
        f = d / "p.npy"
        np.save(f, np.array(pts, dtype=np.int64))
        got = read_integer_points(f)
        assert got is not None and got[0].tolist() == [list(p) for p in pts]
        return
    if kind == "text":
        f = d / "p.txt"
        f.write_text(
            "# name: t\n" + "\n".join(f"{x}, {y}" if x % 2 else f"  {x}\t{y} " for x, y in pts) + "\n"
        )
    else:
        f = d / "p.json"
        body = json.dumps([list(p) for p in pts])
        f.write_text(body if kind == "bare" else json.dumps({"name": "t", "points": [list(p) for p in pts]}))
    got = read_integer_points(f)
    ref = load_configuration(str(f))
    assert got is not None
    assert [tuple(int(v) for v in r) for r in got[0].tolist()] == [
        tuple(int(v) for v in p) for p in ref.points
    ]


@pytest.mark.parametrize(
    "text",
    [
        '{"points": [[0, 0], [1, 2.5], [3, 4]]}',  # a float
        '{"points": [[0, 0], ["1/2", 2], [3, 4]]}',  # a rational string
        '{"points": [[0, 0], [1, 1234567890123456789], [3, 4]]}',  # 19 digits
        '{"points": [[0, 0], [1, 2, 3], [3, 4]]}',  # not planar
        '{"points": [[0, 0], [1, --2], [3, 4]]}',
        '{"name": "[[1, 2]]", "points": [[0, 0], [1, 2], [3, 4]]}',
    ],
)
def test_fast_reader_declines_what_is_not_plain_integers(tmp_path: Path, text: str) -> None:
    f = tmp_path / "p.json"
    f.write_text(text)
    got = read_integer_points(f)
    if got is not None:  # only allowed if it is exactly what the exact reader reads
        ref = load_configuration(str(f))
        assert [tuple(r) for r in got[0].tolist()] == [tuple(int(v) for v in p) for p in ref.points]


@pytest.mark.parametrize(
    "text", ["0 0\n1 2 3\n4\n", "0 0\n1/2 2\n3 4\n", "0 0\n1 2\n3 4 # c\n", "0 0\n1 0.5\n3 4\n"]
)
def test_fast_text_reader_declines(tmp_path: Path, text: str) -> None:
    f = tmp_path / "p.txt"
    f.write_text(text)
    assert read_integer_points(f) is None


def test_npy_floats_exact_only(tmp_path: Path) -> None:
    f = tmp_path / "a.npy"
    np.save(f, np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]))
    got = read_integer_points(f)
    assert got is not None and got[0].dtype == np.int64 and got[0].tolist() == [[0, 0], [4, 0], [0, 3]]
    np.save(f, np.array([[0.0, 0.0], [4.5, 0.0], [0.0, 3.0]]))
    assert read_integer_points(f) is None
    np.save(f, np.zeros((4, 3), dtype=np.int64))
    with pytest.raises(InvalidConfiguration):
        read_integer_points(f)


def test_reduced_array_matches_reduced_points_and_refuses_duplicates() -> None:
    P = _pts(50, 1) * 6 + 5
    R, g = reduced_array(P)
    assert g == 6 and R.min() == 0 and (R * 6 + P.min(axis=0) == P).all()
    with pytest.raises(InvalidConfiguration, match="equal"):
        reduced_array(np.vstack([P, P[7:8]]))
    with pytest.raises(InvalidConfiguration, match="too large"):
        reduced_array(np.array([[0, 0], [2**60 + 1, 0], [0, 1]]))


@pytest.mark.parametrize("n", [300, 2500])
def test_array_input_same_result(n: int) -> None:
    P = _pts(n, n) * 3
    a = solve_mwt(P, triangles="array")
    b = solve_mwt(PointConfiguration(P.tolist()))
    assert a["optimal"] and b["optimal"] and a["weight"] == b["weight"]
    assert a["weight_interval"] == b["weight_interval"]
    assert a["triangulation"].dtype == np.int32 and a["triangulation"].tolist() == b["triangulation"]


def test_cli_reads_npy_json_text_alike(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    P = _pts(400, 3)
    np.save(tmp_path / "p.npy", P)
    (tmp_path / "p.json").write_text(json.dumps({"points": P.tolist()}))
    (tmp_path / "p.txt").write_text("\n".join(f"{x} {y}" for x, y in P.tolist()))
    outs = []
    for f in ("p.npy", "p.json", "p.txt"):
        assert main(["mwt", str(tmp_path / f), "--json"]) == 0
        text = capsys.readouterr().out
        assert text.count("\n") == 1
        outs.append(json.loads(text))
    assert main(["mwt", str(tmp_path / "p.json"), "--from", "json", "--json"]) == 0  # exact reader
    outs.append(json.loads(capsys.readouterr().out))
    assert len({json.dumps(o["triangulation"]) for o in outs}) == 1
    assert len({o["weight"] for o in outs}) == 1 and all(o["optimal"] for o in outs)
    assert outs[0]["triangulation"] == sorted(outs[0]["triangulation"])
    assert main(["mwt", str(tmp_path / "missing.npy"), "--json"]) == 2
