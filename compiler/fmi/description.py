"""modelDescription.xml of an FMU, FMI 2.0 or 3.0, from one table of its variables.

The value references are those of the C (core.c.j2): the parameters, those that follow others,
the inputs, the states, their derivatives, the other outputs, in that order from 0. FMI 2.0
numbers its Integers and Booleans apart, each from 0; FMI 3.0 has one numbering, in which the
Int32s and Booleans follow the outputs, then the time and the event indicators (variables of
their own in FMI 3.0).
"""

from __future__ import annotations

import datetime
import re
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from .. import __version__
from ...runtime.support import element_of
from ..front.units import DISPLAY_UNITS
from .graph import ModelGraph, defaults_stop


@dataclass(frozen=True)
class Variable:
    name: str
    vr: int            # in the C's Real numbering, or its type's (FMI 2.0's) for the typed
    type: str          # Real, Integer, Boolean
    causality: str
    variability: str
    initial: str | None
    start: float | None
    unit: str | None
    nominal: float | None
    description: str
    derivative_of: str | None = None  # a state's derivative: the state's name
    elements: tuple = ()  # an FMI 3.0 array's elements (its start: each one's)


def variables(model, graph: ModelGraph) -> list[Variable]:
    """The FMU's variables in the order of their value references."""
    docs, units = model.DOCS, model.UNITS
    out: list[Variable] = []

    def add(name, vr, causality, variability, initial, start=None, nominal=None,
            description=None, derivative_of=None):
        kind = "Real"
        if name in graph.typed:  # its type's own value reference, no unit
            kind, vr, place = graph.typed[name]
            start = graph.theta_start[place] if place >= 0 else None
        out.append(Variable(name, vr, kind, causality, variability, initial, start,
                            units.get(name) if kind == "Real" else None, nominal,
                            _text(description if description is not None
                                  else docs.get(name, "")), derivative_of))

    np_, nd, nu, nx = len(graph.independent), len(graph.derived), len(graph.inputs), graph.nx
    for k, name in enumerate(graph.independent + graph.derived):
        add(name, k, "parameter", "tunable", "exact", graph.theta_start[k])
    for k, name in enumerate(graph.inputs):
        add(name, np_ + nd + k, "input", "continuous", None, graph.u_start[k])
    outputs, discrete = set(model.OUTPUTS), set(model.DISCRETE)
    for k, name in enumerate(model.STATES):
        causality = "output" if name in outputs else "local"
        if k in discrete:  # held between events: no continuous state of the FMU
            add(name, np_ + nd + nu + k, causality, "discrete", "calculated")
        else:
            add(name, np_ + nd + nu + k, causality, "continuous", "calculated",
                nominal=graph.nominals[k])
    for k, name in enumerate(model.STATES):
        if k not in discrete:
            der = f"der({name})"
            add(der, np_ + nd + nu + nx + k, "output" if der in outputs else "local",
                "continuous", "calculated", description=f"time derivative of {name}",
                derivative_of=name)
    for k, (name, _) in enumerate(graph.output_columns(model)):
        add(name, np_ + nd + nu + 2 * nx + k, "output", "continuous", "calculated")
    return out


def _element(name: str) -> tuple[str, int] | None:
    """(the array's name, the index) of an element `A[k]` or `der(A[k])` of an array of
    numbers outside arrays of instances (not `s[3].p`, nor `s[1].p[2]`)."""
    at = element_of(name)
    if at is None or "[" in at[0]:
        return None
    return (f"der({at[0]})" if at[2] else at[0]), at[1]


def arrays_3(table: list[Variable], model) -> list[Variable]:
    """The variables as FMI 3.0 declares them: the elements A[1] ... A[n] of an array as one
    array variable A, where the table has all n of the spec's and they are of a kind (Real, of
    one variability, initial and unit, each a parameter or each not: an output where one of
    them is), declared where the first of them stands, with element 1's value reference; an
    array that is not, element by element as in FMI 2.0."""
    members: dict[str, dict[int, Variable]] = {}
    for v in table:
        if (at := _element(v.name)) is not None:
            members.setdefault(at[0], {})[at[1]] = v
    names = {v.name for v in table}  # an array is not declared under a name a scalar has
    arrays = {base: [found[k] for k in range(1, len(found) + 1)]
              for base, found in members.items()
              if base not in names and model.ARRAYS.get(_declared(base)) == len(found)
              and set(found) == set(range(1, len(found) + 1)) and _alike(list(found.values()))}
    # a derivative declared as an array names its state's array: both or neither
    arrays = {base: elements for base, elements in arrays.items()
              if not elements[0].derivative_of
              or _element(elements[0].derivative_of)[0] in arrays}
    out: list[Variable] = []
    for v in table:
        at = _element(v.name)
        elements = arrays.get(at[0]) if at else None
        if elements is None:
            out.append(v)
        elif v is elements[0]:
            out.append(_array(at[0], elements, model.DOCS))
    return out


def _declared(base: str) -> str:
    """The array the spec declares of `base`: `T` of `der(T)`."""
    return base[4:-1] if base.startswith("der(") else base


def _alike(elements: list[Variable]) -> bool:
    first = elements[0]
    kinds = {(v.type, v.variability, v.initial, v.unit, v.causality == "parameter")
             for v in elements}
    return first.type == "Real" and len(kinds) == 1


def _array(base: str, elements: list[Variable], docs: dict) -> Variable:
    """The array variable `base` of these elements (in their order)."""
    first, of = elements[0], elements[0].derivative_of
    state = _element(of)[0] if of else None
    nominals = [v.nominal for v in elements if v.nominal is not None]
    causality = "output" if any(v.causality == "output" for v in elements) \
        else first.causality
    return Variable(
        base, first.vr, first.type, causality, first.variability, first.initial,
        tuple(v.start for v in elements) if first.start is not None else None, first.unit,
        min(nominals) if nominals else None,
        f"time derivative of {state}" if of else _text(docs.get(base, first.description)),
        state, tuple(elements))


def _text(text: str) -> str:
    """A description as XML 1.0 can hold it: the control characters it forbids as spaces."""
    return re.sub(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]", " ", text)


def _header(model, graph: ModelGraph, version: str, token: str) -> str:
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return (f'<fmiModelDescription fmiVersion="{version}" '
            f'modelName={quoteattr(_text(model.COMPONENT))} {token}="{graph.guid}" '
            f'description={quoteattr(_text(model.TITLE))} generationTool="polesynth '
            f'{__version__}" generationDateAndTime="{when}" '
            'variableNamingConvention="structured"')


def _experiment(model, graph: ModelGraph) -> str:
    p, s = model.parameters({}), graph.settings
    stop = defaults_stop(model, p)
    step = float(np.ravel(model.settings(p).get("output", (stop - s.start) / 500))[0])
    return (f'  <DefaultExperiment startTime="{s.start!r}" stopTime="{stop!r}" '
            f'tolerance="{s.rtol!r}" stepSize="{step!r}"/>')


def _units(table: list[Variable]) -> list[str]:
    used = sorted({v.unit for v in table if v.unit})
    if not used:
        return []
    return ["  <UnitDefinitions>"] + [f"    <Unit name={quoteattr(u)}/>" for u in used] + \
        ["  </UnitDefinitions>"]


def _attributes(v: Variable, vr: int) -> str:
    text = f'name={quoteattr(v.name)} valueReference="{vr}" causality="{v.causality}" ' \
           f'variability="{v.variability}"'
    if v.initial:
        text += f' initial="{v.initial}"'
    if v.description:
        text += f" description={quoteattr(v.description)}"
    return text


def _values(v: Variable, state: int | None) -> str:
    """A variable's start, unit, nominal and (a derivative's) `derivative`: its state's index
    (FMI 2.0) or value reference (FMI 3.0), `state`."""
    text = _start(v)
    if v.unit:
        text += f" unit={quoteattr(v.unit)}"
    if v.nominal is not None:
        text += f' nominal="{v.nominal!r}"'
    if v.derivative_of:
        text += f' derivative="{state}"'
    return text


def _start(v: Variable) -> str:
    if v.start is None:
        return ""
    if v.elements:
        return f' start="{" ".join(repr(float(x)) for x in v.start)}"'
    if v.type == "Integer":
        return f' start="{int(v.start)}"'
    if v.type == "Boolean":
        return f' start="{"true" if v.start else "false"}"'
    return f' start="{float(v.start)!r}"'


# ---- FMI 2.0 -------------------------------------------------------------------------------------


def description_2(model, graph: ModelGraph, identifier: str, kinds) -> str:
    table = variables(model, graph)
    index = {v.name: k + 1 for k, v in enumerate(table)}
    rows = []
    for v in table:
        extra = _values(v, index.get(v.derivative_of))
        rows.append(f"    <ScalarVariable {_attributes(v, v.vr)}>\n      <{v.type}{extra}/>\n"
                    "    </ScalarVariable>")
    capabilities = ' canGetAndSetFMUstate="true" canSerializeFMUstate="true" ' \
                   'providesDirectionalDerivative="true"'
    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             _header(model, graph, "2.0", "guid") + f' numberOfEventIndicators="{graph.ni}">']
    if "me" in kinds:
        parts.append(f'  <ModelExchange modelIdentifier="{identifier}" '
                     f'completedIntegratorStepNotNeeded="true"{capabilities}/>')
    if "cs" in kinds:
        parts.append(f'  <CoSimulation modelIdentifier="{identifier}" '
                     f'canHandleVariableCommunicationStepSize="true"{capabilities}/>')
    parts += _units(table)
    parts.append(_experiment(model, graph))
    parts += ["  <ModelVariables>"] + rows + ["  </ModelVariables>", "  <ModelStructure>"]
    for tag, items in _structure(model, table, lambda v: index[v.name]):
        parts.append(f"    <{tag}s>")
        parts += [f'      <Unknown index="{i}"/>' for i in items]
        parts.append(f"    </{tag}s>")
    parts += ["  </ModelStructure>", "</fmiModelDescription>"]
    return "\n".join(parts) + "\n"


def _structure(model, table: list[Variable], key) -> list[tuple[str, list[int]]]:
    """(Output, Derivative, InitialUnknown) and their variables' keys, the empty ones left out:
    the outputs, the continuous states' derivatives, and what the start computes of them."""
    by_name = {v.name: v for v in table}
    by_name.update({e.name: v for v in table for e in v.elements})
    outputs = list(dict.fromkeys(key(by_name[n]) for n in model.OUTPUTS if n in by_name))
    derivatives = [key(v) for v in table if v.derivative_of]
    states = [key(v) for v in table if v.variability == "continuous" and v.nominal is not None]
    initial = sorted(set(outputs + derivatives + states))
    return [(tag, items) for tag, items in (("Output", outputs), ("Derivative", derivatives),
                                            ("InitialUnknown", initial)) if items]


# ---- FMI 3.0 -------------------------------------------------------------------------------------


def description_3(model, graph: ModelGraph, identifier: str, kinds) -> str:
    table = variables(model, graph)
    n_real = len(graph.independent) + len(graph.derived) + len(graph.inputs) + 2 * graph.nx + \
        len(graph.output_columns(model))
    n_int = sum(v.type == "Integer" for v in table)
    n_bool = sum(v.type == "Boolean" for v in table)
    first = {"Real": 0, "Integer": n_real, "Boolean": n_real + n_int}
    table = arrays_3(table, model)
    vr_of = {v.name: first[v.type] + v.vr for v in table}
    time_vr = n_real + n_int + n_bool
    tag = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    rows = [f'    <Float64 name="time" valueReference="{time_vr}" causality="independent" '
            'variability="continuous" description="the simulation time"/>']
    for v in table:
        head = f"    <{tag[v.type]} {_attributes(v, vr_of[v.name])}" \
               f"{_values(v, vr_of.get(v.derivative_of))}"
        rows.append(f'{head}>\n      <Dimension start="{len(v.elements)}"/>\n'
                    f"    </{tag[v.type]}>" if v.elements else f"{head}/>")
    indicators = []
    for k, (text, place) in enumerate(model.CROSSINGS):
        where = f" ({place[0].rsplit('/', 1)[-1]}:{place[1]})" if place else ""
        indicators.append(time_vr + 1 + k)
        rows.append(f'    <Float64 name="_crossing_{k + 1}" valueReference="{time_vr + 1 + k}" '
                    'causality="local" variability="continuous" '
                    f'description={quoteattr(_text(f"event indicator of {text}{where}"))}/>')
    capabilities = ' canGetAndSetFMUState="true" canSerializeFMUState="true" ' \
                   'providesDirectionalDerivatives="true" providesAdjointDerivatives="true"'
    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             _header(model, graph, "3.0", "instantiationToken") + ">"]
    if "me" in kinds:
        parts.append(f'  <ModelExchange modelIdentifier="{identifier}" '
                     f'needsCompletedIntegratorStep="false"{capabilities}/>')
    if "cs" in kinds:
        parts.append(f'  <CoSimulation modelIdentifier="{identifier}" '
                     f'canHandleVariableCommunicationStepSize="true" hasEventMode="false"'
                     f'{capabilities}/>')
    parts += _units_3(table)
    parts.append(_experiment(model, graph))
    parts += ["  <ModelVariables>"] + rows + ["  </ModelVariables>", "  <ModelStructure>"]
    names = {"Output": "Output", "Derivative": "ContinuousStateDerivative",
             "InitialUnknown": "InitialUnknown"}
    structure = dict(_structure(model, table, lambda v: vr_of[v.name]))
    for kind in ("Output", "Derivative", "InitialUnknown"):
        parts += [f'    <{names[kind]} valueReference="{vr}"/>' for vr in structure.get(kind, [])]
    parts += [f'    <EventIndicator valueReference="{vr}"/>' for vr in indicators]
    parts += ["  </ModelStructure>", "</fmiModelDescription>"]
    return "\n".join(parts) + "\n"


def _units_3(table: list[Variable]) -> list[str]:
    """The units, each with the display units of `--display` that measure it (shown =
    factor*value + offset)."""
    used = sorted({v.unit for v in table if v.unit})
    if not used:
        return []
    out = ["  <UnitDefinitions>"]
    for unit in used:
        shown = [(name, size, zero) for name, (si, size, zero) in DISPLAY_UNITS.items()
                 if si == unit]
        if not shown:
            out.append(f"    <Unit name={quoteattr(unit)}/>")
            continue
        out.append(f"    <Unit name={quoteattr(unit)}>")
        out += [f'      <DisplayUnit name={quoteattr(name)} factor="{1 / size!r}"'
                + (f' offset="{-zero / size!r}"' if zero else "") + "/>"
                for name, size, zero in shown]
        out.append("    </Unit>")
    return out + ["  </UnitDefinitions>"]


def build_description(identifier: str, interface: str) -> str:
    """sources/buildDescription.xml of FMI 3.0: the C files that build the binary."""
    return "\n".join([
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<fmiBuildDescription fmiVersion="3.0">',
        f'  <BuildConfiguration modelIdentifier="{identifier}">',
        '    <SourceFileSet language="C99">',
        f'      <SourceFile name="{interface}.c"/>',
        '      <SourceFile name="model.c"/>',
        '    </SourceFileSet>',
        '  </BuildConfiguration>',
        '</fmiBuildDescription>']) + "\n"
