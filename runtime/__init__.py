"""The polesynth runtime: what generated models need, and nothing else.

Generated modules import it as `from polesynth import runtime as rt`.
"""

from .engine.history import History
from .errors import ModelError
from .faults import fault_of
from .sources import (corners, interp, interp_slope, pulse, ramp, ramp_slope, sawtooth, sine,
                      step, trapezoid, trapezoid_slope)
from .support import (BlockInfo, ByArray, buffer, call_host, check, elements, filled, fsign,
                      gathered, host, joined, member_by_member, missing, mode, part, put,
                      solve_block, take, tear_sensitivity)

__all__ = [
    "ByArray", "buffer", "elements", "gathered", "filled", "joined", "part", "put", "take",
    "BlockInfo", "History", "ModelError", "call_host", "fault_of", "check", "corners", "fsign", "host", "member_by_member",
    "missing", "mode", "ramp", "ramp_slope", "sine", "solve_block", "step", "tear_sensitivity",
    "trapezoid", "interp", "interp_slope", "pulse", "sawtooth", "trapezoid_slope",
]
