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


def test_none_or_text_inside_an_array_is_refused_naming_the_argument_and_index():
    m = biped.Model()
    for bad in ([0.1, None, 0, 0, 0], np.array([0.1, None, 0, 0, 0]), (0.1, "1", 0, 0, 0), np.array(list("01234"))):
        with pytest.raises(ValueError, match=r"^theta\[\d\]: must be a number, got "):  # None used to be NaN
            m.dynamics(bad, [0] * 5)
    with pytest.raises(ValueError, match=r"^dtheta\[4\]: must be a number, got None$"):
        m.dynamics([0] * 5, [0, 0, 0, 0, None])
    with pytest.raises(ValueError, match=r"^q\[0\]: must be a number, got None$"):
        biped.to_absolute([None] * 5)
    # Every kind of number still reads as before, to the bit.
    th = [0.1, 0.2, 0.0, -0.2, -0.1]
    H = m.dynamics(th, [0] * 5)[0]
    for same in (np.array(th), tuple(th), np.array(th, dtype=object), [np.float64(v) for v in th]):
        assert np.array_equal(m.dynamics(same, np.zeros(5, dtype=np.int32))[0], H)


def test_a_huge_argument_gives_a_short_message():
    m = biped.Model()
    big = list(range(10**6))
    for call in (lambda: m.dynamics(big, [0] * 5), lambda: m.position(big, [0] * 5),
                 lambda: m.position("x" * 10**6, [0] * 5), lambda: biped.Model(plant="y" * 10**7),
                 lambda: biped.Model(t=big)):
        with pytest.raises((ValueError, TypeError)) as e:
            call()
        msg = str(e.value)
        assert len(msg) < 300 and "characters)" in msg, msg[:300]
        assert "incompatible function arguments" not in msg
    with pytest.raises(ValueError) as e:
        m.dynamics(big, [0] * 5)
    assert str(e.value) == f"theta: expected 5 numbers, got {repr(big)[:80]}... ({len(repr(big))} characters)"


def test_typed_arguments_name_themselves():
    with pytest.raises(ValueError, match=r"^t: must be a finite number, got None$"):
        biped.Model(t=None)
    with pytest.raises(ValueError, match=r"^t: must be a finite number, got inf$"):
        biped.Model(t=float("inf"))
    with pytest.raises(TypeError, match=r"^plant: must be a string, got 3$"):
        biped.Model(plant=3)
    with pytest.raises(TypeError, match=r"^point: must be a string, got None$"):
        biped.Model().position(None, [0] * 5)
    assert biped.Model(plant="true", t=np.float32(0.25)).total_mass == biped.Model(plant="true", t=0.25).total_mass


# The two RABBITs and a robot written as a scenario's model: section, against `biped model`.
def test_rabbit_book_equals_the_cli_bit_for_bit():
    theta, dtheta = STATES[0]
    j = model_json(theta, dtheta, "--model", "rabbit_book")
    H, B, G = biped.Model(model="rabbit_book").dynamics(theta, dtheta)
    assert H.tolist() == j["H"] and B.tolist() == j["B"] and G.tolist() == j["G"]
    assert biped.Model(model="rabbit").mass_matrix(theta).tolist() == model_json(theta, dtheta, "--model", "rabbit")["H"]
    # The paper's robot is still the default, and the book's differs from the 2003 table.
    assert biped.Model().mass_matrix(theta).tolist() == model_json(theta, dtheta)["H"]
    assert H.tolist() != biped.Model(model="rabbit").mass_matrix(theta).tolist()


def test_a_model_dict_with_rotors_equals_the_cli_with_set():
    theta, dtheta = STATES[0]
    frost = {"base": "rabbit_book", "rotor": {"inertia_kgm2": 3.32e-4, "gear_ratio": 50}}
    j = model_json(theta, dtheta, "--model", "rabbit_book", "--set", "model.rotor.inertia_kgm2=3.32e-4",
                   "--set", "model.rotor.gear_ratio=50")
    m = biped.Model(model=frost)
    H, B, G = m.dynamics(theta, dtheta)
    assert H.tolist() == j["H"] and B.tolist() == j["B"]
    # J N^2 = 0.83 kg m^2 on each actuated joint's diagonal in relative angles, nothing else.
    rigid = biped.Model(model="rabbit_book").relative(theta, dtheta)["H"]
    np.testing.assert_allclose(m.relative(theta, dtheta)["H"] - rigid, np.diag([0, 0.83, 0.83, 0.83, 0.83]),
                               rtol=0, atol=1e-12)
    true = biped.Model(plant="true", t=0.2, model=frost)
    assert true.mass_matrix(theta).tolist() == model_json(
        theta, dtheta, "--model", "rabbit_book", "--set", "model.rotor.inertia_kgm2=3.32e-4",
        "--set", "model.rotor.gear_ratio=50", "--plant", "true", "--t", "0.2")["H"]


def test_a_bad_model_is_a_clear_error_naming_the_key():
    with pytest.raises(biped.ScenarioError, match=r"model\.rotor\.gear_ratio: must lie in \(0, 1000\], got 0"):
        biped.Model(model={"rotor": {"gear_ratio": 0}})
    with pytest.raises(biped.ScenarioError, match=r"model\.rotor\.inertia_kgm2: must lie in \[0, 1\], got -0\.001"):
        biped.Model(model={"base": "rabbit", "rotor": {"inertia_kgm2": -1e-3}})
    with pytest.raises(biped.ScenarioError, match=r"model\.rotor\.inertia_kgm2"):
        biped.Model(model={"rotor": {"inertia_kgm2": float("nan")}})
    with pytest.raises(biped.ScenarioError, match=r"model\.base: .*rabbit_book"):
        biped.Model(model="robbit")
    with pytest.raises(TypeError, match=r"^model: must be 'paper', 'rabbit', 'rabbit_book' or a dict"):
        biped.Model(model=3)
    with pytest.raises(ValueError, match="plant: must be 'nominal' or 'true', got 'fake'"):
        biped.Model(plant="fake", model="rabbit")


def test_linearize_equals_the_cli_and_differences():
    theta, dtheta = STATES[0]
    u = [10.0, -5.0, 3.0, 1.5]
    j = model_json(theta, dtheta, "--linearize", ",".join(repr(x) for x in u))["linearization"]
    m = biped.Model()
    r = m.relative(theta, dtheta)
    A, B = m.linearize(r["q"], r["dq"], u)
    assert A.shape == (10, 10) and B.shape == (10, 4)
    assert A.tolist() == j["A"] and B.tolist() == j["B"]
    # d q_dd / du_1 by central differences of the relative dynamics
    def qdd(uu):
        H, Bq, G = m.relative_dynamics(r["q"], r["dq"])
        return np.linalg.solve(H, np.concatenate([[0.0], uu]) - Bq - G)
    h = 1e-4
    fd = (qdd(np.array(u) + [h, 0, 0, 0]) - qdd(np.array(u) - [h, 0, 0, 0])) / (2 * h)
    assert np.allclose(B[5:, 0], fd, rtol=1e-6, atol=1e-9)
    with pytest.raises(ValueError, match=r"^u: "):
        m.linearize(r["q"], r["dq"], [1.0, 2.0])
