#!/usr/bin/env python3
"""bassod's web page in a real browser (headless Chromium, software WebGL via SwiftShader).

usage: test_web_page.py BINARY_DIR SOURCE_DIR ARTIFACT_DIR
Each test class starts its own bassod (tests/ui/daemon.py). Screenshots of every view are
written to ARTIFACT_DIR. Without a browser the tests FAIL; BASSO_UI_TESTS=off skips them
(exit 77, which ctest reports as skipped) for a machine that explicitly has no browser.
"""

import json
import os
import sys
import time
import unittest

from daemon import Daemon

BINARY_DIR, SOURCE_DIR, ARTIFACTS = (sys.argv[1:4] + [None] * 3)[:3]
PICTURE = os.path.join(SOURCE_DIR or ".", "examples", "emblem.png")
TOKEN = "ui-test-token-0123456789"
# Tiny jobs: the sanitizer build runs bassod under ASan.
DRY_SPEC = {"bas_relief": {"width_mm": 24, "pitch_mm": 0.3, "depth_mm": 1.5},
            "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1.2}]}
RUN_SPEC = {"bas_relief": {"width_mm": 30, "pitch_mm": 0.3, "depth_mm": 1.5},
            "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1.0}]}


def write_dome_stl(path, n=16):
    """A small binary STL: a bumpy dome over a square (2·n² triangles, 20 mm wide), open at the rim."""
    import math
    import struct
    def z(i, j):
        x, y = i / n - 0.5, j / n - 0.5
        return 6 * max(0.0, 0.36 - x * x - y * y) + 0.4 * math.sin(9 * x) * math.sin(9 * y)
    p = lambda i, j: (20.0 * i / n, 20.0 * j / n, z(i, j))
    tris = []
    for i in range(n):
        for j in range(n):
            tris += [(p(i, j), p(i + 1, j), p(i + 1, j + 1)), (p(i, j), p(i + 1, j + 1), p(i, j + 1))]
    with open(path, "wb") as f:
        f.write(b"ui test dome".ljust(80, b" ") + struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<12fH", 0, 0, 0, *t[0], *t[1], *t[2], 0))


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--window-size=1280,900", "--disable-gpu-sandbox",
                "--no-first-run", "--disable-extensions", "--disable-background-networking"):
        options.add_argument(arg)
    binary = os.environ.get("BASSO_CHROMIUM", "/usr/bin/chromium")
    if os.path.exists(binary):
        options.binary_location = binary
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver_path = os.environ.get("BASSO_CHROMEDRIVER", "/usr/bin/chromedriver")
    return webdriver.Chrome(service=Service(driver_path), options=options)


class PageTest(unittest.TestCase):
    token = ""
    allowed_console = ()  # substrings of console errors a test expects (the server's 4xx answers)

    @classmethod
    def setUpClass(cls):
        cls.daemon = Daemon(BINARY_DIR, SOURCE_DIR, token=cls.token)
        cls.driver = browser()
        cls.driver.set_script_timeout(30)

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        code = cls.daemon.stop()
        if code != 0:
            raise AssertionError("bassod exited with %s:\n%s" % (code, cls.daemon.log_text()))

    def setUp(self):
        self.allowed_console = ()

    def tearDown(self):
        errors = [e for e in self.driver.get_log("browser") if e["level"] == "SEVERE"]
        unexpected = [e["message"] for e in errors if not any(a in e["message"] for a in self.allowed_console)]
        self.assertEqual(unexpected, [], "console errors")

    # --- helpers ----------------------------------------------------------------------------
    def open(self, hash_=""):
        self.driver.get(self.daemon.url + "/" + hash_)

    def wait(self, condition, timeout=60, message=""):
        from selenium.webdriver.support.ui import WebDriverWait
        return WebDriverWait(self.driver, timeout, poll_frequency=0.05).until(lambda d: condition(), message)

    def css(self, selector):
        from selenium.webdriver.common.by import By
        return self.driver.find_elements(By.CSS_SELECTOR, selector)

    # The queue re-renders on every event: read and click through one script call each, so no
    # element reference goes stale between finding and using it.
    def card_state(self, job_id):
        return self.driver.execute_script(
            "const c = document.querySelector(`article.card[data-job='${arguments[0]}']`); return c && c.dataset.state", job_id)

    def card_actions(self, job_id):
        return self.driver.execute_script(
            "return [...document.querySelectorAll(`article.card[data-job='${arguments[0]}'] button`)].map(b => b.dataset.action)",
            job_id)

    def click_card_action(self, job_id, action):
        self.wait(lambda: action in (self.card_actions(job_id) or []), message="%s on card %d" % (action, job_id))
        self.driver.execute_script(
            "document.querySelector(`article.card[data-job='${arguments[0]}'] button[data-action='${arguments[1]}']`).click()",
            job_id, action)

    def shot(self, name, full_page=False):
        """Saves a screenshot to ARTIFACT_DIR; full_page grows the window to the page's height."""
        if not ARTIFACTS:
            return
        os.makedirs(ARTIFACTS, exist_ok=True)
        size = self.driver.get_window_size()
        if full_page:
            height = self.driver.execute_script("return document.documentElement.scrollHeight")
            self.driver.set_window_size(size["width"], min(2400, height + 140))
            self.wait(lambda: self.driver.execute_script("return innerHeight") >= min(2400, height + 140) - 200,
                      timeout=5, message="window resized")
            time.sleep(0.3)  # the 3D view redraws at its new size
        self.driver.save_screenshot(os.path.join(ARTIFACTS, name + ".png"))
        if full_page:
            self.driver.set_window_size(size["width"], size["height"])

    def text(self, selector):
        """The textContent of the first match, read in one script call (views re-render on events)."""
        return self.driver.execute_script("const e = document.querySelector(arguments[0]); return e ? e.textContent : ''",
                                          selector)

    def assert_fits_width(self):
        width, inner, wide = self.driver.execute_script(
            "return [document.documentElement.scrollWidth, innerWidth, [...document.querySelectorAll('main *')]"
            ".filter(e => e.getBoundingClientRect().right > innerWidth + 1).slice(0, 5)"
            ".map(e => e.tagName + '.' + e.className + ' ' + Math.round(e.getBoundingClientRect().right))]")
        self.assertLessEqual(width, inner, "no sideways scrolling; too wide: %s" % wide)

    def live(self):
        self.wait(lambda: self.css("#live")[0].get_attribute("data-state") == "live", message="event stream")


class WebPageTest(PageTest):
    def test_1_upload_dry_run_reaches_ready_by_events(self):
        self.open("#/new")
        self.live()
        self.wait(lambda: len(self.css("#preset option")) == 3, message="presets")
        self.shot("new-job")
        self.assert_fits_width()
        self.css("input[type=file]")[0].send_keys(PICTURE)
        for field, value in (("width", "24"), ("depth", "1.5"), ("stepover", "1.2")):
            el = self.css("#" + field)[0]
            el.clear()
            el.send_keys(value)
        self.css("#name")[0].send_keys("ui dry run")
        self.assertTrue(self.css("input[type=checkbox]")[0].is_selected(), "no machine chosen: dry run")
        # The spec the page will send is the preset's with the common fields.
        spec = json.loads(self.css("#spec")[0].get_property("value"))
        self.assertEqual(spec["bas_relief"]["width_mm"], 24)
        self.assertEqual(spec["operations"][-1]["stepover_mm"], 1.2)
        self.css("button[type=submit]")[0].click()
        self.wait(lambda: self.driver.execute_script("return location.hash") == "#/", message="back to the queue")
        first_card = "const c = document.querySelector('article.card'); return c && c.dataset.job"
        self.wait(lambda: self.driver.execute_script(first_card), message="the card")
        job_id = int(self.driver.execute_script(first_card))
        self.wait(lambda: self.card_state(job_id) == "ready", timeout=90, message="card ready")
        self.assertEqual(self.daemon.job(job_id)["state"], "ready")
        self.assertTrue(self.daemon.job(job_id)["dry_run"])
        # Driven by the event stream: the list was fetched once (on connect), never polled.
        lists = self.driver.execute_script(
            "return performance.getEntriesByType('resource').filter(e => e.name.includes('/api/jobs?')).length")
        self.assertEqual(lists, 1)
        self.wait(lambda: self.driver.execute_script(
            "const i = document.querySelector('img.thumb'); return i && i.complete && i.naturalWidth > 0"), message="thumbnail loads")
        self.__class__.dry_job = job_id

    def test_1b_mesh_upload_dry_run_reaches_ready(self):
        import tempfile
        model = os.path.join(tempfile.mkdtemp(prefix="basso-ui-"), "dome.stl")
        write_dome_stl(model)
        self.open("#/new")
        self.live()
        self.wait(lambda: len(self.css("#preset option")) == 3, message="presets")
        self.assertFalse(self.css("#mesh-view")[0].is_displayed(), "mesh fields hidden for a picture")
        self.css("input[type=file]")[0].send_keys(model)
        self.assertEqual(self.css("#kind")[0].get_property("value"), "mesh", "a .stl file is a 3D model")
        self.assertTrue(self.css("#mesh-view")[0].is_displayed(), "mesh fields shown for a model")
        from selenium.webdriver.support.ui import Select
        Select(self.css("#mesh-kind")[0]).select_by_value("sunken-lines")
        self.assertNotEqual(self.css("#depth")[0].get_property("value"), "", "sunken: the deepest cut")
        sunken = json.loads(self.css("#spec")[0].get_property("value"))["mesh_relief"]
        self.assertEqual(sunken["kind"], "sunken-lines", "the kind reaches the spec")
        Select(self.css("#mesh-kind")[0]).select_by_value("high")
        self.assertEqual(self.css("#depth")[0].get_property("value"), "", "high relief: depth from SF")
        for field, value in (("width", "24"), ("stepover", "1.2"), ("mesh-view", "0,80")):
            el = self.css("#" + field)[0]
            el.clear()
            el.send_keys(value)
        self.css("#name")[0].send_keys("ui mesh")
        if not self.css("input[type=checkbox]")[0].is_selected():
            self.css("input[type=checkbox]")[0].click()  # dry run
        spec = json.loads(self.css("#spec")[0].get_property("value"))
        self.assertNotIn("bas_relief", spec)
        self.assertEqual(spec["mesh_relief"]["kind"], "high")
        self.assertEqual(spec["mesh_relief"]["view"], "0,80")
        self.assertEqual(spec["mesh_relief"]["width_mm"], 24)
        self.assertNotIn("depth_mm", spec["mesh_relief"])
        self.shot("new-job-mesh")
        self.css("button[type=submit]")[0].click()
        self.wait(lambda: self.driver.execute_script("return location.hash") == "#/" or self.text(".form-error"),
                  message="back to the queue")
        self.assertEqual(self.text(".form-error"), "", "the server took the mesh job")
        find = "const c = [...document.querySelectorAll('article.card')].find(c => c.textContent.includes('ui mesh'));" \
               " return c && c.dataset.job"
        self.wait(lambda: self.driver.execute_script(find), message="the mesh job's card")
        job_id = int(self.driver.execute_script(find))
        self.wait(lambda: self.card_state(job_id) == "ready", timeout=90, message="mesh card ready")
        job = self.daemon.job(job_id)
        self.assertEqual(job["input_kind"], "mesh")
        status, report, _ = self.daemon.request("GET", "/api/jobs/%d/files/report.json" % job_id)
        self.assertEqual(status, 200)
        if isinstance(report, bytes):
            report = json.loads(report)
        self.assertEqual(report["mesh"]["triangles"], 2 * 16 * 16)
        self.assertEqual(report["mesh"]["boundary_loops"], 1)
        # High relief: the range is SF (0.6) × the model's depth along the view.
        relief = report["relief"]
        self.assertAlmostEqual(relief["sf"], 0.6, places=6)
        self.assertGreater(relief["model_depth_mm"], 1)
        self.assertAlmostEqual(relief["depth_mm"], 0.6 * relief["model_depth_mm"], places=4)
        self.assertAlmostEqual(relief["z_max_mm"] - relief["z_min_mm"], relief["depth_mm"], places=3)

    def test_1c_bad_mesh_shows_the_servers_error(self):
        import tempfile
        self.allowed_console = ("status of 4",)
        model = os.path.join(tempfile.mkdtemp(prefix="basso-ui-"), "empty.stl")
        with open(model, "wb") as f:
            f.write(b"solid empty\nendsolid empty\n")
        self.open("#/new")
        self.wait(lambda: len(self.css("#preset option")) == 3, message="presets")
        self.css("input[type=file]")[0].send_keys(model)
        self.css("button[type=submit]")[0].click()
        self.wait(lambda: "no triangles" in self.text(".form-error"), message="the reader's error on the page")
        self.assertEqual(self.driver.execute_script("return location.hash"), "#/new")

    def test_2_job_page_draws_the_3d_view(self):
        job_id = self.__class__.dry_job
        self.open("#/jobs/%d" % job_id)
        self.wait(lambda: self.css(".view3d-box[data-loaded]"), message="3D data loaded")
        loaded = json.loads(self.css(".view3d-box")[0].get_attribute("data-loaded"))
        self.assertTrue(loaded["relief"] and loaded["carved"], loaded)
        self.assertGreater(loaded["path"], 10)
        probe = """
          const c = document.querySelector('canvas.view3d');
          const gl = c.getContext('webgl2') || c.getContext('webgl');
          const w = c.width, h = c.height, copy = document.createElement('canvas');
          copy.width = w; copy.height = h;
          const g = copy.getContext('2d'); g.drawImage(c, 0, 0);
          const px = g.getImageData(0, 0, w, h).data;
          let lit = 0; const colours = new Set();
          for (let i = 0; i < px.length; i += 4 * 7) {
            const bg = Math.abs(px[i] - 0x1d) + Math.abs(px[i + 1] - 0x24) + Math.abs(px[i + 2] - 0x33) < 12;
            if (!bg) lit++;
            colours.add((px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | (px[i + 2] >> 3));
          }
          return {gl: !!gl, webgl2: gl instanceof WebGL2RenderingContext, w, h, lit, samples: px.length / 28, colours: colours.size};
        """
        self.wait(lambda: self.driver.execute_script(probe)["lit"] > 0, message="pixels drawn")
        r = self.driver.execute_script(probe)
        self.assertTrue(r["gl"], r)
        self.assertGreater(r["lit"], r["samples"] * 0.05, r)  # the relief covers part of the view
        self.assertGreater(r["colours"], 20, r)                # shaded, not one flat colour
        # Orbit with the keyboard and the mouse wheel: the picture changes.
        from selenium.webdriver.common.action_chains import ActionChains
        canvas = self.css("canvas.view3d")[0]
        before = self.driver.execute_script("return document.querySelector('canvas.view3d').toDataURL()")
        ActionChains(self.driver).move_to_element(canvas).click_and_hold().move_by_offset(60, 20).release().perform()
        self.wait(lambda: self.driver.execute_script("return document.querySelector('canvas.view3d').toDataURL()") != before,
                  message="orbit redraws")
        self.wait(lambda: self.css(".report dl"), message="report")
        self.wait(lambda: self.css(".gcode li"), message="program")
        self.assertEqual(self.text(".gcode li .ln"), "1")
        self.wait(lambda: self.css(".transitions tbody tr"), message="transitions")
        self.wait(lambda: self.driver.execute_script(
            "return [...document.querySelectorAll('.images img')].every(i => i.complete && i.naturalWidth > 0)"), message="pictures")
        self.shot("job-dry-run")
        self.assert_fits_width()

    def test_3_bad_spec_shows_the_servers_field_error(self):
        self.allowed_console = ("status of 422",)
        self.open("#/new")
        self.wait(lambda: len(self.css("#preset option")) == 3, message="presets")
        self.css("input[type=file]")[0].send_keys(PICTURE)
        stepover = self.css("#stepover")[0]
        stepover.clear()
        stepover.send_keys("-1")
        self.css("button[type=submit]")[0].click()
        self.wait(lambda: self.css("#err-stepover")[0].text, message="error next to the stepover field")
        self.assertIn("operations[0].stepover_mm", self.css("#err-stepover")[0].text)
        self.assertEqual(self.css("#stepover")[0].get_attribute("aria-invalid"), "true")
        # The raw spec under Advanced: the server's path shows next to it.
        self.css("details.advanced summary")[0].click()
        spec = self.css("#spec")[0]
        spec.clear()
        spec.send_keys(json.dumps({"bas_relief": {"width_mm": 20, "depth_mm": -2},
                                   "operations": [{"strategy": "raster-x", "tool": "ball3.175"}]}))
        self.css("button[type=submit]")[0].click()
        self.wait(lambda: "bas_relief.depth_mm" in self.css("#err-spec")[0].text, message="error next to the spec")
        self.shot("new-job-error")
        self.assertEqual(self.driver.execute_script("return location.hash"), "#/new")

    def test_4_start_override_hold_resume_progress_done(self):
        job = self.daemon.submit(PICTURE, RUN_SPEC, machine="router1", name="ui stream")
        job_id = job["id"]
        self.open("#/")
        self.live()
        self.wait(lambda: self.card_state(job_id) in ("ready", "waiting"), timeout=90, message="generated")
        self.click_card_action(job_id, "start")
        self.wait(lambda: self.card_state(job_id) == "streaming", message="streaming")
        self.shot("queue-live", full_page=True)
        # Feed override from the machine's view: the controller reports it back.
        self.open("#/machines/router1")
        self.live()
        plus = ("const b = document.querySelector(`button[data-override='{\"feed\":\"+10\"}']`);"
                "if (b && !b.disabled) b.click(); return !!b && !b.disabled")
        self.wait(lambda: self.driver.execute_script(plus), message="Feed +10 % enabled")
        self.wait(lambda: "feed 110 %" in self.text("[data-testid=overrides]"), message="override reported")
        status, machine, _ = self.daemon.request("GET", "/api/machines/router1")
        self.assertEqual(machine["overrides_percent"]["feed"], 110, machine)
        self.shot("machine-streaming")
        # Hold and resume from the strip on the job's page, then its progress advances live to done.
        self.open("#/jobs/%d" % job_id)
        self.live()
        self.wait(lambda: self.css("#hold")[0].is_displayed() and self.css("#hold")[0].is_enabled(), message="Hold shown")
        self.css("#hold")[0].click()
        self.wait(lambda: self.text("[data-testid=job-state]") == "paused", message="held")
        self.assertEqual(self.daemon.job(job_id)["state"], "paused")
        self.wait(lambda: self.css("#resume")[0].is_enabled(), message="Resume enabled")
        self.css("#resume")[0].click()
        self.wait(lambda: self.text("[data-testid=job-state]") in ("streaming", "done"), message="resumed")
        seen = set()

        def progressed():
            text = self.text("[data-testid=job-progress]")
            if text:
                seen.add(text.split(" %")[0])
            return self.text("[data-testid=job-state]") == "done"
        self.wait(progressed, timeout=120, message="done")
        self.assertGreaterEqual(len([v for v in seen if v not in ("0.0", "100.0")]), 2, seen)
        self.assertEqual(self.daemon.job(job_id)["state"], "done")
        self.wait(lambda: self.css(".view3d-box[data-loaded]"), message="3D data")
        self.shot("job", full_page=True)
        self.open("#/machines/router1")
        self.wait(lambda: "work position" in self.text("main"), message="machine view")
        self.assertIn("ui stream", self.text("main"))
        self.shot("machine")
        self.__class__.done_job = job_id

    def test_5_stop_cancels(self):
        job = self.daemon.submit(PICTURE, RUN_SPEC, machine="router1", name="ui cancel")
        job_id = job["id"]
        self.open("#/")
        self.live()
        self.wait(lambda: self.card_state(job_id) in ("ready", "waiting"), timeout=90, message="generated")
        self.click_card_action(job_id, "start")
        self.wait(lambda: self.card_state(job_id) == "streaming", message="streaming")
        self.wait(lambda: self.css("#stop")[0].is_displayed(), message="Stop shown")
        self.css("#stop")[0].click()
        self.wait(lambda: self.card_state(job_id) == "cancelled", message="cancelled")
        self.assertEqual(self.daemon.job(job_id)["state"], "cancelled")
        self.wait(lambda: not self.css("#stop")[0].is_displayed(), message="Stop hidden when nothing moves")
        # Only the actions the state allows: a cancelled job can be retried or deleted.
        self.assertEqual(self.card_actions(job_id), ["retry", "retry-from", "delete"])
        self.shot("queue", full_page=True)

    def test_6_phone_layout(self):
        self.driver.set_window_size(390, 844)
        try:
            for hash_, ready, name in (("#/", "article.card", "queue-phone"), ("#/new", "#preset option", "new-job-phone"),
                                       ("#/jobs/%d" % self.__class__.done_job, ".view3d-box[data-loaded]", "job-phone"),
                                       ("#/machines/router1", ".dro", "machine-phone")):
                self.open(hash_)
                self.live()
                self.wait(lambda: self.css(ready), message=name)
                self.assert_fits_width()
                self.shot(name)
        finally:
            self.driver.set_window_size(1280, 900)

    def test_7_reconnects_and_refetches_after_a_restart(self):
        # While bassod is down the event stream's reconnection attempts are refused.
        self.allowed_console = ("/api/events", "ERR_CONNECTION_REFUSED")
        job = self.daemon.submit(PICTURE, RUN_SPEC, machine="router1", name="ui restart")
        job_id = job["id"]
        self.daemon.wait_state(job_id, ("ready", "waiting"), timeout=90)
        self.daemon.request("POST", "/api/jobs/%d/start" % job_id)
        self.open("#/")
        self.live()
        self.wait(lambda: self.card_state(job_id) == "streaming", message="streaming")
        lists = "return performance.getEntriesByType('resource').filter(e => e.name.includes('/api/jobs?')).length"
        self.assertEqual(self.driver.execute_script(lists), 1)
        self.assertEqual(self.daemon.stop(close_log=False), 0)  # streaming → interrupted, committed
        self.wait(lambda: self.css("#live")[0].get_attribute("data-state") != "live", message="stream lost")
        self.daemon.start()
        self.live()
        self.wait(lambda: self.card_state(job_id) == "interrupted", message="refetched after reconnecting")
        self.assertEqual(self.driver.execute_script(lists), 2)  # once per connect
        self.assertEqual(self.daemon.job(job_id)["state"], "interrupted")


class LoginTest(PageTest):
    token = TOKEN

    def test_login_is_required_and_sets_an_http_only_cookie(self):
        self.allowed_console = ("status of 401",)
        self.open("#/")
        self.wait(lambda: self.css("form.login"), message="login form")
        self.shot("login")
        # Without the login the API refuses the page.
        status = self.driver.execute_async_script(
            "const done = arguments[0]; fetch('/api/jobs').then(r => done(r.status))")
        self.assertEqual(status, 401)
        self.css("#token")[0].send_keys("wrong-token-wrong-token")
        self.css("form.login button")[0].click()
        self.wait(lambda: "wrong API token" in self.css("#err-token")[0].text, message="refused")
        self.css("#token")[0].clear()
        self.css("#token")[0].send_keys(TOKEN)
        self.css("form.login button")[0].click()
        self.wait(lambda: self.css(".board"), message="queue after login")
        self.live()
        cookie = self.driver.get_cookie("basso_session")
        self.assertTrue(cookie and cookie["httpOnly"] and cookie.get("sameSite") == "Strict", cookie)
        self.assertNotIn("basso_session", self.driver.execute_script("return document.cookie"))
        status = self.driver.execute_async_script(
            "const done = arguments[0]; fetch('/api/jobs').then(r => done(r.status))")
        self.assertEqual(status, 200)
        # The cookie without a same-origin proof, or from another origin, changes nothing.
        headers = {"Cookie": "basso_session=" + cookie["value"]}
        job = self.daemon.submit(PICTURE, DRY_SPEC, dry_run=True)
        for extra in ({}, {"Origin": "http://evil.example"}):
            status, body, _ = self.daemon.request("POST", "/api/jobs/%d/cancel" % job["id"], headers={**headers, **extra},
                                                  auth=False)
            self.assertEqual(status, 403, body)
        status, body, _ = self.daemon.request("GET", "/api/jobs/%d" % job["id"], headers=headers, auth=False)
        self.assertEqual(status, 200, body)


if __name__ == "__main__":
    if os.environ.get("BASSO_UI_TESTS") == "off":
        print("BASSO_UI_TESTS=off: the browser tests are skipped")
        sys.exit(77)
    if not BINARY_DIR or not SOURCE_DIR:
        sys.exit(__doc__)
    argv = [sys.argv[0]] + sys.argv[4:]
    result = unittest.main(argv=argv, exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
