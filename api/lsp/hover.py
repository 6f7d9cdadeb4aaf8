"""Hover: what a name is. A variable's or a parameter's declaration (unit, doc, default) and,
once the component is planned, its role (state, algebraic, parameter, input), the step that
computes it and the loop block it is in; a component type's or an instance's documentation and
poles; a built-in's signature."""

from __future__ import annotations

from lsprotocol import types

import importlib

from ..compiler.diagnostics import SOURCES, SpecError
from ..compiler.front import builtins
from ..compiler.front import syntax as ast
from ..compiler.front.syntax import text_of
from .documents import token_range
from .names import KEYWORD_FUNCTIONS, Target


def hover(target: Target, analysis, dynamics, place) -> types.Hover | None:
    text = describe(target, analysis, dynamics)
    if not text:
        return None
    return types.Hover(types.MarkupContent(types.MarkupKind.Markdown, text),
                       token_range(place.tokens[place.index]))


def describe(target: Target, analysis, dynamics) -> str:
    if target.kind == "builtin":
        return _builtin(target.name)
    if target.kind == "type":
        return _type(target.decl)
    if target.kind == "package":
        return f"package `{target.name}`\n\n`{target.file}`"
    if target.kind == "function":
        fn = target.decl
        return _code(f"fn {fn.name}({', '.join(fn.params)}) = {text_of(fn.body)}") + _doc(fn.doc)
    decl = target.decl
    lines = [_code(declaration(target.kind, decl)) + _doc(getattr(decl, "doc", ""))]
    lines.append(f"declared in `{_declaring(analysis.program, decl, target.owner)}`")
    if target.kind == "instance":
        inner = analysis.program.type_of(decl)
        if inner is not None:
            lines.append(_type(inner))
    elif isinstance(dynamics, SpecError) and target.component is analysis.root:
        lines.append("role: not planned, the dynamics do not plan: "
                     + dynamics.diagnostics[0].message)
    elif dynamics is not None and target.component is analysis.root:
        lines.append(role(".".join(target.parts), *dynamics))
    return "\n\n".join(line for line in lines if line)


def _declaring(program, decl, owner) -> str:
    """The component type whose own body declares `decl` (owner's, or one it extends)."""
    for ctype in [owner, *program.types.values()]:
        if any(statement is decl for statement in ctype.decl.body):
            return ctype.name
    return owner.name


def declaration(kind: str, decl) -> str:
    """A declaration as a spec writes it, without its doc string."""
    unit = f" [{decl.unit.text}]" if getattr(decl, "unit", None) is not None else ""
    size = f"[{text_of(decl.size)}]" if getattr(decl, "size", None) is not None else ""
    typed = f"{decl.type} " if getattr(decl, "type", None) in ("Boolean", "Integer") else ""
    if kind == "param":
        default = f" = {_value(decl.default)}" if decl.default is not None else ""
        return f"param {typed}{decl.name}{size}{default}{unit}"
    if kind == "const":
        return f"const {typed}{decl.name} = {_value(decl.value)}{unit}"
    if kind == "var":
        word = f"discrete {typed}" if decl.discrete else "var "
        start = f" = {text_of(decl.start)}" if decl.start is not None else ""
        return f"{word}{decl.name}{size}{start}{unit}"
    if kind == "pole":
        members = ", ".join(("flow " if decl.is_flow(k) else "") + m.dotted
                            for k, m in enumerate(decl.members))
        return f"pole {decl.name} = ({members})"
    modifiers = ", ".join(f"{m.target.dotted} = {_value(m.value)}" for m in decl.modifiers)
    return f"{decl.type_name} {decl.name}{size}" + (f"({modifiers})" if modifiers else "")


def _value(expr) -> str:
    if isinstance(expr, ast.ArrayLit):
        return "[" + ", ".join(_value(e) for e in expr.items) + "]"
    return text_of(expr)


def _expr_text(expr) -> str:
    # deferred, as the plan itself: the symbolic layer brings sympy, which a server just
    # started does not load before its first diagnostics
    return importlib.import_module("..compiler.flat.spec_text", __package__).expr_text(expr)


def role(name: str, system, plan) -> str:
    """The role of a variable of the planned system and the step that computes it."""
    if name in system.params:
        value = system.params[name].value
        return "**parameter**" + (f", value `{_expr_text(value)}`" if value is not None else
                                  ", no value: give one before a run")
    if name not in system.index:
        elements = [v.name for v in system.variables if v.name.startswith(name + "[")]
        if not elements:
            return ""
        return f"an array of {len(elements)} elements: " + ", ".join(
            f"`{e}`" for e in elements[:4]) + (", ..." if len(elements) > 4 else "")
    if name in system.states:
        return "**state** (integrated from its derivative)" + _computed_by(f"der({name})",
                                                                          plan.steps)
    if name in system.discrete:
        kind = "**discrete** (changed at events)"
    elif name in plan.inputs:
        kind = "**input**"
    else:
        kind = "**algebraic**"
    return kind + _computed_by(name, plan.steps)


def _computed_by(name: str, steps) -> str:
    for step in steps:  # the plan's steps (compiler/plan/steps.py): Assign, Call, Block, Check
        kind = type(step).__name__
        if kind == "Assign" and step.target == name:
            return f"; computed by `{name} := {_expr_text(step.expr)}`" + _where(step.span)
        if kind == "Call" and name in step.relation.outputs:
            r = step.relation.template
            return f"; computed by the host function `{r.module}.{r.func}`" + _where(step.span)
        if kind == "Block" and name in step.unknowns:
            inner = next((s for s in step.steps if s.target == name), None)
            how = f"`{name} := {_expr_text(inner.expr)}` given the tear variables" if inner \
                else "as a tear variable" if name in step.tears else "from the residuals"
            return (f"; in loop block {step.number} ({len(step.unknowns)} unknowns, tear "
                    + ", ".join(f"`{t}`" for t in step.tears) + f"), {how}") + _where(step.span)
    return "; not needed by the recorded variables: the plan leaves it out"


def _where(span) -> str:
    if span is None:
        return ""
    line = SOURCES.line(span.file, span.line)
    return f" (line {span.line}" + (f": `{line.strip()}`)" if line else ")")


def _type(ctype) -> str:
    head = _code(f"component {ctype.name}" + (f" extends {ctype.decl.extends}"
                                              if ctype.decl.extends else ""))
    poles = "\n".join(f"- pole `{name}` = ({', '.join(('flow ' if p.is_flow(k) else '') + m.dotted for k, m in enumerate(p.members))})"  # noqa: E501
                      for name, p in ctype.poles.items())
    params = ", ".join(f"`{n}`" for n in ctype.params)
    return "\n\n".join(part for part in (head, ctype.decl.doc, poles,
                                         f"parameters: {params}" if params else "") if part)


def _builtin(name: str) -> str:
    if name in KEYWORD_FUNCTIONS:
        return _code(KEYWORD_FUNCTIONS[name].partition(":")[0]) + "\n\n" + \
            KEYWORD_FUNCTIONS[name].partition(": ")[2]
    if name in builtins.CONSTANTS:
        return _code(f"{name} = {builtins.CONSTANTS[name]!r}") + "\n\na built-in constant"
    if name in builtins.REDUCTIONS and builtins.arity(name) is None:
        return _code(f"{name}(expr for i in a:b)") + "\n\na reduction"
    least, most = builtins.arity(name)
    kind = "a source" if name in builtins.SOURCES else "a table function" \
        if name in builtins.TABLES else "an event function" if name in \
        builtins.EVENT_FUNCTIONS else "a built-in function"
    text = _code(signature(name, least, most)) + f"\n\n{kind}, {builtins.arity_text(least, most)}"
    if name in builtins.REDUCTIONS:
        text += f"; also a reduction: `{name}(expr for i in a:b)`"
    return text


def signature(name: str, least: int, most: int | None) -> str:
    letters = "xyzuvw" if least <= 1 and most == 1 else "abcdef"
    shown = [letters[k] for k in range(min(least, 6))]
    if most is None:
        shown.append("...")
    elif most > least:
        shown += [f"{letters[k]}?" for k in range(least, min(most, 6))]
    return f"{name}({', '.join(shown)})"


def _code(text: str) -> str:
    return f"```spec\n{text}\n```"


def _doc(doc: str) -> str:
    return f"\n\n{doc}" if doc else ""
