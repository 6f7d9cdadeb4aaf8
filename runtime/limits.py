"""The limits on what a spec may ask for: sizes, inlining, sample instants, output points, a
table's bytes. A spec past one gets an error that names the limit, instead of a run that eats
the machine's memory or never ends; each limit is raised with the environment variable its
message names (`POLESYNTH_MAX_<NAME>`)."""

from __future__ import annotations

import os

DEFAULTS = {
    "ELEMENTS": 10_000_000,       # elements of all arrays of a model, and iterations of a `for`
    "INLINING": 1_000_000,        # the nodes of an expression after inlining its `fn` calls
    "SAMPLES": 10_000_000,        # instants of a `sample(t0, dt)` within a run
    "OUTPUT_POINTS": 10_000_000,  # rows of a run's results
    # the states and recorded values a run keeps at every output point of every member (a
    # value takes about 50 bytes at the peak of a native run: CasADi's copies and numpy's)
    "OUTPUT_VALUES": 100_000_000,
    "STEPS": 100_000_000,         # steps of a fixed-step method
    "TABLE_BYTES": 256 << 20,     # the size of a `table` file
    # the bytes of a dense Jacobian an implicit method of the Python backend would make, where
    # neither the code's Jacobian nor its pattern is known
    "DENSE_JACOBIAN_BYTES": 4 << 30,
}

# The iteration at an event's instant, the same on every backend (the Python backend's and the
# native backend's event loop, the FMU's C): the rounds of `when`s firing one another, and the
# rounds of settling the watched relations of the `if`s, before the run stops saying so
EVENT_ROUNDS = 100
MODE_ROUNDS = 10


def limit(name: str) -> int:
    """The limit `name`: its default, or the value of POLESYNTH_MAX_<NAME> where that is a
    whole number."""
    raw = os.environ.get(f"POLESYNTH_MAX_{name}", "")
    try:
        return max(int(float(raw)), 0) if raw else DEFAULTS[name]
    except ValueError:
        return DEFAULTS[name]


def beyond(name: str) -> str:
    """The end of a message about limit `name`: what it is and how to raise it."""
    return (f"the limit is {limit(name):,} (the environment variable POLESYNTH_MAX_{name} "
            "raises it)")


def how_many(count: float) -> str:
    """A count as a message writes it: 1,000,000,000, or 1e+300 where digits would not help."""
    return f"{count:,.0f}" if count < 1e15 else f"{count:.3g}"
