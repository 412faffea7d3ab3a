"""The notebooks of ``notebooks/``: paired source files, executed top to bottom.

Every notebook is a pair (jupytext, configured in ``pyproject.toml``): ``NAME.py`` in percent
format, the file to edit and review, and ``NAME.ipynb``, the same cells with their saved
outputs.  The pair must agree cell for cell.  Each notebook is run with nbclient in a kernel
on this interpreter (:func:`execute` of ``tools/run_notebooks.py``), in a scratch directory;
its cells carry their own assertions (paper values: 16 triangulations, 17 vertices of P2, 45
vertices for the hexagon...), so a run that finishes is a run whose checks passed.  The saved
outputs must be small, executed and contain a figure, and only tripoly's public API is used.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import sys
import time
from pathlib import Path

import jupytext
import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("run_notebooks", ROOT / "tools" / "run_notebooks.py")
assert _spec is not None and _spec.loader is not None
run_notebooks = importlib.util.module_from_spec(_spec)
sys.modules["run_notebooks"] = run_notebooks
_spec.loader.exec_module(run_notebooks)

NAMES = run_notebooks.names()
BUDGET = 120.0
"""Seconds a notebook may take on the development machine (the brief's limit)."""
SLACK = 2.0
"""Allowance for loaded CI machines."""
PUBLIC = {"geometry", "polytopes", "formulations", "proofs", "tripoly"}
TRIPOLY_PUBLIC = {"tripoly.search", "tripoly.plotting", "geometry.errors"}
THIRD_PARTY = {"matplotlib", "numpy", "networkx", "IPython"}


def _path(name: str) -> Path:
    return ROOT / "notebooks" / f"{name}.ipynb"


def _cells(nb: nbformat.NotebookNode) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source) for c in nb.cells]


def _code(cell_source: str) -> str:
    return "\n".join(line for line in cell_source.splitlines() if not line.lstrip().startswith("%"))


def test_every_notebook_is_a_pair():
    assert sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")) == NAMES
    assert len(NAMES) == 8
    assert not (ROOT / "tools" / "make_notebooks.py").exists()


def test_the_pairing_is_configured():
    from jupytext.config import find_jupytext_configuration_file, load_jupytext_configuration_file

    path = find_jupytext_configuration_file(str(ROOT / "notebooks"))
    assert path is not None and Path(path).name == "pyproject.toml"
    config = load_jupytext_configuration_file(path)
    formats = config.formats if isinstance(config.formats, str) else ",".join(config.formats)
    assert formats == "notebooks///ipynb,notebooks///py:percent"


@pytest.mark.parametrize("name", NAMES)
def test_the_pair_agrees(name):
    py = jupytext.read(ROOT / "notebooks" / f"{name}.py")
    nb = nbformat.read(_path(name), as_version=4)
    assert _cells(py) == _cells(nb), f"{name}: run `jupytext --sync notebooks/{name}.ipynb`"
    assert (ROOT / "notebooks" / f"{name}.py").read_text().startswith("# %% [markdown]")


def test_the_pair_check_can_fail():
    py = jupytext.reads("# %%\nx = 1\n\n# %% [markdown]\n# text\n", fmt="py:percent")
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_code_cell("x = 2"), nbformat.v4.new_markdown_cell("text")]
    )
    assert _cells(py) != _cells(nb)
    assert _cells(py)[1] == _cells(nb)[1]


@pytest.mark.parametrize("name", NAMES)
def test_committed_outputs_are_small_and_clean(name):
    nb = nbformat.read(_path(name), as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), "not executed: run tools/run_notebooks.py"
    outputs = [o for c in code for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "no figure"
    assert all("execution" not in c.metadata for c in nb.cells), "timestamps not stripped"
    text = sum(len(o.get("text", "")) + len(o.get("data", {}).get("text/plain", "")) for o in outputs)
    assert text < 20_000, "large text dump"
    assert _path(name).stat().st_size < 500_000


@pytest.mark.parametrize("name", NAMES)
def test_public_api_only(name):
    for kind, source in _cells(nbformat.read(_path(name), as_version=4)):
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
    nb = jupytext.read(ROOT / "notebooks" / f"{name}.py")
    t0 = time.perf_counter()
    run_notebooks.execute(nb, tmp_path, timeout=int(BUDGET * SLACK))
    seconds = time.perf_counter() - t0
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert seconds < BUDGET * SLACK, f"{name} took {seconds:.0f} s"


@pytest.mark.notebook
def test_kernel_runs_this_interpreter(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import sys; print(sys.executable)")]
    run_notebooks.execute(nb, tmp_path, timeout=60)
    printed = nb.cells[0].outputs[0]["text"].strip()
    assert Path(printed).resolve() == Path(sys.executable).resolve()
