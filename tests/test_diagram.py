"""`polesynth diagram`: the scheme of a component as SVG (and PNG), checked on the SVG's own
geometry: every instance and connection of the spec is there, no two boxes overlap, no line
passes through a box, every line ends on its port; the same spec gives the same bytes."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from conftest import LIBRARY, ROOT, SPECS

SVG = "{http://www.w3.org/2000/svg}"
VALVE = SPECS / "servovalve" / "valve.spec"
NF_SPEC = LIBRARY / "servovalve" / "nozzle_flapper.spec"
DRIVE = SPECS / "servovalve" / "drive_step.spec"
DRIVE_SPEC = LIBRARY / "servovalve" / "servo_drive.spec"
FIRST = SPECS / "msl" / "First.spec"
NF_INSTANCES = [f"R{k}" for k in range(1, 9)] + ["N1", "N2", "IE1", "IE2", "IE3", "IE4",
                                                 "end5", "end6"]


def draw(cli, tmp_path, spec, *flags, name="scheme.svg"):
    out = tmp_path / name
    r = cli("diagram", spec, "-o", out, *flags)
    assert r.code == 0, r.err
    return Picture(out.read_text())


class Picture:
    """The SVG's elements by class, with the coordinates of what a test looks at."""

    def __init__(self, text: str):
        self.text = text
        self.root = ET.fromstring(text)
        parents = {child: parent for parent in self.root.iter() for child in parent}
        self.boxes = {}  # instance id -> (x, y, w, h, expanded)
        self.points = {}  # port or junction id -> (x, y)
        self.edges = []  # (from, to, points, ids of the instances it is drawn inside)
        for el in self.root.iter():
            kind = el.get("class", "").split()
            if el.tag == SVG + "g" and "instance" in kind:
                rect = next(r for r in el if r.get("class") == "box")
                self.boxes[el.get("id")] = (*(float(rect.get(a)) for a in ("x", "y", "width",
                                                                           "height")),
                                            "expanded" in kind)
            elif "port" in kind or "junction" in kind:
                if el.tag == SVG + "rect":
                    x, y, w, h = (float(el.get(a)) for a in ("x", "y", "width", "height"))
                    self.points[el.get("id")] = (x + w / 2, y + h / 2)
                else:
                    self.points[el.get("id")] = (float(el.get("cx")), float(el.get("cy")))
            elif "edge" in kind:
                points = [tuple(map(float, p[1:].split(","))) for p in el.get("d").split()]
                inside, up = set(), parents.get(el)
                while up is not None:
                    if "instance" in up.get("class", ""):
                        inside.add(up.get("id"))
                    up = parents.get(up)
                self.edges.append((el.get("data-from"), el.get("data-to"), points, inside))

    def joined(self) -> list[set[str]]:
        """The ports joined by lines (through junctions), as sets of port ids."""
        parent = {}

        def find(a):
            parent.setdefault(a, a)
            while parent[a] != a:
                a = parent[a]
            return a
        for a, b, _, _ in self.edges:
            parent[find(a)] = find(b)
        groups = {}
        for name in parent:
            groups.setdefault(find(name), set()).add(name)
        return list(groups.values())

    def is_joined(self, *ports: str) -> bool:
        return any(set(ports) <= group for group in self.joined())


def assert_drawn_well(picture: Picture) -> None:
    """No two boxes overlap (unless one holds the other), every line is orthogonal, ends on its
    ports and passes through no box it is not drawn inside of, and lines of different
    connections do not run on one another."""
    boxes = picture.boxes
    for a in boxes:
        for b in boxes:
            if a < b and not (b.startswith(a + ".") or a.startswith(b + ".")):
                assert not _overlap(boxes[a], boxes[b], 0.0), (a, b)
    for source, target, points, inside in picture.edges:
        assert points[0] == pytest.approx(picture.points[source], abs=0.05), source
        assert points[-1] == pytest.approx(picture.points[target], abs=0.05), target
        for (x1, y1), (x2, y2) in zip(points, points[1:]):
            assert x1 == x2 or y1 == y2, (source, target, points)
            segment = (min(x1, x2), min(y1, y2), abs(x2 - x1), abs(y2 - y1), False)
            for name, box in boxes.items():
                if name not in inside:
                    assert not _overlap(segment, box, 0.5), (source, target, name)
    assert_lines_apart(picture)


def assert_lines_apart(picture: Picture) -> None:
    """No two lines of different connections run along one another."""
    net = {port: k for k, group in enumerate(picture.joined()) for port in group}
    pieces = [(net[s], (x1, y1), (x2, y2)) for s, _, points, _ in picture.edges
              for (x1, y1), (x2, y2) in zip(points, points[1:])]
    for i, (na, a1, a2) in enumerate(pieces):
        for nb, b1, b2 in pieces[i + 1:]:
            for k in (0, 1):  # k = 0: both vertical on one x; 1: both horizontal on one y
                if na != nb and a1[k] == a2[k] == b1[k] == b2[k]:
                    lo = max(min(a1[1 - k], a2[1 - k]), min(b1[1 - k], b2[1 - k]))
                    hi = min(max(a1[1 - k], a2[1 - k]), max(b1[1 - k], b2[1 - k]))
                    assert hi - lo <= 0.5, (a1, a2, b1, b2)


def _overlap(a, b, inset: float) -> bool:
    """Whether a reaches into b's interior (b shrunk by `inset`)."""
    ax, ay, aw, ah, _ = a
    bx, by, bw, bh, _ = b
    return ax <= bx + bw - inset and bx + inset <= ax + aw and ay <= by + bh - inset \
        and by + inset <= ay + ah and (inset > 0 or (ax < bx + bw and bx < ax + aw and
                                                     ay < by + bh and by < ay + ah))


def pole_equalities(spec_text: str) -> list[tuple[str, str]]:
    """`a.p = b.q;` statements of two instance poles, as written (v1 connections)."""
    return re.findall(r"^\s*(\w+\.\w+) = (\w+\.\w+);", spec_text, re.M)


def connects(spec_text: str) -> list[list[str]]:
    return [[p.strip() for p in body.split(",")]
            for body in re.findall(r"^\s*connect\(([^)]*)\);", spec_text, re.M)]


# ---- what is drawn -----------------------------------------------------------------------------


def test_the_servovalve_is_its_three_parts_joined_by_their_poles(cli, tmp_path):
    picture = draw(cli, tmp_path, VALVE)
    assert set(picture.boxes) == {"tm", "nf", "sp"}
    for a, b in [("tm.nf", "nf.tm"), ("tm.sp", "sp.tm"), ("nf.sp", "sp.nf")]:
        assert any({a, b} == {s, t} for s, t, _, _ in picture.edges), (a, b)
    assert len(picture.edges) == 3
    assert_drawn_well(picture)
    assert picture.root.find(f"{SVG}title").text == "Valve"


@pytest.mark.parametrize("flags", [("--depth", "2"), ("--expand", "nf")])
def test_the_nozzle_flapper_is_drawn_inside_its_box_as_in_fig_2(cli, tmp_path, flags):
    picture = draw(cli, tmp_path, VALVE, *flags)
    assert picture.boxes["nf"][4]  # expanded
    assert {f"nf.{n}" for n in NF_INSTANCES} <= set(picture.boxes)
    bridge = pole_equalities(NF_SPEC.read_text())
    assert len(bridge) == 16
    for a, b in bridge:
        assert picture.is_joined(f"nf.{a}", f"nf.{b}"), (a, b)
    nx, ny, nw, nh, _ = picture.boxes["nf"]
    for name in NF_INSTANCES:
        x, y, w, h, _ = picture.boxes[f"nf.{name}"]
        assert nx < x and x + w < nx + nw and ny < y and y + h < ny + nh, name
    assert_drawn_well(picture)


def test_a_library_circuit_shows_every_connect_and_sets_of_three_as_a_junction(cli, tmp_path):
    picture = draw(cli, tmp_path, FIRST)
    text = FIRST.read_text()
    instances = re.findall(r"^\s*rotational\.\w+ (\w+)", text, re.M)
    assert set(picture.boxes) == set(instances)
    for poles in connects(text):
        assert picture.is_joined(*poles), poles
    # connect(damper.flange_b, fixed.flange) and connect(fixed.flange, ...) merge: one node
    junctions = picture.root.findall(f".//{SVG}circle[@class='junction']")
    assert any(j.get("id") == "damper.flange_b+fixed.flange+idealGear.support+torque.support"
               for j in junctions)
    assert_drawn_well(picture)


def test_the_servo_drive_with_its_signal_line(cli, tmp_path):
    picture = draw(cli, tmp_path, DRIVE, "--expand", "drive")
    text = DRIVE_SPEC.read_text()
    instances = re.findall(r"^    (?:\w+\.)?[A-Z]\w* (\w+)[(;]", text, re.M)
    assert len(instances) == 9
    assert {f"drive.{n}" for n in instances} <= set(picture.boxes)
    for poles in connects(text):
        assert picture.is_joined(*(f"drive.{p}" for p in poles)), poles
    signal = [(s, t) for s, t, _, _ in picture.edges if {s, t} == {"drive.valve.z", "drive.sv.z"}]
    assert signal
    assert 'data-kind="signal"' in picture.text
    assert_drawn_well(picture)


@pytest.mark.parametrize("name, count", [("CauerLowPassAnalog", 11), ("DCPM_Start", 5),
                                         ("CoupledClutches", 13)])
def test_larger_circuits_keep_their_boxes_and_lines_apart(cli, tmp_path, name, count):
    spec = SPECS / "msl" / f"{name}.spec"
    picture = draw(cli, tmp_path, spec)
    text = spec.read_text()
    assert set(picture.boxes) == set(re.findall(r"^\s*[a-z]+\.\w+ (\w+)", text, re.M))
    assert len(picture.boxes) == count
    for poles in connects(text):
        assert picture.is_joined(*poles), poles
    assert_drawn_well(picture)


def test_two_runs_give_the_same_bytes_whatever_the_hash_seed(cli, tmp_path):
    first = draw(cli, tmp_path, VALVE, "--depth", "2", name="a.svg").text
    second = draw(cli, tmp_path, VALVE, "--depth", "2", name="b.svg").text
    assert first == second
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-m", "polesynth.cli", "diagram", str(VALVE),
                          "--depth", "2", "-o", "-"], capture_output=True, text=True, env=env,
                         cwd=tmp_path, check=True).stdout
    assert out == first


# ---- the side hint ----------------------------------------------------------------------------


SIDES = """
component Part {
    var v [V], i [A], w [V], j [A], x [V], k [A], y [V], l [A];
    pole p = (v, flow i) at right;
    pole n = (w, flow j) at left;
    pole t = (x, flow k) at top;
    pole b = (y, flow l) at bottom;
    i + j + k + l = 0; v - w = i; x = v; y = w;
}
component Source {
    var v [V], i [A];
    pole p = (v, flow i);
    v = 1;
}
component Circuit {
    Source s1; Source s2; Part part;
    connect(s1.p, part.p); connect(s2.p, part.t);
}
"""


def test_a_hint_puts_the_port_on_its_side(cli, tmp_path, write):
    picture = draw(cli, tmp_path, write("sides.spec", SIDES))
    x, y, w, h, _ = picture.boxes["part"]
    side = {p: picture.root.find(f".//*[@id='part.{p}']").get("data-side") for p in "pntb"}
    assert side == {"p": "right", "n": "left", "t": "top", "b": "bottom"}
    assert picture.points["part.p"][0] == pytest.approx(x + w)
    assert picture.points["part.n"][0] == pytest.approx(x)
    assert picture.points["part.t"][1] == pytest.approx(y)
    assert picture.points["part.b"][1] == pytest.approx(y + h)
    assert_drawn_well(picture)


def test_the_compiler_ignores_the_hint(cli, write):
    hinted = write("hinted/x.spec", SIDES + "component Run { Circuit c; simulate { stop = 1; } }")
    plain = write("plain/x.spec", re.sub(r" at (left|right|top|bottom);", ";", SIDES)
                  + "component Run { Circuit c; simulate { stop = 1; } }")
    a, b = cli("plan", hinted), cli("plan", plain)
    assert a.code == 0 and b.code == 0
    assert a.out == b.out


def test_at_stays_free_as_a_name(cli, write):
    path = write("at.spec", "component A {\n    var at, left;\n    pole p = (at, left) at top;\n"
                 "    at = 1;\n    left = at;\n}\n")
    r = cli("check", path)
    assert r.code == 0, r.err


def test_a_side_that_is_none_of_the_four_is_an_error(cli, write):
    path = write("wrong.spec", "component A {\n    var v;\n    pole p = (v) at middle;\n"
                 "    v = 1;\n}\n")
    r = cli("diagram", path, "-o", path.with_suffix(".svg"))
    assert r.code == 1
    assert "wrong.spec:3:18: error: after a pole's members comes its side in a diagram, " \
           "`at left`, `at right`, `at top` or `at bottom`" in r.err


# ---- the plan, PNG, notebooks, errors -----------------------------------------------------


def test_the_plan_marks_the_loop_and_its_tears_on_the_scheme(cli, tmp_path):
    picture = draw(cli, tmp_path, SPECS / "servovalve" / "fig4_step.spec", "--plan",
                   "--depth", "3")
    loops = picture.root.findall(f".//{SVG}rect[@class='loop']")
    outlined = set()
    for rect in loops:
        x, y = float(rect.get("x")), float(rect.get("y"))
        outlined |= {name for name, (bx, by, *_rest) in picture.boxes.items()
                     if (bx, by) == pytest.approx((x + 4, y + 4))}
    assert {"sv.nf.N1", "sv.nf.N2", "sv.nf.IE4", "sv.nf.R6"} <= outlined
    assert "sv.nf.end5" not in outlined  # a cap's pressure follows the loop: not in it
    texts = {"".join(t.itertext()) for t in picture.root.iter(f"{SVG}text")}
    assert "loop 1 tears q" in texts and "loop 1 tears p" in texts
    assert any(t.startswith("loop 1 (step ") and "4 tears (" in t for t in texts)


def test_a_png_is_drawn_without_a_system_program(cli, tmp_path):
    out = tmp_path / "valve.png"
    r = cli("diagram", VALVE, "-o", out)
    assert r.code == 0, r.err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_default_output_is_the_component_s_name_in_the_current_folder(cli, tmp_path,
                                                                          monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = cli("diagram", VALVE)
    assert r.code == 0, r.err
    assert "wrote Valve.svg" in r.err
    ET.parse(tmp_path / "Valve.svg")


@pytest.mark.parametrize("flags, message", [
    (("--component", "Nope"), "Nope"),
    (("--expand", "nff"), "error: --expand nff: `Valve` has no instance named `nff`; did you mean "
                         "`nf`?"),
    (("--expand", "nf.R9"), "error: --expand nf.R9: `nf` (servovalve.NozzleFlapper) has no "
                            "instance named `R9`"),
    (("--depth", "0"), "error: --depth 0: the depth is at least 1"),
    (("-o", "scheme.pdf"), "error: -o scheme.pdf: a diagram is written as .svg or .png"),
    (("--goal", "a -> b"), "error: --goal chooses the plan that --plan draws"),
])
def test_mistakes_are_errors_with_a_message(cli, tmp_path, monkeypatch, flags, message):
    monkeypatch.chdir(tmp_path)
    r = cli("diagram", VALVE, *flags)
    assert r.code == 1
    assert message in r.err
    assert "Traceback" not in r.err
    assert not list(tmp_path.iterdir())


RC = """
import electrical;

component RC {
    electrical.StepVoltage source(V = 1);
    electrical.Resistor r(R = 1000);
    electrical.Capacitor c(C = 1e-3);
    electrical.Ground g;
    connect(source.p, r.p);
    connect(r.n, c.p);
    connect(c.n, source.n, g.p);
    simulate { stop = 1; record = (c.v); }
}
"""


def test_a_notebook_shows_the_model_s_scheme(write):
    from polesynth import load

    model = load(write("rc.spec", RC))
    picture = Picture(model._repr_svg_())
    assert set(picture.boxes) == {"source", "r", "c", "g"}
    assert picture.is_joined("c.n", "source.n", "g.p")
    assert_drawn_well(picture)
    assert model._repr_svg_() in model._repr_html_()


def test_a_run_s_plot_can_show_the_scheme_first(cli, write, tmp_path):
    spec = write("rc.spec", RC)

    def height(png) -> int:
        return int.from_bytes(png.read_bytes()[20:24], "big")
    plain, with_scheme = tmp_path / "plain.png", tmp_path / "scheme.png"
    assert cli("run", spec, "--plot", plain).code == 0
    r = cli("run", spec, "--plot", with_scheme, "--plot-scheme")
    assert r.code == 0, r.err
    assert height(with_scheme) > height(plain) + 100
    r = cli("run", spec, "--plot-scheme")
    assert r.code == 1
    assert "--plot-scheme draws the scheme above the plot's panels: give --plot FILE too" in r.err


def test_the_pictures_in_the_docs_are_current():
    """docs/scripts/diagrams.py draws them; a change of the layout or of a spec that would
    leave one stale fails here (run the script again)."""
    spec = importlib.util.spec_from_file_location("diagrams", ROOT / "docs" / "scripts" /
                                                  "diagrams.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    drawn = dict(script.pictures())
    stale = [p.name for p, text in drawn.items()
             if not p.exists() or p.read_text(encoding="utf-8") != text]
    assert not stale, "stale: run .venv/bin/python docs/scripts/diagrams.py"
    docs = "".join(p.read_text() for p in (ROOT / "docs").glob("*.md"))
    assert all(f"figures/{p.name}" in docs for p in drawn)
