"""Ctrl-C during a long biped.run, and KeyboardInterrupt / SystemExit raised by a
Python controller: they reach the caller at once and unchanged."""
import os
import signal
import threading
import time

import pytest

import biped

LATENCY_S = 2.0  # measured: ~0.01-0.06 s (a 50 ms poll); generous for a loaded machine


def interrupted_after(run, delay_s=0.5):
    """Seconds from a SIGINT sent `delay_s` into run() to its KeyboardInterrupt."""
    sent = []

    def send():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay_s, send)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run()
    finally:
        timer.cancel()
    assert sent, "the run ended before the signal: make it longer"
    return time.monotonic() - sent[0]


@pytest.fixture
def long_walk(source):
    """scenarios/walk.yaml walking 5000 steps (~3 min per controller)."""
    return (biped.load_scenario(source / "scenarios/walk.yaml").set("walk.record_every", 100)
            .set("walk.steps", 5000).set("walk.max_time_s", 9000))


def test_ctrl_c_stops_a_long_walk_at_once(long_walk):
    assert interrupted_after(lambda: biped.run(long_walk)) < LATENCY_S
    # The next run is not stopped by the last one's token.
    assert biped.run(long_walk.set("walk.steps", 1)).controllers


def test_ctrl_c_stops_a_long_single_step_run_at_once(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml").set("trials", 16000)  # ~1e7 steps per controller
    assert interrupted_after(lambda: biped.run(sc)) < LATENCY_S


class Pd(biped.Controller):
    def compute(self, t, q, dq, ref):
        return [-100.0 * (q[k] - ref.q[k]) - 10.0 * (dq[k] - ref.dq[k]) for k in range(1, 5)]


def test_ctrl_c_stops_a_run_with_a_python_controller(source):
    sc = biped.load_scenario(source / "scenarios/paper.yaml").set("trials", 1000).set("controllers", [{"kind": "ctc"}])
    assert interrupted_after(lambda: biped.run(sc, controllers={"pd": Pd()})) < LATENCY_S


class Raises(biped.Controller):
    def __init__(self, exc, in_reset=False):
        self.exc, self.in_reset = exc, in_reset

    def reset(self):
        if self.in_reset:
            raise self.exc

    def compute(self, t, q, dq, ref):
        raise self.exc


SHORT = {"sim": {"duration_s": 0.1}, "controllers": [{"kind": "ctc"}]}


@pytest.mark.parametrize("in_reset", [False, True])
def test_keyboard_interrupt_and_system_exit_in_a_controller_propagate_unchanged(in_reset, source):
    with pytest.raises(KeyboardInterrupt) as e:
        biped.run(SHORT, controllers={"c": Raises(KeyboardInterrupt("from compute"), in_reset)})
    assert str(e.value) == "from compute"
    with pytest.raises(SystemExit) as e:
        biped.run(SHORT, controllers={"c": Raises(SystemExit(3), in_reset)})
    assert e.value.code == 3
    walk = biped.load_scenario(source / "scenarios/walk.yaml").set("walk.steps", 1)
    with pytest.raises(KeyboardInterrupt):
        biped.run(walk, controllers={"c": Raises(KeyboardInterrupt(), in_reset)})
    # Any other exception is still the controller's failure, named.
    with pytest.raises(RuntimeError, match=r"controller 'c': (compute|reset)\(\) raised ValueError: bad"):
        biped.run(SHORT, controllers={"c": Raises(ValueError("bad"), in_reset)})
