#!/usr/bin/python3
"""Our HZD gait design against FROST's RABBIT gait library, at the same step length and step time.

FROST's library: the public repository sdanfort/SimRabbit, Data/RabbitGaits_og.mat
(50 one-step gaits, step length 0.001..0.491 m, 0.5 s steps; direct collocation, 10
Hermite-Simpson intervals, cost the integral of sum u^2, friction 0.6, the swing foot
at least 0.1 m high at node 10 of 21, |u| <= 100). Download it yourself and give its path.

For each chosen gait the script
  1. checks that FROST's robot is ours: the joint torques of our rigid `rabbit_book`
     model by inverse dynamics along FROST's trajectory (its x, dx, ddx) against
     FROST's stored inputs times the gear ratio 50 (the relative residual), and the
     unactuated row (the largest |tau_q0|, N m);
  2. integrates FROST's int |tau|^2 dt, tau = 50 u, by Simpson's rule on its 21 nodes;
  3. designs our gait (`biped design`) on `rabbit_book` at the same step length and
     step time, friction 0.6, a clearance of 0.1 m (our profile 0.1 (4 s (1 - s))^2,
     at every node, where FROST asks it at one), every default otherwise (a stable
     orbit, slope <= 0.99), at each Bezier degree asked;
and prints one markdown table (docs/DESIGN.md, "Against FROST's gait library").

    scripts/frost_anchor.py --mat RabbitGaits_og.mat --biped build/release/apps/biped/biped \
        [--gaits 10,20,30,40] [--degrees 6,7] [--out DIR]

Needs python3-scipy (Debian) to read the .mat file and the biped Python package
(build/release/python, or installed). Exit 0 when every design converged, 1 otherwise.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
GEAR = 50.0  # FROST's <mechanicalReduction>: joint torque = 50 u
LT, LF, LS = 0.63, 0.4, 0.4  # torso, thigh, shank lengths of rabbit_book (m)
# theta = S q (docs/MODEL.md §3): tau_q = S^T tau_theta
S = np.array([[1, 0, 0, 0, 0], [1, -1, 0, 0, 0], [1, -1, -1, 0, 0], [-1, 1, 1, 1, 0], [-1, 1, 1, 1, -1]], float)


def frost_to_theta(x):
    """Our absolute angles from FROST's (qx, qz, qy, q1_right, q2_right, q1_left, q2_left), right leg in stance.

    FROST's links point along (-sin phi, -cos phi) from the hip, phi the pitch plus the joint
    angles minus pi; ours are the same links' angles from the vertical (the map was found by a
    least-squares fit of our model's points to FROST's and is exact to 1e-14).
    """
    qy, q1r, q2r, q1l, q2l = x[2], x[3], x[4], x[5], x[6]
    return np.array([qy + q1r + q2r - np.pi, qy + q1r - np.pi, qy, np.pi - qy - q1l, np.pi - qy - q1l - q2l])


def frost_rates(v):
    """The same linear map on rates (or accelerations) of FROST's angles."""
    qy, q1r, q2r, q1l, q2l = v[2], v[3], v[4], v[5], v[6]
    return np.array([qy + q1r + q2r, qy + q1r, qy, -qy - q1l, -qy - q1l - q2l])


def stance_toe_error(x):
    """Distance of FROST's stance toe from the origin (its pRightToe) by our reading of its kinematics."""
    qx, qz, qy, q1r, q2r = x[0], x[1], x[2], x[3], x[4]
    d = lambda ph: np.array([-np.sin(ph), -np.cos(ph)])
    toe = np.array([qx, qz]) + LF * d(qy + q1r - np.pi) + LS * d(qy + q1r - np.pi + q2r)
    return float(np.abs(toe).max())


def check_gait(model, g):
    t, x, dx, ddx, u = g.tspan, g.states.x, g.states.dx, g.states.ddx, g.inputs.u
    ours = []
    for k in range(x.shape[1]):
        H, B, G = model.dynamics(frost_to_theta(x[:, k]), frost_rates(dx[:, k]))
        ours.append(S.T @ (np.asarray(H) @ frost_rates(ddx[:, k]) + np.asarray(B) + np.asarray(G)))
    ours = np.array(ours)
    # FROST's inputs (hip_R, knee_R, hip_L, knee_L) in our joints (stance knee, stance hip, swing hip, swing knee).
    frost = GEAR * u.T[:, [1, 0, 2, 3]] * np.array([1, 1, -1, 1])
    resid = np.linalg.norm(ours[:, 1:] - frost) / np.linalg.norm(frost)
    from scipy.integrate import simpson

    cost = simpson((frost**2).sum(axis=1), x=t)
    f = g.inputs.fRightToe
    return {
        "torque_residual": float(resid),
        "unactuated_Nm": float(np.abs(ours[:, 0]).max()),
        "toe_m": max(stance_toe_error(x[:, k]) for k in range(x.shape[1])),
        "int_tau2": float(cost),
        "step_time_s": float(t[-1] - t[0]),
        "min_Fy": float(f[2].min()),
        "max_ratio": float(np.abs(f[0] / f[2]).max()),
        "peak_torque": float(np.abs(frost).max()),
    }


def design(biped, out, L, T, degree):
    text = f"""name: frost_L{L:.3f}_deg{degree}
model: rabbit_book
design:
  step_length_m: {L!r}
  speed_mps: {L / T!r}
  degree: {degree}
  intervals: 20
  cost: {{torque_sq: 1}}
  constraints: {{min_normal_force_N: 0, mu: 0.6, clearance_m: 0.1, torque_limit_Nm: 5000, max_map_slope: 0.99}}
  start: {{hip_height_m: 0.72, clearance_m: 0.1, torso_angle_rad: -0.03}}
  solver: {{max_iterations: 3000, max_time_s: 600}}
walk: {{steps: 10, mu: 0.7}}
"""
    f = out / f"design_L{L:.3f}_deg{degree}.yaml"
    f.write_text(text)
    d = out / f"design_L{L:.3f}_deg{degree}"
    subprocess.run([str(biped), "design", str(f), "--out", str(d)], stdout=subprocess.DEVNULL, check=False)
    s = json.loads((d / "summary.json").read_text())
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mat", required=True, help="RabbitGaits_og.mat of sdanfort/SimRabbit")
    ap.add_argument("--biped", default=str(ROOT / "build/release/apps/biped/biped"))
    ap.add_argument("--gaits", default="10,20,30,40", help="indices into the library (0..49)")
    ap.add_argument("--degrees", default="6,7", help="our Bezier degrees")
    ap.add_argument("--out", default="", help="keep the designs here (default: a temporary folder)")
    a = ap.parse_args()
    try:
        import scipy.io as sio
    except ImportError:
        sys.exit("frost_anchor: needs scipy to read the .mat file (apt-get install python3-scipy)")
    sys.path.insert(0, str(ROOT / "build/release/python"))
    import biped

    lib = sio.loadmat(a.mat, squeeze_me=True, struct_as_record=False)
    gaits = lib["rabbitGaits"]
    model = biped.Model(model="rabbit_book")
    degrees = [int(d) for d in a.degrees.split(",")]
    tmp = tempfile.TemporaryDirectory()
    out = pathlib.Path(a.out) if a.out else pathlib.Path(tmp.name)
    out.mkdir(parents=True, exist_ok=True)
    head = "| L (m) | T (s) | FROST: torque residual, unactuated (N m), toe (m) | FROST int \\|tau\\|^2 dt | "
    head += " | ".join(f"ours, degree {d}: int \\|u\\|^2 dt (ratio), iterations, time (s)" for d in degrees) + " |"
    print(head)
    print("|" + "---|" * (4 + len(degrees)))
    ok = True
    for i in [int(k) for k in a.gaits.split(",")]:
        L = float(gaits[i, 0])
        g = gaits[i, 2][0]
        c = check_gait(model, g)
        cells = []
        for d in degrees:
            s = design(a.biped, out, L, c["step_time_s"], d)
            conv = s["design"]["converged"]
            ok = ok and conv
            ours = s["orbit"]["torque_sq_per_m"] * s["orbit"]["step_length_m"]
            cells.append(f"{ours:.2f} ({ours / c['int_tau2']:.3f}){'' if conv else ' NOT CONVERGED'}, "
                         f"{s['design']['ipopt_iterations']}, {s['design']['time_s']:.2f}")
        print(f"| {L:.3f} | {c['step_time_s']:.3f} | {c['torque_residual']:.1e}, {c['unactuated_Nm']:.1e}, "
              f"{c['toe_m']:.1e} | {c['int_tau2']:.2f} | " + " | ".join(cells) + " |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
