"""Sage (passagemath) as a second reference: run under a Python that has ``passagemath-polyhedra``.

Usage: ``PYTHON tests/sage_reference.py < {"points": [[x, y], ...]}`` prints one JSON object
with Sage's own answers for the configuration:

``triangulations``
    every triangulation from Sage's internal engine (``PointConfiguration.set_engine
    ("internal")``, not TOPCOM), as sorted lists of sorted simplices;
``gkz``
    ``Triangulation.gkz_phi()`` for each, as strings;
``regular``
    whether ``Triangulation.normal_cone()`` (the secondary cone) is full-dimensional;
``secondary``
    ``PointConfiguration.secondary_polytope()``: its vertices (strings), dimension and
    f-vector.

The tests (``tests/test_secondary.py``, marker ``sage``) find that Python through the
environment variable ``TRIPOLY_SAGE_PYTHON`` or ``.venv-sage/bin/python`` (``make sage-venv``).
Nothing here imports Sage at module level, so collecting this file needs no Sage.
"""

from __future__ import annotations

import json
import sys


def main() -> None:
    """Read the points from stdin, print Sage's answers as JSON."""
    from sage.all__sagemath_polyhedra import QQ  # type: ignore[import-not-found]
    from sage.geometry.triangulation.point_configuration import (  # type: ignore[import-not-found]
        PointConfiguration,
    )

    data = json.load(sys.stdin)
    pts = [[QQ(x) for x in p] for p in data["points"]]
    n = len(pts)
    pc = PointConfiguration(pts)
    pc.set_engine("internal")
    tris, gkz, regular = [], [], []
    for T in pc.triangulations():
        tris.append(sorted(sorted(int(i) for i in s) for s in T))
        gkz.append([str(x) for x in T.gkz_phi()])
        regular.append(T.normal_cone().dim() == n)
    S = pc.secondary_polytope()
    out = {
        "triangulations": tris,
        "gkz": gkz,
        "regular": regular,
        "secondary": {
            "vertices": sorted([str(x) for x in v] for v in S.vertices_list()),
            "dimension": int(S.dim()),
            "f_vector": [int(x) for x in S.f_vector()][1:-1],
        },
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
