"""The polesynth compiler: .spec text to a computation plan to Python."""

__version__ = "0.1.0"
