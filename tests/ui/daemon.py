"""A bassod child process for the browser tests: its own config, machines folder and data
directory in a temp folder, a simulated GRBL router, an ephemeral loopback port (--port-file),
output captured to bassod.log. The same shape as tests/e2e/daemon_process.h."""

import json
import os
import signal
import subprocess
import tempfile
import time
import urllib.error
import urllib.request


class Daemon:
    def __init__(self, binary_dir, source_dir, token="", sim_speedup=6.0):
        self.dir = tempfile.mkdtemp(prefix="basso-ui-")
        self.token = token
        machines = os.path.join(self.dir, "machines")
        os.makedirs(machines)
        with open(os.path.join(machines, "router1.json"), "w") as f:
            json.dump({"name": "router1", "transport": {"kind": "sim", "sim_speedup": sim_speedup},
                       "dialect": "grbl", "time_profile": "hobby-router",
                       "travel": {"x_mm": 600, "y_mm": 400, "z_mm": 100}, "safe_z_mm": 5}, f)
        config = {"listen": "127.0.0.1:0", "data_dir": os.path.join(self.dir, "data"), "workers": 1,
                  "io_threads": 2, "machines_dir": machines,
                  "profiles_dir": os.path.join(source_dir, "config", "machines"),
                  "tools_file": os.path.join(source_dir, "config", "tools.json"), "api_token": token}
        self.config = os.path.join(self.dir, "bassod.json")
        with open(self.config, "w") as f:
            json.dump(config, f)
        self.binary = os.path.join(binary_dir, "server", "bassod")
        self.log = open(os.path.join(self.dir, "bassod.log"), "w")
        self.port = 0
        self.start()

    def start(self):
        """Starts bassod (again: on the same port, with the same data)."""
        port_file = os.path.join(self.dir, "port")
        if os.path.exists(port_file):
            os.remove(port_file)
        env = dict(os.environ)
        env.pop("BASSO_API_TOKEN", None)
        args = [self.binary, "--config", self.config, "--port-file", port_file]
        if self.port:
            args += ["--listen", "127.0.0.1:%d" % self.port]
        self.process = subprocess.Popen(args, stdout=self.log, stderr=subprocess.STDOUT, env=env)
        deadline = time.monotonic() + 30
        self.port = 0
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError("bassod exited with %d:\n%s" % (self.process.returncode, self.log_text()))
            try:
                with open(port_file) as f:
                    self.port = int(f.read().strip() or 0)
            except (FileNotFoundError, ValueError):
                pass
            if self.port:
                break
            time.sleep(0.05)
        if not self.port:
            raise RuntimeError("bassod did not listen within 30 s:\n" + self.log_text())
        self.url = "http://127.0.0.1:%d" % self.port

    def log_text(self):
        self.log.flush()
        with open(os.path.join(self.dir, "bassod.log")) as f:
            return f.read()

    def stop(self, close_log=True):
        """SIGTERM (bassod's graceful stop); its exit status."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if close_log:
            self.log.close()
        return self.process.returncode

    # --- the API, for setting up and for checking what the page shows -----------------------
    def request(self, method, path, body=None, content_type="application/json", headers=None, auth=True):
        data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
        req = urllib.request.Request(self.url + path, data=data, method=method)
        if data is not None:
            req.add_header("Content-Type", content_type)
        if auth and self.token:
            req.add_header("Authorization", "Bearer " + self.token)
        for k, v in (headers or {}).items():
            req.add_header(k, v)
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                raw = r.read()
                return r.status, (json.loads(raw) if raw and r.headers.get_content_type() == "application/json" else raw), r.headers
        except urllib.error.HTTPError as e:
            raw = e.read()
            try:
                return e.code, json.loads(raw), e.headers
            except ValueError:
                return e.code, raw, e.headers

    def job(self, job_id):
        status, body, _ = self.request("GET", "/api/jobs/%d" % job_id)
        assert status == 200, body
        return body

    def submit(self, picture, spec, machine=None, dry_run=False, name=None):
        with open(picture, "rb") as f:
            status, up, _ = self.request("POST", "/api/uploads", f.read(), "image/png")
        assert status == 201, up
        body = {"upload_id": up["upload_id"], "spec": spec, "dry_run": dry_run}
        if machine:
            body["machine"] = machine
        if name:
            body["name"] = name
        status, job, _ = self.request("POST", "/api/jobs", body)
        assert status == 201, job
        return job

    def wait_state(self, job_id, states, timeout=60):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            j = self.job(job_id)
            if j["state"] in states:
                return j
            time.sleep(0.1)
        raise AssertionError("job %d did not reach %s (is %s)" % (job_id, states, self.job(job_id)["state"]))
