"""Execute the notebooks of ``notebooks/`` and save them with small outputs.

Usage::

    .venv/bin/python tools/run_notebooks.py            # all of them
    .venv/bin/python tools/run_notebooks.py 01 07      # only these (name prefixes)

The cells live in the paired files ``notebooks/NAME.py`` (jupytext percent format) and
``notebooks/NAME.ipynb`` (the same cells with their saved outputs); edit either and run
``jupytext --sync notebooks/*.ipynb`` (the pairing is configured in ``pyproject.toml``).  This
script first syncs the pair, then runs every cell with nbclient in a kernel that runs *this*
interpreter (:func:`kernel_manager`), in a scratch directory, so nothing but the ``.ipynb``
is written.  Outputs stay small: figures at 70 dpi re-encoded with a 128-colour palette,
stderr and execution timestamps dropped (:func:`clean`).  ``tests/test_notebooks.py`` uses
:func:`execute` too.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"
TIMEOUT = 600
"""Seconds allowed per cell."""


def names() -> list[str]:
    """The notebooks: every ``notebooks/*.py`` (the source files), sorted."""
    return sorted(p.stem for p in NOTEBOOK_DIR.glob("*.py"))


def sync(path: Path) -> None:
    """``jupytext --sync path`` (the pairing of ``pyproject.toml``)."""
    from jupytext.cli import jupytext

    jupytext(["--sync", "--quiet", str(path)])


def kernel_manager() -> Any:
    """A kernel manager whose kernel runs this interpreter (``sys.executable``).

    The ``python3`` kernelspec is used when it launches ``python`` (which jupyter_client
    replaces by ``sys.executable``) or this very interpreter; otherwise a private
    kernelspec in a temporary directory points at ``sys.executable``.
    """
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel
    from jupyter_client.manager import KernelManager

    short = {"python", f"python{sys.version_info[0]}", f"python{sys.version_info[0]}.{sys.version_info[1]}"}
    try:
        argv0 = KernelSpecManager().get_kernel_spec("python3").argv[0]
        ok = argv0 in short or Path(argv0).resolve() == Path(sys.executable).resolve()
    except NoSuchKernel:
        ok = False
    if ok:
        return KernelManager(kernel_name="python3")
    kdir = Path(tempfile.mkdtemp(prefix="tripoly-kernels-"))
    spec = kdir / "python3"
    spec.mkdir()
    (spec / "kernel.json").write_text(
        json.dumps(
            {
                "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                "display_name": "Python 3 (tripoly)",
                "language": "python",
            }
        )
    )
    return KernelManager(
        kernel_name="python3", kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(kdir)])
    )


def execute(nb: nbformat.NotebookNode, cwd: str | Path, timeout: int = TIMEOUT) -> nbformat.NotebookNode:
    """Run every cell in a kernel started in ``cwd``; raises on the first failing cell."""
    from nbclient import NotebookClient

    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        km=kernel_manager(),
        resources={"metadata": {"path": str(cwd)}},
        allow_errors=False,
    )
    client.execute()
    return nb


def shrink_png(data: str, colors: int = 128) -> str:
    """A base64 PNG re-encoded with a ``colors``-entry palette (about a third of the bytes;
    the figures are flat colours, so nothing visible is lost)."""
    import base64
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")
    out = io.BytesIO()
    img.quantize(colors).save(out, format="PNG", optimize=True)
    small = base64.b64encode(out.getvalue()).decode("ascii")
    return small if len(small) < len(data) else data


def clean(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """Strip execution timestamps and kernel noise (stderr warnings), shrink the PNGs."""
    for k in ("widgets", "papermill"):
        nb.metadata.pop(k, None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        cell.outputs = [
            o for o in cell.outputs if not (o.output_type == "stream" and o.get("name") == "stderr")
        ]
        for o in cell.outputs:
            if "image/png" in o.get("data", {}):
                o["data"]["image/png"] = shrink_png(o["data"]["image/png"])
    return nb


def run(name: str) -> tuple[Path, float]:
    """Sync, execute and save ``notebooks/NAME.ipynb``; returns (path, seconds)."""
    path = NOTEBOOK_DIR / f"{name}.ipynb"
    sync(NOTEBOOK_DIR / f"{name}.py" if not path.exists() else path)
    nb = nbformat.read(str(path), as_version=4)
    nb.metadata.setdefault(
        "kernelspec", {"name": "python3", "display_name": "Python 3", "language": "python"}
    )
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="tripoly-nb-") as cwd:
        execute(nb, cwd)
    seconds = time.perf_counter() - t0
    nb.nbformat, nb.nbformat_minor = 4, 4  # no cell ids: stable diffs
    for cell in nb.cells:
        cell.pop("id", None)
    nbformat.write(clean(nb), str(path))
    sync(path)  # the .py is unchanged; this records that the pair agrees
    return path, seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    parser.add_argument("names", nargs="*", help="notebook name prefixes (default: all)")
    args = parser.parse_args(argv)
    chosen = [n for n in names() if not args.names or any(n.startswith(p) for p in args.names)]
    if not chosen:
        parser.error(f"no notebook matches {args.names}; names: {', '.join(names())}")
    for name in chosen:
        path, seconds = run(name)
        print(f"{path.relative_to(ROOT)}: {seconds:.1f} s, {path.stat().st_size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
