#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The study service end to end: a real rollsim-server with its workers on an ephemeral loopback
port and a real SQLite file. Submission, expansion, validation, idempotency, queries, CSV export,
SSE replay and the OpenAPI document; then a worker killed with SIGKILL mid-run and the server
killed with SIGKILL while its workers run; then workers on "another machine" (rollsim-worker
--server, each with a data directory of its own), one of them killed mid-run. Every finished
history must be byte-identical to `rollsim run` of the same case, uninterrupted.

Usage: service_e2e_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import glob
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

SERVER, WORKER, ROLLSIM, SCRATCH = sys.argv[1:5]
SELECTED = sys.argv[5:]
# Every answer that the service tests get, one JSON line each, next to the scratch directories of
# all the scripts: service_openapi_test.py's declared_statuses checks that the document declares
# it. The server binary's mtime tells this build's answers from an earlier one's.
REQUEST_LOG = os.path.join(os.path.dirname(os.path.abspath(SCRATCH)), "service_requests.log")


def record(method, target, status):
    line = json.dumps({"server": os.path.getmtime(SERVER), "method": method,
                       "path": target.split("?", 1)[0], "status": status})
    # One write of a short line in append mode: tests running at once do not mix their lines.
    with open(REQUEST_LOG, "a") as log:
        log.write(line + "\n")


# The tiny grid, 0.5 tau per step: about 20 ms a step on one thread.
SCHEDULE = {"preset": "custom", "segments": [
    {"type": "ramp", "tau_start": 0, "tau_end": 3, "delta_start_deg": 0, "delta_end_deg": 5},
    {"type": "hold", "tau_start": 3, "tau_end": 1000, "delta_start_deg": 5}]}


def tiny_case(tau_end, checkpoint_every=10):
    return {"name": "tiny", "grid": {"preset": "tiny"}, "steady": {"max_cycles": 40},
            "time": {"dtau": 0.5, "tau_end": tau_end, "inner_max_cycles": 4},
            "schedule": SCHEDULE, "output": {"checkpoint_every": checkpoint_every}}


def vis4_study(name, tau_end, points):
    return {"name": name, "case": tiny_case(tau_end),
            "method": {"type": "list", "variables": [{"path": "numerics.dissipation.vis4"}],
                       "list_of_points": [[p] for p in points]}}


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


class Server:
    """rollsim-server on a port of its choosing, with short leases so that tests are quick."""

    def __init__(self, home, workers=2, token=None):
        self.home = home
        self.workers = workers
        self.token = token
        self.process = None
        self.url = None

    def start(self):
        os.makedirs(self.home, exist_ok=True)
        log = open(os.path.join(self.home, "server.log"), "a")
        env = dict(os.environ, OMP_NUM_THREADS="1")
        self.process = subprocess.Popen(
            [SERVER, "--db", os.path.join(self.home, "study.sqlite"),
             "--data", os.path.join(self.home, "data"), "--port", "0",
             "--workers", str(self.workers), "--worker-binary", WORKER, "--lease", "3",
             "--worker-arg=--heartbeat=0.5", "--worker-arg=--poll=0.2",
             "--worker-arg=--report-every=0.2"] + (["--token", self.token] if self.token else []),
            stdout=subprocess.PIPE, stderr=log, env=env, text=True)
        deadline = time.time() + 30
        while time.time() < deadline:
            line = self.process.stdout.readline()
            log.write(line)
            log.flush()
            match = re.search(r"listening on (http://[0-9.]+:[0-9]+)/", line)
            if match:
                self.url = match.group(1)
                break
        check(self.url, "the server did not say where it listens")
        # The rest of its output goes on to the log.
        self.pump = subprocess.Popen(["cat"], stdin=self.process.stdout, stdout=log)
        return self

    def stop(self, sig=signal.SIGTERM):
        if self.process and self.process.poll() is None:
            self.process.send_signal(sig)
            self.process.wait(timeout=60)

    def request(self, method, path, body=None, headers=None, anonymous=False):
        """With the server's token unless `anonymous`."""
        data = None if body is None else (body if isinstance(body, bytes)
                                          else json.dumps(body).encode())
        headers = dict(headers or {})
        if self.token and not anonymous:
            headers.setdefault("Authorization", f"Bearer {self.token}")
        req = urllib.request.Request(self.url + path, data=data, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                answer = r.status, dict(r.headers), r.read()
        except urllib.error.HTTPError as e:
            answer = e.code, dict(e.headers), e.read()
        record(method, path, answer[0])
        return answer

    def get(self, path):
        status, _, body = self.request("GET", path)
        check(status == 200, f"GET {path}: {status} {body[:300]!r}")
        return json.loads(body)

    def post(self, path, body=None, headers=None):
        return self.request("POST", path, body if body is not None else b"", headers)

    def submit(self, study, key=None):
        status, headers, body = self.post("/api/studies", study,
                                          {"Idempotency-Key": key} if key else {})
        check(status in (200, 202), f"submit: {status} {body[:500]!r}")
        return json.loads(body), status, headers

    def wait_runs(self, study_id, predicate, timeout=180, what="runs"):
        deadline = time.time() + timeout
        while time.time() < deadline:
            runs = self.get(f"/api/studies/{study_id}/runs")["items"]
            if predicate(runs):
                return runs
            time.sleep(0.1)
        raise Failure(f"timed out waiting for {what}: " +
                      json.dumps([(r["id"], r["state"], r["step"]) for r in runs]))


def reference_csv(run, name):
    """history.csv of `rollsim run` of the run's stored case, uninterrupted."""
    directory = os.path.join(SCRATCH, "reference", name)
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(directory)
    case_file = os.path.join(directory, "case.json")
    with open(case_file, "w") as f:
        json.dump(run["case"], f)
    subprocess.run([ROLLSIM, "run", case_file, "--dir", os.path.join(directory, "run")],
                   check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    with open(os.path.join(directory, "run", "history.csv"), "rb") as f:
        return f.read()


def stored_csv(server, run_id):
    status, headers, body = server.request("GET", f"/api/runs/{run_id}/history?format=csv")
    check(status == 200 and headers.get("Content-Type", "").startswith("text/csv"),
          f"history csv: {status} {headers}")
    return body


def expect_problem(server, method, path, status, body=None, error_path=None):
    got, headers, text = server.request(method, path, body)
    check(got == status, f"{method} {path}: {got}, expected {status}: {text[:300]!r}")
    check(headers.get("Content-Type", "").startswith("application/problem+json"),
          f"{method} {path}: not problem+json: {headers}")
    problem = json.loads(text)
    check(problem["status"] == status and problem["title"] and problem["detail"],
          f"{method} {path}: incomplete problem {problem}")
    if error_path is not None:
        paths = [e["path"] for e in problem.get("errors", [])]
        check(error_path in paths, f"{method} {path}: errors {paths} do not name {error_path}")
    return problem


def test_study_lifecycle(home):
    server = Server(home).start()
    try:
        study, status, headers = server.submit(vis4_study("vis4", 30, [2.0, 1.75]), key="lc-1")
        check(status == 202, f"first submission: {status}")
        check(headers.get("Location") == f"/api/studies/{study['id']}", f"Location {headers}")
        again, status, _ = server.submit(vis4_study("vis4", 30, [2.0, 1.75]), key="lc-1")
        check(status == 200 and again["id"] == study["id"], "a retried submission is the same")
        check(study["runs_total"] == 2, f"two runs: {study}")

        # Refusals name the field, and queue nothing.
        bad = vis4_study("bad", 30, [2.0, -1.0])
        expect_problem(server, "POST", "/api/studies", 422, bad, "method.list_of_points[1][0]")
        bad_path = vis4_study("bad", 30, [2.0])
        bad_path["method"]["variables"][0]["path"] = "numerics.dissipation.vis5"
        expect_problem(server, "POST", "/api/studies", 422, bad_path, "method.variables[0].path")
        expect_problem(server, "POST", "/api/studies", 422, b"{not json")
        check(len(server.get("/api/studies")["items"]) == 1, "a refused study queued something")
        expect_problem(server, "GET", "/api/runs/999", 404)
        expect_problem(server, "GET", "/api/runs?stat=queued", 400, error_path="stat")
        expect_problem(server, "GET", "/api/runs?state=sleeping", 400, error_path="state")
        expect_problem(server, "GET", "/api/runs?page_size=0", 400, error_path="page_size")
        expect_problem(server, "POST", "/api/runs/1/requeue", 409)

        runs = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                what="both runs to succeed")
        for run in runs:
            full = server.get(f"/api/runs/{run['id']}")
            check(full["step"] == full["steps_total"] == 60, f"run {run['id']}: {full['step']}")
            history = server.get(f"/api/runs/{run['id']}/history")["rows"]
            check([r["step"] for r in history] == list(range(61)), "history rows 0..60")
            check(stored_csv(server, run["id"]) == reference_csv(full, f"lc-{run['id']}"),
                  f"run {run['id']}: the stored history is not rollsim run's, byte for byte")
            outcomes = server.get(f"/api/runs/{run['id']}/outcomes")["outcomes"]
            kinds = [o["kind"] for o in outcomes]
            check(kinds[-1] == "end" and "hold" in kinds, f"outcomes {kinds}")
            check(all(o["rule"] for o in outcomes), "every outcome says why")
            # The steps that ran out of inner cycles, of the run and of each outcome's window.
            limit = full["case"]["time"]["inner_max_cycles"]
            at_limit = [r for r in history if r["step"] > 0 and r["inner_cycles"] >= limit]
            check(at_limit and full["steps_at_inner_max_cycles"] == len(at_limit),
                  f"run {run['id']}: {full['steps_at_inner_max_cycles']} steps at the inner "
                  f"limit, the history has {len(at_limit)}")
            for o in outcomes:
                inside = [r for r in at_limit
                          if o["tau_start"] - 1e-9 <= r["tau"] <= o["tau_end"] + 1e-9]
                check(o["figures"]["steps_at_inner_max_cycles"] == len(inside),
                      f"{o['kind']} {o['tau_start']}-{o['tau_end']}: {o['figures']}")
            check(full["outcome"] == outcomes[-1]["classification"], "run carries its end outcome")
            reclassified = json.loads(server.post(f"/api/runs/{run['id']}/classify")[2])
            check(reclassified["outcomes"] == outcomes, "classify recomputes the same outcomes")
            checkpoints = server.get(f"/api/runs/{run['id']}/checkpoints")["checkpoints"]
            check([c["step"] for c in checkpoints] == [60, 50], f"two generations {checkpoints}")
            check(all(len(c["sha256"]) == 64 and os.path.isabs(c["path"]) for c in checkpoints),
                  "checkpoints are registered with SHA-256 and absolute paths")

        # Queries across studies by case value.
        low = server.get("/api/runs?param.numerics.dissipation.vis4.lt=2")["items"]
        check([r["parameters"] for r in low] == [{"numerics.dissipation.vis4": 1.75}],
              f"vis4 < 2: {low}")
        ends = server.get("/api/outcomes?kind=end&param.numerics.dissipation.vis4.lt=2")["items"]
        check(len(ends) == 1 and ends[0]["run_id"] == low[0]["id"], f"end outcomes {ends}")
        page = server.get("/api/runs?page_size=1")
        check(len(page["items"]) == 1 and page["next_page_token"], "pagination")
        rest = server.get(f"/api/runs?page_size=1&page_token={page['next_page_token']}")
        check(rest["items"][0]["id"] != page["items"][0]["id"], "the next page goes on")
        counts = server.get(f"/api/studies/{study['id']}")["counts"]
        check(counts["succeeded"] == 2, f"counts {counts}")

        # Events: polling and SSE replay from Last-Event-ID give the same sequence.
        events = server.get("/api/events?limit=1000")["events"]
        ids = [e["id"] for e in events]
        check(ids == sorted(ids) and len(set(ids)) == len(ids), "event ids increase")
        types = {e["type"] for e in events}
        check({"study.submitted", "run.started", "run.progress", "run.checkpoint",
               "run.succeeded"} <= types, f"event types {types}")
        replay_from = ids[len(ids) // 2]
        req = urllib.request.Request(server.url + "/api/events/stream",
                                     headers={"Last-Event-ID": str(replay_from)})
        with urllib.request.urlopen(req, timeout=30) as stream:
            record("GET", "/api/events/stream", stream.status)
            check(stream.headers["Content-Type"].startswith("text/event-stream"), "SSE type")
            seen = []
            while len(seen) < 3:
                line = stream.readline().decode()
                if line.startswith("id: "):
                    seen.append(int(line[4:]))
        check(seen == [i for i in ids if i > replay_from][:3], f"SSE replay {seen}")

        # The OpenAPI document lists the routes that exist.
        spec = server.get("/api/openapi.json")
        check(spec["openapi"].startswith("3.1"), "OpenAPI 3.1")
        for path, operations in spec["paths"].items():
            # The database routes have no database here: service_models_test.py asks them.
            if ("get" not in operations or path == "/api/events/stream" or
                    path.startswith("/api/databases/")):
                continue
            concrete = path.replace("{id}", "1").replace("{step}", "60")
            status, _, _ = server.request("GET", concrete)
            check(status == 200, f"documented GET {concrete}: {status}")
        for path in ["/api/studies/{id}/cancel", "/api/runs/{id}/classify", "/api/studies",
                     "/api/worker/claim", "/api/runs/{id}/lease/report"]:
            check("post" in spec["paths"].get(path, {}), f"{path} is documented")
        check("put" in spec["paths"].get("/api/runs/{id}/lease/checkpoint", {}),
              "the checkpoint upload is documented")
    finally:
        server.stop()


def wait_step(server, run_id, step, timeout=120):
    deadline = time.time() + timeout
    while time.time() < deadline:
        run = server.get(f"/api/runs/{run_id}")
        if run["state"] == "running" and run["step"] >= step:
            return run
        check(run["state"] in ("queued", "running"), f"run {run_id} ended early: {run['state']}")
        time.sleep(0.05)
    raise Failure(f"run {run_id} did not reach step {step}")


def test_worker_killed(home):
    server = Server(home).start()
    try:
        study, _, _ = server.submit(vis4_study("kill worker", 100, [2.0]))
        run_id = server.get(f"/api/studies/{study['id']}/runs")["items"][0]["id"]
        running = wait_step(server, run_id, 45)
        pid = int(running["worker"].rsplit(":", 1)[1])
        os.kill(pid, signal.SIGKILL)
        server.wait_runs(study["id"], lambda rs: rs[0]["state"] == "succeeded", what="resume")
        run = server.get(f"/api/runs/{run_id}")
        attempts = run["attempt_log"]
        check([a["result"] for a in attempts] == ["expired", "succeeded"],
              f"attempts {attempts}")
        resumed = attempts[1]["resumed_from_step"]
        check(resumed is not None and resumed >= 40, f"resumed from step {resumed}")
        check(run["attempts"] == 1, "the expired lease spent one attempt")
        check(stored_csv(server, run_id) == reference_csv(run, "killed-worker"),
              "after a killed worker the history is not the uninterrupted one, byte for byte")
    finally:
        server.stop()


def test_server_killed(home):
    server = Server(home).start()
    study, _, _ = server.submit(vis4_study("kill server", 100, [2.0, 1.75]))
    runs = server.get(f"/api/studies/{study['id']}/runs")["items"]
    wait_step(server, runs[0]["id"], 45)
    server.stop(signal.SIGKILL)
    # Its workers get SIGTERM: they finish the step, checkpoint and release.
    time.sleep(2)
    server = Server(home).start()
    try:
        done = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                what="both runs after the restart")
        for r in done:
            run = server.get(f"/api/runs/{r['id']}")
            check(run["attempts"] == 0, f"run {r['id']}: a release spent an attempt")
            results = [a["result"] for a in run["attempt_log"]]
            check(results[-1] == "succeeded" and all(x in ("released", "succeeded")
                                                     for x in results), f"attempts {results}")
            history = server.get(f"/api/runs/{r['id']}/history")["rows"]
            check([h["step"] for h in history] == list(range(201)), "nothing lost or doubled")
            check(stored_csv(server, r["id"]) == reference_csv(run, f"killed-server-{r['id']}"),
                  f"run {r['id']}: history differs from the uninterrupted run")
        first = server.get(f"/api/runs/{runs[0]['id']}")["attempt_log"]
        check(first[0]["result"] == "released" and first[1]["resumed_from_step"] >= 45,
              f"the running run was released and resumed: {first}")
    finally:
        server.stop()


def remote_worker(server, data, name, token):
    """rollsim-worker --server with a data directory of its own, as on another machine."""
    log = open(os.path.join(server.home, f"{name}.log"), "a")
    command = [WORKER, "--server", server.url, "--data", data, "--name", name,
               "--heartbeat=0.5", "--poll=0.2", "--report-every=0.2"]
    if token:
        command += ["--token", token]
    env = {k: v for k, v in os.environ.items() if k != "ROLLSIM_TOKEN"}
    env["OMP_NUM_THREADS"] = "1"
    return subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)


def test_remote_worker(home):
    token = "remote-test-token"
    server = Server(home, workers=0, token=token).start()
    server_data = os.path.realpath(os.path.join(home, "data"))
    workers = []
    try:
        # Without the token the worker routes refuse, and a worker stops at once.
        status, headers, _ = server.request("POST", "/api/worker/claim", {"worker": "nobody"},
                                            anonymous=True)
        check(status == 401 and headers.get("Content-Type", "").startswith(
            "application/problem+json"), f"a claim without the token: {status}")
        refused = remote_worker(server, os.path.join(home, "refused"), "refused", None)
        check(refused.wait(timeout=30) != 0, "a worker without the token went on")
        check("401" in open(os.path.join(home, "refused.log")).read(),
              "the refused worker does not say why")
        status, _, _ = server.request("GET", "/api/runs/1/checkpoints/10/file", anonymous=True)
        check(status == 401, f"a checkpoint download without the token: {status}")

        # Two runs on one remote worker.
        study, _, _ = server.submit(vis4_study("remote", 30, [2.0, 1.75]))
        workers.append(remote_worker(server, os.path.join(home, "machine-a"), "a", token))
        runs = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                what="both runs on the remote worker")
        for r in runs:
            run = server.get(f"/api/runs/{r['id']}")
            check(stored_csv(server, r["id"]) == reference_csv(run, f"remote-{r['id']}"),
                  f"run {r['id']}: the remote worker's history is not rollsim run's")
            checkpoints = server.get(f"/api/runs/{r['id']}/checkpoints")["checkpoints"]
            check([c["step"] for c in checkpoints] == [60, 50], f"generations {checkpoints}")
            run_dir = os.path.join(server_data, "runs", str(r["id"]), "checkpoints")
            for c in checkpoints:
                check(os.path.realpath(c["path"]).startswith(run_dir + os.sep),
                      f"a checkpoint registered outside the server's data: {c['path']}")
            check(sorted(os.listdir(run_dir)) == ["step-00000050.h5", "step-00000060.h5"],
                  f"the server keeps the registered generations only: {os.listdir(run_dir)}")
            status, _, data = server.request("GET", f"/api/runs/{r['id']}/checkpoints/60/file")
            check(status == 200 and hashlib.sha256(data).hexdigest() == checkpoints[0]["sha256"],
                  f"the download of a checkpoint: {status}")
        rows = server.get(f"/api/runs/{runs[0]['id']}/history")["rows"]
        workers[0].send_signal(signal.SIGTERM)
        check(workers[0].wait(timeout=30) == 0, "the remote worker did not stop on SIGTERM")

        # A lease by hand: a bad body names its field, a retried report is applied once, a
        # conflicting one is refused, and once the lease is stale its writes change nothing.
        long_study, _, _ = server.submit(vis4_study("remote kill", 60, [2.0]))
        run_id = server.get(f"/api/studies/{long_study['id']}/runs")["items"][0]["id"]
        status, _, text = server.post("/api/worker/claim", {"worker": "by hand"})
        check(status == 200, f"claim: {status} {text[:300]!r}")
        claim = json.loads(text)
        check(claim["run_id"] == run_id and len(claim["lease_token"]) == 32 and
              claim["engine"] == "level3" and claim["attempts"] == 0 and
              claim["case"]["time"]["tau_end"] == 60, f"claim {claim}")
        check(server.post("/api/worker/claim", {"worker": "by hand"})[0] == 204, "empty queue")
        lease = claim["lease_token"]
        report = f"/api/runs/{run_id}/lease/report"

        def report_body(rows, lease_token=lease):
            return {"lease_token": lease_token, "rows": rows, "checkpoint": None,
                    "checkpoint_steps_on_disk": [], "eta_s": None}

        bad = dict(rows[1], tau="soon")
        problem = expect_problem(server, "POST", report, 422, report_body([rows[0], bad]),
                                 "rows[1].tau")
        check("rows[1].tau" in problem["detail"], f"problem {problem}")
        expect_problem(server, "POST", report, 422, dict(report_body([]), colour="red"), "colour")
        expect_problem(server, "POST", report, 400, b"{not json")
        upload = f"/api/runs/{run_id}/lease/checkpoint?step=5"
        content = b"not really HDF5"
        good = {"X-Lease-Token": lease, "X-Content-SHA256": hashlib.sha256(content).hexdigest()}
        status, _, text = server.request("PUT", upload, content,
                                         dict(good, **{"X-Content-SHA256": "0" * 64}))
        check(status == 422 and "X-Content-SHA256" in text.decode(), f"a bad SHA-256: {status}")
        status, _, text = server.request("PUT", upload, content, good)
        check(status == 201, f"upload: {status} {text[:300]!r}")
        uploaded = json.loads(text)
        check(open(uploaded["path"], "rb").read() == content, "the upload is not in place")
        misplaced = dict(report_body([]), checkpoint={
            "step": 5, "tau": 2.5, "path": "/etc/passwd", "sha256": good["X-Content-SHA256"],
            "bytes": len(content), "created_at": 0.0})
        expect_problem(server, "POST", report, 422, misplaced, "checkpoint.path")
        for _ in range(2):
            status, _, text = server.post(report, report_body(rows[:2]))
            check(status == 204, f"a (retried) report: {status} {text[:300]!r}")
        stored = server.get(f"/api/runs/{run_id}/history")["rows"]
        check(stored == rows[:2], f"a retried report is stored once: {stored}")
        other = dict(rows[1], phi_deg=rows[1]["phi_deg"] + 1.0)
        expect_problem(server, "POST", report, 422, report_body([other]), "rows[0]")
        status, _, _ = server.post(f"/api/runs/{run_id}/lease/release", {"lease_token": lease})
        check(status == 204, f"release: {status}")
        expect_problem(server, "POST", report, 409, report_body([rows[2]]))
        expect_problem(server, "POST", f"/api/runs/{run_id}/lease/heartbeat", 409,
                       {"lease_token": lease})
        expect_problem(server, "POST", f"/api/runs/{run_id}/lease/complete", 409,
                       {"lease_token": lease, "outcomes": []})
        check(server.get(f"/api/runs/{run_id}/history")["rows"] == rows[:2],
              "a stale lease's report changed the history")
        check(server.get(f"/api/runs/{run_id}")["state"] == "queued", "the stale lease's writes")

        # A remote worker killed mid-run; another, with an empty disk, resumes from the
        # checkpoint it downloads.
        workers.append(remote_worker(server, os.path.join(home, "machine-b"), "b", token))
        wait_step(server, run_id, 25)
        workers[1].kill()
        workers[1].wait()
        workers.append(remote_worker(server, os.path.join(home, "machine-c"), "c", token))
        server.wait_runs(long_study["id"], lambda rs: rs[0]["state"] == "succeeded",
                         what="the resume on another remote worker")
        run = server.get(f"/api/runs/{run_id}")
        attempts = run["attempt_log"]
        check([a["result"] for a in attempts] == ["released", "expired", "succeeded"],
              f"attempts {attempts}")
        resumed = attempts[2]["resumed_from_step"]
        check(resumed is not None and resumed >= 20, f"resumed from step {resumed}")
        check(re.search(rf"run {run_id} resumes at step {resumed}\b",
                        open(os.path.join(home, "c.log")).read()),
              "the second remote worker did not say it resumed")
        check(stored_csv(server, run_id) == reference_csv(run, "remote-killed"),
              "after a killed remote worker the history is not the uninterrupted one")
        files = sorted(os.listdir(os.path.join(server_data, "runs", str(run_id), "checkpoints")))
        check(files == ["step-00000110.h5", "step-00000120.h5"],
              f"unregistered uploads are not kept: {files}")
    finally:
        for w in workers:
            if w.poll() is None:
                w.kill()
                w.wait()
        server.stop()


def run_scenarios(tests):
    """Runs the scenarios named on the command line (all without names), each in a fresh
    directory under SCRATCH; a failure prints the tails of the scenario's logs. Exits."""
    failed = []
    for name, test in tests.items():
        if SELECTED and name not in SELECTED:
            continue
        home = os.path.join(SCRATCH, name)
        shutil.rmtree(home, ignore_errors=True)
        start = time.time()
        try:
            test(home)
            print(f"ok    {name} ({time.time() - start:.1f} s)")
        except Failure as e:
            failed.append(name)
            print(f"FAIL  {name}: {e}")
            for log in sorted(glob.glob(os.path.join(home, "*.log"))):
                print(f"--- {os.path.basename(log)}")
                print(open(log).read()[-3000:])
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    run_scenarios({"study_lifecycle": test_study_lifecycle, "worker_killed": test_worker_killed,
                   "server_killed": test_server_killed, "remote_worker": test_remote_worker})
