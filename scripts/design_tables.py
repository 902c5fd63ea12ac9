#!/usr/bin/env python3
"""The measured tables of docs/DESIGN.md §7, regenerated.

    python3 scripts/design_tables.py --biped build/release/apps/biped/biped [--out out/design_tables]

Designs the shipped gaits (scenarios/design_paper.yaml, scenarios/design_rabbit.yaml), walks
each DIR/walk.yaml with its controllers, and designs the paper gait again at twice the nodes;
prints the tables in markdown on stdout. Standard library only.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--biped", required=True)
    ap.add_argument("--out", default=os.path.join("out", "design_tables"))
    a = ap.parse_args()
    rows, walks = [], []
    for name in ("design_paper", "design_rabbit"):
        src = os.path.join(ROOT, "scenarios", name + ".yaml")
        d = os.path.join(a.out, name)
        p, wall = run([a.biped, "design", src, "--out", d])
        if p.returncode not in (0, 1):
            sys.exit(p.stderr)
        s = json.load(open(os.path.join(d, "summary.json")))
        rows.append((name, s, wall))
        w, _ = run([a.biped, "run", os.path.join(d, "walk.yaml"), "--no-plots", "--out", d + "_walk"])
        for line in w.stdout.splitlines():
            m = re.match(r"\S+ \[(\S+) / .*\]: (\S+) after (\d+) step\(s\).*mean speed ([0-9.]+) m/s, scuffs (\d+)", line)
            if m:
                walks.append((name, m.group(1), m.group(2), m.group(3), m.group(4), m.group(5)))
            if line.strip().startswith("stance contact:") and walks:
                walks[-1] = walks[-1] + (line.split(":", 1)[1].split("(")[0].strip(),)
    # Doubling the nodes of the paper design.
    src = open(os.path.join(ROOT, "scenarios", "design_paper.yaml")).read().replace("intervals: 20", "intervals: 40")
    os.makedirs(a.out, exist_ok=True)
    f40 = os.path.join(a.out, "design_paper_40.yaml")
    open(f40, "w").write(src)
    run([a.biped, "design", f40, "--out", os.path.join(a.out, "design_paper_40")])
    s40 = json.load(open(os.path.join(a.out, "design_paper_40", "summary.json")))

    print("| design | converged | IPOPT iterations | time (s) | of which derivatives (s) | command wall (s) | step (m) | "
          "step time (s) | speed (m/s) | int \\|u\\|^2 dt / L | peak \\|u\\| (N m) | cost of transport | min F_y (N) | "
          "max \\|F_x\\|/F_y | fixed point zeta- | slope delta^2 | worst constraint between nodes |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, s, wall in rows:
        d, o, b, z = s["design"], s["orbit"], s["between_nodes"], s["restricted_poincare_map"]
        print(f"| {name} | {d['converged']} | {d['ipopt_iterations']} | {d['time_s']:.2f} | {d['derivative_time_s']:.3f} | "
              f"{wall:.2f} | {o['step_length_m']:.4f} | {o['step_time_s']:.4f} | {o['speed_mps']:.4f} | "
              f"{o['torque_sq_per_m']:.3f} | {o['peak_torque_Nm']:.2f} | {o['cost_of_transport']:.4f} | "
              f"{o['min_normal_force_N']:.1f} | {o['max_friction_ratio']:.4f} | {z['fixed_point_zeta_minus']:.4f} | "
              f"{z['slope']:.4f} | {b['max_constraint_violation']:.2e} ({b['where']}) |")
    print()
    print("| design | controller | status | steps | mean speed (m/s) | scuffs | stance contact |")
    print("|---|---|---|---|---|---|---|")
    for w in walks:
        print("| " + " | ".join(w) + " |")
    print()
    c20 = rows[0][1]["orbit"]["cost"]
    c40 = s40["orbit"]["cost"]
    print("| paper design | cost | relative change |")
    print("|---|---|---|")
    print(f"| 20 intervals | {c20:.6f} | |")
    print(f"| 40 intervals | {c40:.6f} | {abs(c40 - c20) / c20:.2e} |")


if __name__ == "__main__":
    main()
