"""Controllers written in Python, in the C++ loop beside the built-in ones."""
import sys

import numpy as np
import pytest

import biped

SHORT = {"sim": {"duration_s": 0.1}, "controllers": [{"kind": "ctc"}]}


class Constant(biped.Controller):
    def __init__(self, u):
        self.u = u
        self.calls = 0
        self.resets = 0

    def reset(self):
        self.resets += 1

    def compute(self, t, q, dq, ref):
        self.calls += 1
        return self.u


class Ctc(biped.Controller):
    """Computed torque in Python: U = ddq_d - Kd de - Kp e, closed by the library (ref.torques_for)."""

    def __init__(self, kp=1000.0, kd=500.0):
        self.kp, self.kd = kp, kd

    def compute(self, t, q, dq, ref):
        U = ref.ddq[1:] - self.kd * (dq[1:] - ref.dq[1:]) - self.kp * (q[1:] - ref.q[1:])
        return ref.torques_for(U)


def test_a_python_computed_torque_matches_the_builtin_ctc():
    res = biped.run(SHORT, controllers={"py_ctc": Ctc()})
    a, b = res.controllers["ctc"], res.controllers["py_ctc"]
    np.testing.assert_allclose(b.tau, a.tau, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.metrics["max_abs_error"], a.metrics["max_abs_error"], rtol=1e-6, atol=1e-12)


def test_a_python_controller_runs_beside_the_builtin_ones_with_the_same_metrics():
    c = Constant([1.0, 2.0, 3.0, 4.0])
    res = biped.run(dict(SHORT, sim={"duration_s": 0.1, "mode": "sampled"}), controllers={"mine": c})
    assert list(res.controllers) == ["ctc", "mine"]
    mine = res.controllers["mine"]
    assert mine.kind == "python"
    assert set(mine.metrics) == set(res.controllers["ctc"].metrics)
    # The torques it returned are the ones applied and recorded (sampled: one call per sample).
    assert np.array_equal(mine.tau, np.tile([1.0, 2.0, 3.0, 4.0], (len(mine.t), 1)))
    assert c.resets == 1 and c.calls == len(mine.t) == 101
    assert mine.metrics["max_abs_torque"] == [1.0, 2.0, 3.0, 4.0]


def test_a_python_pd_tracks_the_step(source):
    sys.path.insert(0, str(source / "examples/python"))
    from pd_vs_ctc import PdGravity  # the example's controller
    res = biped.run(SHORT, controllers={"pd": PdGravity(kp=400.0, kd=40.0)})
    pd = res.controllers["pd"]
    assert pd.status == "completed"
    assert max(pd.metrics["max_abs_error"]) < 0.05


def test_a_python_controller_walks(source):
    sc = biped.load_scenario(source / "scenarios/walk.yaml").set("walk.steps", 2)
    res = biped.run(sc, controllers={"py_ctc": Ctc(kp=400.0, kd=40.0)})
    c = res.controllers["py_ctc"]
    assert c.walking and c.status == "completed", c.reason
    assert c.metrics["steps"] == 2 and len(c.steps["step"]) == 2
    assert set(c.metrics) == set(next(iter(res.controllers.values())).metrics)


def test_errors_in_a_python_controller_are_python_exceptions():
    class Raises(biped.Controller):
        def compute(self, t, q, dq, ref):
            raise ZeroDivisionError("boom")

    with pytest.raises(RuntimeError, match=r"controller 'bad': compute\(\) raised ZeroDivisionError: boom"):
        biped.run(SHORT, controllers={"bad": Raises()})
    with pytest.raises(RuntimeError, match="must return 4 torques"):
        biped.run(SHORT, controllers={"bad": Constant([1.0, 2.0])})
    with pytest.raises(TypeError, match="compute"):
        biped.run(SHORT, controllers={"bad": 42})
    with pytest.raises(NotImplementedError):
        biped.Controller().compute(0, None, None, None)


def test_a_bad_return_value_is_named_with_a_short_message():
    with pytest.raises(RuntimeError, match=r"compute\(\) must return 4 torques \(u1\.\.u4, N m\), got \[1\.0, None, 2\.0, 3\.0\]: "
                                           r"\[1\] is not a number$"):
        biped.run(SHORT, controllers={"bad": Constant([1.0, None, 2.0, 3.0])})  # None used to be a NaN torque
    with pytest.raises(RuntimeError) as e:
        biped.run(SHORT, controllers={"bad": Constant(list(range(10**6)))})
    assert len(str(e.value)) < 300 and "characters)" in str(e.value)
    with pytest.raises(biped.ScenarioError) as e:
        biped.run(SHORT, controllers={"bad": "x" * 10**6})  # a kind name
    assert len(str(e.value)) < 300
    with pytest.raises(TypeError) as e:
        biped.run(SHORT, controllers={"bad": [0] * 10**6})
    assert len(str(e.value)) < 300 and "characters)" in str(e.value)
    with pytest.raises(TypeError) as e:
        biped.run(SHORT, controllers={"n" * 10**6: 42})
    assert len(str(e.value)) < 300


def test_torques_for_refuses_what_is_not_a_number():
    class UsesNone(biped.Controller):
        def compute(self, t, q, dq, ref):
            return ref.torques_for([0.0, None, 0.0, 0.0])

    with pytest.raises(RuntimeError, match=r"raised ValueError: U_actuated\[1\]: must be a number, got None"):
        biped.run(SHORT, controllers={"c": UsesNone()})


def test_the_adaptive_integrator_runs_python_controllers_and_keeps_their_exceptions():
    """sim.integrator: cvode_bdf calls a Python controller inside CVODE's right-hand side:
    the same tracking as the built-in law, its work in the metrics, its exceptions unchanged."""
    sc = {"sim": {"duration_s": 0.1, "integrator": "cvode_bdf"}, "controllers": [{"kind": "ctc"}]}
    res = biped.run(sc, controllers={"py_ctc": Ctc()})
    a, b = res.controllers["ctc"], res.controllers["py_ctc"]
    assert a.metrics["integrator"]["method"] == "cvode_bdf" and a.metrics["integrator"]["steps"] > 0
    np.testing.assert_allclose(b.metrics["max_abs_error"], a.metrics["max_abs_error"], rtol=1e-6, atol=1e-12)

    class Raises(biped.Controller):
        def compute(self, t, q, dq, ref):
            raise ZeroDivisionError("boom")

    with pytest.raises(RuntimeError, match=r"controller 'bad': compute\(\) raised ZeroDivisionError: boom"):
        biped.run(sc, controllers={"bad": Raises()})
