"""biped: the planar 5-link biped robot under robust control, from Python.

A thin layer over the C++ library (the extension ``biped._biped``); see
docs/PYTHON.md.

>>> import biped
>>> H, B, G = biped.Model().dynamics([0.1, 0.2, 0.0, -0.2, -0.1], [0] * 5)
>>> sc = biped.load_scenario("scenarios/paper.yaml").set("sim.mode", "sampled")
>>> res = biped.run(sc)
>>> res.controllers["ctc"].metrics["max_abs_error"]
"""
import os as _os

from . import _biped
from ._biped import (
    ControllerResult,
    Model,
    Reference,
    Scenario,
    ScenarioError,
    controller_kinds,
    to_absolute,
    to_relative,
)
from ._controller import Controller
from ._mc import mc
from ._result import Result, table as _table
from ._view import View

__version__ = _biped.__version__

__all__ = [
    "Controller", "ControllerResult", "Model", "Reference", "Result", "Scenario", "ScenarioError", "View",
    "controller_kinds", "load_scenario", "mc", "run", "to_absolute", "to_relative", "__version__",
]


ControllerResult.steps = property(
    lambda self: _table(self.steps_csv) if self.walking else None,
    doc="Walking: the per-step table (the columns of steps.csv), a DataFrame with pandas, else a dict of arrays.")


def load_scenario(source):
    """A Scenario from a YAML file (path) or a dict with the file's keys.

    Single-step, walking and Monte Carlo campaign files are all accepted; the
    CLI's strict loader checks them, and an invalid one raises ScenarioError
    with the message ``biped run`` prints (each problem with its path and value).
    """
    if isinstance(source, Scenario):
        return _copy(source)
    if isinstance(source, dict):
        return _biped._load_tree(source)
    if isinstance(source, (str, bytes, _os.PathLike)):
        return _biped._load_file(_os.fsdecode(source))
    raise TypeError(f"load_scenario: expected a path or a dict, got {type(source).__name__}")


def _copy(scenario):
    import pickle
    return pickle.loads(pickle.dumps(scenario))


def run(scenario, controllers=None):
    """Runs every controller of a scenario (and those of ``controllers``) in C++.

    ``scenario``: a Scenario, a path or a dict (load_scenario). ``controllers``:
    ``{name: c}`` added beside the scenario's own, where ``c`` is a kind name
    ("ctc"), a pair (kind, params) such as ``("ctc", {"kp": 800})``, a dict
    written as a file's controller entry, or a Python controller (a subclass
    of biped.Controller). Returns a Result: ``result.controllers[name]`` has
    numpy arrays t, q, dq, q_ref, e, tau (views on the C++ result) and
    ``.metrics`` (the summary.json entry). The GIL is released while C++ runs.
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return Result(_biped._run(scenario, controllers))

for _cls in (ControllerResult, Model, Reference, Scenario, ScenarioError):
    _cls.__module__ = "biped"
