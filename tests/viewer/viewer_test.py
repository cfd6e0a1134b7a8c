#!/usr/bin/env python3
"""The 3D viewer in a real browser (ctest label `viewer`): plans bundled robots with capped
iterations (deterministic: a file, seed and cap give one path), renders each page with
`qsplan render -o PAGE.html` and opens it in headless Chromium (one browser, driven over the
DevTools protocol: cdp.py), which must show
  - no error: no uncaught exception, console.error or error log entry, and #qs-status `ok`,
  - a canvas that is not blank (enough pixels off the background colour in a screenshot),
  - an animation that advances (two screenshots a second apart differ),
  - with #t=1, the last animation state, every body at its goal pose (#qs-status says so),
  - the planner's trees (`qsplan --trees`, `render --trees`): one toggle per level of the trees
    file, and switching them off changes the picture while switching them on again restores it
    pixel for pixel.
Negative controls show each check can fail: a page with a broken script must report an error,
a paused page (#play=0) must give identical screenshots, and a missing three.js must be exit 2
with the output untouched.

usage: viewer_test.py QSPLAN [--keep DIR]   (QS_SANITIZED=1: fewer robots, as the build is slow)
"""
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import cdp  # noqa: E402
import png  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# robot file -> (seed, iteration cap), or (None, cap): not solvable within a capped run, rendered
# without a path but with the trees of an unsolved run of that many iterations (where it got stuck).
# Each cap is several times the iterations the seed needs in Release (kuka_iiwa 220,
# planar_arm_8 3571, spatial_snake 9689, planar_snake 28737, narrow_passage 10429).
ROBOTS = {
    "kuka_iiwa": (1, 20000),
    "spatial_snake": (1, 40000),
    "narrow_passage": (2, 60000),
    "planar_arm": (1, 3000000),  # plain RRT on R^8: seed 1 needs 2,474,455 iterations (1 s)
    "planar_arm_5": (1, 60000),
    "planar_arm_6": (1, 40000),
    "planar_arm_7": (1, 60000),
    "planar_arm_8": (1, 20000),
    "planar_snake": (3, 100000),
}
SANITIZED_ROBOTS = ["kuka_iiwa", "planar_arm_8", "planar_arm"]
BACKGROUND = (0xF4, 0xF5, 0xF7)   # the page's background (viewer.js)
WINDOW = (800, 600)
CANVAS_ROWS = (30, 530)           # rows below the title and above the toolbar: the canvas alone
GAP_S = 1.0                       # between the animation check's two screenshots


def status(browser):
    """The page's #qs-status attributes (viewer/page.html) as a dict."""
    return browser.evaluate("JSON.stringify(Object.assign({}, document.getElementById('qs-status').dataset))")


def load(browser, url):
    """Opens url; the page's state, raising on any error it reported."""
    browser.open(url)
    state = json.loads(status(browser))
    errors = browser.errors()
    if errors or state.get("state") != "ok":
        raise AssertionError(f"{url}: page reports {state.get('state')} {state.get('error', '')}; errors: {errors}")
    return state


def screenshot(browser):
    return png.decode(browser.screenshot())


def canvas_pixels(image):
    width, _, rows = image
    return [row for row in rows[CANVAS_ROWS[0]:CANVAS_ROWS[1]]], width


def drawn_fraction(image):
    """Share of the canvas's pixels visibly off the background colour."""
    rows, width = canvas_pixels(image)
    off = 0
    for row in rows:
        for x in range(0, 3 * width, 3):
            if abs(row[x] - BACKGROUND[0]) + abs(row[x + 1] - BACKGROUND[1]) + abs(row[x + 2] - BACKGROUND[2]) > 30:
                off += 1
    return off / (len(rows) * width)


def changed_pixels(a, b):
    rows_a, width = canvas_pixels(a)
    rows_b, _ = canvas_pixels(b)
    return sum(1 for ra, rb in zip(rows_a, rows_b) for x in range(0, 3 * width, 3) if ra[x:x + 3] != rb[x:x + 3])


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)


def make_page(qsplan, work, robot):
    """Plans the robot (capped) with its trees and renders its page; returns (page, tree levels)."""
    qs, page, trees = ROOT / "robots" / f"{robot}.qs", work / f"{robot}.html", work / f"{robot}_trees.json"
    seed, cap = ROBOTS[robot]
    result = work / f"{robot}.json"
    plan = [qsplan, qs, "--iterations", cap, "--trees", trees]
    if seed is not None:
        plan += ["--seed", seed, "--out", result]
    p = run(plan)
    if p.returncode != (0 if seed is not None else 1):
        raise AssertionError(f"{robot}: planning exit {p.returncode} within {cap} iterations (seed {seed}): {p.stdout[-300:]}")
    render = [qsplan, "render", qs, "--trees", trees, "-o", page]
    if seed is not None:
        render[3:3] = ["--path", result]
    p = run(render)
    if p.returncode != 0:
        raise AssertionError(f"{robot}: render failed: {p.stderr}")
    return page, len(json.loads(trees.read_text())["levels"])


TREE_BOXES = "Array.from(document.querySelectorAll('#qs-trees input'))"


def check_trees(browser, robot, url, levels):
    """One toggle per tree; off changes the picture, on again restores it exactly."""
    load(browser, url + "#t=0.5")  # paused: nothing moves between the screenshots
    if browser.evaluate(TREE_BOXES + ".length") != levels:
        raise AssertionError(f"{robot}: {browser.evaluate(TREE_BOXES + '.length')} tree toggles for {levels} levels")
    shown = screenshot(browser)
    browser.evaluate(TREE_BOXES + ".forEach(function (b) { b.click(); })")
    hidden = screenshot(browser)
    browser.evaluate(TREE_BOXES + ".forEach(function (b) { b.click(); })")
    again = screenshot(browser)
    off, back = changed_pixels(shown, hidden), changed_pixels(shown, again)
    if off < 20 or back != 0:
        raise AssertionError(f"{robot}: hiding the trees changed {off} pixels, showing them again left {back} changed")
    return f"{levels} tree toggles, {off} pixels of trees"


def check_page(browser, robot, page, levels):
    """Every check of one page; returns a line for the log or raises AssertionError."""
    url = page.as_uri()
    trees = check_trees(browser, robot, url, levels)
    states = int(load(browser, url)["states"])
    first = screenshot(browser)
    drawn = drawn_fraction(first)
    if drawn < 0.02:
        raise AssertionError(f"{robot}: canvas nearly blank ({100 * drawn:.2f}% drawn)")
    line = f"{robot}: {100 * drawn:.1f}% drawn, {trees}"
    if states == 0:
        return line
    # The robot may pass behind an obstacle for a while: a few tries before it counts as still.
    for tries in range(1, 4):
        time.sleep(GAP_S)
        changed = changed_pixels(first, screenshot(browser))
        if changed >= 50:
            break
    else:
        raise AssertionError(f"{robot}: the animation did not advance ({changed} pixels changed in {tries * GAP_S} s)")
    browser.navigate(url + "#t=1")  # the page follows its #hash without reloading
    deadline = time.monotonic() + 10
    while (end := json.loads(status(browser)))["index"] != str(states - 1) and time.monotonic() < deadline:
        time.sleep(0.05)
    if end.get("state") != "ok" or int(end["index"]) != states - 1 or float(end["goalError"]) > 1e-6:
        raise AssertionError(f"{robot}: #t=1 shows state {end['index']} of {states}, {end['goalError']} from the goal")
    if browser.errors():
        raise AssertionError(f"{robot}: errors while playing: {browser.errors()}")
    return line + f", {changed} pixels moved within {tries * GAP_S} s, #t=1 at the goal (state {states})"


def negative_controls(qsplan, browser, work, page):
    """Each check must be able to fail: prove it on purpose-made bad inputs."""
    broken = work / "broken.html"
    text = page.read_text()
    if "new THREE.WebGLRenderer(" not in text:
        raise AssertionError("negative control: the page no longer creates its renderer where expected")
    broken.write_text(text.replace("new THREE.WebGLRenderer(", "new THREE.NoSuchRenderer(", 1))
    try:
        load(browser, broken.as_uri())
        raise AssertionError("negative control: a broken script was not reported")
    except AssertionError as e:
        if "NoSuchRenderer" not in str(e):
            raise
    load(browser, page.as_uri() + "#play=0")
    early = screenshot(browser)
    time.sleep(GAP_S)
    if changed_pixels(early, screenshot(browser)) != 0:
        raise AssertionError("negative control: a paused page changed between screenshots")
    keep = work / "keep.html"
    keep.write_text("old")
    p = run([qsplan, "render", ROOT / "robots" / "kuka_iiwa.qs", "-o", keep],
            env=dict(os.environ, QSPLAN_THREE_DIR=str(work / "no-three")))
    if p.returncode != 2 or "three.js" not in p.stderr or keep.read_text() != "old":
        raise AssertionError(f"negative control: missing three.js gave exit {p.returncode}: {p.stderr}")
    return "negative controls: broken script reported, paused page still, missing three.js exit 2"


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    qsplan = pathlib.Path(sys.argv[1]).resolve()
    if shutil.which("chromium") is None:
        print("viewer_test: chromium not found (tools/install-deps.sh installs it)")
        return 1
    start = time.monotonic()
    keep = sys.argv[3] if len(sys.argv) > 3 and sys.argv[2] == "--keep" else None
    work = pathlib.Path(keep or tempfile.mkdtemp(prefix="qs-viewer-"))
    work.mkdir(parents=True, exist_ok=True)
    robots = SANITIZED_ROBOTS if os.environ.get("QS_SANITIZED") == "1" else list(ROBOTS)
    failures = []
    pages = {r: make_page(qsplan, work, r) for r in robots}  # robot -> (page, tree levels)
    print(f"viewer_test: planned and rendered {len(pages)} pages in {time.monotonic() - start:.1f} s")
    browser = cdp.Browser(work / "profile")
    try:
        checks = [(r, lambda r=r, p=p: check_page(browser, r, *p)) for r, p in pages.items()]
        checks.append(("negative controls", lambda: negative_controls(qsplan, browser, work, pages["kuka_iiwa"][0])))
        for name, check in checks:
            try:
                print("  ok   " + check(), flush=True)
            except (AssertionError, RuntimeError) as e:
                failures.append(f"{name}: {e}")
                print(f"  FAIL {name}: {e}", flush=True)
    finally:
        browser.close()
    print(f"viewer_test: {len(pages)} pages, {len(failures)} failures, {time.monotonic() - start:.1f} s")
    if not keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
