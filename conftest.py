"""Collection rules shared by the test suite and the module doctests (``make test``).

``pytest`` collects ``tests/`` and the doctests of every module of the five packages
(``testpaths`` and ``--doctest-modules`` in ``pyproject.toml``).  A module whose examples run
an optional external program has its doctests skipped, with the reason, when the program is
missing; the tests of ``tests/`` skip on their own.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest


def _lrs() -> bool:
    from polytopes.lrs import lrs_available

    return lrs_available()


#: Module file (relative to the repository) -> the program its doctests run, and its check.
DOCTEST_NEEDS: dict[str, tuple[str, Callable[[], bool]]] = {"polytopes/lrs.py": ("lrs", _lrs)}


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    root = config.rootpath
    for item in items:
        if not isinstance(item, pytest.DoctestItem):
            continue
        rel = item.path.relative_to(root).as_posix() if item.path.is_relative_to(root) else ""
        need = DOCTEST_NEEDS.get(rel)
        if need is None:
            continue
        program, available = need
        if not available():
            item.add_marker(pytest.mark.skip(reason=f"the doctest runs {program}, which is not installed"))
