"""The code of the arrays kept whole: one numpy statement an array step, over index arrays the
module makes once when it loads, so that the code's size does not grow with the elements.

In `evaluate`, a state array is its part of x (`x_line_p`), a derivative or an algebraic array
a buffer (`der_line_p`, `a_line_q`) that array steps fill a box at a time and the other steps
an element at a time. An element the other steps name has its identifier as any variable: a
state's taken from its part at the start, one an array step computes taken after that step,
one a plain step computes stored into its buffer after it.
"""

from __future__ import annotations

import re

import numpy as np

from ..flat.arrays import array_key, array_of
from .lines import Lines, comment_of


def _base(name: str) -> str:
    return re.sub(r"\W", "_", name).strip("_")


class ArrayCode:
    """The names and index arrays of one module's arrays kept whole."""

    def __init__(self, e):
        self.e = e
        system = e.system
        self.system = system
        offset = len(system.states)
        self.parts: dict[str, tuple[str, int]] = {}  # state array -> (identifier, offset in x)
        self.buffers: dict[str, str] = {}  # der(x) of a state array, or an array -> identifier
        # a parameter array -> its identifier: its elements' values, gathered once by bind()
        self.params: dict[str, str] = {}
        for info in system.arrays.values():
            if info.param:
                self.params[info.name] = e.fresh("p_" + _base(info.name))
                continue
            if info.state:
                self.parts[info.name] = (e.fresh("x_" + _base(info.name)), offset)
                offset += info.size
            self.buffers[array_key(info.name, info.state)] = e.fresh(
                ("der_" if info.state else "a_") + _base(info.name))
        # the elements the other steps name, by name (variables of the flat system)
        self.named = {v.name: found for v in system.variables
                      if (found := array_of(v.name, system.arrays)) is not None}
        self.boxes: list[tuple[str, str]] = []  # (identifier, its box)
        self._box_of: dict[tuple, str] = {}

    def array_ident(self, key: str) -> str:
        """The identifier of an array (`line.p`) or a state array's derivatives."""
        if key in self.params:
            return self.params[key]
        return self.parts[key][0] if key in self.parts else self.buffers[key]

    def element_code(self, name: str) -> str | None:
        """An element's value read from its array, or None where `name` is no such element."""
        found = array_of(name, self.system.arrays)
        if found is None or found.info.param:  # a parameter's element is a parameter
            return None
        return f"{self.array_ident(found.key)}[{found.index}]"

    def box(self, access, counts) -> str:
        """The identifier of a box: (offset, counts, strides) of the elements an access
        takes, a module-level constant."""
        key = (access.offset, counts, access.strides)
        if key not in self._box_of:
            ident = self.e.fresh(f"BOX{len(self.boxes)}")
            self._box_of[key] = ident
            self.boxes.append((ident, repr(key)))
        return self._box_of[key]

    # ---- evaluate's code ------------------------------------------------------------------

    def prologue(self, out: Lines, static_outputs) -> None:
        """The parts of x, the buffers, the state elements the other steps name, and the
        elements computed once (by static steps) stored into their buffers."""
        for name, (ident, offset) in self.parts.items():
            out.line(f"{ident} = rt.part(x, {offset}, {self.system.arrays[name].size})")
        for key, ident in self.buffers.items():
            size = self.system.arrays[key[4:-1] if key.startswith("der(") else key].size
            out.line(f"{ident} = rt.buffer({size}, x)")
        for name, found in self.named.items():
            if found.info.state and not found.der:
                out.line(f"{self.e.ident(name)} = {self.element_code(name)}")
        self.store(static_outputs, out)

    def store(self, names, out: Lines) -> None:
        """Elements a plain step computed, stored into their buffers."""
        for name in names:
            code = self.element_code(name)
            if code is not None:
                out.line(f"{code} = {self.e.ident(name)}")

    def write(self, step, out: Lines) -> None:
        """An array step's statement, then the elements of it the other steps name."""
        eq = step.equation
        counts = eq.counts
        reads = {}
        for k, access in enumerate(eq.accesses):
            reads[f"@{k}"] = f"rt.take({self.array_ident(eq.access_name(k))}, " \
                f"{self.box(access, counts)})"
        saved = dict(self.e.aliases)
        self.e.aliases.update(reads)
        try:
            code = self.e.code(step.expr)
        finally:
            self.e.aliases.clear()
            self.e.aliases.update(saved)
        target = self.array_ident(eq.access_name(step.target))
        where = self.box(eq.accesses[step.target], counts)
        out.line(f"rt.put({target}, {where}, {code})", comment_of(step.span))
        key = eq.access_name(step.target)
        named = [(name, found.index) for name, found in self.named.items() if found.key == key]
        if named:
            written = np.isin([k for _, k in named], eq.accesses[step.target].elements(counts))
            for (name, _), mine in zip(named, written):
                if mine:
                    out.line(f"{self.e.ident(name)} = {self.element_code(name)}")

    def reads(self, step) -> set[str]:
        """The spec names (and `time`) an array step's code reads."""
        return {s.name for s in step.expr.free_symbols if not s.name.startswith("@")}

    # ---- the module's frame ---------------------------------------------------------------

    def gathered(self) -> list[tuple[str, str, int]]:
        """bind()'s vectors of the parameter arrays: (identifier, array, size) each."""
        return [(ident, name, self.system.arrays[name].size) for name, ident in self.params.items()]

    def derivatives(self, scalar: list[str]) -> str:
        arrays = [self.buffers[array_key(name, True)] for name in self.parts]
        return f"rt.joined([{', '.join(scalar)}], [{', '.join(arrays)}])"

    def initial_state(self, scalar: list[str]) -> str:
        """The code of initial_state's value: the scalar states' inits, then each state
        array's (its `init`, and the `init`s of single elements)."""
        arrays = []
        for name in self.parts:
            info = self.system.arrays[name]
            value = self.system.array_inits.get(name)
            elements = {}
            for target, (expr, _) in self.system.inits.items():
                found = array_of(target, self.system.arrays)
                if found is not None and found.info is info and not found.der:
                    elements[found.index] = self.e.code(expr)
            fill = self.e.code(value[0]) if value is not None else "0.0"
            given = "{" + ", ".join(f"{k}: {v}" for k, v in sorted(elements.items())) + "}"
            arrays.append(f"rt.filled({info.size}, {fill}, {given})")
        return f"rt.joined([{', '.join(scalar)}], [{', '.join(arrays)}])"

    def state_names(self, scalar: list[str]) -> str:
        parts = [repr(scalar)] + [f"rt.elements({name!r}, {self.system.arrays[name].size})"
                                  for name in self.parts]
        return " + ".join(parts)

