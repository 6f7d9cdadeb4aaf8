"""The polesynth runtime: what generated models need, and nothing else.

Generated modules import it as `from polesynth import runtime as rt`.
"""

from .engine.history import History
from .errors import ModelError
from .faults import fault_of
from .sources import (corners, interp, interp_slope, pulse, ramp, ramp_slope, sawtooth, sine,
                      step, trapezoid, trapezoid_slope)
from .support import (BlockInfo, call_host, check, fsign, host, member_by_member, missing, mode,
                      solve_block, tear_sensitivity)

__all__ = [
    "BlockInfo", "History", "ModelError", "call_host", "fault_of", "check", "corners", "fsign", "host", "member_by_member",
    "missing", "mode", "ramp", "ramp_slope", "sine", "solve_block", "step", "tear_sensitivity",
    "trapezoid", "interp", "interp_slope", "pulse", "sawtooth", "trapezoid_slope",
]
