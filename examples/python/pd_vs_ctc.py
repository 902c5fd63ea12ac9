"""A PD controller written in Python against the built-in CTC, in the same C++
loop on the same uncertain plant (scenarios/paper.yaml with CTC alone).

    python examples/python/pd_vs_ctc.py [OUT_DIR]    # writes OUT_DIR/pd_vs_ctc.png
"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import biped

ROOT = Path(__file__).resolve().parents[2]


class PdGravity(biped.Controller):
    """u = G_q(q) - Kp (q - q_d) - Kd (dq - dq_d) on joints 1..4 (nominal gravity)."""

    def __init__(self, kp=600.0, kd=60.0):
        self.kp, self.kd = kp, kd
        self.model = biped.Model()

    def compute(self, t, q, dq, ref):
        _, _, G = self.model.relative_dynamics(q, dq)
        return G[1:] - self.kp * (q[1:] - ref.q[1:]) - self.kd * (dq[1:] - ref.dq[1:])


def main(out):
    sc = biped.load_scenario(ROOT / "scenarios/paper.yaml")
    sc.set("controllers", [{"name": "ctc", "kind": "ctc", "ctc": {"kp": 1000, "kd": 500}}])
    res = biped.run(sc, controllers={"python_pd": PdGravity()})
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for name, c in res.controllers.items():
        axes[0].plot(c.t, abs(c.e).max(axis=1), label=name)
        axes[1].plot(c.t, c.tau[:, 1], label=name)
    axes[0].set_ylabel("max_j |e_j| (rad)")
    axes[0].set_yscale("log")
    axes[1].set_ylabel("u2 (N m)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "pd_vs_ctc.png", dpi=100)
    for name, c in res.controllers.items():
        print(f"{name}: {c.status}, max |e| = {max(c.metrics['max_abs_error']):.3g} rad, "
              f"energy {c.metrics['energy_J']:.3g} J")
    return out / "pd_vs_ctc.png"


if __name__ == "__main__":
    print("wrote", main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")))
