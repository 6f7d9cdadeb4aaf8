"""polesynth: declarative model specs, synthesized computation plans, simulations.

    import polesynth as ps
    valve = ps.load("specs/servovalve/fig4_step.spec")
    valve                                   # in Jupyter: the plan's summary
    results = valve.run(Uamp=4)             # Results: results["sv.z"] is (time, members)
    results.to_pandas(), results.to_xarray(), results.plot()
    valve.linearize(inputs=["sv.U"]).A

See docs/api.md. Errors: `SpecError` about a spec, `ModelError` about a run.
"""

from polesynth.compiler import __version__
from polesynth.compiler.diagnostics import SpecError
from polesynth.runtime.errors import ModelError
from polesynth.runtime.results import Results

from .model import Model, Parameter, load

__all__ = ["Model", "ModelError", "Parameter", "Results", "SpecError", "__version__", "load"]
