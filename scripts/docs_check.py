#!/usr/bin/env python3
"""Recompute the deterministic numbers the README quotes and fail when it disagrees.

    python3 scripts/docs_check.py [--biped PATH] [--keep DIR]

Each check runs a shipped command (the CLI at --biped, default
build/release/apps/biped/biped), formats the numbers as the README prints them,
and requires that exact text in README.md. Machine-dependent timings are not
checked here: they carry the date, commit and machine they were measured on. Runs
in CI (`make docs-check`, part of `make test` through ctest). Standard library only.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CHECKS = []


def check(fn):
    CHECKS.append(fn)
    return fn


def run(biped, *args):
    r = subprocess.run([biped, *args], cwd=ROOT, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise RuntimeError(f"biped {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def summary(folder, *parts):
    with open(os.path.join(folder, *parts, "summary.json")) as f:
        return json.load(f)


@check
def table2(biped, tmp, readme):
    """The Table-2 block: every controller row of `biped reproduce`."""
    out = run(biped, "reproduce", "--no-plots", "--out", os.path.join(tmp, "reproduce"))
    rows = [ln for ln in out.splitlines() if re.match(r"^(ctc|smc|hybrid_smc|ctc_matched|paper:) ", ln)]
    assert len(rows) >= 6, out
    return rows


@check
def sampled(biped, tmp, readme):
    """The sampled-mode sentence: CTC's and the sliding-mode controllers' max |e| per joint."""
    run(biped, "reproduce", "--mode", "sampled", "--no-plots", "--out", os.path.join(tmp, "sampled"))
    c = summary(os.path.join(tmp, "sampled"))["controllers"]
    e = lambda name: " ".join(f"{v:.3e}" for v in c[name]["max_abs_error"])
    assert e("smc") == e("hybrid_smc"), "the sentence quotes SMC and hybrid together"
    return [f"{e('ctc')} (CTC) and {e('smc')}\n(SMC and hybrid SMC)"]


@check
def orders_of_magnitude(biped, tmp, readme):
    """CTC's max |e| over the sliding-mode controllers', per joint (continuous, paper plant)."""
    c = summary(os.path.join(tmp, "reproduce"))["controllers"]
    ratios = [a / b for a, b in zip(c["ctc"]["max_abs_error"], c["smc"]["max_abs_error"])]
    import math
    lo, hi = min(ratios), max(ratios)
    return [f"{lo:.0f}–{hi:.0f}× ({math.log10(lo):.1f}–{math.log10(hi):.1f} orders of magnitude)"]


@check
def walk_blend(biped, tmp, readme):
    """The post-impact blend's hybrid SMC under uncertainty: contact, peak torque, speed."""
    d = os.path.join(tmp, "walk_blend")
    run(biped, "run", "scenarios/walk_uncertain_blend.yaml", "--no-plots", "--out", d)
    s = summary(d)
    assert s["controller"] == "hybrid_smc"
    c = s["contact"]
    return [f"{c['min_normal_force_N']:.0f} N, max |F_x|/F_y {c['max_friction_ratio']:.2f}, peak torque "
            f"{max(s['tracking']['max_abs_torque']):.0f} N m, {s['mean_speed_mps']:.2f} m/s"]


@check
def paper_mc(biped, tmp, readme):
    """The 10 000-robot campaign's max |e1|: mean [p5, p95]."""
    d = os.path.join(tmp, "paper_mc")
    run(biped, "mc", "scenarios/paper_mc.yaml", "--no-plots", "--out", d)
    st = summary(d)["statistics"]["controllers"]
    m = lambda c: st[c]["metrics"]["max_abs_error[0]"]
    smc, hyb = m("smc"), m("hybrid_smc")
    g = lambda v: f"{v:.2e}".replace("e-0", "e-")  # 7.76e-5, as the README writes it
    assert all(g(smc[k]) == g(hyb[k]) for k in ("mean", "p5", "p95")), "SMC = hybrid is quoted"
    ctc = m("ctc")
    return [f"CTC {ctc['mean']:.3g} [{ctc['p5']:.3g}, {ctc['p95']:.3g}] rad, SMC =\nhybrid "
            f"{g(smc['mean'])} [{g(smc['p5'])}, {g(smc['p95'])}] rad"]


@check
def walk_mc(biped, tmp, readme):
    """The walking campaign's success rates with their Wilson intervals."""
    d = os.path.join(tmp, "walk_mc")
    run(biped, "mc", "scenarios/walk_mc.yaml", "--no-plots", "--out", d)
    st = summary(d)["statistics"]["controllers"]
    pct = lambda c: (f"{100 * st[c]['success']['fraction']:.1f} % [{100 * st[c]['success']['wilson95'][0]:.1f}, "
                     f"{100 * st[c]['success']['wilson95'][1]:.1f}]")
    return [f"CTC {pct('ctc')}", f"SMC {pct('smc')}, hybrid {pct('hybrid_smc')}"]


@check
def walk_double_support(biped, tmp, readme):
    """The exact-contact double-support walk: micro-impacts per step (hops, apex; slides, distance)."""
    import csv
    d = os.path.join(tmp, "walk_ds")
    run(biped, "walk", "scenarios/walk_double_support.yaml", "--quiet", "--no-plots", "--out", d)
    assert summary(d)["status"] == "completed"
    with open(os.path.join(d, "steps.csv")) as f:
        rows = list(csv.DictReader(f))
    col = lambda k: [float(r[k]) for r in rows]
    hops, slides = col("micro_flights"), col("micro_slides")
    return [f"{min(hops):.0f}–{max(hops):.0f} hops per step (apex ≤ {1e9 * max(col('micro_flight_max_height')):.1f} nm) "
            f"and {min(slides):.0f}–{max(slides):.0f} slides (≤ {1e9 * max(col('micro_slide_distance')):.0f} nm)"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--biped", default=os.path.join(ROOT, "build/release/apps/biped/biped"))
    ap.add_argument("--keep", help="write the commands' outputs here (default: a temporary folder, removed)")
    a = ap.parse_args()
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    flat = " ".join(readme.split())  # a quoted sentence may be wrapped anywhere
    failed = 0
    with tempfile.TemporaryDirectory() as t:
        tmp = a.keep or t
        for fn in CHECKS:
            for text in fn(a.biped, tmp, readme):
                if text in readme or " ".join(text.split()) in flat:
                    continue
                failed += 1
                print(f"README.md: {fn.__name__} ({fn.__doc__.strip()}): expected\n    {text!r}", file=sys.stderr)
    print(f"docs_check: {len(CHECKS)} checks, {failed} quoted numbers differ from the commands' output")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
