"""The specs of the large models (benchmark and test inputs). A 3-D heat-conduction block of
N x N x N cells: one array of cell temperatures, the heat flows through the cells' faces in
three arrays, a fixed temperature on the face x = 0, a heat flux into the face x = L, the other
faces insulated. The library's Pipeline of many segments, a constant flow pumped into it."""

from __future__ import annotations

import sys


def heat_block_spec(n: int, stop: str = "L^2/alpha", method: str = "bdf") -> str:
    c = "(i - 1)*N*N + (j - 1)*N + k"  # cell (i, j, k)
    fx, fy, fz = c, "(i - 1)*(N + 1)*N + (j - 1)*N + k", "(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + k"
    return "\n".join([
        f"/// A cube of {n}^3 cells conducting heat: T fixed on x = 0, a flux q into x = L.",
        "component HeatBlock {",
        f"    const N = {n};",
        "    param L = 0.1 [m] \"edge of the cube\";",
        "    param lambda = 200 [W/(m*K)] \"thermal conductivity (aluminium)\";",
        "    param rho_c = 2.4e6 [J/(m^3*K)] \"volumetric heat capacity\";",
        "    param alpha = lambda/rho_c [m^2/s] \"thermal diffusivity\";",
        "    param T0 = 293.15 [K] \"the fixed face's and the start's temperature\";",
        "    param q = 1e5 [W/m^2] \"heat flux into the face x = L\";",
        "    param h = L/N [m];",
        "    param G = lambda*h [W/K] \"conductance between neighbouring cells\";",
        "    param C = rho_c*h^3 [J/K] \"heat capacity of a cell\";",
        "    var T[N*N*N] [K], Qx[(N + 1)*N*N] [W], Qy[N*(N + 1)*N] [W], Qz[N*N*(N + 1)] [W];",
        "    for i in 1:N { for j in 1:N { for k in 1:N {",
        f"        C*der(T[{c}]) = Qx[{fx}] - Qx[{fx} + N*N] + Qy[{fy}] - Qy[{fy} + N]",
        f"            + Qz[{fz}] - Qz[{fz} + 1];",
        "    } } }",
        "    for i in 2:N { for j in 1:N { for k in 1:N {",
        f"        Qx[{fx}] = G*(T[{c} - N*N] - T[{c}]);",
        "    } } }",
        "    for i in 1:N { for j in 2:N { for k in 1:N {",
        f"        Qy[{fy}] = G*(T[{c} - N] - T[{c}]);",
        "    } } }",
        "    for i in 1:N { for j in 1:N { for k in 2:N {",
        f"        Qz[{fz}] = G*(T[{c} - 1] - T[{c}]);",
        "    } } }",
        "    for j in 1:N { for k in 1:N {",
        "        Qx[(j - 1)*N + k] = 2*G*(T0 - T[(j - 1)*N + k]);",
        "        Qx[N*N*N + (j - 1)*N + k] = -q*h^2;",
        "    } }",
        "    for i in 1:N { for k in 1:N {",
        "        Qy[(i - 1)*(N + 1)*N + k] = 0;",
        "        Qy[(i - 1)*(N + 1)*N + N*N + k] = 0;",
        "    } }",
        "    for i in 1:N { for j in 1:N {",
        "        Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + 1] = 0;",
        "        Qz[(i - 1)*N*(N + 1) + (j - 1)*(N + 1) + N + 1] = 0;",
        "    } }",
        "    init T = T0;",
        f"    simulate {{ stop = {stop}; method = {method}; output = ({stop})/10; "
        "record = (T[1], T[N*N*N]); }",
        "}",
    ]) + "\n"


def pipeline_spec(segments: int, simulate: str) -> str:
    """The library's Pipeline of `segments` segments (2 m, 4 mm), a constant flow of 2e-5 m^3/s
    pumped into it from the start, a tank at its end; `simulate` the simulate block's body."""
    return "\n".join([
        "import hydraulics;",
        "",
        f"/// A line of {segments} segments: a constant flow pumped into it from the start.",
        "component Line {",
        "    hydraulics.FlowSource pump(Q = 2e-5);",
        "    hydraulics.Tank tank(p0 = 1e5);",
        f"    hydraulics.Pipeline pipe(N = {segments}, L = 2, d = 0.004, p_start = 1e5);",
        "    connect(pump.port, pipe.a);",
        "    connect(pipe.b, tank.port);",
        f"    simulate {{ {simulate} }}",
        "}",
    ]) + "\n"


if __name__ == "__main__":
    sys.stdout.write(heat_block_spec(int(sys.argv[1]) if len(sys.argv) > 1 else 10))
