#!/usr/bin/env python3
"""Opens a susplab report.html in headless Chromium, as a person would.

    check_report.py REPORT.html SCREENSHOT.png [--width 1400] [--height 1000]
                    [--max-bytes N] [--max-load-ms T]

Uses Debian's chromium and chromium-driver (/usr/bin/chromium,
/usr/bin/chromedriver) through selenium, with a fresh profile and nothing
that reaches the network. Fails (exit 1) on any console error (a SEVERE
log entry), a broken image (naturalWidth 0), or an inline SVG that did not
render (no size, or no drawn element). Prints the load time (the load event
after navigation start, from performance.timing) and the page's size, and
saves a screenshot of the whole page to SCREENSHOT.png; with --max-bytes or
--max-load-ms, a larger page or a slower load fails too. Exit 2: selenium,
chromium or chromedriver missing.
"""

import argparse
import json
import os
import shutil
import sys
import tempfile
import time

CHROMIUM = os.environ.get("SUSPLAB_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("SUSPLAB_CHROMEDRIVER", "/usr/bin/chromedriver")

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--hide-scrollbars",
]

# Per inline SVG: its rendered box and how many shapes it drew.
SVG_CHECK = """
return Array.from(document.querySelectorAll('svg')).map(function (s, i) {
  var r = s.getBoundingClientRect();
  var drawn = s.querySelectorAll('polyline,path,circle,rect,line').length;
  var bbox = 0;
  try { var b = s.getBBox(); bbox = b.width * b.height; } catch (e) { bbox = -1; }
  var t = s.querySelector('text');
  return {index: i, width: r.width, height: r.height, drawn: drawn, bbox: bbox,
          title: t ? t.textContent.trim() : ''};
});
"""

IMG_CHECK = """
return Array.from(document.images).map(function (im) {
  return {src: im.currentSrc || im.src, complete: im.complete, natural: im.naturalWidth};
});
"""

TIMING = """
var t = performance.timing;
return {load: t.loadEventEnd - t.navigationStart,
        dom: t.domContentLoadedEventEnd - t.navigationStart,
        done: t.loadEventEnd > 0};
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report")
    ap.add_argument("screenshot")
    ap.add_argument("--width", type=int, default=1400)
    ap.add_argument("--height", type=int, default=1000)
    ap.add_argument("--max-bytes", type=int, default=None)
    ap.add_argument("--max-load-ms", type=int, default=None)
    a = ap.parse_args()

    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        print("check_report: selenium is not installed (pip install selenium)", file=sys.stderr)
        return 2
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            print(f"check_report: {path} is missing (apt-get install chromium chromium-driver)",
                  file=sys.stderr)
            return 2

    report = os.path.abspath(a.report)
    if not os.path.isfile(report):
        print(f"check_report: {report}: no such file", file=sys.stderr)
        return 1
    profile = tempfile.mkdtemp(prefix="susplab-chromium-")
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for f in FLAGS:
        opts.add_argument(f)
    opts.add_argument(f"--user-data-dir={profile}")
    opts.add_argument(f"--window-size={a.width},{a.height}")
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = None
    problems = []
    try:
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
        driver.set_page_load_timeout(60)
        driver.get("file://" + report)
        timing = driver.execute_script(TIMING)
        for _ in range(100):
            if timing["done"]:
                break
            time.sleep(0.05)
            timing = driver.execute_script(TIMING)
        for entry in driver.get_log("browser"):
            if entry.get("level") == "SEVERE":
                problems.append(f"console error: {entry.get('message')}")
        for im in driver.execute_script(IMG_CHECK):
            if not im["complete"] or im["natural"] == 0:
                problems.append(f"broken image: {im['src']}")
        svgs = driver.execute_script(SVG_CHECK)
        for s in svgs:
            if s["width"] <= 0 or s["height"] <= 0 or s["drawn"] == 0 or s["bbox"] <= 0:
                problems.append(f"SVG {s['index']} ({s['title']!r}) did not render: {json.dumps(s)}")
        # The whole page in one image: the window as tall as the document.
        height = driver.execute_script(
            "return Math.ceil(document.documentElement.scrollHeight)")
        driver.set_window_size(a.width, min(max(height, a.height), 30000))
        os.makedirs(os.path.dirname(os.path.abspath(a.screenshot)), exist_ok=True)
        if not driver.save_screenshot(a.screenshot):
            problems.append(f"screenshot not written: {a.screenshot}")
    finally:
        if driver is not None:
            driver.quit()
        shutil.rmtree(profile, ignore_errors=True)

    size = os.path.getsize(report)
    if a.max_bytes is not None and size > a.max_bytes:
        problems.append(f"the page has {size} bytes, more than --max-bytes {a.max_bytes}")
    if a.max_load_ms is not None and timing["load"] > a.max_load_ms:
        problems.append(f"the page loaded in {timing['load']} ms, over --max-load-ms {a.max_load_ms}")
    print(f"report: {report}")
    print(f"size: {size} bytes ({size / 1e6:.2f} MB)")
    print(f"load time: {timing['load']} ms (DOMContentLoaded {timing['dom']} ms)")
    print(f"inline SVGs: {len(svgs)}")
    print(f"screenshot: {a.screenshot}")
    for p in problems:
        print(f"FAIL {p}")
    print("ok" if not problems else f"{len(problems)} problem(s)")
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
