"""The independent labelling count of P0's vertices (proofs.verify_p0_count), the
completeness half of the every-vertex check, against plain cddlib (GMP): P0 of small
configurations and random pair systems drawn by hypothesis."""

from __future__ import annotations

from fractions import Fraction as F  # noqa: N817

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from polytopes.builders import P0
from polytopes.constraint import Constraint
from polytopes.polytope import Polytope
from proofs.verify_p0_count import count_vertices
from proofs.verify_p0_vertices import p0_system, pair_rows


def _integral(vertices: tuple[tuple[F, ...], ...]) -> int:
    return sum(all(x.denominator == 1 for x in v) for v in vertices)


def test_p0_instances_equal_cdd() -> None:
    for pts in ([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]], [[0, 0], [4, 0], [0, 3], [1, 1], [2, 5]]):
        simps, rows = p0_system(pts)
        V = P0(PointConfiguration(pts)).vertices
        assert count_vertices(len(simps), *pair_rows(rows)) == (len(V), _integral(V))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(1, 7), data=st.data())
def test_random_pair_systems_equal_cdd(n: int, data: st.DataObject) -> None:
    pairs = [(s, t) for s in range(n) for t in range(s + 1, n)]
    edges = (
        sorted(data.draw(st.lists(st.sampled_from(pairs), max_size=len(pairs), unique=True))) if pairs else []
    )
    w = data.draw(st.lists(st.integers(1, 6), min_size=n, max_size=n))
    V2 = data.draw(st.integers(1, 2 * sum(w)))  # volume V2 / 2: half-integral right-hand sides too
    I = [[F(int(i == j)) for j in range(n)] for i in range(n)]
    rows = [Constraint(tuple(-x for x in I[i]), F(0)) for i in range(n)]
    rows += [Constraint(tuple(I[i]), F(1)) for i in range(n)]
    rows += [Constraint(tuple(I[s][k] + I[t][k] for k in range(n)), F(1)) for s, t in edges]
    rows.append(Constraint(tuple(F(x) for x in w), F(V2, 2), True))
    V = Polytope.from_h(range(n), rows).vertices
    assert count_vertices(n, edges, [2 * x for x in w], V2) == (len(V), _integral(V))
