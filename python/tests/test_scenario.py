"""load_scenario / Scenario.set / ScenarioError: the CLI's rules and messages."""
import pytest

import biped
from conftest import cli


def cli_error(*args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith("biped: ")
    return p.stderr[len("biped: "):].rstrip("\n")


def test_load_file_and_dict(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    assert sc.name == "paper" and sc.kind == "single_step"
    assert sc.controllers == ["ctc", "smc", "hybrid_smc"]
    d = biped.load_scenario({"name": "mine", "sim": {"duration_s": 0.1}, "controllers": [{"kind": "ctc"}]})
    assert d.name == "mine" and d.controllers == ["ctc"]
    assert biped.load_scenario(source / "scenarios/walk.yaml").kind == "walking"
    assert biped.load_scenario(source / "scenarios/paper_mc.yaml").kind == "campaign"


def test_set_takes_the_paths_and_values_of_dash_dash_set(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    assert sc.set("sim.mode", "sampled") is sc
    sc.set("controllers[1].smc.phi", 0.05).set("sim.torque_limit", [50, 50, 50, 50])
    text = sc.resolved_yaml()
    assert "mode: sampled" in text and "phi: 0.05" in text


def test_invalid_set_raises_the_cli_message_and_keeps_the_scenario(source, tmp_path):
    path = source / "scenarios/paper.yaml"
    expected = cli_error("run", path, "--set", "controllers[1].smc.phi=-0.1", "--out", tmp_path, "--no-plots")
    sc = biped.load_scenario(path)
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("controllers[1].smc.phi", -0.1)
    assert str(e.value) == expected
    assert "controllers[1].smc.phi" in str(e.value) and "-0.1" in str(e.value)
    assert "phi: 0.1" in sc.resolved_yaml()  # unchanged
    expected = cli_error("run", path, "--set", "sim.mode=fast", "--out", tmp_path, "--no-plots")
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("sim.mode", "fast")
    assert str(e.value) == expected


def test_invalid_file_raises_the_cli_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sim:\n  dt_s: -1\n  bogus: 3\n")
    expected = cli_error("run", bad, "--out", tmp_path / "o", "--no-plots")
    with pytest.raises(biped.ScenarioError) as e:
        biped.load_scenario(bad)
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)


def test_invalid_dict_and_type_errors():
    with pytest.raises(biped.ScenarioError, match=r"sim.dt_s"):
        biped.load_scenario({"sim": {"dt_s": "x"}})
    with pytest.raises(TypeError):
        biped.load_scenario(42)
    with pytest.raises(biped.ScenarioError, match="missing.yaml"):
        biped.load_scenario("missing.yaml")


def test_scenarios_pickle(source):
    import pickle
    sc = biped.load_scenario(source / "scenarios/paper.yaml").set("sim.mode", "sampled")
    back = pickle.loads(pickle.dumps(sc))
    assert back.resolved_yaml() == sc.resolved_yaml()


def test_set_of_a_key_of_another_kind_of_scenario_gives_the_cli_message(source, tmp_path):
    # The kind is the file's, as the CLI tells it before its --set: walk.steps on a
    # single-step file is an unknown key, not a switch to a walk.
    path = source / "scenarios/paper.yaml"
    expected = cli_error("run", path, "--set", "walk.steps=3", "--out", tmp_path, "--no-plots")
    sc = biped.load_scenario(path)
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("walk.steps", 3)
    assert str(e.value) == expected
    assert sc.kind == "single_step"


def test_set_takes_numpy_numbers_as_the_numbers_they_are(source):
    import numpy as np
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    sc.set("trials", np.int64(2)).set("controllers[1].smc.phi", np.float32(0.25)).set("sim.record_every", np.uint8(3))
    text = sc.resolved_yaml()
    assert "trials: 2\n" in text and "phi: 0.25" in text and "record_every: 3" in text
    with pytest.raises(TypeError, match=r"^path: must be a string, got 3$"):
        sc.set(3, 1)
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("name", "n" * 10**6)
    assert len(str(e.value)) < 300
