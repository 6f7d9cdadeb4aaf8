"""The error a model raises when a run fails: what, where in the spec, and when."""

from __future__ import annotations


class ModelError(Exception):
    """A run that cannot go on. `place` is (file, line, column) in the spec, or None."""

    def __init__(self, message: str, place=None, time=None, member=None):
        self.message, self.place, self.time = message, place, time
        self.member = member  # which member of a batch, where the error concerns one
        super().__init__(self.describe())

    # a failure of the model itself (chattering, an event iteration that does not settle):
    # every backend meets it alike, and none is asked to try instead
    final = False

    def describe(self) -> str:
        when = f" at t = {format_time(self.time)} s" if self.time is not None else ""
        return f"{self.message}{when}"


class EventError(ModelError):
    """The model's events cannot go on: the same on every backend."""

    final = True


def format_time(t) -> str:
    try:
        return format(float(t), ".6g")
    except (TypeError, ValueError):
        return str(t)


# Ctrl-C that lands inside compiled code (CasADi, SUNDIALS) comes back as that code's own error:
# the command line notes every interrupt here, so that such an error is not taken for the
# model's (nor answered by a fallback to the Python backend).
_INTERRUPTED = [False]


def note_interrupt() -> None:
    _INTERRUPTED[0] = True


def clear_interrupt() -> None:
    _INTERRUPTED[0] = False


def interrupted() -> bool:
    return _INTERRUPTED[0]
