"""The Python API: docs/api.md's walk-through runs as written, and results round-trip through
pandas and xarray with their values and labels."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

from conftest import ROOT

WALK_THROUGH = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "api.md").read_text(), re.S)


def test_the_walk_through_runs(monkeypatch):
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    for block in WALK_THROUGH:
        exec(compile(block, "docs/api.md", "exec"), namespace)
    assert len(WALK_THROUGH) >= 6


def test_import_polesynth_gives_the_api():
    import polesynth as ps

    assert callable(ps.load) and issubclass(ps.SpecError, Exception)
    assert ps.__version__


@pytest.fixture
def study(write):
    import polesynth as ps

    path = write("grid.spec", """
    component Grid {
        param tau = 1 [s] "time constant";
        param x0 = 1 [m] "start";
        var x [m] "the decaying value";
        init x = x0;
        der(x) = -x/tau;
        simulate { stop = 1; output = 0.25; record = (x, der(x));
                   sweep tau = [0.5, 1]; sweep x0 = linspace(1, 2, 3); }
    }
    """)
    return ps.load(path).run()


def test_pandas_holds_every_value_under_its_labels(study):
    frame = study.to_pandas()
    assert frame.index.name == "time" and np.array_equal(frame.index, study.times)
    assert frame.columns.names == ["variable", "member", "tau", "x0"]
    for name, values in study.series.items():
        for k in range(study.members.size):
            tau, x0 = (study.members.values[p][k] for p in ("tau", "x0"))
            assert np.array_equal(frame[(name, k, tau, x0)], values[:, k])
    picked = frame["x"].xs((0.5, 2.0), level=("tau", "x0"), axis=1)
    assert np.allclose(picked.iloc[:, 0], 2 * np.exp(-study.times / 0.5), rtol=1e-5)


def test_xarray_holds_every_value_with_coordinates_and_units(study):
    data = study.to_xarray()
    assert dict(data.sizes) == {"time": len(study.times), "member": 6}
    for name, values in study.series.items():
        assert np.array_equal(data[name].values, values)
    assert list(data["label"].values) == study.members.labels
    assert np.array_equal(data["tau"].values, study.members.values["tau"])
    assert data["x"].attrs == {"units": "m", "long_name": "the decaying value"}
    assert data["tau"].attrs["units"] == "s"
    back = data["x"].where((data.tau == 1) & (data.x0 == 1.5), drop=True)
    assert np.allclose(back.values[:, 0], 1.5 * np.exp(-study.times), rtol=1e-5)


def test_the_rich_displays(study, tmp_path):
    import polesynth as ps

    html = study._repr_html_()
    assert "<table>" in html and "data:image/png;base64," in html
    model = ps.load(ROOT / "specs" / "examples" / "decay.spec")
    shown = model._repr_html_()
    assert "plan for `Decay`" in shown and "<code>tau</code>" in shown
    assert os.fspath(model.path) in repr(model) or "Decay" in repr(model)
