"""The planner's graph algorithms against networkx, an independent implementation, on random
graphs: the blocks and their order, the matching, and tearing's promise (as many residuals as
tears, and every other equation an explicit assignment in an order that works)."""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from polesynth.compiler.structure.blt import block_order
from polesynth.compiler.structure.matching import maximum_matching
from polesynth.compiler.structure.tearing import tear_block

edges = st.lists(st.tuples(st.integers(0, 29), st.integers(0, 29)), max_size=90)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 30), edges)
def test_blocks_are_the_strongly_connected_components_in_topological_order(n, pairs):
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from((a, b) for a, b in pairs if a < n and b < n)
    successors = {v: list(graph.successors(v)) for v in graph}

    order = block_order(list(range(n)), successors.__getitem__)

    expected = nx.condensation(graph)
    expected_order = nx.lexicographical_topological_sort(
        expected, key=lambda c: min(expected.nodes[c]["members"]))
    assert order == [sorted(expected.nodes[c]["members"]) for c in expected_order]


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 20), st.integers(1, 20),
       st.lists(st.tuples(st.integers(0, 19), st.integers(0, 19)), max_size=80))
def test_matching_is_maximum(n_eqs, n_vars, pairs):
    neighbours = {e: sorted({v for a, v in pairs if a == e and v < n_vars}) for e in range(n_eqs)}
    matched = maximum_matching(list(range(n_eqs)), neighbours.__getitem__)

    assert len(set(matched.values())) == len(matched)
    assert all(v in neighbours[e] for e, v in matched.items())
    graph = nx.Graph()
    graph.add_nodes_from(("e", e) for e in range(n_eqs))
    graph.add_edges_from((("e", e), ("v", v)) for e, vs in neighbours.items() for v in vs)
    best = nx.bipartite.maximum_matching(graph, top_nodes=[("e", e) for e in range(n_eqs)])
    assert len(matched) == len(best) // 2


@settings(max_examples=200, deadline=None)
@given(st.integers(2, 25), st.data())
def test_tearing_leaves_as_many_residuals_as_tears_and_a_valid_order(n, data):
    # a square block: equation i holds variable i and a few others, some not explicitly solvable
    eq_vars = {e: sorted({e} | set(data.draw(st.lists(st.integers(0, n - 1), max_size=3))))
               for e in range(n)}
    implicit = data.draw(st.sets(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1))))
    names = [f"x{v:02d}" for v in range(n)]

    assignments, tears, residuals = tear_block(
        list(range(n)), list(range(n)), eq_vars.__getitem__,
        lambda e, v: (e, v) not in implicit, names, set(), set())

    assert len(tears) == len(residuals)
    assert sorted([e for e, _ in assignments] + residuals) == list(range(n))
    assert sorted([v for _, v in assignments] + tears) == list(range(n))
    known = set(tears)
    for e, v in assignments:  # each assignment needs only what is known by then
        assert (e, v) not in implicit and set(eq_vars[e]) - {v} <= known
        known.add(v)
