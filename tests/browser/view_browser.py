#!/usr/bin/env python3
"""biped view in a real browser (a ctest test): pages made from real outputs
(a short biped reproduce, a 5-step walk, a double-support walk, a walk of two
controllers, a tiny walking campaign, a tiny two-objective tuning, a comparison,
a folder whose summary was edited to hold markup) are loaded in headless
Chromium, driven through the DevTools protocol (tests/browser/cdp.py, over a
pipe), and checked: no console error, the animation advances, the slider moves
the time marker and the robot, a click on a plot or a step row jumps there, the
campaign's sample shows its command, tables sort, no markup from the data runs,
a screenshot is not blank. --walk50: the 50-step walk's page instead, its size
(< 5 MB) and load time (< 2 s) measured. Exit 77 (skipped) without Chromium.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cdp  # noqa: E402

FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)
    return ok


def run(*args, cwd=None, ok_codes=(0,)):
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd)
    if p.returncode not in ok_codes:
        raise SystemExit(f"{' '.join(map(str, args))}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


TUNE_FILE = """name: tiny_tune
campaign: {runs: 2, seed: 1}
uncertainty:
  torso_mass_amplitude: {uniform: [0.0, 0.4]}
sim: {duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc}
tune:
  controller: ctc
  robots: 2
  budget: 16
  population: 8
  algorithm: nsga2
  objectives: [p95(max_abs_error), p95(chattering)]
  parameters:
    ctc.kp: {min: 100, max: 10000, scale: log}
    ctc.kd: {min: 10, max: 1000, scale: log}
"""


def make_outputs(biped, src, w):
    """The folders the pages are made of, each as its command writes it."""
    s = src / "scenarios"
    run(biped, "reproduce", "--out", w / "reproduce", "--no-plots")
    run(biped, "walk", s / "walk.yaml", "--steps", "5", "--out", w / "walk", "--quiet", "--no-plots")
    run(biped, "walk", s / "walk_double_support.yaml", "--steps", "3", "--out", w / "walk_ds", "--quiet", "--no-plots",
        ok_codes=(0, 1))
    run(biped, "walk", s / "walk_learning.yaml", "--steps", "2", "--out", w / "walk_two", "--quiet", "--no-plots")
    run(biped, "mc", s / "walk_mc.yaml", "--runs", "3", "--threads", "2", "--out", w / "walk_mc", "--no-plots")
    (w / "tiny_tune.yaml").write_text(TUNE_FILE)
    run(biped, "tune", w / "tiny_tune.yaml", "--threads", "2", "--out", w / "tune", "--no-plots")
    walk2 = (s / "walk.yaml").read_text().replace("steps: 50", "steps: 2")
    (w / "walk2.yaml").write_text(walk2)
    run(biped, "compare", s / "paper.yaml", w / "walk2.yaml", s / "paper_mc.yaml", "--runs", "3", "--threads", "2",
        "--out", w / "compare", "--no-plots")
    # A run whose summary and CSV were edited to hold markup: it must show as text, never run.
    run(biped, "reproduce", "--out", w / "hostile", "--no-plots")
    evil = "<img src=x onerror=window.PWNED=1>"
    summary = json.loads((w / "hostile/summary.json").read_text())
    summary["scenario"] = "</script><script>window.PWNED=2</script>"
    summary["controllers"] = {evil: summary["controllers"]["ctc"]}
    summary["controllers"][evil]["status"] = "<b onmouseover=window.PWNED=3>x</b>"
    (w / "hostile/summary.json").write_text(json.dumps(summary))
    os.rename(w / "hostile/ctc.csv", w / f"hostile/{evil}.csv")
    pages = {}
    for name in ("reproduce", "walk", "walk_ds", "walk_two", "walk_mc", "tune", "compare", "hostile"):
        run(biped, "view", w / name)
        pages[name] = w / name / "view.html"
    return pages


class Checker:
    def __init__(self, browser, shots):
        self.b = browser
        self.shots = shots

    def open(self, name, path):
        page = self.b.new_page()
        start = time.monotonic()
        page.navigate(path.resolve().as_uri())
        for _ in range(200):
            if page.eval("!!(window.BV && BV.ready)"):
                break
            time.sleep(0.05)
        wall = time.monotonic() - start
        check(page.eval("!!(window.BV && BV.ready)"), f"{name}: the page is drawn")
        ready_ms = page.eval("BV.readyAt")
        print(f"     {name}: {path.stat().st_size / 1e6:.2f} MB, drawn {ready_ms:.0f} ms after navigation "
              f"({wall:.2f} s wall)", flush=True)
        return page, ready_ms

    def finish(self, name, page, min_fraction=0.03):
        errs = page.console_errors()
        check(not errs, f"{name}: no console error {errs[:3]}")
        box = page.eval("document.getElementById('errors').textContent")
        check(not box, f"{name}: no error on the page {box[:300]!r}")
        png = page.screenshot()
        if self.shots:
            (self.shots / f"{name}.png").write_bytes(png)
        w, h, frac = cdp.non_background(page, png)
        check(frac > min_fraction, f"{name}: the screenshot ({w}x{h}) is not blank: {frac:.1%} of its pixels drawn")

    def click_at(self, page, selector, fx=0.5, fy=0.5, index=0):
        """A real mouse click (press and release) at a fraction of an element's box."""
        r = page.eval(f"(() => {{ const e = document.querySelectorAll({json.dumps(selector)})[{index}];"
                      "e.scrollIntoView({block: 'center'}); const b = e.getBoundingClientRect();"
                      "return [b.left, b.top, b.width, b.height]; })()")
        x, y = r[0] + fx * r[2], r[1] + fy * r[3]
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            self.b.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1},
                        session=page.session)
        time.sleep(0.1)

    def robot_pixels(self, page):
        return page.eval("document.getElementById('robot').toDataURL().length + ':' + "
                         "document.getElementById('robot').toDataURL().slice(-200)")

    def run_page(self, name, path, walk):
        page, _ = self.open(name, path)
        s0 = page.eval("BV.state")
        check(s0 is not None and abs(s0["t"] - page.eval("BV.player.t0")) < 1e-9, f"{name}: starts at the first sample")
        pix0 = self.robot_pixels(page)
        page.eval("document.querySelector('.player button').click()")  # play
        time.sleep(0.8)
        s1 = page.eval("BV.state")
        check(s1["t"] > s0["t"] + 0.1, f"{name}: the animation advances (t {s0['t']:.3f} -> {s1['t']:.3f} s)")
        page.eval("BV.player.playing && document.querySelector('.player button').click()")  # pause (a short run has stopped)
        check(not page.eval("BV.player.playing"), f"{name}: pause stops it")
        check(self.robot_pixels(page) != pix0, f"{name}: the robot is redrawn as it moves")
        # The slider: half-way in time; the marker of every plot and the robot follow.
        marks0 = page.eval("Array.from(document.querySelectorAll('.tmark')).map(m => m.style.left)")
        pix1 = self.robot_pixels(page)
        page.eval("(() => { const s = document.querySelector('.player input[type=range]'); s.value = 5000;"
                  "s.dispatchEvent(new Event('input')); })()")
        s2 = page.eval("BV.state")
        mid = page.eval("(BV.player.t0 + BV.player.t1) / 2")
        check(abs(s2["t"] - mid) < 1e-3 * max(1, mid), f"{name}: the slider sets the time ({s2['t']:.4f} s, half-way {mid:.4f})")
        marks1 = page.eval("Array.from(document.querySelectorAll('.tmark')).map(m => m.style.left)")
        check(len(marks1) >= 4 and all(a != b for a, b in zip(marks0, marks1)),
              f"{name}: the slider moves the cursor of every plot ({len(marks1)} plots)")
        check(self.robot_pixels(page) != pix1, f"{name}: the slider moves the robot")
        if walk:
            check(abs(s2["hip_x"] - s1["hip_x"]) > 0.05, f"{name}: the hip walked ({s1['hip_x']:.3f} -> {s2['hip_x']:.3f} m)")
        # A click (no drag) on a plot moves the animation to the time under the mouse.
        self.click_at(page, ".plot .u-over", fx=0.25)
        s3 = page.eval("BV.state")
        t_quarter = page.eval("(() => { const u = BV.Plots.timed[0].u; return u.posToVal(u.over.clientWidth * 0.25, 'x'); })()")
        check(abs(s3["t"] - t_quarter) < 0.02 * (page.eval("BV.player.t1") - page.eval("BV.player.t0")),
              f"{name}: a click on a plot moves the animation there ({s3['t']:.3f} s, clicked {t_quarter:.3f})")
        # Every tab of plots draws.
        tabs = page.eval("document.querySelectorAll('.tabs button').length")
        for k in range(tabs):
            page.eval(f"document.querySelectorAll('.tabs button')[{k}].click()")
        check(page.eval("document.querySelectorAll('.uplot').length") >= 4 * (tabs - 1),
              f"{name}: the {tabs} tabs of plots draw")
        page.eval("document.querySelectorAll('.tabs button')[0].click()")
        if walk:
            page.eval("document.querySelector('.player input[type=range]').value = 0;"
                      "document.querySelector('.player input[type=range]').dispatchEvent(new Event('input'))")
            imps = page.eval("BV.player.impacts")
            page.eval("Array.from(document.querySelectorAll('.player button')).find(b => /impact \u25B6/.test(b.textContent)).click()")
            check(imps and abs(page.eval("BV.state.t") - imps[0]) < 1e-9, f"{name}: 'next impact' jumps to the first impact")
            rows = page.eval("document.querySelectorAll('tr.clickable').length")
            self.click_at(page, "tr.clickable", index=min(2, rows - 1))
            st = page.eval("BV.state")
            current = page.eval("(() => { const r = document.querySelector('tr.current'); return r ? r.cells[0].textContent : null; })()")
            check(st["step"] == min(2, rows - 1) and current == str(st["step"]),
                  f"{name}: a click on step row {min(2, rows - 1)} jumps there (step {st['step']}, highlighted {current})")
        self.finish(name, page)

    def campaign_page(self, name, path):
        page, _ = self.open(name, path)
        check(page.eval("document.querySelectorAll('.uplot').length") >= 2, f"{name}: success bars and histogram drawn")
        self.click_at(page, "tr.clickable", index=1)
        cmd = page.eval("(() => { const c = document.querySelector('.detail .cmd'); return c ? c.textContent : ''; })()")
        k = page.eval("BV.state.sample")
        check(f"--sample {k} " in cmd and cmd.startswith("biped mc "), f"{name}: a click on sample {k} shows its command: {cmd}")
        page.eval("document.querySelector('.player') === null")
        self.finish(name, page)

    def tune_page(self, name, path):
        page, _ = self.open(name, path)
        check(page.eval("document.querySelectorAll('.uplot').length") == 2, f"{name}: convergence and Pareto plots drawn")
        first = lambda: page.eval("document.querySelectorAll('table.data')[1].tBodies[0].rows[0].cells[0].textContent")
        n = page.eval("BV.data.tune.history.rows")
        page.eval("document.querySelectorAll('table.data')[1].tHead.rows[0].cells[0].click()")
        page.eval("document.querySelectorAll('table.data')[1].tHead.rows[0].cells[0].click()")
        check(first() == str(n - 1), f"{name}: the history sorts by evaluation, descending ({first()} first of {n})")
        self.finish(name, page)

    def compare_page(self, name, path):
        page, _ = self.open(name, path)
        tables = page.eval("document.querySelectorAll('table.data').length")
        check(tables >= 5, f"{name}: benchmark tables and the campaign's ({tables} tables)")
        col = "Array.from(document.querySelector('table.data').tBodies[0].rows).map(r => r.cells[5].textContent)"
        page.eval("document.querySelector('table.data').tHead.rows[0].cells[5].click()")
        vals = [float(v) for v in page.eval(col)]
        check(vals == sorted(vals), f"{name}: a header click sorts the single-step table by max |e| {vals}")
        self.finish(name, page)

    def hostile_page(self, name, path):
        page, _ = self.open(name, path)
        check(page.eval("window.PWNED === undefined"), f"{name}: no markup from the data ran")
        text = page.eval("document.body.textContent")
        check("<img src=x onerror=window.PWNED=1>" in text and "</script><script>window.PWNED=2</script>" in text,
              f"{name}: the names show as text")
        check(page.eval("document.title").startswith("biped view: </script>"), f"{name}: the title is the text")
        self.finish(name, page)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--biped", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--shots", help="keep the screenshots in this folder")
    ap.add_argument("--walk50", action="store_true", help="measure the 50-step walk's page instead")
    a = ap.parse_args()
    if not shutil.which(a.chromium):
        print(f"view_browser: {a.chromium} not found (scripts/install-deps.sh installs chromium): skipped")
        return 77
    work = Path(tempfile.mkdtemp(prefix="biped-view-browser-"))
    shots = Path(a.shots) if a.shots else None
    if shots:
        shots.mkdir(parents=True, exist_ok=True)
    browser = None
    try:
        if a.walk50:
            run(a.biped, "walk", Path(a.source) / "scenarios/walk.yaml", "--out", work / "walk50", "--quiet", "--no-plots")
            run(a.biped, "view", work / "walk50")
            pages = {"walk50": work / "walk50/view.html"}
        else:
            pages = make_outputs(a.biped, Path(a.source), work)
        browser = cdp.Browser(a.chromium)
        c = Checker(browser, shots)
        if a.walk50:
            size = pages["walk50"].stat().st_size
            check(size < 5e6, f"walk50: the page is {size / 1e6:.2f} MB (< 5 MB)")
            # Three loads, each in a new tab: the best says what the page costs, not what the shared machine did.
            times = []
            for k in range(3):
                page, ms = c.open("walk50", pages["walk50"])
                times.append(ms)
            check(min(times) < 2000, f"walk50: drawn in {min(times):.0f} ms, best of {', '.join(f'{t:.0f}' for t in times)} (< 2 s)")
            c.finish("walk50", page)
        else:
            c.run_page("reproduce", pages["reproduce"], walk=False)
            c.run_page("walk", pages["walk"], walk=True)
            c.run_page("walk_ds", pages["walk_ds"], walk=True)
            c.run_page("walk_two", pages["walk_two"], walk=True)
            c.campaign_page("walk_mc", pages["walk_mc"])
            c.tune_page("tune", pages["tune"])
            c.compare_page("compare", pages["compare"])
            c.hostile_page("hostile", pages["hostile"])
    finally:
        if browser:
            browser.close()
        shutil.rmtree(work, ignore_errors=True)
    print(f"view_browser: {len(FAILURES)} failure(s)" + ("".join("\n  " + f for f in FAILURES)))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
