"""`make bench`: every benchmark, one after the other, each printing its figures."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

for script, args in (("bench_planner.py", []), ("bench_arrays.py", []), ("bench_index.py", []), ("bench_events.py", []), ("bench_batch.py", []),
                     ("bench_servovalve.py", sys.argv[1:]), ("bench_native.py", sys.argv[1:]),
                     ("bench_studies.py", []), ("bench_fmi.py", []), ("bench_diagram.py", []),
                     ("bench_lsp.py", [])):
    print(f"==== {script} {' '.join(args)}", flush=True)
    subprocess.run([sys.executable, str(HERE / script), *args], check=True, cwd=HERE)
