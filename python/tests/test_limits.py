"""Dicts and `set` values under the bounds of an input file: no recursion without
bound (a self-reference, 100 000 levels of lists), no quadratic time (200 000 keys)."""
import time

import pytest

import biped

DEPTH_LIMIT = "nested more than 64 levels deep (lists and maps; the limit of an input file)"
NODE_LIMIT = "more than 100000 YAML nodes with every alias expanded (the limit of an input file)"


def nested(levels):
    x = 0
    for _ in range(levels):
        x = [x]
    return x


def file_problem(tmp_path, text):
    """The file reader's message for a scenario file of this text, without its name."""
    path = tmp_path / "f.yaml"
    path.write_text(text)
    with pytest.raises(biped.ScenarioError) as e:
        biped.load_scenario(path)
    return str(e.value).replace(str(path), "FILE")


def test_a_dict_that_contains_itself_is_a_type_error_naming_the_path():
    d = {"name": "x"}
    d["sim"] = d
    with pytest.raises(TypeError, match=r"^sim: contains itself \(it is the dict at <root>\): a scenario is a tree$"):
        biped.load_scenario(d)
    d = {"sim": {"a": [1, 2]}}
    d["sim"]["a"].append(d["sim"])
    with pytest.raises(TypeError, match=r"^sim\.a\[2\]: contains itself \(it is the dict at sim\)"):
        biped.load_scenario(d)


def test_a_set_value_that_contains_itself_is_a_type_error(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    before = sc.yaml()
    l = [1.0]
    l.append(l)
    with pytest.raises(TypeError, match=r"^sim\.torque_limit\[1\]: contains itself \(it is the list at sim\.torque_limit\)"):
        sc.set("sim.torque_limit", l)
    assert sc.yaml() == before


def test_deep_nesting_is_refused_at_the_file_limit_with_the_path(tmp_path, source):
    deep = nested(100000)  # used to overflow the C stack (SIGSEGV)
    with pytest.raises(biped.ScenarioError) as e:
        biped.load_scenario({"sim": deep})
    msg = str(e.value)
    assert msg == f"<dict>: sim[0][0][0]...[0][0][0] (64 levels): {DEPTH_LIMIT}"
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("sim.torque_limit", deep)
    assert str(e.value) == f"{sc.source}: sim.torque_limit[0][0][0][0]...[0][0][0] (64 levels): {DEPTH_LIMIT}"
    # The limit is the file reader's: 64 nested lists and maps pass it, 65 do not.
    assert file_problem(tmp_path, "sim: " + "[" * 63 + "]" * 63 + "\n").count(DEPTH_LIMIT) == 0
    assert file_problem(tmp_path, "sim: " + "[" * 64 + "]" * 64 + "\n") == f"FILE: {DEPTH_LIMIT}"
    with pytest.raises(biped.ScenarioError) as e:
        biped.load_scenario({"sim": nested(63)})
    assert DEPTH_LIMIT not in str(e.value)  # refused by the loader, for what the value is
    with pytest.raises(biped.ScenarioError, match=r"^<dict>: sim(\[0\]){3}\.\.\.(\[0\]){3} \(64 levels\): nested"):
        biped.load_scenario({"sim": nested(64)})


def test_a_huge_dict_is_refused_quickly_by_the_node_limit(tmp_path):
    start = time.monotonic()
    with pytest.raises(biped.ScenarioError) as e:
        biped.load_scenario({f"k{i}": i for i in range(200000)})  # 120 s and more when it was quadratic
    elapsed = time.monotonic() - start
    assert str(e.value) == f"<dict>: {NODE_LIMIT}"
    assert elapsed < 10, elapsed  # ~0.2 s; generous for a loaded machine
    # The same count as a file's: a map of n keys is 1 + 2n nodes.
    for n, refused in ((49999, False), (50000, True)):
        text = "".join(f"k{i}: {i}\n" for i in range(n))
        assert (NODE_LIMIT in file_problem(tmp_path, text)) == refused
        with pytest.raises(biped.ScenarioError) as e:
            biped.load_scenario({f"k{i}": i for i in range(n)})
        assert (str(e.value) == f"<dict>: {NODE_LIMIT}") == refused


def test_many_keys_under_the_limit_load_in_linear_time():
    def load(n):
        d = {"name": "wide", "sim": {"duration_s": 0.1}, "controllers": [{"kind": "ctc"}]}
        d.update({f"k{i}": i for i in range(n)})
        start = time.monotonic()
        with pytest.raises(biped.ScenarioError, match="k0: unknown key"):
            biped.load_scenario(d)
        return time.monotonic() - start
    assert load(40000) < 5  # 14 s when each key searched all the others


def test_a_set_value_over_the_node_limit_names_its_path(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml")
    with pytest.raises(biped.ScenarioError) as e:
        sc.set("sim.torque_limit", list(range(10**6)))
    assert str(e.value) == f"{sc.source}: sim.torque_limit: {NODE_LIMIT}"


def test_controller_parameters_are_bounded_too(source):
    d = {}
    d["kp"] = d
    with pytest.raises(TypeError, match=r"^controllers\[3\]\.ctc\.kp: contains itself"):
        biped.run(source / "scenarios/paper.yaml", controllers={"mine": ("ctc", d)})
    with pytest.raises(biped.ScenarioError, match=r"controllers\[3\]\.ctc(\[0\])+\.\.\..*: nested more than 64"):
        biped.run(source / "scenarios/paper.yaml", controllers={"mine": ("ctc", nested(1000))})


def test_an_unpickled_scenario_is_read_within_the_bounds():
    sc = biped.Scenario.__new__(biped.Scenario)
    with pytest.raises(biped.ScenarioError) as e:
        sc.__setstate__(("x: " + "[" * 70 + "]" * 70, "<pickle>"))  # the state of a pickle
    assert str(e.value) == f"<pickle>: {DEPTH_LIMIT}"
