"""biped.Result.view(): the page of `biped view` for a result, inline in Jupyter."""
import html
import json
import re

import pytest

import biped


def page_data(page):
    m = re.search(r'<script type="application/json" id="biped-data">(.*?)</script>', page, re.S)
    assert m, "the page holds its data"
    return json.loads(m.group(1))


def test_single_step_view_is_the_cli_page(source, tmp_path):
    from conftest import cli
    res = biped.run(source / "scenarios/paper.yaml")
    v = res.view(tmp_path / "py")
    assert v.path == str(tmp_path / "py")
    for f in ("ctc.csv", "smc.csv", "hybrid_smc.csv", "summary.json", "scenario.resolved.yaml", "view.html"):
        assert (tmp_path / "py" / f).is_file(), f
    d = page_data(v.html)
    assert d["kind"] == "run"
    assert [t["name"] for t in d["robot"]["tracks"]] == ["ctc", "smc", "hybrid_smc"]
    # The same page as `biped view` of the folder `biped run` writes: the same samples drawn.
    cli("run", source / "scenarios/paper.yaml", "--out", tmp_path / "cli", "--no-plots")
    cli("view", tmp_path / "cli")
    d_cli = page_data((tmp_path / "cli/view.html").read_text())
    for a, b in zip(d["robot"]["tracks"], d_cli["robot"]["tracks"]):
        assert a["t"] == b["t"] and a["series"]["q1"] == b["series"]["q1"] and a["pos"] == b["pos"]


def test_view_shows_inline_as_an_iframe(source, tmp_path):
    res = biped.run(biped.load_scenario(source / "scenarios/paper.yaml").set("sim.duration_s", 0.1))
    v = res.view(tmp_path)
    frame = v._repr_html_()
    assert frame.startswith('<iframe srcdoc="') and frame.endswith("</iframe>")
    srcdoc = frame[len('<iframe srcdoc="'):frame.index('" style=')]
    assert '"' not in srcdoc and "<" not in srcdoc  # the page is wholly inside the attribute
    assert html.unescape(srcdoc) == v.html
    assert "biped.View of" in repr(v)


def test_walk_view_and_default_folder(source):
    res = biped.run(biped.load_scenario(source / "scenarios/walk_learning.yaml").set("walk.steps", 1))
    v = res.view()  # a fresh temporary folder
    d = page_data(v.html)
    assert d["kind"] == "walk"
    assert [t["name"] for t in d["robot"]["tracks"]] == list(res.controllers)
    assert all(t["steps"]["rows"] == 1 for t in d["robot"]["tracks"])


def test_python_controller_run_views(source, tmp_path):
    class Zero(biped.Controller):
        def compute(self, t, q, dq, ref):
            return [0.0, 0.0, 0.0, 0.0]

    sc = biped.load_scenario(source / "scenarios/paper.yaml").set("sim.duration_s", 0.02)
    res = biped.run(sc, controllers={"zero": Zero()})
    d = page_data(res.view(tmp_path).html)
    assert "zero" in [t["name"] for t in d["robot"]["tracks"]]


def test_view_into_another_commands_folder_is_refused(source, tmp_path):
    from conftest import cli
    cli("mc", source / "scenarios/paper_mc.yaml", "--runs", "2", "--threads", "1", "--out", tmp_path / "mc", "--no-plots")
    res = biped.run(biped.load_scenario(source / "scenarios/paper.yaml").set("sim.duration_s", 0.02))
    with pytest.raises(ValueError, match="holds a Monte Carlo campaign"):
        res.view(tmp_path / "mc")
