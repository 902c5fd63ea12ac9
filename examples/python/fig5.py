"""The paper's Fig. 5 from biped.run: the tracking error of each joint under CTC,
classical SMC and the hybrid WNN-SMC on the uncertain robot (scenarios/paper.yaml).

    python examples/python/fig5.py [OUT_DIR]    # writes OUT_DIR/fig5.png
"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import biped

ROOT = Path(__file__).resolve().parents[2]


def main(out):
    res = biped.run(ROOT / "scenarios/paper.yaml")
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for name, c in res.controllers.items():
        for j, ax in enumerate(axes):
            ax.plot(c.t, c.e[:, j], label=name)
    for j, ax in enumerate(axes):
        ax.set_ylabel(f"e{j + 1} (rad)")
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Tracking error, paper's uncertain plant (Fig. 5)")
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "fig5.png", dpi=100)
    for name, c in res.controllers.items():
        print(name, "max |e| =", ", ".join(f"{v:.3g}" for v in c.metrics["max_abs_error"]))
    return out / "fig5.png"


if __name__ == "__main__":
    print("wrote", main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")))
