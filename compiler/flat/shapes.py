"""The shape of an unrolled equation: the key under which the elements of a loop that have the
same form share one symbolic template."""

from __future__ import annotations

from ..front import syntax as ast


def equation_shape(eq: ast.Equation) -> tuple[tuple, tuple[str, ...]]:
    """The structure of an unrolled equation with its names numbered by first occurrence (two
    elements of a loop with the same shape share one symbolic template), and those names."""
    slots: dict[str, int] = {}
    out: list = []
    stack = [eq.rhs, eq.lhs]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Path):
            out.append(slots.setdefault(node.dotted, len(slots)))
        elif isinstance(node, (ast.Number, ast.Bool)):
            out.append(("n", node.text) if isinstance(node, ast.Number) else node.value)
        elif isinstance(node, ast.Call):
            out.append(("c", node.func, len(node.args)))
            stack.extend(reversed(node.args))
        elif isinstance(node, (ast.Binary, ast.Unary)):
            out.append(node.op)
            stack.extend(reversed(ast.children(node)))
        else:
            out.append(type(node).__name__)
            stack.extend(reversed(ast.children(node)))
    return tuple(out), tuple(slots)


