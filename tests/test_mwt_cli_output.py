"""The output path of ``tripoly mwt FILE --json`` (issue #13: everything that is not the solve).

References: Python's own formatting (``sep.join(f"[{a}, {b}, {c}]" ...)``) for the
vectorised triangle writer, the exact reader of :mod:`tripoly.io` for the fast reader, the
in-process :func:`tripoly.cli.main` for ``python -m tripoly`` (which ends the process with
``os._exit`` after the at-scale path), and the full parser for the parser of one command.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from formulations.mwt.points_io import _digits, read_integer_points, write_triangles
from tripoly.cli import COMMAND_HOME, build_parser, main
from tripoly.io import load_configuration

ROOT = Path(__file__).resolve().parents[1]
TIMING = ("seconds", "read_seconds", "cpu_seconds", "timings", "candidate_stats")


def _reference(t: np.ndarray, sep: str = ", ") -> str:
    return sep.join(f"[{a}, {b}, {c}]" for a, b, c in np.asarray(t).reshape(-1, 3).tolist())


def _written(t: np.ndarray, **kw: object) -> str:
    f = io.StringIO()
    write_triangles(f, t, **kw)  # type: ignore[arg-type]
    return f.getvalue()


@settings(max_examples=60, deadline=None)
@given(
    arrays(np.int64, st.tuples(st.integers(0, 40), st.just(3)), elements=st.integers(0, 10**8 - 1)),
    st.sampled_from([np.int64, np.int32, np.uint32]),
    st.sampled_from([1, 2, 7, 1 << 16]),
    st.sampled_from([", ", ",", "", ",\n"]),
)
def test_property_writer_equals_python_formatting(t: np.ndarray, dtype: type, chunk: int, sep: str) -> None:
    t = t.astype(dtype)
    assert _written(t, chunk=chunk, sep=sep) == _reference(t, sep)


@pytest.mark.parametrize(
    "rows",
    [
        [[0, 0, 0]],
        [[9, 10, 99], [100, 999, 1000]],
        [[10**k - 1, 10**k, 10**k + 1] for k in range(1, 8)],
        [[0, 1, 99_999_999]],  # the largest index of the vectorised path
        [[0, 1, 10**8]],  # Python formatting from here on
        [[-1, 2, 3]],
        [[2**62, 0, 1]],
    ],
)
def test_writer_digit_boundaries(rows: list[list[int]]) -> None:
    t = np.array(rows, dtype=np.int64)
    assert _written(t) == _reference(t)
    assert _written(t.astype(np.float64)) == _reference(t.astype(np.float64))  # not integers


def test_writer_dense_table_and_sparse_values_alike() -> None:
    """Dense indices use one table of all values, sparse ones format each entry."""
    rng = np.random.default_rng(3)
    dense = np.sort(rng.integers(0, 50_000, size=(70_000, 3)), axis=1)
    sparse = rng.integers(0, 10**8, size=(1_000, 3))
    for t in (dense, sparse, dense.astype(np.int32)):
        assert _written(t) == _reference(t)
    v = np.array([0, 5, 10, 99, 12_345_678, 99_999_999])
    assert [bytes(b).lstrip(b"\0").decode() for b in _digits(v).view(np.uint8).reshape(-1, 8)] == [
        str(x) for x in v
    ]


def test_writer_bytes_follow_the_text_written_before() -> None:
    """On a text stream with a byte buffer (``sys.stdout``) the text written before comes first."""
    raw = io.BytesIO()
    fh = io.TextIOWrapper(raw, encoding="utf-8")
    fh.write('{"a": 1, "triangulation": [')
    write_triangles(fh, np.array([[0, 1, 2], [1, 2, 3]]), chunk=1)
    fh.write("]}")
    fh.flush()
    assert json.loads(raw.getvalue()) == {"a": 1, "triangulation": [[0, 1, 2], [1, 2, 3]]}


@pytest.mark.parametrize(
    ("text", "ok"),
    [
        ("0 0\n7 0\n0 007\n", True),  # leading zeros: the digit runs are measured one by one
        ("0 0\n7 0\n0 -000000000000000000001\n", False),  # 21 digits
        ("0 0\n7 0\n0 999999999999999999\n", True),  # 18 digits
        ("0 0\n7 0\n0 1000000000000000000\n", False),  # 19 digits
        ("0 0\n7 0\n-0 5\n", True),
        ("0 0\n7 0\n0 - 1\n", False),
        ("0 0\n7 0\n0 1-1\n", False),
        ("0 0\n7 0\n1 2-\n", False),
    ],
)
def test_text_reader_digit_checks(tmp_path: Path, text: str, ok: bool) -> None:
    f = tmp_path / "p.txt"
    f.write_text(text)
    got = read_integer_points(f)
    if not ok:
        assert got is None
        return
    assert got is not None
    assert got[0].tolist() == [[int(x) for x in p] for p in load_configuration(str(f)).points]


@pytest.mark.parametrize(
    "body",
    [
        "[[0, 0], [1, 0], [0, 1]]",
        "[ [0,0] ,\n[1 , 0],[0,1]]",
        "[[-5, 0], [1, -0], [0, 123456789012345678]]",
    ],
)
def test_json_reader_layouts(tmp_path: Path, body: str) -> None:
    f = tmp_path / "p.json"
    f.write_text('{"name": "t", "points": ' + body + "}")
    got = read_integer_points(f)
    assert got is not None and got[1] == "t"
    assert got[0].tolist() == json.loads(body)


@pytest.mark.parametrize(
    "body",
    [
        "[[0, 0], [1, 0], [0, 1]",
        "[[0, 0], [1, 0] [0, 1]]",
        "[[0, 0], [1, 0], [0, 1], []]",
        "[[0, 0], [1, 0], [0, 1e3]]",
    ],
)
def test_json_reader_declines_other_shapes(tmp_path: Path, body: str) -> None:
    f = tmp_path / "p.json"
    f.write_text('{"points": ' + body + "}")
    assert read_integer_points(f) is None


def test_parser_of_one_command_equals_the_full_parser() -> None:
    argv = ["mwt", "p.json", "--json", "--threads", "2", "--lmt", "edge", "--limit", "3", "--lp-only"]
    full = build_parser().parse_args(argv)
    one = build_parser((COMMAND_HOME["mwt"],)).parse_args(argv)
    assert vars(full) == vars(one)


def _points_file(tmp_path: Path, n: int = 300) -> Path:
    rng = np.random.default_rng(7)
    P = np.unique(rng.integers(0, 10**6, size=(n + 20, 2)), axis=0)[:n]
    f = tmp_path / "p.json"
    f.write_text(json.dumps({"name": "r", "points": P.tolist()}))
    return f


def _strip(out: dict[str, object]) -> dict[str, object]:
    return {k: v for k, v in out.items() if k not in TIMING}


def test_python_m_tripoly_output_equals_in_process_main(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``python -m tripoly mwt FILE --json`` (at scale: it ends with ``os._exit``) writes the
    same complete JSON as :func:`main` in-process, and exits 0; the in-process call returns."""
    f = _points_file(tmp_path)
    assert main(["mwt", str(f), "--json"]) == 0
    ref = json.loads(capsys.readouterr().out)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run(
        [sys.executable, "-m", "tripoly", "mwt", str(f), "--json"], capture_output=True, env=env, cwd=ROOT
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.endswith(b"]}\n") and p.stdout.count(b"\n") == 1
    got = json.loads(p.stdout)
    assert ref["solver"] == "formulations.mwt.solve_mwt" and ref["optimal"] is True
    assert _strip(got) == _strip(ref)
    # to a pipe that is closed early: no traceback, the broken-pipe exit code
    q = subprocess.Popen(
        [sys.executable, "-m", "tripoly", "mwt", str(f), "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        cwd=ROOT,
    )
    assert q.stdout is not None and q.stderr is not None
    q.stdout.read(10)
    q.stdout.close()
    err = q.stderr.read()
    assert q.wait() in (0, 141) and b"Traceback" not in err


def test_exit_fast_only_after_the_at_scale_path(capsys: pytest.CaptureFixture[str]) -> None:
    """Other commands return from ``main(exit_fast=True)`` as usual (the interpreter's shutdown runs)."""
    assert main(["mwt", "convex:6", "--objective", "cardinality", "--json"], exit_fast=True) == 0
    assert json.loads(capsys.readouterr().out)["solver"] == "formulations.solve.solve"
    assert main(["info", "convex:5", "--json"], exit_fast=True) == 0
    assert json.loads(capsys.readouterr().out)["n"] == 5


@settings(max_examples=60, deadline=None)
@given(
    arrays(np.int64, st.tuples(st.integers(0, 30), st.just(3)), elements=st.integers(0, 40)),
    st.sampled_from([1, 2**20, 2**21 - 41, 2**21, 2**31, 2**40]),
    st.sampled_from([np.int64, np.int32]),
)
def test_property_sorted_triangle_array_equals_lexsort(t: np.ndarray, shift: int, dtype: type) -> None:
    """The key-sort path (indices below 2^21) and the lexsort path give the reference order and dtype."""
    from formulations.mwt.conventions import sorted_triangle_array

    t = t + np.array([0, shift, 0], dtype=np.int64) * (t[:, :1] % 2)  # some large entries
    if dtype is np.int32 and t.size and t.max() >= 2**31:
        return
    t = t.astype(dtype)
    ref = np.sort(t, axis=1).astype(np.int32 if t.size and t.max() < 2**31 else np.int64)
    ref = ref[np.lexsort((ref[:, 2], ref[:, 1], ref[:, 0]))]
    got = sorted_triangle_array(t)
    assert got.dtype == ref.dtype and got.tolist() == ref.tolist()


def test_sorted_triangle_array_pairs_path() -> None:
    """Indices of 2^21 and more (10^7 points): equal (min, mid) keys in pairs put in order by
    their maxima; three equal keys (repeated rows) go to the lexsort."""
    from formulations.mwt.conventions import sorted_triangle_array

    B = 2**21
    t = np.array([[B + 9, 1, 0], [1, 0, B + 3], [7, B, 2], [2, B + 1, 7], [0, 2, 1]])
    assert sorted_triangle_array(t).tolist() == [
        [0, 1, 2],
        [0, 1, B + 3],
        [0, 1, B + 9],
        [2, 7, B],
        [2, 7, B + 1],
    ]
    t3 = np.array([[0, 1, B], [1, 0, B], [B, 1, 0], [0, 1, 2]])
    assert sorted_triangle_array(t3).tolist() == [[0, 1, 2]] + [[0, 1, B]] * 3


@pytest.mark.parametrize(("encoding", "sep"), [("utf-16", ", "), ("utf-8", ",\n"), ("latin-1", ", ")])
def test_writer_text_streams_that_are_not_ascii_bytes(encoding: str, sep: str) -> None:
    """A stream whose encoding is not ASCII-compatible (or a separator with a newline) gets text."""
    raw = io.BytesIO()
    fh = io.TextIOWrapper(raw, encoding=encoding, newline="\r\n")
    fh.write("[")
    t = np.array([[0, 1, 2], [1, 2, 3]])
    write_triangles(fh, t, sep=sep)
    fh.write("]")
    fh.flush()
    assert raw.getvalue().decode(encoding) == ("[" + _reference(t, sep) + "]").replace("\n", "\r\n")


def test_console_script_is_the_fast_exit_entry_point() -> None:
    """The installed ``tripoly`` script ends the process like ``python -m tripoly``."""
    import tomllib
    from pathlib import Path

    from tripoly import cli

    meta = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())
    assert meta["project"]["scripts"]["tripoly"] == "tripoly.cli:console_main"
    assert callable(cli.console_main)
