"""biped.Model against `biped model` (its JSON), to the last digit."""
import numpy as np
import pytest

import biped
from conftest import cli_json

STATES = [
    ([0.1, 0.2, 0.0, -0.2, -0.1], [0.3, -0.5, 0.2, 1.0, -0.7]),
    ([0.05, -0.3, 0.4, 0.25, -0.6], [0, 0, 0, 0, 0]),
]


def model_json(theta, dtheta, *extra):
    fmt = lambda v: ",".join(repr(float(x)) for x in v)
    return cli_json("model", "--theta", fmt(theta), "--dtheta", fmt(dtheta), *extra)


@pytest.mark.parametrize("theta,dtheta", STATES)
def test_dynamics_equal_the_cli_bit_for_bit(theta, dtheta):
    j = model_json(theta, dtheta)
    m = biped.Model()
    H, B, G = m.dynamics(theta, dtheta)
    assert H.shape == (5, 5) and B.shape == (5,) and G.shape == (5,)
    assert H.tolist() == j["H"] and B.tolist() == j["B"] and G.tolist() == j["G"]
    r = m.relative(theta, dtheta)
    for key in ("q", "dq", "H", "B", "G"):
        assert r[key].tolist() == j["relative"][key], key
    assert m.hip(theta).tolist() == j["hip"]
    assert m.swing_foot(theta).tolist() == j["swing_foot"]
    assert m.kinetic_energy(theta, dtheta) == j["energy"]["kinetic"]
    assert m.potential_energy(theta) == j["energy"]["potential"]


def test_true_plant_at_a_time_equals_the_cli():
    theta, dtheta = STATES[0]
    j = model_json(theta, dtheta, "--plant", "true", "--t", "0.3")
    H, B, G = biped.Model(plant="true", t=0.3).dynamics(theta, dtheta)
    assert H.tolist() == j["H"] and G.tolist() == j["G"]


def test_relative_coordinates_and_consistency():
    theta = np.array(STATES[0][0])
    q = biped.to_relative(theta)
    np.testing.assert_allclose(biped.to_absolute(q), theta, rtol=0, atol=1e-15)
    m = biped.Model()
    H, B, G = m.dynamics(theta, STATES[0][1])
    np.testing.assert_array_equal(m.mass_matrix(theta), H)
    np.testing.assert_array_equal(m.gravity(theta), G)
    ddth = m.forward_dynamics(theta, STATES[0][1], np.zeros(5))
    np.testing.assert_allclose(H @ ddth + B + G, np.zeros(5), atol=1e-9)
    assert m.jacobian("hip", theta).shape == (2, 5)
    assert m.total_mass > 0


def test_bad_input_is_a_clear_error():
    m = biped.Model()
    with pytest.raises(ValueError, match=r"theta: expected 5 numbers, got \[1, 2, 3\]"):
        m.dynamics([1, 2, 3], [0] * 5)
    with pytest.raises(ValueError, match="point: must be one of"):
        m.position("elbow", [0] * 5)
    with pytest.raises(ValueError, match="plant: must be 'nominal' or 'true', got 'fake'"):
        biped.Model(plant="fake")


def test_version():
    assert biped.__version__ == "0.1.0"
