"""The polesynth compiler: .spec text to a computation plan to Python, in stages, each a folder:
front (text -> Program), flat (Program -> System), structure (integer graphs: matching, BLT,
tearing, index reduction), plan (System -> Plan), emit (Plan -> model module), fmi (model ->
FMU). pipeline.py calls them in order; build.py caches what they build."""

import contextlib
import gc

__version__ = "0.1.0"


@contextlib.contextmanager
def compiling():
    """The context every pass runs in. The compiler allocates millions of objects and frees few
    cycles: the cycle collector's repeated scans of them made planning grow faster than the
    system. It runs again after."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
