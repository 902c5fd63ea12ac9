"""biped.run against `biped run`: the same metrics; the arrays are views."""
import gc

import numpy as np
import pytest

import biped


def test_paper_metrics_equal_the_cli(paper_run):
    summary, res = paper_run
    assert list(res.controllers) == list(summary["controllers"])
    for name, entry in summary["controllers"].items():
        assert res.controllers[name].metrics == entry, name
    assert res.summary["controllers"] == summary["controllers"]


def test_arrays_have_the_documented_shapes(paper_run):
    _, res = paper_run
    c = res.controllers["ctc"]
    n = len(c.t)
    assert n == 601 and c.t[0] == 0.0 and c.t[-1] == pytest.approx(0.6)
    assert c.q.shape == c.dq.shape == c.q_ref.shape == (n, 5)
    assert c.e.shape == c.tau.shape == (n, 4)
    np.testing.assert_array_equal(c.e, c.q[:, 1:] - c.q_ref[:, 1:])
    assert np.max(np.abs(c.e), axis=0).tolist() == c.metrics["max_abs_error"]
    assert c.status == "completed"


def test_arrays_are_views_that_keep_the_result_alive(paper_run):
    _, res = paper_run
    c = res.controllers["hybrid_smc"]
    for a in (c.t, c.q, c.dq, c.q_ref, c.tau):
        assert not a.flags.owndata and a.base is not None
        assert not a.flags.writeable
    # t, q and dq are strided views into the same records (t, then q's five doubles, then dq's).
    assert c.q.ctypes.data - c.t.ctypes.data == 8 and c.dq.ctypes.data - c.q.ctypes.data == 5 * 8
    assert c.t.strides[0] == c.q.strides[0] == c.dq.strides[0] > 15 * 8
    q = biped.run({"sim": {"duration_s": 0.05}, "controllers": [{"kind": "ctc"}]}).controllers["ctc"].q
    gc.collect()
    assert q.shape == (51, 5) and np.isfinite(q).all()  # the result lives as long as its arrays


def test_extra_builtin_controllers_by_kind_and_params():
    sc = {"sim": {"duration_s": 0.1}, "controllers": [{"kind": "ctc"}]}
    res = biped.run(sc, controllers={"soft": ("ctc", {"kp": 100, "kd": 20}), "smc2": "smc"})
    assert list(res.controllers) == ["ctc", "soft", "smc2"]
    assert res.controllers["soft"].kind == "ctc"
    assert res.controllers["soft"].metrics["max_abs_error"] != res.controllers["ctc"].metrics["max_abs_error"]
    with pytest.raises(biped.ScenarioError, match=r"controllers\[1\].ctc.kp"):
        biped.run(sc, controllers={"bad": ("ctc", {"kp": -1})})
    with pytest.raises(biped.ScenarioError, match="kind"):
        biped.run(sc, controllers={"bad": "nonsense"})
    with pytest.raises(ValueError, match="campaign"):
        biped.run(biped.load_scenario({"campaign": {"runs": 2, "seed": 1}}))


def test_walking_run_has_the_step_table(source):
    sc = biped.load_scenario(source / "scenarios/walk.yaml").set("walk.steps", 3)
    res = biped.run(sc)
    assert res.walking
    c = next(iter(res.controllers.values()))
    assert c.walking and c.tau.shape == (len(c.t), 4) and c.e.shape == (len(c.t), 4)
    assert c.status == "completed" and c.metrics["steps"] == 3 and c.s is None and c.step.shape == c.t.shape
    assert list(c.steps["step"]) == [0, 1, 2] or list(c.steps["step"]) == [1, 2, 3]
    assert c.metrics["status"] == c.status


def test_walking_metrics_equal_biped_walk(source, tmp_path):
    import json
    from conftest import cli
    cli("walk", source / "scenarios/walk.yaml", "--set", "walk.steps=3", "--out", tmp_path)
    expected = json.loads((tmp_path / "summary.json").read_text())
    res = biped.run(biped.load_scenario(source / "scenarios/walk.yaml").set("walk.steps", 3))
    (c,) = res.controllers.values()
    assert c.metrics == expected


def test_kind_python_in_a_file_is_a_clear_error():
    with pytest.raises(ValueError, match="kind python runs a Python object"):
        biped.run({"sim": {"duration_s": 0.05}, "controllers": [{"name": "p", "kind": "python"}]})
