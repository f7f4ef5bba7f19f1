#!/usr/bin/python3
"""`smplsynth check --report`'s web page in headless Chromium (ctest `check_page_browser`),
driven through the DevTools protocol (Debian's python3-websocket). On a small generated dataset
checked with the committed fixture network:

  * index.html loads from file:// with no console error and no request for anything but file://
    URLs (the page and its viewer/ scripts);
  * the 3D viewer draws: the WebGL canvas, read back, is not the background alone;
  * selecting another entry of the viewer changes the picture, and so do its two toggles (the
    ground truth over the prediction, wireframe);
  * the numbers of the page's tables (the seed's Table 4, the PMD conventions and the checked
    network's distribution) equal check.json's, formatted as the report prints them.

Skipped (exit 77, ctest SKIP_RETURN_CODE) where chromium or python3-websocket is missing, or
where smplsynth was built without three.js (no viewer to test).

usage: test_check_page.py SMPLSYNTH_BINARY WEIGHTS
       test_check_page.py --measure REPORT_DIR [--screenshot PNG]
         (time to interactive and size of a report made elsewhere, e.g. of --preset npt;
          docs/transfer.md)
"""

import base64
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from checks import check, finish, run  # noqa: E402

SKIP = 77
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# Headless, software WebGL (SwiftShader: no GPU on CI machines), nothing the browser would fetch
# for itself; --no-sandbox because CI runs as root.
CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--no-first-run", "--no-default-browser-check",
                  "--disable-extensions", "--disable-background-networking", "--disable-sync",
                  "--disable-component-update", "--window-size=1200,900",
                  "--remote-debugging-port=0"]


class Browser:
    """One headless Chromium and a DevTools connection to its page; keeps every event."""

    def __init__(self, profile):
        import websocket
        self.process = subprocess.Popen([CHROMIUM, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
                                         "about:blank"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True)  # its own process group
        port_file = Path(profile) / "DevToolsActivePort"
        for _ in range(300):
            if port_file.exists() and port_file.read_text().count("\n") >= 1:
                break
            time.sleep(0.05)
        port = port_file.read_text().split("\n")[0]
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list") as answer:
            page = next(t for t in json.load(answer) if t["type"] == "page")
        self.socket = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=60)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.socket.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.socket.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression[:60]}...: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, expression, seconds=20):
        """-> True once `expression` is truthy in the page, False after `seconds`."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                if self.evaluate(expression):
                    return True
            except RuntimeError:  # the page between documents while it navigates
                pass
            time.sleep(0.05)
        return False

    def warm_up(self, folder):
        """Loads an empty file:// page that makes a WebGL context: the browser's first page and
        its first context pay seconds of start-up here (the renderer process, SwiftShader in the
        GPU process), which a browser already running has paid before the report is opened."""
        blank = Path(folder) / "blank.html"
        blank.write_text("<!DOCTYPE html><canvas id=c></canvas><script>"
                         "document.getElementById('c').getContext('webgl');"
                         "document.title = 'blank';</script>")
        self.call("Page.navigate", url=blank.resolve().as_uri())
        self.wait_for("document.title === 'blank'")

    def open(self, url):
        for domain in ("Page", "Runtime", "Network", "Log"):
            self.call(f"{domain}.enable")
        self.call("Page.navigate", url=url)

    def __enter__(self):
        return self

    def __exit__(self, *error):
        self.close()

    def close(self):
        """Ends the browser and its helper processes (its process group), so that none writes
        in its profile while the test removes it."""
        self.socket.close()
        os.killpg(self.process.pid, signal.SIGTERM)
        self.process.wait(timeout=10)
        for _ in range(100):
            try:
                os.killpg(self.process.pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.05)
        os.killpg(self.process.pid, signal.SIGKILL)


# A canvas read back through a 2D canvas: the share of pixels that are not the background
# (#f7f7f7), the share that are red (the prediction's error colours) and a hash of them all.
def canvas_pixels(canvas_id):
    return """(() => {
  const c = document.getElementById('%s');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const g = t.getContext('2d');
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, t.width, t.height).data;
  let lit = 0, red = 0, hash = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - 247) + Math.abs(d[i + 1] - 247) + Math.abs(d[i + 2] - 247) > 24) ++lit;
    if (d[i] > 150 && d[i] - d[i + 1] > 60 && d[i] - d[i + 2] > 60) ++red;
    hash = (Math.imul(hash, 31) + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
  }
  const n = d.length / 4;
  return {lit: lit / n, red: red / n, hash: hash, width: t.width, height: t.height};
})()""" % canvas_id


PIXELS = canvas_pixels("viewer-canvas")

# Every table of the page as rows of cell texts.
TABLES = """Array.from(document.querySelectorAll('table')).map(t =>
  Array.from(t.querySelectorAll('tr')).map(r =>
    Array.from(r.querySelectorAll('th,td')).map(c => c.textContent.trim())))"""

SHOWN = "document.documentElement.dataset.viewerShown === '{}'"


def console_errors(events):
    errors = []
    for e in events:
        method, params = e.get("method"), e.get("params", {})
        if method == "Runtime.exceptionThrown":
            errors.append(params["exceptionDetails"].get("text", "exception"))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            errors.append(" ".join(str(a.get("value", a.get("description"))) for a in params["args"]))
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            errors.append(params["entry"].get("text", ""))
    return errors


def requested_urls(events):
    return [e["params"]["request"]["url"] for e in events
            if e.get("method") == "Network.requestWillBeSent"]


def check_file_only(events, least):
    """At least `least` requests, all for file:// URLs, and no console error."""
    urls = requested_urls(events)
    check(len(urls) >= least and all(u.startswith("file://") for u in urls),
          f"{len(urls)} requests, all file://: {[u for u in urls if not u.startswith('file://')]}")
    errors = console_errors(events)
    check(not errors, f"no console error: {errors}")


def without_browser():
    """-> True, having said which, where chromium or python3-websocket is missing."""
    missing = None if CHROMIUM else "chromium"
    try:
        import websocket  # noqa: F401
    except ImportError:
        missing = missing or "python3-websocket"
    if missing:
        print(f"skipped: {missing} is not installed (tools/dev.sh test installs it)")
    return missing is not None


def scaled(value):
    return f"{value * 1e4:.2f}"


def methods_of(split):
    """The method objects of one split of check.json (those with a PMD distribution)."""
    return {key: value for key, value in split.items()
            if isinstance(value, dict) and "per_triplet" in value}


def check_tables(tables, report):
    """Table 4 (methods × splits), the PMD conventions and the distribution against check.json."""
    splits = report["splits"]
    table4 = next(t for t in tables if t and t[0][0] == "method" and t[0][1:] == list(splits))
    for column, name in enumerate(splits, start=1):
        shown = sorted(row[column] for row in table4[1:])
        expected = sorted(scaled(m["mean"]) for m in methods_of(splits[name]).values())
        check(shown == expected, f"Table 4, {name}: {shown} are check.json's means {expected}")
    conventions = next(t for t in tables if t and t[0][:3] == ["method", "split", "PMD ×10⁴ (m², NPT)"])
    for name in splits:
        shown = sorted(row[2:] for row in conventions[1:] if row[1] == name)
        expected = sorted([scaled(m["mean"]), f"{m['mean_vertex_error'] * 1e3:.1f}",
                           scaled(m["scaled_pmd"])] for m in methods_of(splits[name]).values())
        check(shown == expected, f"PMD conventions, {name}: {shown} are check.json's {expected}")
    distribution = next(t for t in tables if t and t[0][:3] == ["split", "triplets", "mean"])
    for row in distribution[1:]:
        m = splits[row[0]]["network"]
        expected = [str(splits[row[0]]["triplets"])] + [scaled(m[k]) for k in
                                                         ("mean", "median", "p95", "max")]
        check(row[1:] == expected, f"distribution, {row[0]}: {row[1:]} are check.json's {expected}")


def report_bytes(folder):
    return sum(f.stat().st_size for f in Path(folder).rglob("*") if f.is_file())


def measure(folder, screenshot):
    """Time to interactive and size of a report; optionally a screenshot of its viewer."""
    with tempfile.TemporaryDirectory() as profile:
        browser = Browser(profile)
        browser.warm_up(profile)
        print(f"report: {report_bytes(folder) / 1e6:.1f} MB in {folder}")
        for attempt in ("first open", "opened again"):
            browser.open((Path(folder).resolve() / "index.html").as_uri())
            shown = browser.wait_for(SHOWN.format(0), 30)
            ready = browser.evaluate("window.smplsynthViewerReadyAt")
            loaded = browser.evaluate("performance.getEntriesByType('navigation')[0].loadEventEnd")
            print(f"{attempt}: viewer shown: {shown}, page loaded at {loaded:.0f} ms, first "
                  f"entry drawn at {ready:.0f} ms after navigation")
        if screenshot:
            browser.evaluate("document.getElementById('viewer').scrollIntoView()")
            box = browser.evaluate("""(() => {
              const top = document.getElementById('viewer').getBoundingClientRect();
              const end = document.getElementById('viewer-files').getBoundingClientRect();
              return {x: 0, y: top.top + window.scrollY - 8,
                      width: document.documentElement.clientWidth,
                      height: end.bottom - top.top + 16}; })()""")
            shot = browser.call("Page.captureScreenshot", format="png",
                                clip={**box, "scale": 1}, captureBeyondViewport=True)
            Path(screenshot).write_bytes(base64.b64decode(shot["data"]))
            print(f"screenshot: {screenshot}, {Path(screenshot).stat().st_size / 1e3:.0f} KB")
        browser.close()


def main():
    if len(sys.argv) >= 3 and sys.argv[1] == "--measure":
        screenshot = sys.argv[4] if len(sys.argv) >= 5 and sys.argv[3] == "--screenshot" else None
        return measure(sys.argv[2], screenshot)
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    smplsynth, weights = sys.argv[1], sys.argv[2]
    if without_browser():
        return SKIP
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        run(smplsynth, "generate", "--out", tmp / "data", "--identities", "3", "--poses", "4",
            "--triplets", "6", "--shard-size", "4", "--seed", "2", "--quiet")
        report = tmp / "report"
        run(smplsynth, "check", "--weights", weights, "--data", tmp / "data", "--split", "train",
            "--report", report, "--detail-cm", "0,0", "--noise-cm", "0", "--view-triplets",
            "train:1", "--quiet")
        if not (report / "viewer" / "three.min.js").exists():
            print("skipped: smplsynth was built without three.js (Debian's libjs-three), so the "
                  "report has no viewer")
            return SKIP
        expected = json.loads((report / "check.json").read_text())
        with Browser(tmp / "profile") as browser:
            browser.warm_up(tmp)
            started = time.monotonic()
            browser.open((report / "index.html").as_uri())
            check(browser.wait_for(SHOWN.format(0)), "the viewer shows its first entry")
            print(f"     interactive {1e3 * (time.monotonic() - started):.0f} ms after navigating")
            first = browser.evaluate(PIXELS)
            check(first["lit"] > 0.05, f"the canvas is not blank: {first['lit']:.1%} of "
                                       f"{first['width']}x{first['height']} pixels drawn")
            check(first["red"] > 0.0005, f"the prediction carries error colours: {first['red']:.2%}")
            entries = browser.evaluate("document.getElementById('viewer-entry').options.length")
            check(entries >= 3, f"{entries} entries: triplets and error maps")
            browser.evaluate("(() => { const s = document.getElementById('viewer-entry'); "
                             "s.value = '1'; s.dispatchEvent(new Event('change')); })()")
            check(browser.wait_for(SHOWN.format(1)), "selecting another entry shows it")
            second = browser.evaluate(PIXELS)
            check(second["hash"] != first["hash"] and second["lit"] > 0.05,
                  "another entry changes the picture")
            for toggle in ("viewer-overlay", "viewer-wireframe"):
                browser.evaluate(f"document.getElementById('{toggle}').click()")
                toggled = browser.evaluate(PIXELS)
                check(toggled["hash"] != second["hash"], f"{toggle} changes the picture")
                second = toggled
            check_tables(browser.evaluate(TABLES), expected)
            check_file_only(browser.events, 6)
    finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
