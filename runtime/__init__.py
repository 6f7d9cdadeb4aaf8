"""The polesynth runtime: what generated models need, and nothing else."""
