#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The study service against what goes wrong: a table of bad requests (each the right 4xx with
problem details, nothing stored, never a 5xx), a damaged newest checkpoint (the previous
generation is used and the history is still the uninterrupted one), and concurrent submissions
and claims by several workers (no run ever runs twice at once). Same harness and arguments as
service_e2e_test.py.

Usage: service_robustness_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import concurrent.futures
import json
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import service_e2e_test as e2e  # noqa: E402

check = e2e.check


def stored_counts(server):
    """What the database holds that a refused request must not change."""
    studies = server.get("/api/studies?page_size=1000")["items"]
    runs = server.get("/api/runs?page_size=1000")["items"]
    events = server.get("/api/events?limit=1000")["events"]
    return len(studies), len(runs), len(events)


def test_bad_inputs(home):
    os.environ["ROLLSIM_TOKEN"] = "s3cret"
    try:
        server = e2e.Server(home, workers=0).start()
    finally:
        del os.environ["ROLLSIM_TOKEN"]
    auth = {"Authorization": "Bearer s3cret"}
    try:
        good = e2e.vis4_study("good", 30, [2.0])
        status, _, body = server.request("POST", "/api/studies", good, auth)
        check(status == 202, f"a good study with the token: {status} {body[:200]!r}")
        study_id = json.loads(body)["id"]

        def study(mutate):
            s = json.loads(json.dumps(good))
            mutate(s)
            return s

        def set_at(path, value):
            def mutate(s):
                node = s
                for key in path[:-1]:
                    node = node.setdefault(key, {})
                node[path[-1]] = value
            return mutate

        def drop(path):
            def mutate(s):
                node = s
                for key in path[:-1]:
                    node = node[key]
                del node[path[-1]]
            return mutate

        # (what, method, path, body, headers, status, the error path named or None)
        cases = [
            ("malformed JSON", "POST", "/api/studies", b'{"name": ', auth, 422, ""),
            ("not an object", "POST", "/api/studies", b"[1, 2]", auth, 422, None),
            ("empty body", "POST", "/api/studies", b"", auth, 422, None),
            ("unknown top-level key", "POST", "/api/studies",
             study(set_at(["colour"], "red")), auth, 422, "colour"),
            ("unknown case key", "POST", "/api/studies",
             study(set_at(["case", "numerics", "vis4"], 2)), auth, 422, "case.numerics.vis4"),
            ("unknown method key", "POST", "/api/studies",
             study(set_at(["method", "points"], [])), auth, 422, "method.points"),
            ("missing name", "POST", "/api/studies", study(drop(["name"])), auth, 422, "name"),
            ("missing case", "POST", "/api/studies", study(drop(["case"])), auth, 422, "case"),
            ("name of the wrong type", "POST", "/api/studies", study(set_at(["name"], 5)), auth,
             422, "name"),
            ("mach of the wrong type", "POST", "/api/studies",
             study(set_at(["case", "flow", "mach"], "fast")), auth, 422, "case.flow.mach"),
            ("integer given 2.5", "POST", "/api/studies",
             study(set_at(["case", "output", "checkpoint_every"], 2.5)), auth, 422,
             "case.output.checkpoint_every"),
            ("vis4 below 0", "POST", "/api/studies",
             study(set_at(["method", "list_of_points"], [[-1.0]])), auth, 422,
             "method.list_of_points[0][0]"),
            ("mach out of range", "POST", "/api/studies",
             study(set_at(["case", "flow", "mach"], 7.0)), auth, 422, "case.flow.mach"),
            ("tau_end beyond its range", "POST", "/api/studies",
             study(set_at(["case", "time", "tau_end"], 1e300)), auth, 422, "case.time.tau_end"),
            ("dtau below its range", "POST", "/api/studies",
             study(set_at(["case", "time", "dtau"], 1e-300)), auth, 422, "case.time.dtau"),
            ("too many physical steps", "POST", "/api/studies",
             study(set_at(["case", "time"], {"dtau": 0.001, "tau_end": 1e5})), auth, 422,
             "case.time.tau_end"),
            ("unknown scheme", "POST", "/api/studies",
             study(set_at(["case", "numerics", "scheme"], "osher")), auth, 422,
             "case.numerics.scheme"),
            ("unknown variable path", "POST", "/api/studies",
             study(set_at(["method", "variables"], [{"path": "numerics.vis9"}])), auth, 422,
             "method.variables[0].path"),
            ("unknown method type", "POST", "/api/studies",
             study(set_at(["method", "type"], "random")), auth, 422, "method.type"),
            ("unknown engine", "POST", "/api/studies",
             study(set_at(["case", "model", "engine"], "level9")), auth, 422, "case.model.engine"),
            ("database not stored", "POST", "/api/studies",
             study(set_at(["case", "model"], {"engine": "level2", "database": 77})), auth, 422,
             "case.model.database"),
            ("empty design", "POST", "/api/studies",
             study(set_at(["method", "list_of_points"], [])), auth, 422,
             "method.list_of_points"),
            ("point of the wrong length", "POST", "/api/studies",
             study(set_at(["method", "list_of_points"], [[2.0, 1.0]])), auth, 422,
             "method.list_of_points[0]"),
            ("negative partitions", "POST", "/api/studies",
             study(set_at(["method"], {"type": "multidim", "partitions": [-1], "variables": [
                 {"path": "numerics.dissipation.vis4", "lower_bound": 1.5,
                  "upper_bound": 2.0}]})), auth, 422, "method.partitions[0]"),
            ("huge body", "POST", "/api/studies", b'{"name": "' + b"x" * (2 << 20) + b'"}',
             auth, 413, None),
            ("no token", "POST", "/api/studies", good, {}, 401, None),
            ("wrong token", "POST", "/api/studies", good, {"Authorization": "Bearer guess"}, 401,
             None),
            ("wrong token on cancel", "POST", f"/api/studies/{study_id}/cancel", b"",
             {"Authorization": "Basic czNjcmV0"}, 401, None),
            ("idempotency key too long", "POST", "/api/studies", good,
             dict(auth, **{"Idempotency-Key": "k" * 201}), 400, "Idempotency-Key"),
            ("idempotency key reused for another study", "POST", "/api/studies",
             study(set_at(["name"], "other")), dict(auth, **{"Idempotency-Key": "k"}), None,
             None),
            ("... refused the second time", "POST", "/api/studies",
             study(set_at(["name"], "another")), dict(auth, **{"Idempotency-Key": "k"}), 409,
             None),
            ("run id not a number", "GET", "/api/runs/abc", None, {}, 404, None),
            ("run id too large", "GET", "/api/runs/99999999999999999999999", None, {}, 404, None),
            ("no such study", "GET", "/api/studies/4242", None, {}, 404, None),
            ("no such run's history", "GET", "/api/runs/4242/history", None, {}, 404, None),
            ("no such route", "GET", "/api/nothing", None, {}, 404, None),
            ("unknown query parameter", "GET", "/api/runs?colour=red", None, {}, 400, "colour"),
            ("unknown state", "GET", "/api/runs?state=asleep", None, {}, 400, "state"),
            ("page size 0", "GET", "/api/studies?page_size=0", None, {}, 400, "page_size"),
            ("page token not a number", "GET", "/api/runs?page_token=xyz", None, {}, 400,
             "page_token"),
            ("bad filter operator", "GET", "/api/runs?param.numerics.dissipation.vis4.like=2",
             None, {}, 400, None),
            ("bad filter path", "GET", "/api/runs?param.numerics..vis4=2", None, {}, 400, None),
            ("bad history format", "GET", "/api/runs/1/history?format=xml", None, {}, 400,
             "format"),
            ("bad Last-Event-ID", "GET", "/api/events/stream", None, {"Last-Event-ID": "soon"},
             400, "Last-Event-ID"),
            ("re-queue a run that is not dead", "POST", "/api/runs/1/requeue", b"", auth, 409,
             None),
            ("classify a run without history", "POST", "/api/runs/1/classify", b"", auth, 409,
             None),
        ]
        check(len([c for c in cases if c[5] is not None]) >= 25, "the table has 25 bad inputs")
        for what, method, path, body, headers, status, error_path in cases:
            before = stored_counts(server)
            got, got_headers, text = server.request(method, path, body, headers)
            check(got < 500, f"{what}: {got} {text[:300]!r}")
            if status is None:  # a step that sets up the next case
                continue
            check(got == status, f"{what}: {method} {path} gave {got}, expected {status}: "
                                 f"{text[:300]!r}")
            check(got_headers.get("Content-Type", "").startswith("application/problem+json"),
                  f"{what}: not problem details: {got_headers}")
            problem = json.loads(text)
            check(problem.get("status") == status and problem.get("title") and
                  problem.get("detail"), f"{what}: incomplete problem {problem}")
            if error_path:
                paths = [e["path"] for e in problem.get("errors", [])]
                check(error_path in paths, f"{what}: errors {paths} do not name {error_path}")
            check(stored_counts(server) == before, f"{what}: something was stored")
            for value in got_headers.values():
                check("asleep" not in value and "colour" not in value,
                      f"{what}: user input in a response header")
    finally:
        server.stop()


def test_corrupt_checkpoint(home):
    server = e2e.Server(home, workers=1).start()
    try:
        study, _, _ = server.submit(e2e.vis4_study("corrupt", 100, [2.0]))
        run_id = server.get(f"/api/studies/{study['id']}/runs")["items"][0]["id"]
        running = e2e.wait_step(server, run_id, 45)
        os.kill(int(running["worker"].rsplit(":", 1)[1]), signal.SIGKILL)
        checkpoints = server.get(f"/api/runs/{run_id}/checkpoints")["checkpoints"]
        newest, older = checkpoints[0], checkpoints[1]
        # Damage the newest in the middle (its flow data) before the lease (3 s) expires.
        with open(newest["path"], "r+b") as f:
            f.seek(newest["bytes"] // 2)
            f.write(b"\xff" * 64)
        server.wait_runs(study["id"], lambda rs: rs[0]["state"] == "succeeded", what="resume")
        run = server.get(f"/api/runs/{run_id}")
        resumed = run["attempt_log"][1]["resumed_from_step"]
        check(resumed == older["step"],
              f"resumed from step {resumed}, expected the older generation {older['step']}")
        check(e2e.stored_csv(server, run_id) == e2e.reference_csv(run, "corrupt"),
              "after a damaged checkpoint the history is not the uninterrupted one")
        log = open(os.path.join(home, "data", "logs", "worker-0.log")).read()
        check("does not have its registered SHA-256" in log, "the damage was not reported")
    finally:
        server.stop()


def test_concurrency(home):
    server = e2e.Server(home, workers=4).start()
    try:
        studies = [e2e.vis4_study(f"c{n}", 10, [2.0, 1.9]) for n in range(8)]

        def submit(n):
            # Studies 0 and 1 are submitted twice each, at once, under one key.
            key = f"same-{n % 2}" if n < 4 else None
            return server.submit(studies[n % 2 if n < 4 else n], key=key)[0]["id"]

        with concurrent.futures.ThreadPoolExecutor(8) as pool:
            ids = list(pool.map(submit, range(8)))
        check(ids[0] == ids[2] and ids[1] == ids[3], f"concurrent retries made duplicates {ids}")
        check(len(set(ids)) == 6, f"six distinct studies expected: {ids}")
        runs = server.get("/api/runs?page_size=1000")["items"]
        check(len(runs) == 12, f"{len(runs)} runs, expected 12")
        deadline = time.time() + 300
        while time.time() < deadline:
            runs = server.get("/api/runs?page_size=1000")["items"]
            if all(r["state"] == "succeeded" for r in runs):
                break
            time.sleep(0.2)
        check(all(r["state"] == "succeeded" for r in runs), "not every run succeeded")
        for r in runs:
            attempts = server.get(f"/api/runs/{r['id']}")["attempt_log"]
            check([a["result"] for a in attempts] == ["succeeded"],
                  f"run {r['id']} ran more than once: {attempts}")
            rows = server.get(f"/api/runs/{r['id']}/history")["rows"]
            check([h["step"] for h in rows] == list(range(21)), f"run {r['id']} history")
        workers = {server.get(f"/api/runs/{r['id']}")["attempt_log"][0]["worker"] for r in runs}
        check(len(workers) >= 2, f"the runs were not shared among the workers: {workers}")
    finally:
        server.stop()


if __name__ == "__main__":
    e2e.run_scenarios({"bad_inputs": test_bad_inputs, "corrupt_checkpoint": test_corrupt_checkpoint,
                       "concurrency": test_concurrency})
