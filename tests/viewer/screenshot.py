#!/usr/bin/env python3
"""A screenshot of a viewer page in headless Chromium (as the browser test opens it), for the
README's and docs/figures/' pictures: the page paused at a point of its path.

usage: screenshot.py PAGE.html OUT.png [--at F] [--size WxH]
  --at F     the fraction of the path shown, 0 to 1 (default 0.5)
  --size     the window (default 1000x700)
Exit 1 when the page reports an error (its #qs-status), and no picture is written then.
"""
import argparse
import json
import pathlib
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import cdp  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("page")
    p.add_argument("out")
    p.add_argument("--at", type=float, default=0.5)
    p.add_argument("--size", default="1000x700")
    a = p.parse_args()
    width, height = (int(v) for v in a.size.split("x"))
    with tempfile.TemporaryDirectory(prefix="qs-shot-") as profile:
        browser = cdp.Browser(pathlib.Path(profile), size=(width, height))
        try:
            browser.open(pathlib.Path(a.page).resolve().as_uri() + f"#t={a.at}")
            state = json.loads(browser.evaluate(
                "JSON.stringify(Object.assign({}, document.getElementById('qs-status').dataset))"))
            if state.get("state") != "ok" or browser.errors():
                print(f"screenshot: {a.page}: {state} {browser.errors()}", file=sys.stderr)
                return 1
            pathlib.Path(a.out).write_bytes(browser.screenshot())
        finally:
            browser.close()
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
