#!/usr/bin/env python3
"""A screenshot of a biped view page in headless Chromium (docs/img/view_walk.png):

    biped walk scenarios/walk.yaml --out out/walk --quiet && biped view out/walk
    python3 scripts/view_screenshot.py out/walk/view.html docs/img/view_walk.png --time 5.03 --zoom 3.8,6.3

--time: the animation's time (s); --zoom: the plots' time range. Uses the browser
test's DevTools client (tests/browser/cdp.py) and /usr/bin/chromium.
"""
import argparse
import base64
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests/browser"))
import cdp  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("page")
    ap.add_argument("png")
    ap.add_argument("--time", type=float, default=None)
    ap.add_argument("--zoom", default=None, help="t0,t1 of the plots")
    ap.add_argument("--size", default="1280x860")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    a = ap.parse_args()
    w, h = (int(v) for v in a.size.split("x"))
    b = cdp.Browser(a.chromium)
    try:
        p = b.new_page(w, h)
        p.navigate(Path(a.page).resolve().as_uri())
        if a.zoom:
            t0, t1 = (float(v) for v in a.zoom.split(","))
            p.eval(f"BV.Plots.timed[0].u.setScale('x', {{min: {t0}, max: {t1}}})")
        if a.time is not None:
            p.eval(f"BV.player.set({a.time})")
        time.sleep(0.3)
        errors = p.console_errors()
        if errors:
            sys.exit(f"view_screenshot: the page logged errors: {errors}")
        png = base64.b64decode(b.send("Page.captureScreenshot", {"format": "png"}, session=p.session)["data"])
        Path(a.png).write_bytes(png)
        print(f"wrote {a.png} ({len(png) / 1e3:.0f} kB)")
    finally:
        b.close()


if __name__ == "__main__":
    main()
