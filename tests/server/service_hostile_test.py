#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The study service against requests made to break it, sent as raw bytes (no client library
would send them): invalid UTF-8 in a query, a header or a body, JSON nested 100,000 deep, bogus
Content-Length headers, a NUL in a page path, filters that are not numbers, the bearer scheme in
lower case. Each gets its 4xx at once, nothing is stored, and the server lives on. Then the
files a study may name (a stored run's steady solution by its id), the start-up checks of the token, the loopback bind and the executor's
settings, and slow clients holding connections. Same harness and arguments as
service_e2e_test.py.

Usage: service_hostile_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import hashlib
import json
import os
import re
import select
import socket
import sqlite3
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import service_e2e_test as e2e  # noqa: E402
from service_robustness_test import stored_counts  # noqa: E402

check = e2e.check
TOKEN = "s3cret"


def raw_request(server, head, body=b""):
    """Sends `head` (the request line and headers, without the blank line) and `body` as they
    are; returns (status, problem or None, seconds to the answer)."""
    host, port = server.url[len("http://"):].split(":")
    start = time.time()
    with socket.create_connection((host, int(port)), timeout=10) as s:
        s.sendall(head + b"\r\nHost: test\r\nConnection: close\r\n\r\n" + body)
        answer = b""
        while True:
            try:
                chunk = s.recv(65536)
            except ConnectionResetError:
                break
            if not chunk:
                break
            answer += chunk
    elapsed = time.time() - start
    top, _, content = answer.partition(b"\r\n\r\n")
    check(top.startswith(b"HTTP/1.1 "), f"{head[:80]!r}: no HTTP answer: {answer[:200]!r}")
    status = int(top.split()[1])
    problem = json.loads(content) if b"application/problem+json" in top else None
    return status, problem, elapsed


def test_malformed_requests(home):
    server = e2e.Server(home, workers=0, token=TOKEN).start()
    auth = f"Authorization: Bearer {TOKEN}".encode()
    deep = b"[" * 100_000 + b"]" * 100_000
    try:
        # (what, request head, body, status, the error path named or None)
        cases = [
            ("invalid UTF-8 in a query value", b"GET /api/runs?state=%FF HTTP/1.1", b"", 400,
             "state"),
            ("invalid UTF-8 in a query name", b"GET /api/runs?%C0%AF=1 HTTP/1.1", b"", 400,
             "query"),
            ("invalid UTF-8 in a header", b"GET /api/health HTTP/1.1\r\nX-Note: caf\xe9", b"",
             400, "X-Note"),
            ("invalid UTF-8 in a body", b"POST /api/studies HTTP/1.1\r\n" + auth +
             b"\r\nContent-Length: 13", b'{"name": "\xff"}', 400, "body"),
            ("a study nested 100,000 deep", b"POST /api/studies HTTP/1.1\r\n" + auth +
             b"\r\nContent-Length: %d" % len(deep), deep, 422, ""),
            ("a claim nested 100,000 deep", b"POST /api/worker/claim HTTP/1.1\r\n" + auth +
             b"\r\nContent-Length: %d" % len(deep), deep, 400, ""),
            ("an ordered filter on text",
             b"GET /api/runs?param.numerics.dissipation.vis4.lt=abc HTTP/1.1", b"", 400,
             "param.numerics.dissipation.vis4.lt"),
            ("an ordered filter on NaN",
             b"GET /api/outcomes?param.numerics.dissipation.vis4.ge=NaN HTTP/1.1", b"", 400,
             "param.numerics.dissipation.vis4.ge"),
            ("a filter beyond the doubles",
             b"GET /api/runs?param.numerics.dissipation.vis4.gt=1e999 HTTP/1.1", b"", 400,
             "param.numerics.dissipation.vis4.gt"),
            ("NUL in a page path", b"GET /index.html%00.js HTTP/1.1", b"", 400, "path"),
            ("NUL in an API path", b"GET /api/health%00 HTTP/1.1", b"", 400, "path"),
            ("a Content-Length beyond 64 bits",
             b"GET /api/health HTTP/1.1\r\nContent-Length: 123456789012345678901234567890",
             b"", 413, None),
            ("a Content-Length beyond every limit",
             b"POST /api/studies HTTP/1.1\r\nContent-Length: 1000000000000", b"", 413, None),
            ("a negative Content-Length", b"GET /api/health HTTP/1.1\r\nContent-Length: -1",
             b"", 400, "Content-Length"),
            ("two differing Content-Lengths", b"POST /api/studies HTTP/1.1\r\n" + auth +
             b"\r\nContent-Length: 2\r\nContent-Length: 3", b"{}", 400, "Content-Length"),
            ("Content-Length with chunks", b"POST /api/studies HTTP/1.1\r\n" + auth +
             b"\r\nContent-Length: 7\r\nTransfer-Encoding: chunked", b"2\r\n{}\r\n0\r\n\r\n", 400,
             "Content-Length"),
        ]
        for what, head, body, status, error_path in cases:
            before = stored_counts(server)
            got, problem, elapsed = raw_request(server, head, body)
            check(server.process.poll() is None, f"{what}: the server ended")
            check(got == status, f"{what}: {got}, expected {status}: {problem}")
            check(elapsed < 2.0, f"{what}: answered after {elapsed:.1f} s")
            check(problem and problem["status"] == status and problem["detail"],
                  f"{what}: not problem details: {problem}")
            if error_path is not None:
                paths = [e["path"] for e in problem.get("errors", [])]
                check(error_path in paths, f"{what}: errors {paths} do not name {error_path}")
            check(stored_counts(server) == before, f"{what}: something was stored")

        # The scheme is case-insensitive; the token is not.
        study = json.dumps(e2e.vis4_study("lower", 3, [2.0])).encode()
        for scheme, status in [(b"bearer", 202), (b"BEARER", 200), (b"Bearer", 200),
                               (b"bearer  ", 200), (b"Basic", 401)]:
            head = (b"POST /api/studies HTTP/1.1\r\nAuthorization: " + scheme + b" " +
                    TOKEN.encode() + b"\r\nIdempotency-Key: lower\r\nContent-Length: %d" %
                    len(study))
            got, problem, _ = raw_request(server, head, study)
            check(got == status, f"scheme {scheme!r}: {got}, expected {status}: {problem}")
        got, problem, _ = raw_request(
            server, b"POST /api/studies HTTP/1.1\r\nAuthorization: bearer S3CRET\r\n"
            b"Content-Length: %d" % len(study), study)
        check(got == 401, f"a token in another case: {got}")
        check(server.get("/api/health")["status"] == "ok", "the server does not answer")
    finally:
        server.stop()


def test_named_files(home):
    """A study over REST names no file of the server, by any path; a run whose file cannot be
    read fails as an input error, spending no retries."""
    server = e2e.Server(home, workers=0).start()
    try:
        study = e2e.vis4_study("restart", 3, [2.0])
        for path in ["/etc/passwd", "../../study.sqlite"]:
            study["case"]["steady"]["restart"] = path
            before = stored_counts(server)
            e2e.expect_problem(server, "POST", "/api/studies", 422, study, "case.steady.restart")
            check(stored_counts(server) == before, f"restart {path}: something was stored")

        # A run whose file cannot be read (as one stored before the rule would name): the case
        # and its fingerprint changed in the database, then one local worker.
        del study["case"]["steady"]["restart"]
        created, _, _ = server.submit(study)
        run = server.get(f"/api/runs?study_id={created['id']}")["items"][0]
        case = server.get(f"/api/runs/{run['id']}")["case"]
        check(run_fingerprint(case) == run["fingerprint"],
              "run_fingerprint here is not case_json.cpp's (model version, or dump)")
        case["steady"]["restart"] = os.path.join(home, "server.log")
        with sqlite3.connect(os.path.join(home, "study.sqlite")) as db:
            db.execute("UPDATE runs SET case_json = ?, fingerprint = ? WHERE id = ?",
                       (json.dumps(case), run_fingerprint(case), run["id"]))
        subprocess.run([e2e.WORKER, "--db", os.path.join(home, "study.sqlite"), "--data",
                        os.path.join(home, "data"), "--exit-when-idle"], check=True, timeout=60,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        run = server.get(f"/api/runs/{run['id']}")
        check(run["state"] == "failed", f"the run is {run['state']}, not failed")
        check(len(run["attempt_log"]) == 1, f"retries spent: {run['attempt_log']}")
        check("input: steady.restart: " in (run["error"] or ""), f"the reason: {run['error']}")

        # A case stored under looser ranges than today's is still shown as it was stored.
        case["time"]["dtau"] = 1e-9
        with sqlite3.connect(os.path.join(home, "study.sqlite")) as db:
            db.execute("UPDATE runs SET case_json = ? WHERE id = ?", (json.dumps(case), run["id"]))
        shown = server.get(f"/api/runs/{run['id']}")
        check(shown["case"]["time"]["dtau"] == 1e-9, f"the stored case: {shown['case']['time']}")
        problem = e2e.expect_problem(server, "POST", f"/api/runs/{run['id']}/classify", 409)
        check("time.dtau" in problem["detail"], f"the reason: {problem['detail']}")
    finally:
        server.stop()


def run_workers_until_idle(home, *remote):
    """One worker until the queue is empty: on the server's disk (--db), or with `remote` as
    (url, data directory) through the REST API as on another machine."""
    if remote:
        where = ["--server", remote[0], "--data", remote[1]]
    else:
        where = ["--db", os.path.join(home, "study.sqlite"), "--data", os.path.join(home, "data")]
    subprocess.run([e2e.WORKER, *where, "--exit-when-idle", "--poll=0.2"], check=True,
                   timeout=120, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))


def test_restart_from_stored_run(home):
    """A study starts from a stored run's steady solution by the run's id: the server resolves it
    in its data directory and records the file's SHA-256 in the run's case, and the history is
    that of rollsim run with steady.restart set to the file, from a local worker and from a remote
    one. A run that cannot be started from is a 422 naming case.steady.restart_from, storing
    nothing; a file changed since fails the run as an input error, spending no retries."""
    server = e2e.Server(home, workers=0).start()
    try:
        source = server.submit(e2e.vis4_study("source", 3, [2.0]))[0]
        run_workers_until_idle(home)
        src = server.get(f"/api/studies/{source['id']}/runs")["items"][0]
        check(src["state"] == "succeeded", f"the source run is {src['state']}")
        steady_file = os.path.join(home, "data", "runs", str(src["id"]), "steady.h5")
        with open(steady_file, "rb") as f:
            content = f.read()
        sha = hashlib.sha256(content).hexdigest()
        status, _, body = server.request("GET", f"/api/runs/{src['id']}/steady/file")
        check(status == 200 and body == content, f"the steady solution's download: {status}")

        def from_run(name, run_id, vis4=2.0, **more):
            study = e2e.vis4_study(name, 3, [vis4])
            study["case"]["steady"]["restart_from"] = {"run": run_id, **more}
            return study

        queued = server.submit(e2e.vis4_study("queued", 4, [2.0]))[0]
        queued_run = server.get(f"/api/studies/{queued['id']}/runs")["items"][0]["id"]
        e2e.expect_problem(server, "GET", f"/api/runs/{queued_run}/steady/file", 404)
        other_grid = from_run("other grid", src["id"])
        other_grid["case"]["grid"]["preset"] = "coarse"
        with_path = from_run("with path", src["id"])
        with_path["case"]["steady"]["restart"] = steady_file
        for study, path, detail in [
                (from_run("unknown", 999), "case.steady.restart_from", "run 999 is not a stored"),
                (from_run("queued", queued_run), "case.steady.restart_from",
                 f"run {queued_run} has not succeeded: it is queued"),
                (other_grid, "case.steady.restart_from", f"run {src['id']} is on another grid"),
                (from_run("malformed", "1"), "case.steady.restart_from.run", "expected an integer"),
                (from_run("a file", src["id"], file="/etc/passwd"),
                 "case.steady.restart_from.file", "unknown key"),
                (from_run("pinned", src["id"], sha256="0" * 64),
                 "case.steady.restart_from.sha256", "is not that of"),
                (with_path, "case.steady.restart", "give steady.restart_from or")]:
            before = stored_counts(server)
            problem = e2e.expect_problem(server, "POST", "/api/studies", 422, study, path)
            details = [e["detail"] for e in problem["errors"] if e["path"] == path]
            check(any(d.startswith(detail) for d in details), f"{path}: {details}")
            check(stored_counts(server) == before, f"{study['name']}: something was stored")

        restarted = server.submit(from_run("restarted", src["id"], sha256=sha))[0]
        run_workers_until_idle(home)  # the restarted study's run (and the queued one)
        remote = server.submit(from_run("remote", src["id"], vis4=1.75))[0]
        remote_data = os.path.join(home, "remote-data")
        run_workers_until_idle(home, server.url, remote_data)
        for study, name in [(restarted, "restarted"), (remote, "remote")]:
            run = server.get(f"/api/studies/{study['id']}/runs")["items"][0]
            full = server.get(f"/api/runs/{run['id']}")
            check(full["state"] == "succeeded", f"{name}: {full['state']} {full['error']}")
            steady = full["case"]["steady"]
            check(steady["restart_from"] == {"run": src["id"], "sha256": sha},
                  f"{name}: the case records {steady['restart_from']}")
            check(os.path.samefile(steady["restart"], steady_file),
                  f"{name}: resolved to {steady['restart']}")
            # As a command-line user starts it: the file by its path.
            cli = json.loads(json.dumps(full["case"]))
            cli["steady"]["restart_from"] = None
            cli["steady"]["restart"] = steady_file
            stored = e2e.stored_csv(server, run["id"])
            check(stored == e2e.reference_csv({"case": cli}, name),
                  f"{name}: the history is not rollsim run's with steady.restart")
            if name == "restarted":
                check(stored != e2e.stored_csv(server, src["id"]),
                      "the restarted run's history is the source's: the restart changed nothing")
        check(os.path.exists(os.path.join(remote_data, "runs", str(run["id"]), "restart.h5")),
              "the remote worker did not download the steady solution")
        status, _, _ = server.request("GET", f"/api/runs/{run['id']}/steady/file")
        check(status == 200, f"the remote worker's steady solution was not stored: {status}")

        # The file changed after its study was submitted: the run fails with the reason, at once.
        corrupt = server.submit(from_run("corrupt", src["id"], vis4=1.5))[0]
        with open(steady_file, "r+b") as f:
            f.seek(len(content) // 2)
            f.write(bytes([content[len(content) // 2] ^ 0xFF]))
        e2e.expect_problem(server, "POST", "/api/studies", 422,
                           from_run("changed", src["id"], vis4=1.25), "case.steady.restart_from")
        run_workers_until_idle(home)
        run = server.get(f"/api/studies/{corrupt['id']}/runs")["items"][0]
        run = server.get(f"/api/runs/{run['id']}")
        check(run["state"] == "failed", f"the run is {run['state']}, not failed")
        check(len(run["attempt_log"]) == 1, f"retries spent: {run['attempt_log']}")
        check("input: steady.restart: " in (run["error"] or "") and "SHA-256" in run["error"],
              f"the reason: {run['error']}")
    finally:
        server.stop()


def run_fingerprint(case):
    """case_json.cpp's run_fingerprint of a resolved level-3 case."""
    case = json.loads(json.dumps(case))
    for key in ["name", "output", "database"]:
        del case[key]
    del case["time"]["tau_end"]
    for key in ["database", "table", "table_branch", "hysteresis_tolerance"]:
        del case["model"][key]
    text = "rollsim-level3/1\n" + json.dumps(case, sort_keys=True, separators=(",", ":"),
                                              ensure_ascii=False)
    return hashlib.sha256(text.encode()).hexdigest()


def start_server(home, *args):
    """rollsim-server with `args`; (process, url or None when it ended instead)."""
    os.makedirs(home, exist_ok=True)
    process = subprocess.Popen(
        [e2e.SERVER, "--db", os.path.join(home, "study.sqlite"), "--data",
         os.path.join(home, "data"), "--port", "0", *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for line in process.stdout:
        match = re.search(r"listening on (http://[0-9.]+:[0-9]+)/", line)
        if match:
            return process, match.group(1)
    process.wait(timeout=10)
    return process, None


def test_startup_checks(home):
    env_token = os.environ.pop("ROLLSIM_TOKEN", None)
    try:
        for args in [("--token", " "), ("--token", "\t"), ("--bind", "0.0.0.0", "--token", " ")]:
            process, url = start_server(home, *args)
            if url:
                process.terminate()
                process.wait(timeout=30)
            check(url is None and process.returncode != 0, f"{args}: the server started")
            error = process.stderr.read()
            check("--token" in error, f"{args}: the refusal does not name --token: {error!r}")
        # The executor's settings, each refusal naming its option.
        for args, named in [(("--executor", "pbs"), "--executor"),
                            (("--executor", "slurm"), "--token"),
                            (("--executor", "slurm", "--token", "t", "--workers", "2"),
                             "--workers"),
                            (("--executor", "slurm", "--token", "t", "--slurm-max-jobs", "0"),
                             "--slurm-max-jobs")]:
            process, url = start_server(home, *args)
            if url:
                process.terminate()
                process.wait(timeout=30)
            check(url is None and named in process.stderr.read(),
                  f"{args}: not refused naming {named}")
        process, url = start_server(home, "--bind", "0.0.0.0")
        check(url is None and "--bind" in process.stderr.read(),
              "a public bind without a token was not refused")
        # The connection bounds and time-outs, each refused by name.
        for flag, value in [("--max-connections", "16"), ("--max-connections", "5000"),
                            ("--max-connections-per-client", "0"),
                            ("--max-connections-per-client", "129"), ("--header-timeout", "0"),
                            ("--read-timeout", "nan"), ("--read-timeout", "1e9")]:
            process, url = start_server(home, flag, value)
            if url:
                process.terminate()
                process.wait(timeout=30)
            check(url is None and flag + ":" in process.stderr.read(),
                  f"{flag} {value} was not refused by name")
        # Any address of 127.0.0.0/8 is loopback.
        process, url = start_server(home, "--bind", "127.0.0.2")
        try:
            check(url and url.startswith("http://127.0.0.2:"), "127.0.0.2 was refused")
            with socket.create_connection(("127.0.0.2", int(url.rsplit(":", 1)[1])), 10) as s:
                s.sendall(b"GET /api/health HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n")
                check(s.recv(100).startswith(b"HTTP/1.1 200"), "no answer on 127.0.0.2")
        finally:
            if url:
                process.terminate()
                process.wait(timeout=30)
    finally:
        if env_token is not None:
            os.environ["ROLLSIM_TOKEN"] = env_token


class SlowClients:
    """Connections that send a request's head a byte every half second, all driven by one
    thread; each records the first bytes the server sent and when it closed the connection."""
    HEAD = b"GET /api/health HTTP/1.1\r\nHost: slow\r\nX-Pad: " + b"x" * 200

    def __init__(self, port):
        self.port = port
        self.lock = threading.Lock()
        self.connections = []
        self.stopping = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def open(self, source):
        s = socket.socket()
        s.bind((source, 0))
        s.connect(("127.0.0.1", self.port))
        s.setblocking(False)
        c = {"socket": s, "source": source, "opened": time.time(), "sent": 0, "answer": b"",
             "closed": None}
        with self.lock:
            self.connections.append(c)
        return c

    def live(self):
        with self.lock:
            return [c for c in self.connections if c["closed"] is None]

    def run(self):
        next_byte = time.time()
        while not self.stopping:
            live = self.live()
            if not live:
                time.sleep(0.05)
                continue
            readable, _, _ = select.select([c["socket"] for c in live], [], [], 0.05)
            for c in live:
                if c["socket"] in readable:
                    try:
                        data = c["socket"].recv(4096)
                    except OSError:
                        data = b""
                    c["answer"] += data
                    if not data:
                        c["closed"] = time.time()
            if time.time() >= next_byte:
                next_byte += 0.5
                for c in self.live():
                    try:
                        c["socket"].send(self.HEAD[c["sent"] % len(self.HEAD):][:1])
                        c["sent"] += 1
                    except BlockingIOError:
                        pass
                    except OSError:
                        c["closed"] = c["closed"] or time.time()

    def stop(self):
        self.stopping = True
        self.thread.join(timeout=10)
        for c in self.connections:
            c["socket"].close()


def timed_get(port, path, source="127.0.0.1"):
    """GET `path` from `source`: (status, seconds to the whole answer, answer)."""
    start = time.time()
    with socket.socket() as s:
        s.settimeout(10)
        s.bind((source, 0))
        s.connect(("127.0.0.1", port))
        s.sendall(b"GET " + path.encode() + b" HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n")
        answer = b""
        while chunk := s.recv(65536):
            answer += chunk
    check(answer.startswith(b"HTTP/1.1 "), f"GET {path} from {source}: {answer[:100]!r}")
    return int(answer.split()[1]), time.time() - start, answer


def status_of(c):
    return int(c["answer"].split()[1]) if c["answer"].startswith(b"HTTP/1.1 ") else None


def wait_for(predicate, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise e2e.Failure(f"timed out waiting for {what}")


def test_slow_clients(home):
    """64 slow clients from 8 addresses hold connections while /api/health and the page answer
    within a second each; one address beyond --max-connections-per-client gets 429s, the server
    beyond --max-connections 503s, at once; the head's time-out closes every slow connection
    with a 408, and then everyone is served again. The bounds are the defaults."""
    per_client, total, timeout = 32, 128, 10.0
    try:
        socket.socket().bind(("127.0.0.2", 0))
    except OSError as e:
        raise e2e.Failure(f"127.0.0.2 cannot be a source address here: {e}")
    process, url = start_server(home, "--header-timeout", str(timeout))
    check(url, "the server did not start")
    port = int(url.rsplit(":", 1)[1])
    slow = SlowClients(port)
    try:
        held = [slow.open(f"127.0.0.{2 + k % 8}") for k in range(64)]
        time.sleep(1.0)
        latencies = {"/api/health": [], "/": []}
        for _ in range(20):
            for path, seconds in latencies.items():
                status, elapsed, _ = timed_get(port, path)
                check(status == 200, f"GET {path} beside 64 slow clients: {status}")
                seconds.append(elapsed)
        for path, seconds in latencies.items():
            print(f"GET {path} beside 64 slow clients: max {max(seconds):.3f} s, "
                  f"median {sorted(seconds)[10]:.3f} s")
            check(max(seconds) < 1.0, f"GET {path}: {max(seconds):.2f} s beside 64 slow clients")
        check(len(slow.live()) == 64, "a slow client was closed before its time-out")

        # One address: the connections beyond its bound are answered 429 at once.
        started = time.time()
        crowd = [slow.open("127.0.0.10") for _ in range(per_client + 4)]
        wait_for(lambda: sum(c["closed"] is not None for c in crowd) >= 4, 3,
                 "the connections beyond the per-client bound to be refused")
        refused = [c for c in crowd if c["closed"] is not None]
        check(len(refused) == 4 and all(status_of(c) == 429 for c in refused),
              f"beyond the per-client bound: {[(status_of(c), c['answer'][:60]) for c in refused]}")
        problem = json.loads(refused[0]["answer"].partition(b"\r\n\r\n")[2])
        check(problem["status"] == 429 and "--max-connections-per-client" in problem["detail"],
              f"the 429 does not say why: {problem}")
        check(time.time() - started < 2.0, "the refusals took long")
        status, _, _ = timed_get(port, "/api/health", "127.0.0.10")
        check(status == 429, f"a request from the crowded address: {status}")
        status, elapsed, _ = timed_get(port, "/api/health")
        check(status == 200 and elapsed < 1.0, f"another address meanwhile: {status}, {elapsed:.2f} s")
        held += [c for c in crowd if c not in refused]

        # The whole server: 96 connections held, 32 more fill it, then everyone gets 503s.
        held += [slow.open("127.0.0.11") for _ in range(total - len(held))]
        time.sleep(0.5)
        beyond = [slow.open("127.0.0.12") for _ in range(2)]
        wait_for(lambda: all(c["closed"] is not None for c in beyond), 3,
                 "the connections beyond the server's bound to be refused")
        check(all(status_of(c) == 503 for c in beyond), f"beyond the bound: {beyond[0]['answer']!r}")
        status, _, answer = timed_get(port, "/api/health")
        check(status == 503 and b"--max-connections" in answer, f"a full server: {answer[:300]!r}")
        check(len(slow.live()) == total, f"{len(slow.live())} slow connections held, not {total}")

        # The head's time-out ends every slow connection with a 408.
        wait_for(lambda: not slow.live(), timeout + 5, "the slow connections to be closed")
        for c in held:
            after = c["closed"] - c["opened"]
            check(timeout - 0.5 < after < timeout + 3, f"a slow connection closed after {after:.1f} s")
            check(status_of(c) == 408, f"a slow connection got {c['answer'][:100]!r}")
        for source in ["127.0.0.1", "127.0.0.10", "127.0.0.12"]:
            status, elapsed, _ = timed_get(port, "/api/health", source)
            check(status == 200 and elapsed < 1.0, f"from {source} after: {status}, {elapsed:.2f} s")
        check(process.poll() is None, "the server ended")
    finally:
        slow.stop()
        process.terminate()
        process.wait(timeout=30)


if __name__ == "__main__":
    e2e.run_scenarios({"malformed_requests": test_malformed_requests,
                       "named_files": test_named_files,
                       "restart_from_stored_run": test_restart_from_stored_run,
                       "startup_checks": test_startup_checks,
                       "slow_clients": test_slow_clients})
