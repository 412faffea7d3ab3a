"""Sphinx configuration of the tripoly documentation (``make docs`` -> ``docs/_build/html``).

Three kinds of page are generated at the start of every build into ``docs/_generated/``
(not committed), so they cannot go stale:

- the CLI reference, from the argparse parser of :func:`tripoly.cli.build_parser`;
- the API reference, one page per module of the five packages (autodoc, numpydoc-style
  docstrings read by napoleon);
- the notebooks, copied from ``notebooks/*.ipynb`` and rendered by myst-nb with their saved
  outputs (never re-executed: ``nb_execution_mode = "off"``).

The build is offline: no intersphinx, no remote images.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import shutil
import sys
from pathlib import Path
from typing import Any

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
GENERATED = DOCS / "_generated"
PACKAGES = ("geometry", "polytopes", "formulations", "proofs", "tripoly")
sys.path.insert(0, str(ROOT))

project = "tripoly"
author = "the tripoly authors"
copyright = "the tripoly authors, BSD-3-Clause"
try:
    from importlib.metadata import version as _version

    release = _version("tripoly")
except Exception:  # pragma: no cover - a source tree that is not installed
    release = "0+unknown"
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints"]
html_theme = "alabaster"
html_theme_options = {"description": "exact polyhedral analysis of triangulation formulations"}
html_static_path: list[str] = []
html_title = f"tripoly {release}"

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
nb_execution_mode = "off"  # render the saved outputs; never re-execute
nb_merge_streams = True

autodoc_default_options = {
    "members": True,
    "show-inheritance": True,
    "ignore-module-all": True,  # document each object once, where it is defined
}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_preserve_defaults = True
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True  # "Attributes" sections as fields: no second description of a property
napoleon_custom_sections = [
    ("Conventions", "notes_style"),
    ("Guarantees", "notes_style"),
    ("Guarantee", "notes_style"),
    ("Exactness", "notes_style"),
    ("Algorithm", "notes_style"),
    ("Complexity", "notes_style"),
]

# Docstrings cite each other with roles such as :class:`Polytope`; names that autodoc cannot
# resolve (type aliases, third-party types) stay plain text instead of failing the build.
nitpicky = False
# Words of a type description ("list of edges", "int or n") are turned into cross-references
# by the Python domain; a word naming several attributes is ambiguous, not a broken link.
suppress_warnings = ["ref.python"]


_CITATION = re.compile(r"^(\s*)\.\. \[([^\]]+)\]\s+(.*)$")
_CITE_REF = re.compile(r"\[([A-Za-z][\w-]*)\]_")


def local_citations(app: Any, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    """Turn the docstrings' reST citations (``.. [TI] ...`` and ``[TI]_``) into plain text.

    reST citations are global to a Sphinx project, and many modules cite the same paper
    under the same key; as plain "[TI] ..." lines each module keeps its own references.
    """
    out: list[str] = []
    k = 0
    while k < len(lines):
        m = _CITATION.match(lines[k])
        if m is None:
            out.append(_CITE_REF.sub(r"[\1]", lines[k]))
            k += 1
            continue
        indent, key, text = m.groups()
        parts = [text.strip()]
        k += 1
        while k < len(lines) and lines[k].strip() and len(lines[k]) - len(lines[k].lstrip()) > len(indent):
            parts.append(lines[k].strip())
            k += 1
        out.append(f"{indent}- [{key}] {' '.join(parts)}")
    lines[:] = out


# ------------------------------------------------------------------ generated pages
def _modules(package: str) -> list[str]:
    pkg = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(pkg.__path__, prefix=f"{package}."):
        if info.name.split(".")[-1] == "__main__":
            continue
        names.append(info.name)
    return sorted(names)


def _first_line(module: str) -> str:
    doc = importlib.import_module(module).__doc__ or ""
    return doc.strip().split("\n")[0].rstrip(".") if doc.strip() else ""


def write_api() -> None:
    """One page per module (``automodule``), one index per package, one overall index."""
    api = GENERATED / "api"
    api.mkdir(parents=True, exist_ok=True)
    top = [
        "API reference",
        "=============",
        "",
        "Every module of the five packages, lowest layer first (a module imports only its own",
        "and lower layers; ``tests/test_layering.py`` checks it).",
        "",
        ".. toctree::",
        "   :maxdepth: 1",
        "",
    ]
    for package in PACKAGES:
        top.append(f"   {package}")
        mods = _modules(package)
        lines = [
            f"``{package}``",
            "=" * (len(package) + 4),
            "",
            f".. automodule:: {package}",
            "   :no-members:",
            "",
        ]
        lines += [".. toctree::", "   :maxdepth: 1", ""]
        for m in mods[1:]:
            lines.append(f"   {m}")
        (api / f"{package}.rst").write_text("\n".join(lines) + "\n")
        for m in mods[1:]:
            title = f"``{m}``"
            body = [title, "=" * len(title), "", f".. automodule:: {m}", ""]
            (api / f"{m}.rst").write_text("\n".join(body))
    (api / "index.rst").write_text("\n".join(top) + "\n")


def _subcommands(parser: argparse.ArgumentParser) -> list[tuple[str, str, argparse.ArgumentParser]]:
    out = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help or "" for a in action._choices_actions}
            for name, sub in action.choices.items():
                out.append((name, helps.get(name, ""), sub))
    return out


def write_cli() -> None:
    """The reference of every command and subcommand, from the parser itself."""
    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal width: make it fixed
    from tripoly.cli import build_parser

    parser = build_parser()
    parser.prog = "tripoly"
    lines = [
        "# Command reference",
        "",
        "Generated from the argument parser of `tripoly` (`tripoly.cli.build_parser`) at every",
        "documentation build, so it is the `--help` of the installed version.  Exit codes:",
        "0 success, 1 a claim refuted or a certificate rejected, 2 bad input (a one-line",
        "message, never a traceback), 3 the time limit of `--max-seconds` was reached.",
        "",
        "```text",
        parser.format_help().rstrip(),
        "```",
        "",
    ]

    def emit(prefix: str, p: argparse.ArgumentParser, level: int) -> None:
        for name, help_text, sub in _subcommands(p):
            full = f"{prefix} {name}"
            lines.extend([f"{'#' * level} `{full}`", ""])
            if help_text:
                lines.extend([help_text[0].upper() + help_text[1:] + ".", ""])
            lines.extend(["```text", sub.format_help().rstrip(), "```", ""])
            emit(full, sub, min(level + 1, 4))

    emit("tripoly", parser, 2)
    (GENERATED / "cli.md").write_text("\n".join(lines))


def copy_notebooks() -> None:
    """The saved notebooks (their outputs included), for myst-nb to render as they are."""
    dest = GENERATED / "notebooks"
    dest.mkdir(parents=True, exist_ok=True)
    names = sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb"))
    for name in names:
        shutil.copy2(ROOT / "notebooks" / name, dest / name)
    lines = [
        "# Notebooks",
        "",
        "The notebooks of `notebooks/` with the outputs saved in them (not re-executed for",
        "this site).  Each is a pair of files, `NAME.py` (jupytext percent format) and",
        "`NAME.ipynb`; see `notebooks/README.md` for how to edit and re-run them.",
        "",
        "```{toctree}",
        ":maxdepth: 1",
        "",
        *[Path(n).stem for n in names],
        "```",
        "",
    ]
    (dest / "index.md").write_text("\n".join(lines))


def generate(app: Any = None) -> None:
    if GENERATED.exists():
        shutil.rmtree(GENERATED)
    GENERATED.mkdir()
    write_api()
    write_cli()
    copy_notebooks()


def setup(app: Any) -> dict[str, Any]:
    app.connect("builder-inited", generate)
    app.connect("autodoc-process-docstring", local_citations)
    return {"parallel_read_safe": True}
