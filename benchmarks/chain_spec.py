"""Write the spec of a chain of N resistors connected pole to pole (a benchmark input)."""

from __future__ import annotations

import sys


def chain_spec(n: int) -> str:
    lines = [
        "/// An ohmic resistor between two poles.",
        "component R {",
        "    param R = 1 [Ohm];",
        "    var u_in [V], u_out [V], i [A];",
        "    pole a = (u_in, i);",
        "    pole b = (u_out, i);",
        "    u_in - u_out = R*i;",
        "}",
        "",
        f"/// {n} resistors in series.",
        "component Chain {",
        "    var u0 [V], un [V], i [A];",
    ]
    lines += [f"    R r{k}(R = {1 + k % 7});" for k in range(1, n + 1)]
    lines += ["    u0 = r1.u_in;", "    i = r1.i;", f"    un = r{n}.u_out;"]
    lines += [f"    r{k}.b = r{k + 1}.a;" for k in range(1, n)]
    lines += ["    goal u0, i -> un;", "    goal u0, un -> i;", "}"]
    return "\n".join(lines) + "\n"


def array_chain_spec(n: int, written_out: bool = False) -> str:
    """N first-order stages in a row, each driven by the one before: with `for`, or with every
    element's equation written out (the same equations, the same names)."""
    lines = [
        f"/// {n} first-order stages in a row" + (", written out." if written_out else "."),
        "component ArrayChain {",
        f"    const N = {n};",
        "    param tau = 1e-3 [s];",
        "    var x[N];",
        "    der(x[1]) = (1 - x[1])/tau;",
    ]
    if written_out:
        lines += [f"    der(x[{k}]) = (x[{k - 1}] - x[{k}])/tau;" for k in range(2, n + 1)]
    else:
        lines += ["    for k in 2:N { der(x[k]) = (x[k - 1] - x[k])/tau; }"]
    lines += ["    simulate { stop = 1e-3; method = rk4; step = 1e-4; output = 1e-4; "
              "record = (x[1], x[N]); }", "}"]
    return "\n".join(lines) + "\n"


def gear_chain_spec(n: int) -> str:
    """N inertias, each joined to the next by an ideal gear (phi[k] = ratio*phi[k + 1]), a
    torque on the first: N - 1 constraints among the states, one degree of freedom."""
    return "\n".join([
        f"/// {n} inertias coupled by gears.",
        "component GearChain {",
        f"    const N = {n};",
        "    param J = 1 [kg*m^2];",
        "    param ratio = 1;",
        "    param T = 1 [N*m];",
        "    var phi[N] [rad], w[N] [rad/s], ta[N] [N*m], tb[N] [N*m];",
        "    for k in 1:N { der(phi[k]) = w[k]; J*der(w[k]) = ta[k] + tb[k]; }",
        "    ta[1] = T;",
        "    tb[N] = 0;",
        "    for k in 1:N - 1 { phi[k] = ratio*phi[k + 1]; ratio*tb[k] + ta[k + 1] = 0; }",
        "    simulate { stop = 1; output = 0.1; record = (phi[1], phi[N]); }",
        "}",
    ]) + "\n"


if __name__ == "__main__":
    sys.stdout.write(chain_spec(int(sys.argv[1])))
