#!/usr/bin/env python3
"""The planner (`edrill serve`) end to end: its API against the command line, then its page in
Debian's Chromium driven by Playwright, headless.

Usage: check_planner.py EDRILL CHROMIUM [SCREENSHOTS]

Starts `edrill serve DIR --port 0` on a new folder (on 127.0.0.1) and reads the URL it prints.
  1. Parity: for every embedded example scenario, every command of POST /api/<command> answers
     exactly the object `edrill <command> FILE --json` prints (compared as parsed JSON), or both
     refuse it.
  2. A bounded load on 127.0.0.1: 400 requests from 16 threads (plans, checks, refusals); every
     answer right, the server still up.
  3. The page, as a contractor plans the 150 m road crossing without touching a file: open the
     printed URL; make the crossing from the "New crossing" questions; save it; change the
     depth in the form and see the plan, the pullback and the frac-out change; type a bad unit
     and see the located error at its field; drag the exit point and see the length follow;
     save, reload, open it again and find the edit kept; download the report. No request of the
     page leaves 127.0.0.1, and the page logs no error.
Screenshots of each step go to SCREENSHOTS (default target/planner-screenshots). Needs the
venv's playwright (its own browser is not downloaded: Debian's Chromium is used). Exits 1 with
the reasons on failure.
"""

import json
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_report import CHROMIUM_FLAGS  # noqa: E402

# The commands of the API, with the command line's.
COMMANDS = ["check", "run", "plan", "pullback", "frac-out", "torque-drag", "track", "envelope",
            "battery", "compare", "torsion"]
# The examples that are scenarios (the others are sweep and optimisation specs).
SPECS = {"sweep", "optimize"}


class Server:
    def __init__(self, edrill, folder):
        self.proc = subprocess.Popen([edrill, "serve", str(folder), "--port", "0"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        if "open http://127.0.0.1:" not in line:
            raise SystemExit(f"edrill serve printed {line!r}, stderr {self.proc.stderr.read()}")
        self.url = line.split("open ", 1)[1].strip()
        self.base = self.url.split("/?token=")[0]
        self.token = self.url.split("token=")[1]

    def call(self, method, path, body=None, headers=None):
        data = json.dumps(body).encode() if isinstance(body, (dict, list)) else body
        h = {"X-Edrill-Token": self.token, **(headers or {})}
        if isinstance(body, (dict, list)):
            h["Content-Type"] = "application/json"
        req = urllib.request.Request(self.base + path, data=data, headers=h, method=method)
        try:
            with urllib.request.urlopen(req, timeout=600) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def stop(self):
        self.proc.terminate()
        self.proc.wait(timeout=10)


def parity(edrill, server, folder, failures):
    names = subprocess.run([edrill, "example"], capture_output=True, text=True, check=True)
    listed = names.stdout.split("Study files")[0].splitlines()
    examples = [l.split()[0] for l in listed if l.startswith("  ")]
    examples = [e for e in examples if e not in SPECS]
    if len(examples) < 7:
        failures.append(f"parity: only {examples} listed by `edrill example`")
    compared = refused = 0
    for name in examples:
        text = subprocess.run([edrill, "example", name], capture_output=True, text=True,
                              check=True).stdout
        path = folder / f"{name}.toml"
        path.write_text(text)
        for command in COMMANDS:
            cli = subprocess.run([edrill, command, str(path), "--json"], capture_output=True,
                                 text=True)
            status, body = server.call("POST", f"/api/{command}",
                                       {"scenario": text, "name": f"{name}.toml"})
            answer = json.loads(body)
            if cli.returncode == 2:
                # Both refuse, in the same words (the CLI names the file by its path).
                said = cli.stderr.strip().removeprefix("error: ").replace(str(path), f"{name}.toml")
                message = answer.get("error", {}).get("message") if status >= 400 else None
                if message != said:
                    failures.append(f"parity {name} {command}: the CLI refused ({said[:200]}) "
                                    f"but the API answered {status}: {message}")
                refused += 1
                continue
            expected = json.loads(cli.stdout)
            if status != 200 or answer != expected:
                failures.append(f"parity {name} {command}: API {status} differs from the CLI's "
                                f"--json: {str(answer)[:300]}")
            compared += 1
    print(f"check_planner: parity: {compared} answers equal the CLI's --json, {refused} refusals "
          f"in the CLI's words ({len(examples)} examples x {len(COMMANDS)} commands)")


def load(server, failures):
    text = (pathlib.Path(server.folder) / "crossing.toml").read_text()
    status, reference = server.call("POST", "/api/plan", {"scenario": text})
    errors = []

    def client(k):
        for j in range(25):
            kind = (k + j) % 3
            if kind == 0:
                s, b = server.call("POST", "/api/plan", {"scenario": text})
                if s != 200 or b != reference:
                    errors.append(f"plan {s}")
            elif kind == 1:
                s, _ = server.call("POST", "/api/check", {"scenario": text})
                if s != 200:
                    errors.append(f"check {s}")
            else:
                s, b = server.call("POST", "/api/check", {"scenario": "[x"})
                if s != 422 or json.loads(b)["error"]["kind"] != "scenario":
                    errors.append(f"refusal {s} {b[:100]}")

    start = time.time()
    threads = [threading.Thread(target=client, args=(k,)) for k in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        failures.append(f"load: {len(errors)} wrong answers, e.g. {errors[:3]}")
    if server.proc.poll() is not None:
        failures.append("load: the server died")
    print(f"check_planner: load: 400 requests from 16 threads in {time.time() - start:.1f} s, "
          f"{len(errors)} wrong")


def browser(chromium, server, folder, shots, failures):
    from playwright.sync_api import sync_playwright

    shots.mkdir(parents=True, exist_ok=True)
    # Playwright sets headless itself; the server's 127.0.0.1 resolves as localhost does.
    flags = [f + " , EXCLUDE 127.0.0.1" if f.startswith("--host-resolver-rules=") else f
             for f in CHROMIUM_FLAGS if f != "--headless"]
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=flags, headless=True)
        page = b.new_page(viewport={"width": 1500, "height": 1000}, accept_downloads=True)
        logged, foreign = [], []
        # The API's own refusals (a bad unit's 422) are logged by the browser as failed loads.
        page.on("console", lambda m: m.type == "error" and not m.text.startswith(
            "Failed to load resource: the server responded with a status of 4") and logged.append(m.text))
        page.on("pageerror", lambda e: logged.append(str(e)))
        page.on("request", lambda r: r.url.startswith(server.base) or r.url.startswith("data:")
                or r.url.startswith("blob:") or foreign.append(r.url))

        def wait_until(expression, timeout=120):
            # Polled from here: the page's Content-Security-Policy forbids the string
            # evaluation `wait_for_function` does inside the page.
            end = time.time() + timeout
            while not page.evaluate(expression):
                if time.time() > end:
                    raise AssertionError(f"timed out waiting for {expression}")
                page.wait_for_timeout(50)

        def settled():
            # The last recompute answered: no computation in flight, a verdict shown.
            wait_until(
                "document.querySelector('#verdict').textContent !== '…' && "
                "!document.querySelector('#status').textContent.startsWith('…')")
            page.wait_for_timeout(600)

        def finding(check):
            return page.locator(f"#findings li:has(b:text-is('{check}: '))").first.inner_text()

        def step(name):
            page.screenshot(path=str(shots / f"{name}.png"), full_page=True)

        page.goto(server.url)
        page.wait_for_url(server.base + "/")
        settled()
        step("1-opened")
        # A new crossing from what the contractor knows.
        page.click("#new-btn")
        form = page.locator("#new-form")
        for k, v in {"length": "150 m", "depth": "4 m", "pipe": "PE4710 160 SDR11",
                     "soil": "medium-clay", "file": "road.toml"}.items():
            form.locator(f"input[name={k}]").fill(v)
        page.click("#new-make")
        wait_until("document.querySelector('#file-name').textContent.startsWith('road.toml')")
        settled()
        step("2-new-crossing")
        page.click("#save")
        wait_until("document.querySelector('#file-name').textContent === 'road.toml'")
        if not (folder / "road.toml").exists():
            failures.append("browser: Save wrote no road.toml")
        before = {c: finding(c) for c in ("frac-out", "pipe")}
        bore_before = page.get_attribute("#bore-line", "d")
        # The depth, changed in the form.
        depth = page.locator("#form input[data-path='bore.design.depth']")
        depth.fill("7 m")
        depth.press("Enter")
        wait_until("document.querySelector('#bore-line') && "
                               f"document.querySelector('#bore-line').getAttribute('d') !== {json.dumps(bore_before)}")
        settled()
        step("3-deeper")
        after = {c: finding(c) for c in ("frac-out", "pipe")}
        for c in before:
            if before[c] == after[c]:
                failures.append(f"browser: the {c} finding did not change with the depth: {after[c]}")
        if "7 m" not in page.input_value("#toml"):
            failures.append("browser: the TOML text does not show the new depth")
        # A bad unit: the error at its field.
        depth = page.locator("#form input[data-path='bore.design.depth']")
        depth.fill("7 furlong")
        depth.press("Enter")
        page.wait_for_selector("#form .field-error")
        settled()
        step("4-bad-unit")
        note = page.locator("#form .field-error").first
        where = note.evaluate("n => n.parentElement.querySelector('input').dataset.path")
        if where != "bore.design.depth" or "furlong" not in note.inner_text():
            failures.append(f"browser: the bad unit's error is at {where!r}: {note.inner_text()!r}")
        if "line" not in page.inner_text("#errors"):
            failures.append("browser: the TOML pane does not locate the error's line")
        depth = page.locator("#form input[data-path='bore.design.depth']")
        depth.fill("5 m")
        depth.press("Enter")
        wait_until("!document.querySelector('#form .field-error')")
        settled()
        # Drag the exit point 120 px to the left: a shorter crossing.
        page.locator("#h-exit").scroll_into_view_if_needed()
        handle = page.locator("#h-exit").bounding_box()
        x, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        for k in range(1, 7):
            page.mouse.move(x - 20 * k, y)
            page.wait_for_timeout(60)
        page.mouse.up()
        wait_until(
            "document.querySelector(\"#form input[data-path='bore.design.length']\") && "
            "document.querySelector(\"#form input[data-path='bore.design.length']\").value !== '150 m'")
        settled()
        step("5-dragged")
        length = page.input_value("#form input[data-path='bore.design.length']")
        metres = float(length.split()[0])
        if not 100 < metres < 148:
            failures.append(f"browser: dragging the exit point gave a length of {length}")
        # Save over the opened version, reload, open it again.
        page.click("#save")
        wait_until("document.querySelector('#file-name').textContent === 'road.toml'")
        if f'length = "{length}"' not in (folder / "road.toml").read_text():
            failures.append("browser: the saved file lacks the dragged length")
        if not (folder / "road.toml.bak").exists():
            failures.append("browser: no backup of the old road.toml")
        page.reload()
        settled()
        page.select_option("#open", "file:road.toml")
        wait_until("document.querySelector('#file-name').textContent === 'road.toml'")
        settled()
        if page.input_value("#form input[data-path='bore.design.length']") != length:
            failures.append("browser: the reopened file lost the dragged length")
        step("6-reopened")
        drawn = page.evaluate("['power-over-time', 'soc-over-time'].map("
                              "id => document.getElementById(id).naturalWidth)")
        if not all(w > 0 for w in drawn):
            failures.append(f"browser: the job's figures over time are not drawn: {drawn}")
        # The report, downloaded.
        with page.expect_download(timeout=120000) as d:
            page.click("#report-btn")
        report = pathlib.Path(d.value.path()).read_text()
        if "<svg" not in report or "150 m crossing" not in report:
            failures.append("browser: the downloaded report has no figure or is not the crossing's")
        if logged:
            failures.append(f"browser: the page logged errors: {logged[:5]}")
        if foreign:
            failures.append(f"browser: the page asked for other hosts: {foreign[:5]}")
        b.close()
    print(f"check_planner: browser: the road crossing planned, saved, dragged, reopened and "
          f"reported; screenshots in {shots}")


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    edrill, chromium = sys.argv[1], sys.argv[2]
    shots = pathlib.Path(sys.argv[3] if len(sys.argv) > 3 else "target/planner-screenshots")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        server = Server(edrill, folder)
        server.folder = folder
        try:
            parity(edrill, server, folder, failures)
            load(server, failures)
            for p in folder.glob("*.toml"):
                if p.name != "crossing.toml":
                    p.unlink()
            browser(chromium, server, folder, shots, failures)
        finally:
            server.stop()
    if failures:
        print("check_planner: FAILED", *failures, sep="\n  ", file=sys.stderr)
        sys.exit(1)
    print("check_planner: passed")


if __name__ == "__main__":
    main()
