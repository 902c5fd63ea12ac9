#!/usr/bin/env python3
"""Two biped binaries on the shipped scenarios: are their output folders byte for byte the same?

For a change that must not change results (a refactor, a format pass, a merge): run the
binary from before and the one from after on every command's shipped scenarios (reproduce,
run, walk, mc, mc --sample, tune, compare, design) and compare every file of every output
folder. What legitimately differs between two builds or two runs is masked in JSON files
only: wall times, rates, the build block (revision, compiler) and the manifest's command
line (it names the binary). Every other byte must match; the first differences are printed.

    scripts/same_outputs.py --before OLD/biped --after NEW/biped [--quick] [--keep DIR]

Exit 0 when every folder matches, 1 when one differs, 2 on bad usage.
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
S = ROOT / "scenarios"

# (name, arguments after the binary; OUT is the output folder). --quick keeps the first group.
QUICK = [
    ("reproduce", ["reproduce", "--out", "OUT", "--no-plots"]),
    ("run_paper", ["run", str(S / "paper.yaml"), "--out", "OUT", "--no-plots"]),
    ("run_sampled", ["run", str(S / "sampled.yaml"), "--out", "OUT", "--no-plots"]),
    ("run_torque_limited", ["run", str(S / "torque_limited.yaml"), "--out", "OUT", "--no-plots"]),
    ("run_super_twisting_sampled", ["run", str(S / "super_twisting_sampled.yaml"), "--out", "OUT", "--no-plots"]),
    ("walk", ["walk", str(S / "walk.yaml"), "--out", "OUT"]),
    ("walk_double_support", ["walk", str(S / "walk_double_support.yaml"), "--out", "OUT"]),
    ("mc_paper", ["mc", str(S / "paper_mc.yaml"), "--runs", "40", "--out", "OUT", "--no-plots"]),
    ("mc_sample", ["mc", str(S / "paper_mc.yaml"), "--sample", "3", "--out", "OUT", "--no-plots"]),
]
FULL = QUICK + [
    ("run_learning", ["run", str(S / "learning.yaml"), "--out", "OUT", "--no-plots"]),
    ("run_rabbit", ["run", str(S / "rabbit.yaml"), "--out", "OUT", "--no-plots"]),
    ("walk_uncertain_blend", ["walk", str(S / "walk_uncertain_blend.yaml"), "--out", "OUT"]),
    ("walk_learning", ["walk", str(S / "walk_learning.yaml"), "--out", "OUT"]),
    ("mc_sampled_matched", ["mc", str(S / "paper_mc_sampled_matched.yaml"), "--runs", "40", "--out", "OUT",
                            "--no-plots"]),
    ("mc_walk", ["mc", str(S / "walk_mc.yaml"), "--runs", "8", "--out", "OUT", "--no-plots"]),
    ("mc_sensing_sweep", ["mc", str(S / "sensing_sweep.yaml"), "--runs", "4", "--out", "OUT", "--no-plots"]),
    ("tune_smc", ["tune", str(S / "tune_smc.yaml"), "--budget", "32", "--threads", "1", "--out", "OUT",
                  "--no-plots"]),
    ("compare", ["compare", str(S / "paper.yaml"), str(S / "walk.yaml"), "--out", "OUT", "--no-plots"]),
    ("design_rabbit", ["design", str(S / "design_rabbit.yaml"), "--out", "OUT"]),
]

# JSON keys whose values differ between two builds or two runs of the same code.
VOLATILE = {"wall_time_s", "build", "elapsed_s", "evaluations_per_s", "runs_per_s", "samples_per_s", "command",
            "controller_runs_per_s", "time_s", "solve_time_s", "derivative_time_s", "rate"}


def masked(value):
    if isinstance(value, dict):
        return {k: ("<masked>" if k in VOLATILE else masked(v)) for k, v in value.items()}
    if isinstance(value, list):
        return [masked(v) for v in value]
    return value


def same_file(a: pathlib.Path, b: pathlib.Path) -> str:
    """'' when the same, else what differs."""
    x, y = a.read_bytes(), b.read_bytes()
    if x == y:
        return ""
    if a.suffix == ".json":
        try:
            if masked(json.loads(x)) == masked(json.loads(y)):
                return ""
        except ValueError:
            pass
    for i, (lx, ly) in enumerate(zip(x.splitlines(), y.splitlines())):
        if lx != ly:
            return f"line {i + 1}: {lx[:160]!r} vs {ly[:160]!r}"
    return f"{len(x.splitlines())} vs {len(y.splitlines())} lines"


def run(binary: str, args: list, out: pathlib.Path) -> int:
    # The folder by its name, from its parent: files that name their own path read the same on both sides.
    cmd = [binary] + [out.name if a == "OUT" else a for a in args]
    return subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=out.parent).returncode


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True, help="the biped binary from before the change")
    ap.add_argument("--after", required=True, help="the biped binary from after the change")
    ap.add_argument("--quick", action="store_true", help="only run, walk, mc and reproduce (about a minute)")
    ap.add_argument("--keep", help="write the output folders here (default: a temporary folder, removed)")
    o = ap.parse_args()
    o.before, o.after = os.path.abspath(o.before), os.path.abspath(o.after)
    for b in (o.before, o.after):
        if not os.access(b, os.X_OK):
            print(f"same_outputs: {b}: not an executable", file=sys.stderr)
            return 2
    base = pathlib.Path(o.keep) if o.keep else pathlib.Path(tempfile.mkdtemp(prefix="same-outputs-"))
    base.mkdir(parents=True, exist_ok=True)
    bad = 0
    try:
        for name, args in (QUICK if o.quick else FULL):
            outs = []
            codes = []
            for side, binary in (("before", o.before), ("after", o.after)):
                d = base / side
                d.mkdir(exist_ok=True)
                out = d / name
                shutil.rmtree(out, ignore_errors=True)
                codes.append(run(binary, args, out))
                outs.append(out)
            problems = []
            if codes[0] != codes[1]:
                problems.append(f"exit {codes[0]} vs {codes[1]}")
            files = sorted({p.relative_to(outs[0]) for p in outs[0].rglob("*") if p.is_file()} |
                           {p.relative_to(outs[1]) for p in outs[1].rglob("*") if p.is_file()})
            for f in files:
                a, b = outs[0] / f, outs[1] / f
                if not a.exists() or not b.exists():
                    problems.append(f"{f}: only {'after' if not a.exists() else 'before'}")
                elif (why := same_file(a, b)):
                    problems.append(f"{f}: {why}")
            print(f"{'same' if not problems else 'DIFFERENT'}  {name} ({len(files)} files, exit {codes[0]})")
            for p in problems[:5]:
                print(f"    {p}")
            bad |= bool(problems)
    finally:
        if not o.keep:
            shutil.rmtree(base, ignore_errors=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
