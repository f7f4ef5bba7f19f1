#!/usr/bin/python3
"""`smplsynth export --format glb --viewer`'s page in headless Chromium (ctest
`export_player_browser`), with test_check_page.py's Browser over the DevTools protocol. A
3-keyframe animation of the default body (tiny_forward_ref.npz's first three poses, its first
shape), exported with its page:

  * NAME.html loads from file:// with no console error and no request for anything but file://
    URLs;
  * the skinned body is drawn: the canvas, read back, is not the background alone;
  * the animation plays: a later read differs from the first; after pressing pause, two reads
    0.4 s apart are equal, and the keyframe shown stays the same.

Skipped (exit 77) where chromium or python3-websocket is missing, or where smplsynth was built
without three.js (export then writes the .glb alone, saying so).

usage: test_export_player.py SMPLSYNTH_BINARY TINY_FORWARD_REF_NPZ
       test_export_player.py --screenshot SMPLSYNTH_BINARY TINY_FORWARD_REF_NPZ PNG
         (docs/render.md's picture: a 30-keyframe export of the default body, playing)
"""

import base64
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from checks import check, finish, run  # noqa: E402
from test_check_page import (SKIP, Browser, canvas_pixels, check_file_only,  # noqa: E402
                             without_browser)

PIXELS = canvas_pixels("player-canvas")
READY = "document.documentElement.dataset.playerReady === '1'"
KEYFRAME = "document.getElementById('player-keyframe').textContent"


def write_poses(reference, path, count):
    """`count` poses of one shape (the reference's first): its first rows (a short walk of the
    default body), or past its R rows, keyframe k at reference row k·R/count, blended linearly
    (in axis-angle) between rows and back to row 0, without translation."""
    ref = np.load(reference)
    rows = len(ref["pose"])
    betas = np.repeat(ref["betas"][:1], count, axis=0)
    if count <= rows:
        return np.savez(path, betas=betas, pose=ref["pose"][:count], transl=ref["transl"][:count])
    t = np.arange(count) * rows / count
    row = np.floor(t).astype(int)
    blend = (t - row)[:, None]
    pose = (1 - blend) * ref["pose"][row] + blend * ref["pose"][(row + 1) % rows]
    np.savez(path, betas=betas, pose=pose, transl=np.zeros((count, 3)))


def changes(browser, first, seconds=5):
    """-> True once a read of the canvas differs from hash `first`. Reads 0.2 s apart: a read may
    meet the same picture again, as 3 keyframes loop every 2/30 s and a loaded machine draws few
    frames a second."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        time.sleep(0.2)
        if browser.evaluate(PIXELS)["hash"] != first:
            return True
    return False


def screenshot(smplsynth, reference, png):
    """docs/render.md's picture: a 30-keyframe export of the default body, playing."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_poses(reference, tmp / "walk30.npz", 30)
        run(smplsynth, "export", "--params", tmp / "walk30.npz", "--format", "glb", "--viewer",
            "--out", tmp, "--quiet")
        with Browser(tmp / "profile") as browser:
            browser.open((tmp / "walk30.html").as_uri())
            check(browser.wait_for(READY, 30), "the page has loaded its .glb")
            time.sleep(1.2)
            shot = browser.call("Page.captureScreenshot", format="png")
            Path(png).write_bytes(base64.b64decode(shot["data"]))
            print(f"screenshot: {png}, {Path(png).stat().st_size / 1e3:.0f} KB")


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "--screenshot":
        return screenshot(*sys.argv[2:])
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    smplsynth, reference = sys.argv[1], sys.argv[2]
    if without_browser():
        return SKIP
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_poses(reference, tmp / "walk.npz", 3)
        run(smplsynth, "export", "--params", tmp / "walk.npz", "--format", "glb", "--viewer",
            "--out", tmp / "out", "--quiet")
        if not (tmp / "out" / "viewer" / "three.min.js").exists():
            print("skipped: smplsynth was built without three.js (Debian's libjs-three), so "
                  "export writes no page")
            return SKIP
        with Browser(tmp / "profile") as browser:
            started = time.monotonic()
            browser.open((tmp / "out" / "walk.html").as_uri())
            check(browser.wait_for(READY), "the page has parsed its .glb")
            print(f"     ready {1e3 * (time.monotonic() - started):.0f} ms after navigating")
            time.sleep(0.3)
            first = browser.evaluate(PIXELS)
            check(first["lit"] > 0.02, f"the canvas is not blank: {first['lit']:.1%} of "
                                       f"{first['width']}x{first['height']} pixels drawn")
            check(changes(browser, first["hash"]), "the animation plays: a later read differs")
            browser.evaluate("document.getElementById('player-play').click()")
            time.sleep(0.2)  # a frame drawn before the click may land
            paused, shown = browser.evaluate(PIXELS), browser.evaluate(KEYFRAME)
            time.sleep(0.4)
            still, shown_later = browser.evaluate(PIXELS), browser.evaluate(KEYFRAME)
            check(still["hash"] == paused["hash"] and shown == shown_later,
                  f"paused, two reads 0.4 s apart are equal ({shown})")
            check(shown.startswith("keyframe ") and shown.endswith(" of 3 (0 to 2)"),
                  f"the keyframe shown: {shown}")
            check_file_only(browser.events, 6)
    finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
