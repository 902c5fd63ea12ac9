"""A Monte Carlo histogram: the worst-joint maximum error of each controller
over sampled plants (scenarios/paper_mc.yaml, a few runs of a short step).

    python examples/python/mc_histogram.py [OUT_DIR] [RUNS]    # writes OUT_DIR/mc_histogram.png
"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import biped

ROOT = Path(__file__).resolve().parents[2]


def main(out, runs=20):
    sc = biped.load_scenario(ROOT / "scenarios/paper_mc.yaml").set("sim.duration_s", 0.2)
    rows = biped.mc(sc, runs=runs, threads=2, seed=1)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name in sc.controllers:
        worst = np.max([np.asarray(rows[f"{name}.max_abs_error[{j}]"]) for j in range(4)], axis=0)
        ax.hist(np.log10(worst), bins=10, alpha=0.6, label=name)
    ax.set_xlabel("log10 max_j max|e_j| (rad)")
    ax.set_ylabel("samples")
    ax.legend()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "mc_histogram.png", dpi=100)
    return out / "mc_histogram.png"


if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
    print("wrote", main(out, int(sys.argv[2]) if len(sys.argv) > 2 else 20))
