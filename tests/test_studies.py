"""Studies in chunks: in this process into a results folder, on a real Dask cluster (a
scheduler and two workers started as a user starts them), a worker killed mid-study, a study
interrupted and resumed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest


STUDY = """
/// A Monte-Carlo study of a damped oscillator: its time constant scattered.
component Slow {
    param tau = 1 [s];
    param n = 2000;
    var x [m], v [m/s];
    init x = 1;
    der(x) = v;
    der(v) = -x/tau^2 - 0.1*v/tau;
    simulate { stop = 10; output = 0.1; record = (x, v); seed = 4;
               sweep tau = uniform(0.5, 1.5, n); }
}
"""

BIN = Path(sys.executable).parent


def polesynth(*args, env=None, **kw):
    return subprocess.run([str(BIN / "polesynth"), *map(str, args)], capture_output=True,
                          text=True, env=env, **kw)


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "slow.spec"
    path.write_text(STUDY)
    return path


@pytest.fixture(scope="module")
def single(spec, tmp_path_factory):
    """The study in one process, as one run: every trajectory."""
    out = tmp_path_factory.mktemp("single") / "all.npz"
    r = polesynth("run", spec, "--out", out)
    assert r.returncode == 0, r.stderr
    return dict(np.load(out))


def summary_of(folder: Path) -> dict:
    with np.load(folder / "summary.npz") as data:
        return {k: data[k] for k in data.files}


def assert_summary_is(summary: dict, single: dict) -> None:
    for name in ("x", "v"):
        assert np.array_equal(summary[f"final:{name}"], single[name][-1])
        assert np.allclose(summary[f"summary:{name}:mean"], single[name].mean(axis=1),
                           rtol=0, atol=1e-13)
        assert np.allclose(summary[f"summary:{name}:sd"], single[name].std(axis=1), rtol=0,
                           atol=1e-13)
        assert np.array_equal(summary[f"summary:{name}:p95"],
                              np.percentile(single[name], 95, axis=1))
        assert np.array_equal(summary[f"summary:{name}:max"], single[name].max(axis=1))
    assert np.array_equal(summary["param:tau"], single["param:tau"])


def test_a_study_in_a_results_folder_summarizes_every_member(spec, single, tmp_path):
    folder = tmp_path / "study"
    r = polesynth("run", spec, "--out", folder, "--chunk", "300")
    assert r.returncode == 0, r.stderr
    assert "2000 members (Monte Carlo)" in r.stdout and f"wrote {folder}/summary.npz" in r.stdout
    assert sorted(p.name for p in folder.iterdir()) == [
        *(f"chunk-{k:06d}.npz" for k in range(7)), "manifest.json", "summary.npz"]
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["members"] == 2000 and manifest["chunk"] == 300
    assert_summary_is(summary_of(folder), single)
    again = polesynth("run", spec, "--out", folder)
    assert again.returncode == 1 and "holds a study already; --resume continues it" in again.stderr


def test_without_the_flags_nothing_of_dask_is_imported(spec, tmp_path):
    code = ("import sys\nfrom polesynth.cli import main\n"
            f"assert main(['run', {str(spec)!r}, '--set', 'n=10', '--out', "
            f"{str(tmp_path / 'a.npz')!r}]) == 0\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"


def test_study_flags_are_checked(spec, tmp_path):
    r = polesynth("run", spec, "--resume")
    assert r.returncode == 1 and "--resume needs a results folder" in r.stderr
    r = polesynth("run", spec, "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert r.returncode == 1 and "exclude each other" in r.stderr
    r = polesynth("run", spec, "--out", tmp_path / "nothing", "--resume")
    assert r.returncode == 1 and "holds no study to continue" in r.stderr


def test_an_interrupted_study_resumes_without_rerunning_its_chunks(spec, single, tmp_path):
    folder = tmp_path / "study"
    process = subprocess.Popen([str(BIN / "polesynth"), "run", str(spec), "--out", str(folder),
                                "--chunk", "50"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and len(list(folder.glob("chunk-*.npz"))) < 3:
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130 and "interrupted" in err
    finished = {p.name: p.stat().st_mtime_ns for p in folder.glob("chunk-*.npz")}
    assert 3 <= len(finished) < 40 and not (folder / "summary.npz").exists()
    assert not list(folder.glob(".polesynth-*"))  # no chunk left half written
    r = polesynth("run", spec, "--out", folder, "--chunk", "50", "--resume")
    assert r.returncode == 0, r.stderr
    assert f"{len(finished)} chunks already done" in r.stdout
    for name, mtime in finished.items():
        assert (folder / name).stat().st_mtime_ns == mtime
    assert len(list(folder.glob("chunk-*.npz"))) == 40
    assert_summary_is(summary_of(folder), single)
    other = polesynth("run", spec, "--out", folder, "--chunk", "60", "--resume")
    assert other.returncode == 1 and "holds a different study" in other.stderr
    assert "(the chunk size: 50 there, 60 here)" in other.stderr


def test_chunks_of_another_study_are_never_mixed_in(spec, single, tmp_path):
    """A folder whose manifest was removed holds chunks of an older study: a new study is
    refused there without --resume; with a manifest of this study put back, the older chunks
    (another key) and a damaged chunk are run again, not read."""
    folder = tmp_path / "study"
    other = spec.parent / "other.spec"
    other.write_text(STUDY.replace("0.1*v/tau", "0.3*v/tau"))
    assert polesynth("run", other, "--out", folder, "--chunk", "500").returncode == 0
    manifest = folder / "manifest.json"
    manifest.unlink()

    refused = polesynth("run", spec, "--out", folder, "--chunk", "500")
    assert refused.returncode == 1 and "holds a study already" in refused.stderr

    fresh = tmp_path / "fresh"
    assert polesynth("run", spec, "--out", fresh, "--chunk", "500").returncode == 0
    manifest.write_bytes((fresh / "manifest.json").read_bytes())
    (folder / "chunk-000001.npz").write_bytes(b"PK damaged")
    resumed = polesynth("run", spec, "--out", folder, "--chunk", "500", "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert "already done" not in resumed.stdout
    assert_summary_is(summary_of(folder), single)


HOSTED = """
component Hosted {
    param n = 4;
    var x, f;
    init x = 1;
    der(x) = -f;
    x -> f {rate.of};
    simulate { stop = 1; output = 0.5; record = (x); sweep n = uniform(1, 2, n); }
}
"""


def test_resume_refuses_a_study_whose_host_module_changed(tmp_path):
    spec = tmp_path / "hosted.spec"
    spec.write_text(HOSTED)
    host = tmp_path / "rate.py"
    host.write_text("def of(x):\n    return x\n")
    folder = tmp_path / "study"
    assert polesynth("run", spec, "--out", folder, "--chunk", "2").returncode == 0, \
        polesynth("run", spec).stderr
    host.write_text("def of(x):\n    return 3*x\n")
    r = polesynth("run", spec, "--out", folder, "--chunk", "2", "--resume")
    assert r.returncode == 1 and "holds a different study" in r.stderr


# ---- a real cluster ----------------------------------------------------------------------------


def _scheduler_address(file: Path, deadline: float) -> str:
    """The address the scheduler writes into its file: the file appears before its contents
    (Dask does not write it atomically), so it is read until it parses."""
    while time.time() < deadline:
        try:
            return json.loads(file.read_text())["address"]
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            time.sleep(0.1)
    raise TimeoutError(f"the Dask scheduler wrote no address into {file} within 60 s")


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two workers on 127.0.0.1, started as a user starts them."""
    pytest.importorskip("distributed")
    file = tmp_path / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    processes = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1",
                                   "--port", "0", "--no-dashboard", "--scheduler-file",
                                   str(file)], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=env)]
    try:
        address = _scheduler_address(file, time.time() + 60)
        for _ in range(2):
            processes.append(subprocess.Popen(
                [str(BIN / "dask"), "worker", address, "--nworkers", "1", "--nthreads", "1",
                 "--no-dashboard", "--no-nanny", "--host", "127.0.0.1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env))
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address, processes[1:]
    finally:
        for p in processes:  # the workers would wait for their scheduler: no grace needed
            p.kill()
            p.wait(timeout=20)


def test_a_study_on_a_cluster_equals_the_single_process_run(spec, single, cluster, tmp_path):
    address, _ = cluster
    out = tmp_path / "cluster.npz"
    r = polesynth("run", spec, "--scheduler", address, "--chunk", "200", "--out", out)
    assert r.returncode == 0, r.stderr
    gathered = dict(np.load(out))
    for name in ("x", "v", "param:tau", "labels"):
        assert np.array_equal(gathered[name], single[name])


def test_a_worker_lost_mid_study_has_its_chunks_rerun(spec, single, cluster, tmp_path):
    address, workers = cluster
    folder = tmp_path / "study"
    process = subprocess.Popen([str(BIN / "polesynth"), "run", str(spec), "--scheduler",
                                address, "--chunk", "100", "--out", str(folder)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and len(list(folder.glob("chunk-*.npz"))) < 2:
        time.sleep(0.02)
    workers[0].kill()
    assert len(list(folder.glob("chunk-*.npz"))) < 20  # mid-study
    out, err = process.communicate(timeout=180)
    assert process.returncode == 0, err
    assert len(list(folder.glob("chunk-*.npz"))) == 20
    assert_summary_is(summary_of(folder), single)


def test_trajectories_on_request_go_to_the_chunk_files(spec, single, tmp_path):
    folder = tmp_path / "study"
    r = polesynth("run", spec, "--out", folder, "--chunk", "1000", "--trajectories")
    assert r.returncode == 0, r.stderr
    with np.load(folder / "chunk-000001.npz") as data:
        assert np.array_equal(data["series:x"], single["x"][:, 1000:])


def test_the_progress_of_a_study():
    import io

    from polesynth.cli.progress import StudyProgress

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    screen = Terminal()
    progress = StudyProgress("Slow", screen)
    progress.begin(1000, 200)
    time.sleep(0.05)
    progress.advance(300)
    shown = screen.getvalue()
    assert "500/1000 members" in shown and "/s, " in shown and " s left" in shown


def test_a_manifest_that_is_no_study_is_refused_on_resume(spec, tmp_path):
    folder = tmp_path / "study"
    folder.mkdir()
    (folder / "manifest.json").write_text("[1, 2, 3]")
    r = polesynth("run", spec, "--out", folder, "--resume")
    assert r.returncode == 1 and "holds no study to continue" in r.stderr
    assert "internal error" not in r.stderr


def test_a_study_in_chunks_takes_the_run_settings(spec, tmp_path):
    """--stop, --output, --rtol, ... apply to every chunk, and a results folder's study is one
    of those settings: --resume with others is refused, naming them."""
    folder = tmp_path / "short"
    r = polesynth("run", spec, "--out", folder, "--chunk", "1000", "--set", "n=2000",
                  "--stop", "2", "--output", "0.5", "--rtol", "1e-8")
    assert r.returncode == 0, r.stderr
    with np.load(folder / "summary.npz") as summary:
        assert list(summary["time"]) == [0, 0.5, 1, 1.5, 2]
        # every member starts at x = 1 and is at cos(2/tau)-ish at 2 s: the chunks ran to 2 s
        assert summary["summary:x:mean"][0] == pytest.approx(1)
    other = polesynth("run", spec, "--out", folder, "--chunk", "1000", "--stop", "3",
                      "--output", "0.5", "--rtol", "1e-8", "--resume")
    assert other.returncode == 1 and "holds a different study" in other.stderr
    assert "settings" in other.stderr
