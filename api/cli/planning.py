"""The commands that compile a spec without running it: `check`, `plan`, `compile`. They
import the compiler's passes, which a run from the cache does not need (api/cli/commands.py)."""

from __future__ import annotations

import sys
from dataclasses import replace

from ..compiler.diagnostics import did_you_mean, error, render
from ..compiler import compiling
from ..compiler.pipeline import (DYNAMICS, check_findings, checked_balance, choose_problem,
                                 generate, planned_system)
from ..compiler.plan import plan_text
from .commands import front_end, report_warnings


# ---- check -------------------------------------------------------------------------------------


def check(args) -> int:
    program, ctype = front_end(args)
    with compiling():
        system, balance = checked_balance(program, ctype)
    print(balance.line())
    findings = check_findings(system, balance)  # what the language server shows too
    warnings = [d for d in findings if d.severity == "warning"]
    if args.strict and not balance.balanced:  # an error, with whatever else --strict refuses
        warnings.insert(0, replace(balance.report(), severity="warning"))
    report_warnings(warnings, args.strict)
    for note in (d for d in findings if d.severity != "warning"):
        print(render(note), file=sys.stderr)
    print(f"{args.file}: component `{ctype.name}` checks out")
    return 0


# ---- plan --------------------------------------------------------------------------------------


def plan(args) -> int:
    program, ctype = front_end(args)
    problem = _plan_problem(program, ctype, args.goal)
    with compiling():
        system, the_plan = planned_system(program, ctype, problem, import_hosts=False,
                                          keep_arrays=not args.unroll)
        if args.why_not:
            print(plan_text.why_not(system, the_plan, problem.inputs, _variable(system,
                                                                                 args.why_not)))
            return 0
    report_warnings(the_plan.warnings, args.strict)
    if args.explain:
        print(plan_text.explanation(system, the_plan, _variable(system, args.explain)))
        return 0
    if args.format == "json":
        sys.stdout.write(plan_text.to_json(the_plan, system))
    elif args.format == "dot":
        sys.stdout.write(plan_text.to_dot(the_plan, system))
    else:
        sys.stdout.write(plan_text.text(the_plan, system))
    return 0


def _plan_problem(program, ctype, goal):
    if goal is None and len(ctype.goals) == 0:
        return DYNAMICS
    return choose_problem(program, ctype, goal)


def _variable(system, name: str) -> str:
    if name not in system.index:
        if name in system.params:
            raise error(f"`{name}` is a parameter: it is given, not computed")
        raise error(f"no variable named `{name}` in `{system.root.name}`"
                    + did_you_mean(name, [v.name for v in system.variables]))
    return name


# ---- compile -----------------------------------------------------------------------------------


def compile(args) -> int:
    program, ctype = front_end(args)
    with compiling():
        source, the_plan, _ = generate(program, ctype, DYNAMICS)
    report_warnings(the_plan.warnings, args.strict)
    if args.output:
        with open(args.output, "w") as f:
            f.write(source)
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(source)
    return 0
