"""The notebooks of ``notebooks/``: executed top to bottom, regenerated from one script.

Each notebook is run with nbclient in a kernel on this interpreter (the kernel manager of
``tools/make_notebooks.py``), in a scratch directory; its cells carry their own assertions
(paper values: 16 triangulations, 17 vertices of P2, 45 vertices for the hexagon...), so a
run that finishes is a run whose checks passed.  The committed files must be the ones the
script writes (same cells), executed, with small outputs and at least one figure, and must
use tripoly's public API only.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import sys
import time
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("make_notebooks", ROOT / "tools" / "make_notebooks.py")
assert _spec is not None and _spec.loader is not None
make_notebooks = importlib.util.module_from_spec(_spec)
sys.modules["make_notebooks"] = make_notebooks
_spec.loader.exec_module(make_notebooks)

NAMES = list(make_notebooks.NOTEBOOKS)
BUDGET = 120.0
"""Seconds a notebook may take on the development machine (the brief's limit)."""
SLACK = 2.0
"""Allowance for loaded CI machines."""
PUBLIC = {"geometry", "polytopes", "formulations", "proofs", "tripoly"}
TRIPOLY_PUBLIC = {"tripoly.search", "tripoly.plotting", "geometry.errors"}
THIRD_PARTY = {"matplotlib", "numpy", "networkx", "IPython"}


def _path(name: str) -> Path:
    return ROOT / "notebooks" / f"{name}.ipynb"


def _missing(name: str) -> list[str]:
    return [m for m in make_notebooks.REQUIRES.get(name, ()) if importlib.util.find_spec(m) is None]


def _code(cell_source: str) -> str:
    return "\n".join(line for line in cell_source.splitlines() if not line.lstrip().startswith("%"))


def test_every_notebook_is_committed():
    assert sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")) == sorted(NAMES)
    assert len(NAMES) == 7


@pytest.mark.parametrize("name", NAMES)
def test_committed_cells_are_the_script_cells(name):
    nb = nbformat.read(_path(name), as_version=4)
    want = make_notebooks.build(name)
    assert [(c.cell_type, c.source) for c in nb.cells] == [(c.cell_type, c.source) for c in want.cells]


@pytest.mark.parametrize("name", NAMES)
def test_committed_outputs_are_small_and_clean(name):
    if _missing(name):
        pytest.skip(f"waits on {', '.join(_missing(name))}")
    nb = nbformat.read(_path(name), as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), "not executed: run tools/make_notebooks.py"
    outputs = [o for c in code for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "no figure"
    assert all("execution" not in c.metadata for c in nb.cells), "timestamps not stripped"
    text = sum(len(o.get("text", "")) + len(o.get("data", {}).get("text/plain", "")) for o in outputs)
    assert text < 20_000, "large text dump"
    assert _path(name).stat().st_size < 500_000


@pytest.mark.parametrize("name", NAMES)
def test_public_api_only(name):
    for kind, source in make_notebooks.NOTEBOOKS[name]:
        if kind != "code":
            continue
        tree = ast.parse(_code(source))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom | ast.Import):
                mods = (
                    [node.module or ""] if isinstance(node, ast.ImportFrom) else [a.name for a in node.names]
                )
                for mod in mods:
                    root = mod.split(".")[0]
                    ok = (
                        root in PUBLIC and (root != "tripoly" or mod in TRIPOLY_PUBLIC)
                    ) or root in THIRD_PARTY
                    ok = ok or root in sys.stdlib_module_names
                    assert ok, f"{name} imports {mod}"
                    assert not any(part.startswith("_") for part in mod.split(".")), f"{name}: private {mod}"
                if isinstance(node, ast.ImportFrom):
                    assert not [a.name for a in node.names if a.name.startswith("_")], f"{name}: private name"
        assert not re.search(r"\.\_[a-z]", _code(source)), f"{name} touches a private attribute"


@pytest.mark.notebook
@pytest.mark.parametrize("name", NAMES)
def test_notebook_executes(name, tmp_path):
    missing = _missing(name)
    if missing:
        pytest.skip(f"waits on {', '.join(missing)} (another engineer's module)")
    nb = nbformat.read(_path(name), as_version=4)
    t0 = time.perf_counter()
    make_notebooks.execute(nb, tmp_path, timeout=int(BUDGET * SLACK))
    seconds = time.perf_counter() - t0
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert seconds < BUDGET * SLACK, f"{name} took {seconds:.0f} s"


@pytest.mark.notebook
def test_kernel_runs_this_interpreter(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import sys; print(sys.executable)")]
    make_notebooks.execute(nb, tmp_path, timeout=60)
    printed = nb.cells[0].outputs[0]["text"].strip()
    assert Path(printed).resolve() == Path(sys.executable).resolve()
