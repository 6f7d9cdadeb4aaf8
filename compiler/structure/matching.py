"""Maximum bipartite matching of equations to unknowns, on integer graphs, without recursion
(a chain-long loop has augmenting paths as long as the chain): the one matching of the planner,
the start problem, the analyses' benches and index reduction (Pantelides' algorithm, which reads
what a search visited in vain)."""

from __future__ import annotations


def maximum_matching(equations, neighbours) -> dict[int, int]:
    """equation -> variable for a maximum matching: greedy, then shortest augmenting paths.
    `neighbours(e)` lists e's candidate variables; the result depends only on the order of
    both, so it is deterministic."""
    assign: dict[int, int] = {}  # variable -> equation
    for e in equations:  # greedy start: most equations match at once
        for v in neighbours(e):
            if v not in assign:
                assign[v] = e
                break
    matched = set(assign.values())
    for e in equations:
        if e not in matched:
            augment(e, neighbours, assign)
    return {e: v for v, e in assign.items()}


def augment(root: int, neighbours, assign: dict[int, int]):
    """A shortest alternating path from equation `root` to a free variable, flipped into the
    matching `assign` (variable -> equation): None; or, where there is none, the equations and
    variables it visited in vain. Breadth first: on a chain the nearest free variable is near,
    where a depth-first search walks the chain's whole matched part first."""
    visited_vars: set[int] = set()
    visited_eqs = [root]
    came: dict[int, int] = {}  # equation -> the variable it is matched to, by which reached
    parent: dict[int, int] = {}  # variable -> the equation that reached it
    frontier = [root]
    while frontier:
        following = []
        for e in frontier:
            for v in neighbours(e):
                if v in visited_vars:
                    continue
                visited_vars.add(v)
                parent[v] = e
                if v not in assign:  # flip the path back to the root
                    while True:
                        previous = came.get(e)
                        assign[v] = e
                        if previous is None:
                            return None
                        v, e = previous, parent[previous]
                nxt = assign[v]
                came[nxt] = v
                visited_eqs.append(nxt)
                following.append(nxt)
        frontier = following
    return visited_eqs, visited_vars
