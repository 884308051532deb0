#!/usr/bin/python3
"""The dashboard in a real browser (Debian's chromium, driven by
chromium-driver through python3-selenium) against a running plant.

The plant is mhm_launch with --dashboard (read-only: no token), on a domain of
its own; a second mhm_dashboard on the same domain has a token file. Checks:
the page loads with no console error; a play sent with mhmctl shows in the
queue, then as playing in a player; the gripper's drawn level changes during
the moves; an agent taken out of service with mhmctl shows as out with a
reason; the actions are refused without the token (read-only page, and
token page with no token) and done with it. Saves a screenshot.

Usage: dashboard_browser_test.py BUILD_DIR SOURCE_DIR
Exit 77 (skipped) when chromium, chromedriver or selenium is missing.
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

DOMAIN = 222
TIME_SCALE = 1  # real time: a move lasts long enough for several frames on a busy machine


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get_json(url):
    with urllib.request.urlopen(url, timeout=5) as r:
        return json.loads(r.read() or b"null")


def wait_until(what, predicate, timeout, step=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            value = predicate()
            if value:
                return value
        except Exception:  # the page or the server is not there yet
            pass
        time.sleep(step)
    raise AssertionError("timed out waiting for " + what)


class Test:
    def __init__(self, build, src):
        self.build, self.src = build, src
        self.bin = os.path.join(build, "bin")
        self.dir = tempfile.mkdtemp(prefix="mhm-dashboard-test-")
        self.procs = []
        self.driver = None
        self.failures = []

    def check(self, ok, what):
        print(("ok: " if ok else "FAILED: ") + what, flush=True)
        if not ok:
            self.failures.append(what)

    def start(self, name, args):
        log = open(os.path.join(self.dir, name + ".log"), "w")
        p = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def mhmctl(self, *args):
        r = subprocess.run([os.path.join(self.bin, "mhmctl"), "--domain", str(DOMAIN), *args],
                           capture_output=True, text=True, timeout=30)
        return r.returncode, r.stdout + r.stderr

    def stop(self):
        if self.driver:
            self.driver.quit()
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in reversed(self.procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        if os.environ.get("MHM_KEEP_LOGS"):
            print("logs kept in", self.dir)
        else:
            shutil.rmtree(self.dir, ignore_errors=True)

    def browser(self):
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        o = webdriver.ChromeOptions()
        o.binary_location = shutil.which("chromium")
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--window-size=1600,1250", "--user-data-dir=" + os.path.join(self.dir, "chromium")):
            o.add_argument(a)
        o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=o)

    def console_errors(self):
        # A refused action's 403 is what the test asks for, not an error of the page.
        return [e for e in self.driver.get_log("browser") if e["level"] == "SEVERE"
                and not ("/api/action" in e["message"] and "403" in e["message"])]

    def js(self, script):
        return self.driver.execute_script(script)

    def run(self):
        plant = os.path.join(self.src, "launch", "plant.yaml")
        token = "browser-test-token"
        with open(os.path.join(self.dir, "token"), "w") as f:
            f.write(token + "\n")
        ro_port, op_port = free_port(), free_port()
        self.start("launch", [os.path.join(self.bin, "mhm_launch"), plant, "--bin-dir", self.bin,
                              "--domain", str(DOMAIN), "--time-scale", str(TIME_SCALE),
                              "--dashboard", str(ro_port), "--state-dir", os.path.join(self.dir, "state")])
        self.start("dashboard", [os.path.join(self.bin, "mhm_dashboard"), "--config", plant,
                                 "--domain", str(DOMAIN), "--time-scale", str(TIME_SCALE),
                                 "--http", str(op_port), "--token-file", os.path.join(self.dir, "token")])
        ro = "http://127.0.0.1:%d/" % ro_port
        op = "http://127.0.0.1:%d/" % op_port
        t0 = time.monotonic()
        wait_until("every agent in service", lambda: all(a["in_service"] for a in get_json(op + "api/state")["agents"]), 90)
        print("plant up, every agent in service after %.1f s" % (time.monotonic() - t0), flush=True)

        self.driver = self.browser()
        self.driver.get(op)
        wait_until("the event stream", lambda: self.js("return document.getElementById('link').textContent") == "live", 20)
        wait_until("the first frame", lambda: self.js("return document.querySelectorAll('#agents tbody tr').length") == 22, 10)
        errors = self.console_errors()
        self.check(not errors, "the page loads with no console error" + (": %s" % errors if errors else ""))

        # A disc high on column 0's shelves: long moves, to the shelf and to a player.
        state = get_json(op + "api/state")
        contents = state["columns"][0]["contents"]
        level = max(l for l, d in enumerate(contents) if d >= 0 and l < 90)
        disc = contents[level]
        code, out = self.mhmctl("play", "--user", "browser", "--post", "3", "--disc", str(disc))
        self.check(code == 0, "mhmctl play accepted: " + out.strip())
        request = out.split()[1] if code == 0 else "?"
        seen_states, levels, playing = set(), set(), None
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and playing is None:
            probe = self.js("""
              const r = document.querySelector('#queue tr[data-request="%s"]');
              const g = document.getElementById('gripper-0');
              const p = [...document.querySelectorAll('#players tbody tr')]
                .find(tr => tr.dataset.mode === 'playing' && tr.children[1].textContent === '%d');
              return [r ? r.dataset.state : null, g.getAttribute('data-level'), p ? p.dataset.player : null];
            """ % (request, disc))
            if probe[0]:
                seen_states.add(probe[0])
            levels.add(probe[1])
            playing = probe[2]
            time.sleep(0.03)
        self.check(bool(seen_states), "the play appears in the queue (states seen: %s)" % sorted(seen_states))
        self.check(playing is not None, "disc %d shows as playing in player %s" % (disc, playing))
        self.check(len(levels) >= 3, "gripper 0's drawn level changes during the moves (%d levels drawn, shelf %d)"
                   % (len(levels), level))

        code, out = self.mhmctl("service", "--agent", "player/4", "out")
        self.check(code == 0, "mhmctl service --agent player/4 out: " + out.strip())
        row = "document.querySelector('#agents tr[data-agent=\"player/4\"]')"
        shown = wait_until("player/4 out of service on the page",
                           lambda: self.js("const r = %s; return r && r.dataset.inService === 'false' ? r.children[1].textContent : null" % row), 15)
        self.check(shown.startswith("out:"), "player/4 shows out of service: " + shown)

        def click_put_back():
            self.js("%s.querySelector('button').click()" % row)
            return wait_until("the action's answer", lambda: self.js(
                "const n = document.getElementById('notice'); return n.hidden ? null : n.textContent"), 15)

        # The token page with no token given: refused, and says why.
        self.js("document.getElementById('notice').hidden = true")
        answer = click_put_back()
        self.check("refused" in answer and "token" in answer, "without the token the action is refused: " + answer)
        # The read-only dashboard refuses every action.
        self.driver.get(ro)
        wait_until("the read-only page", lambda: self.js("return document.querySelectorAll('#agents tbody tr').length") == 22, 20)
        answer = click_put_back()
        self.check("refused" in answer and "read-only" in answer, "the read-only page refuses: " + answer)
        self.check(get_json(op + "api/state") and not next(a for a in get_json(op + "api/state")["agents"]
                                                             if a["agent"] == "player/4")["in_service"],
                   "player/4 is still out after the refusals")

        # The screenshot: the token page, the disc playing, player/4 out.
        self.driver.get(op)
        wait_until("the page again", lambda: self.js("return document.getElementById('link').textContent") == "live", 20)
        time.sleep(1.0)
        shot = os.path.join(self.build, "dashboard-test.png")
        self.driver.save_screenshot(shot)
        if os.environ.get("MHM_DASHBOARD_SCREENSHOT"):
            shutil.copy(shot, os.environ["MHM_DASHBOARD_SCREENSHOT"])
        print("screenshot:", shot, flush=True)

        # With the token, the page's action goes to the manager.
        self.js("document.getElementById('token').value = '%s'; document.getElementById('notice').hidden = true" % token)
        answer = click_put_back()
        self.check("done" in answer, "with the token, putting player/4 back is done: " + answer)
        wait_until("player/4 back in service", lambda: self.js("const r = %s; return r && r.dataset.inService === 'true'" % row), 15)
        self.check(True, "player/4 shows in service again")
        errors = self.console_errors()
        self.check(not errors, "no console error during the run" + (": %s" % errors if errors else ""))
        return not self.failures


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    try:
        import selenium  # noqa: F401
    except ImportError:
        print("dashboard_browser_test: python3-selenium is missing: skipped")
        return 77
    if not shutil.which("chromium") or not shutil.which("chromedriver"):
        print("dashboard_browser_test: chromium or chromedriver is missing: skipped")
        return 77
    t = Test(os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]))
    try:
        ok = t.run()
    except AssertionError as e:
        print("FAILED:", e)
        ok = False
    finally:
        t.stop()
    print("dashboard_browser_test:", "passed" if ok else "FAILED: " + "; ".join(t.failures))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
