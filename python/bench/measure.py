"""The costs docs/PYTHON.md quotes: a Python controller's cost per call, and
biped.run's overhead over the CLI. Run with the package importable:

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/measure.py
"""
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import biped

ROOT = Path(__file__).resolve().parents[2]
CLI = ROOT / "build/release/apps/biped/biped"


class Zero(biped.Controller):
    calls = 0

    def compute(self, t, q, dq, ref):
        Zero.calls += 1
        return (0.0, 0.0, 0.0, 0.0)


class Ctc(biped.Controller):
    calls = 0

    def compute(self, t, q, dq, ref):
        Ctc.calls += 1
        return ref.torques_for(ref.ddq[1:] - 500.0 * (dq[1:] - ref.dq[1:]) - 1000.0 * (q[1:] - ref.q[1:]))


def best(f, n=5):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    base = {"sim": {"duration_s": 0.6, "mode": "continuous"}, "controllers": [{"kind": "ctc"}]}
    sc = biped.load_scenario(base)
    t_builtin = best(lambda: biped.run(sc))
    for cls in (Zero, Ctc):
        cls.calls = 0
        biped.run(sc, controllers={"py": cls()})  # counts the calls of one run
        calls = cls.calls
        t = best(lambda: biped.run(sc, controllers={"py": cls()}))
        print(f"Python controller {cls.__name__}: {calls} calls in a run, {(t - t_builtin) / calls * 1e6:.1f} us per "
              f"call (continuous mode: 4 calls per step, {4 * (t - t_builtin) / calls * 1e6:.0f} us per step)")
    steps = 600
    print(f"built-in CTC, the same 0.6 s run: {t_builtin * 1e3:.2f} ms ({t_builtin / steps * 1e6:.2f} us per step)")

    paper = biped.load_scenario(ROOT / "scenarios/paper.yaml")
    timings = []
    for _ in range(5):
        t0 = time.perf_counter()
        r = biped.run(paper)
        timings.append((time.perf_counter() - t0, r.wall_time_s))
    total, inner = min(timings)
    with tempfile.TemporaryDirectory() as d:
        t_cli = best(lambda: subprocess.run([str(CLI), "run", str(ROOT / "scenarios/paper.yaml"), "--out", d,
                                             "--no-plots"], check=True, capture_output=True))
    t_import = float(subprocess.run([sys.executable, "-c", "import time; t = time.perf_counter(); import biped; "
                                     "print(time.perf_counter() - t)"], capture_output=True, text=True,
                                    check=True).stdout)
    print(f"scenarios/paper.yaml: biped.run {total * 1e3:.0f} ms, of which C++ run_scenario {inner * 1e3:.0f} ms "
          f"(overhead {(total - inner) * 1e3:.1f} ms); `biped run --no-plots` {t_cli * 1e3:.0f} ms (writes the CSVs); "
          f"import biped {t_import * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
