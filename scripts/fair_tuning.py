"""Tables and figure of docs/TUNING.md's fair comparison from scripts/fair_tuning.sh's folder.

python3 scripts/fair_tuning.py OUT [--campaign-only] CONTROLLER...   (standard library only)

Writes OUT/tuned_mc.yaml (the seed-1 gains of every controller on 1000 new robots,
campaign seed 2; with --campaign-only nothing else), OUT/tables.md, and
OUT/pareto_fair.png (gnuplot) when the NSGA-II fronts are there. The
out-of-sample table needs `biped mc OUT/tuned_mc.yaml --out OUT/validation` to
have finished on the current tuned_mc.yaml; without it the exit code is 1.
"""
import csv
import hashlib
import json
import math
import os
import subprocess
import sys

TORQUE_LIMIT = 150.0
CHATTER_BUDGETS = [0.3, 0.5, 1.0, 2.0, math.inf]


def summary(path):
    with open(os.path.join(path, "summary.json")) as f:
        return json.load(f)["tune"]


def g(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.3g}"


def seeds_table(out, controllers):
    rows = ["| controller | file's gains | best, seed 1 | seed 2 | seed 3 | tuned gains (seed 1) |", "|---|---|---|---|---|---|"]
    for c in controllers:
        s = [summary(os.path.join(out, f"pso_{c}_seed{k}")) for k in (1, 2, 3)]
        init = s[0]["initial_cost"]
        gains = ", ".join(f"{k.split('.', 1)[1]} {v:.4g}" for k, v in s[0]["best"]["parameters"].items())
        first = "infeasible: " + s[0]["initial"].get("first_violation", "") if init is None else g(init)
        rows.append(f"| {c} | {first} | {g(s[0]['best_cost'])} | {g(s[1]['best_cost'])} | {g(s[2]['best_cost'])} | {gains} |")
    return "\n".join(rows)


SEEDS = (1, 2, 3)


def renamed(entry, name):
    """A controller entry of best.yaml (YAML text) under another name."""
    lines = entry.splitlines()
    for i, ln in enumerate(lines):
        if ln.lstrip("- ").startswith("name:"):
            indent = ln[: len(ln) - len(ln.lstrip())]
            lines[i] = indent + ("- " if ln.lstrip().startswith("- ") else "") + "name: " + name
            return "\n".join(lines)
    raise ValueError("no name: in a best.yaml controller entry")


def tuned_campaign(out, controllers):
    """Every seed's best.yaml joined: one campaign of the tuned controllers (CONTROLLER_seedK), new robots,
    and the seed-1 hybrid WNN-SMC without its observer and compensator (the ablation of its tuned gains)."""
    head, entries = None, []
    for c in controllers:
        for k in SEEDS:
            with open(os.path.join(out, f"pso_{c}_seed{k}", "best.yaml")) as f:
                text = f.read()
            before, after = text.split("\ncontrollers:\n", 1)
            if head is None:
                head = before
            entry = renamed(after.rstrip("\n"), f"{c}_seed{k}")
            entries.append(entry)
            if c == "hybrid_smc" and k == 1:
                ablated = renamed(after.rstrip("\n"), "hybrid_smc_seed1_no_observer")
                ablated = ablated.replace("      observer: true", "      observer: false").replace(
                    "      compensator: true", "      compensator: false")
                assert "observer: false" in ablated and "compensator: false" in ablated, "observer keys not found"
                entries.append(ablated)
    lines = [ln for ln in head.splitlines() if not ln.startswith("#")]
    text = "\n".join(lines)
    text = text.replace("campaign:\n  seed: 1\n  runs: 32", "campaign:\n  seed: 2\n  runs: 1000")
    assert "seed: 2" in text, "campaign block not found in best.yaml"
    text = text.replace("name: tune_fair_" + controllers[0], "name: tuned_fair_mc", 1)
    text = "\n".join(
        'description: "the four controllers tuned on the same 32 robots at 1 kHz, on 1000 new ones"'
        if ln.startswith("description:") else ln for ln in text.splitlines())
    body = ("# The seed-1 tuned gains of scripts/fair_tuning.sh on 1000 robots none was tuned on.\n" + text +
            "\ncontrollers:\n" + "\n".join(entries) + "\n")
    with open(os.path.join(out, "tuned_mc.yaml"), "w") as f:
        f.write(body)


def wilson(k, n, z=1.959964):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return c - h, c + h


def percentile(sorted_v, p):
    if not sorted_v:
        return float("nan")
    h = (len(sorted_v) - 1) * p
    lo = math.floor(h)
    hi = min(lo + 1, len(sorted_v) - 1)
    return sorted_v[lo] + (h - lo) * (sorted_v[hi] - sorted_v[lo])


def validation_rows_path(out):
    """OUT/validation/samples.csv when it is the finished campaign of the current OUT/tuned_mc.yaml, else None.

    A stopped validation, or one of earlier tuned gains, must not be reported as this one's."""
    folder = os.path.join(out, "validation")
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            c = json.load(f)["campaign"]
        with open(os.path.join(out, "tuned_mc.yaml"), "rb") as f:
            sha = hashlib.sha256(f.read()).hexdigest()
    except (OSError, KeyError, ValueError):
        return None
    if c.get("status") != "complete" or c.get("file_sha256") != sha:
        return None
    return os.path.join(folder, "samples.csv")


def validation_rows(out):
    path = validation_rows_path(out)
    if path is None:
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def lost(rows, c):
    """Robots on which controller c did not complete with its contact valid and every torque within the limit."""
    n = 0
    for r in rows:
        ok = r[f"{c}.status"] == "completed" and r[f"{c}.contact_valid"] == "1" and \
            max(float(r[f"{c}.max_abs_torque[{j}]"]) for j in range(4)) <= TORQUE_LIMIT
        n += not ok
    return n


def seeds_lost_table(rows, controllers):
    """Robots lost by each seed's gains, and the ablation of the hybrid's observer."""
    table = ["| controller | robots lost, seed 1 / 2 / 3 | of |", "|---|---|---|"]
    for c in controllers:
        table.append(f"| {c} | {' / '.join(str(lost(rows, f'{c}_seed{k}')) for k in SEEDS)} | {len(rows)} |")
    if "hybrid_smc_seed1_no_observer.status" in rows[0]:
        table.append(f"| hybrid_smc seed 1, observer and compensator off | {lost(rows, 'hybrid_smc_seed1_no_observer')} | "
                     f"{len(rows)} |")
    return "\n".join(table)


def validation_table(rows, controllers):
    table = ["| controller | completed, contact valid (95 % CI) | within 150 N m | max error p50 | p95 | worst | peak torque p95 | worst "
             "| chattering p50 | p95 (N m) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for c in controllers:
        err, tq, ch, ok, within = [], [], [], 0, 0
        for r in rows:
            if r[f"{c}.status"] != "completed":
                continue
            e = max(float(r[f"{c}.max_abs_error[{j}]"]) for j in range(4))
            t = max(float(r[f"{c}.max_abs_torque[{j}]"]) for j in range(4))
            err.append(e)
            tq.append(t)
            # The worst joint's chattering (RMS torque change per 1 ms sample), over the completed runs.
            ch.append(max(float(r[f"{c}.chattering[{j}]"]) for j in range(4)))
            ok += r[f"{c}.contact_valid"] == "1"
            within += r[f"{c}.contact_valid"] == "1" and t <= TORQUE_LIMIT
        err.sort()
        tq.sort()
        ch.sort()
        lo, hi = wilson(ok, len(rows))
        table.append(f"| {c} | {ok}/{len(rows)} ({lo:.3f}-{hi:.3f}) | {within}/{len(rows)} | {g(percentile(err, .5))} | "
                     f"{g(percentile(err, .95))} | {g(err[-1] if err else None)} | {g(percentile(tq, .95))} | {g(tq[-1] if tq else None)} "
                     f"| {g(percentile(ch, .5))} | {g(percentile(ch, .95))} |")
    return "\n".join(table)


def front(out, c):
    with open(os.path.join(out, f"nsga2_{c}", "pareto.csv")) as f:
        rows = list(csv.DictReader(f))
    return [(float(r["p95(max_abs_error)"]), float(r["p95(chattering)"])) for r in rows]


def pareto_table(out, controllers):
    head = "| controller | " + " | ".join("chattering <= " + (f"{b:g} N m" if b < math.inf else "any") for b in CHATTER_BUDGETS) + " |"
    rows = [head, "|---|" + "---|" * len(CHATTER_BUDGETS)]
    for c in controllers:
        f = front(out, c)
        cells = []
        for b in CHATTER_BUDGETS:
            ok = [e for e, ch in f if ch <= b]
            cells.append(g(min(ok)) if ok else "none")
        rows.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def pareto_figure(out, controllers):
    colours = ["#000000", "#0072B2", "#D55E00", "#CC79A7"]
    plots = []
    for i, c in enumerate(controllers):
        with open(os.path.join(out, f"front_{c}.dat"), "w") as f:
            for e, ch in sorted(front(out, c), key=lambda p: p[1]):
                f.write(f"{ch:.6g} {e:.6g}\n")
        plots.append(f"'front_{c}.dat' u 1:2 w lp pt 7 ps 0.8 lw 2 lc rgb '{colours[i % 4]}' t '{c.replace('_', ' ')}'")
    script = ("set terminal pngcairo size 1000,650 enhanced font 'Sans,12'\nset output 'pareto_fair.png'\n"
              "set title 'Tuned on the same 32 robots at 1 kHz, NSGA-II, 400 evaluations each: the non-dominated gains'\n"
              "set grid\nset logscale xy\nset format y '10^{%L}'\nset key top right box\n"
              "set xlabel 'p95 over the robots of the chattering, worst joint (N m)'\n"
              "set ylabel 'p95 over the robots of max |e|, worst joint (rad)'\n"
              "plot " + ", ".join(plots) + "\n")
    with open(os.path.join(out, "pareto_fair.gp"), "w") as f:
        f.write(script)
    subprocess.run(["gnuplot", "pareto_fair.gp"], cwd=out, check=True)


def main():
    out, controllers = sys.argv[1], sys.argv[2:]
    if controllers and controllers[0] == "--campaign-only":  # the first step: tuned_mc.yaml, before the validation
        tuned_campaign(out, controllers[1:])
        return 0
    tuned_campaign(out, controllers)
    s = summary(os.path.join(out, f"pso_{controllers[0]}_seed1"))
    rows = validation_rows(out)
    names = [f"{c}_seed{k}" for c in controllers for k in SEEDS] + ["hybrid_smc_seed1_no_observer"]
    validation = None if rows is None else validation_table(rows, names)
    if validation is None:
        print(f"fair_tuning.py: {out}/validation holds no finished campaign of {out}/tuned_mc.yaml: "
              f"run `biped mc {out}/tuned_mc.yaml --out {out}/validation` (scripts/fair_tuning.sh does)", file=sys.stderr)
    runs = "?"
    if validation is not None:
        with open(os.path.join(out, "validation", "summary.json")) as f:
            runs = json.load(f)["campaign"]["samples_done"]
    parts = [f"## PSO, budget {s['budget']} ({s['evaluations']} evaluations), p95 of max error over the {s['robots']} robots",
             seeds_table(out, controllers)]
    if validation is not None:
        parts += [f"## Every seed's gains on the same {runs} new robots (campaign seed 2): robots lost",
                  seeds_lost_table(rows, controllers),
                  f"## Every seed's gains on {runs} new robots (campaign seed 2)", validation]
    if all(os.path.exists(os.path.join(out, f"nsga2_{c}", "pareto.csv")) for c in controllers):
        parts += ["## NSGA-II fronts: the lowest p95 max error within a p95 chattering budget", pareto_table(out, controllers)]
        pareto_figure(out, controllers)
    text = "\n\n".join(parts) + "\n"
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(text)
    print(text)
    return 0 if validation is not None else 1


if __name__ == "__main__":
    sys.exit(main())
