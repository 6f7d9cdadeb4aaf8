"""FMI export: a component as an FMU (FMI 2.0 or 3.0) for Model Exchange and Co-Simulation.

The FMU computes what `polesynth run` computes, from the same source: the test bench's
generated module (the plan emitted; see opening: the variables the component leaves
undetermined are the FMU's inputs) is traced into CasADi expressions (graph.py), and CasADi
writes the model's functions as C (model.c). The model's core in C (core.c.j2: the loop
blocks' tears solved by Newton's method at every evaluation, the `if` modes held between
events, the event iteration of the `when`s and the discrete equations round by round as the
runtime's event loop has it, the start problem, a Rosenbrock method for Co-Simulation, FMU
states, directional derivatives) is shared by the two interfaces, fmi2.c.j2 and fmi3.c.j2.
Where a C compiler is present, the binary for this platform is built; an export that cannot
build one fails, unless only the sources were asked for.
"""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import tempfile
import zipfile
import zlib

import numpy as np
from jinja2 import Environment, FileSystemLoader

from ...runtime import limits, newton
from ...runtime.native.machine_code import c_compiler
from ...runtime.engine.results import write_atomically
from .. import __version__, compiling
from ..build import compile_bench
from ..diagnostics import error
from ..emit.emit import comment_text
from ..front.resolve import load_program
from ..pipeline import reduced_system
from .description import arrays_3, build_description, description_2, description_3, variables
from .graph import ModelGraph, c_list

_TEMPLATES = os.path.dirname(__file__)
VERSIONS = ("2.0", "3.0")
# the model identifier names the binary: a file name of at most 255 bytes on every system,
# with room for the suffix
IDENTIFIER_LIMIT = 64
# the C compiler's time on the model's functions: beyond it the export says so
COMPILE_SECONDS = 600
# model.c up to this size is compiled with the optimizer
OPTIMIZED_BYTES = 400_000


class Exported:
    def __init__(self, path: str, binary: str | None, why_not: str | None, counts: dict):
        self.path, self.binary, self.why_not, self.counts = path, binary, why_not, counts


def export(file: str, component: str | None, path: str, kinds=("me", "cs"), lib=(),
           fmi: str = "2.0", source_only: bool = False) -> Exported:
    """The FMU of `component` of `file` (packages also from the library directories `lib`):
    FMI `fmi` ("2.0" or "3.0"), with the binary for this platform unless `source_only`."""
    _refuse_hosts(file, component, lib)
    model = compile_bench(file, component, [], None, lib=lib).module
    _refuse_infinite_starts(model)
    graph = ModelGraph(model)
    identifier = model_identifier(model.COMPONENT)
    work = tempfile.mkdtemp(prefix="polesynth-fmu-")
    try:
        sources = os.path.join(work, "sources")
        os.makedirs(sources)
        interface = write_sources(graph, sources, identifier, file, model, fmi)
        binary, why_not = (None, "only the sources were asked for") if source_only else \
            _build(sources, work, identifier, interface, fmi)
        if binary is None and not source_only:
            raise error(f"the FMU's binary could not be built: {why_not}; `--source-only` "
                        "writes the FMU with its sources alone")
        describe = description_2 if fmi == "2.0" else description_3
        with open(os.path.join(work, "modelDescription.xml"), "w") as f:
            f.write(describe(model, graph, identifier, kinds))
        if fmi == "3.0":
            with open(os.path.join(sources, "buildDescription.xml"), "w") as f:
                f.write(build_description(identifier, interface))
        _zip(work, path)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    counts = {"parameters": len(graph.independent) + len(graph.derived),
              "following": len(graph.derived),
              "inputs": len(model.INPUTS), "states": len(model.STATES),
              "tears": graph.nz, "indicators": graph.ni, "whens": graph.nw}
    return Exported(path, binary, why_not, counts)


def model_identifier(component: str) -> str:
    """The component's name as a C identifier and a file name: letters, digits and `_`; a long
    one cut, with a checksum of the whole so that two long names stay apart."""
    text = "".join(ch if ch.isascii() and (ch.isalnum() or ch == "_") else "_"
                   for ch in component)
    if not text or text[0].isdigit():
        text = "_" + text
    if len(text) > IDENTIFIER_LIMIT:
        text = f"{text[:IDENTIFIER_LIMIT - 9]}_{zlib.crc32(component.encode()):08x}"
    return text


def _refuse_hosts(file: str, component: str | None, lib) -> None:
    """What an FMU cannot carry, refused before the bench is compiled (that would import the
    host modules): host functions, and delays (the FMU's C keeps no past)."""
    with compiling():
        program, _ = load_program(file, lib)
        system = reduced_system(program, program.component(component), import_hosts=False,
                                keep_arrays=False)
    for relation in system.relations:
        raise error(f"this relation calls the host function `{relation.template.module}."
                    f"{relation.template.func}`, which an FMU cannot carry (it is Python): an "
                    "FMU holds the model's equations as C", relation.span)
    for node, span in system.delays:
        raise error("the model cannot be exported as an FMU yet: `delay` reads the run's past, "
                    "which the FMU's C does not keep; run it with `polesynth run`", span)


def _refuse_infinite_starts(model) -> None:
    """A start value an FMU cannot declare: a default that overflows (`1e200*1e200`)."""
    for name, value in model.parameters({}).items():
        values = np.ravel(value)
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            raise error(f"`{name}` = {values[0]} by default: an FMU's start values are finite "
                        "numbers; give it a finite default")


# ---- the C sources -----------------------------------------------------------------------------


def write_sources(graph: ModelGraph, folder: str, identifier: str, spec: str, model,
                  fmi: str) -> str:
    """model.c (CasADi's), the interface's C and its header into `folder`; the C's name."""
    ca = graph.ca
    generator = ca.CodeGenerator("model.c", {"with_header": True})
    for f in graph.functions:
        generator.add(f)
    here = os.getcwd()
    try:
        os.chdir(folder)
        generator.generate()
    finally:
        os.chdir(here)
    interface = "fmi2" if fmi == "2.0" else "fmi3"
    shutil.copy(os.path.join(_TEMPLATES, f"{interface}.h"),
                os.path.join(folder, f"{interface}.h"))
    sizes = [(f.sz_arg(), f.sz_res(), f.sz_iw(), f.sz_w()) for f in graph.functions]
    ns = len(graph.start_free)
    outputs = graph.output_columns(model)
    text = Environment(loader=FileSystemLoader(_TEMPLATES), keep_trailing_newline=True) \
        .get_template(f"{interface}.c.j2").render(
            identifier=identifier, component=comment_text(model.COMPONENT),
            spec=comment_text(spec), version=__version__, newton=newton,
            event_rounds=limits.EVENT_ROUNDS, mode_rounds=limits.MODE_ROUNDS,
            nx=graph.nx, nz=graph.nz, np=len(graph.independent), nd=len(graph.derived),
            discrete=list(model.DISCRETE), nominals=c_list(graph.nominals),
            continuous=[k for k in range(graph.nx) if k not in set(model.DISCRETE)],
            theta_size=len(graph.independent) + len(graph.derived),
            nu=len(graph.inputs), nr=graph.nr, nm=graph.nm, ni=graph.ni, ns=ns,
            nf=ns + graph.nz, na=graph.nx + graph.nz,
            sz_arg=max(s[0] for s in sizes), sz_res=max(s[1] for s in sizes),
            sz_iw=max(s[2] for s in sizes), sz_w=max(s[3] for s in sizes),
            big=max(1, graph.nx + graph.nz, ns + graph.nz),
            function_names=[f.name() for f in graph.functions],
            packed=max(f.nnz_out(k) for f in graph.functions for k in range(f.n_out())),
            guid=graph.guid, state_mark=graph.state_mark,
            theta_start=c_list(graph.theta_start), u_start=c_list(graph.u_start),
            z_start=c_list(graph.z_start),
            w_scale=c_list(list(graph.x_scale) + list(graph.z_scale)),
            linear=int(graph.linear), nw=graph.nw, na_=len(graph.actions),
            act_when=", ".join(str(k) for k, _ in graph.actions) or "0",
            act_target=", ".join(str(t) for _, t in graph.actions) or "0",
            nsamples=graph.nsamples,
            when_sample=", ".join(str(k) for k in graph.when_sample) or "0",
            start_free=", ".join(str(k) for k in graph.start_free) or "0",
            steady=int(graph.steady), rtol=repr(graph.settings.rtol),
            atol=repr(graph.settings.atol),
            out_index=", ".join(str(k) for _, k in outputs) or "0", nout=len(outputs),
            **_array_tables(model, graph, fmi),
            **graph.tables(model))
    with open(os.path.join(folder, f"{interface}.c"), "w") as f:
        f.write(text)
    return interface


def _array_tables(model, graph: ModelGraph, fmi: str) -> dict:
    """FMI 3.0's arrays as the C finds them (fmi3.c.j2): (value reference, size, where its
    elements are) each, sorted; their elements' Reals; the Reals of the elements past the
    first, sorted."""
    arrays = sorted((v for v in arrays_3(variables(model, graph), model) if v.elements),
                    key=lambda v: v.vr) if fmi == "3.0" else []
    rows, elements = [], []
    for v in arrays:
        rows.append((v.vr, len(v.elements), len(elements)))
        elements += [e.vr for e in v.elements]
    return {"arrays": rows, "elements": elements,
            "inner": sorted(e.vr for v in arrays for e in v.elements[1:])}


# ---- building and packing ----------------------------------------------------------------------


def platform_folder(fmi: str) -> str:
    """The binaries' folder of this platform: FMI 2.0's `linux64`, FMI 3.0's `x86_64-linux`."""
    system = {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}.get(platform.system(),
                                                                         "linux")
    if fmi == "2.0":
        return system + ("64" if platform.architecture()[0] == "64bit" else "32")
    machine = platform.machine().lower()
    arch = {"amd64": "x86_64", "arm64": "aarch64"}.get(machine, machine or "x86_64")
    return f"{arch}-{'windows' if system == 'win' else system}"


def _build(sources: str, work: str, identifier: str, interface: str,
           fmi: str) -> tuple[str | None, str | None]:
    """The shared library for this platform, or (None, why not)."""
    cc = c_compiler()
    if cc is None:
        return None, "no C compiler found (cc, gcc or clang; or set CC)"
    folder = platform_folder(fmi)
    system = folder.rstrip("0123456789").rsplit("-", 1)[-1]
    suffix = {"linux": ".so", "darwin": ".dylib", "win": ".dll", "windows": ".dll"}[system]
    os.makedirs(os.path.join(work, "binaries", folder))
    target = os.path.join(work, "binaries", folder, identifier + suffix)
    model_c = os.path.join(sources, "model.c")
    # the optimizer's time grows faster than a function's length: the model's functions of a
    # large model (a chain of 2,000 states: 1.2 MB, 42 s at -O2, 3.6 s at -O0) go without it
    level = "-O2" if os.path.getsize(model_c) <= OPTIMIZED_BYTES else "-O0"
    objects = [os.path.join(work, "interface.o"), os.path.join(work, "model.o")]
    steps = [[cc, "-c", "-fPIC", "-O2", "-fvisibility=hidden", "-o", objects[0],
              os.path.join(sources, f"{interface}.c")],
             [cc, "-c", "-fPIC", level, "-fvisibility=hidden", "-o", objects[1], model_c],
             [cc, "-shared", "-o", target, *objects, "-lm"]]
    try:
        for command in steps:
            done = subprocess.run(command, capture_output=True, text=True,
                                  timeout=COMPILE_SECONDS)
            if done.returncode != 0:
                break
    except subprocess.TimeoutExpired:
        shutil.rmtree(os.path.join(work, "binaries"))
        return None, f"the C compiler did not finish in {COMPILE_SECONDS} s"
    finally:
        for path in objects:
            if os.path.exists(path):
                os.remove(path)
    if done.returncode != 0 or not os.path.exists(target):
        shutil.rmtree(os.path.join(work, "binaries"))
        why = done.stderr.strip()[:2000] or f"it stopped with status {done.returncode}"
        return None, f"the C compiler failed: {why}"
    return os.path.join("binaries", folder, identifier + suffix), None


def _zip(folder: str, path: str) -> None:
    def into(tmp):
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for root, _, files in os.walk(folder):
                for name in sorted(files):
                    full = os.path.join(root, name)
                    z.write(full, os.path.relpath(full, folder))

    write_atomically(path, into)
