#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Backups of the study database while the server runs: POST /api/admin/backup and
`rollsim-server backup`, each taken while a worker writes a tiny run's history. Every copy passes
PRAGMA integrity_check, has the live database's studies and runs, and of the run's history the
rows the live database had before the backup began, none it did not have after it ended, each
row as the live one, and the run's step at its last row (one snapshot, not a torn copy).
Refused, naming the field and leaving every file as it was: a file that exists (409, exit 1), a
name that is a path or hidden (422), a body without the name or with another member (422), a
request without the token (401), a database or a directory that does not exist.

Usage: service_backup_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import contextlib
import hashlib
import os
import sqlite3
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import service_e2e_test as e2e  # noqa: E402

check = e2e.check
TOKEN = "backup-token"


def rows(path, sql, *args):
    with contextlib.closing(sqlite3.connect(path)) as db:
        return db.execute(sql, args).fetchall()


def history(path, run_id):
    return rows(path, "SELECT * FROM history WHERE run_id = ? ORDER BY step", run_id)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def check_copy(copy, live, run_id, before, what):
    """`copy` against the live database: `before` is the run's history just before the backup."""
    after = history(live, run_id)
    check(rows(copy, "PRAGMA integrity_check") == [("ok",)], f"{what}: integrity_check fails")
    check(rows(copy, "SELECT * FROM studies") == rows(live, "SELECT * FROM studies"),
          f"{what}: the studies differ")
    runs_sql = "SELECT id, study_id, position, case_json, fingerprint FROM runs ORDER BY id"
    check(rows(copy, runs_sql) == rows(live, runs_sql), f"{what}: the runs differ")
    copied = history(copy, run_id)
    check(before == copied[:len(before)], f"{what}: {len(copied)} rows lack some of the "
          f"{len(before)} the database had before the backup")
    check(copied == after[:len(copied)], f"{what}: {len(copied)} rows are not the first of the "
          f"{len(after)} the database has after it")
    state, step = rows(copy, "SELECT state, step FROM runs WHERE id = ?", run_id)[0]
    check(state == "running" and step == copied[-1][1],
          f"{what}: the run is {state} at step {step}, its last row is step {copied[-1][1]}")
    return len(copied)


def wait_rows(server, run_id, count):
    deadline = time.time() + 120
    while server.get(f"/api/runs/{run_id}")["step"] < count:
        check(time.time() < deadline, f"run {run_id} did not reach step {count}")
        time.sleep(0.1)


def backup_command(*args):
    return subprocess.run([e2e.SERVER, "backup", *args], capture_output=True, text=True,
                          timeout=60)


def test_backup_while_running(home):
    server = e2e.Server(home, workers=1, token=TOKEN).start()
    live = os.path.join(home, "study.sqlite")
    backups = os.path.join(home, "data", "backups")
    try:
        # 800 steps: the run is still being written when the test is done with it.
        study, _, _ = server.submit(e2e.vis4_study("backup", 400, [2.0]))
        run_id = server.get(f"/api/studies/{study['id']}/runs")["items"][0]["id"]
        wait_rows(server, run_id, 10)

        before = history(live, run_id)
        status, _, body = server.post("/api/admin/backup", {"file": "first.sqlite"})
        check(status == 201, f"backup: {status} {body[:300]!r}")
        first = os.path.join(backups, "first.sqlite")
        first_rows = check_copy(first, live, run_id, before, "the endpoint's copy")

        # The command, on the same database, while the worker goes on writing.
        wait_rows(server, run_id, first_rows + 5)
        second = os.path.join(home, "second.sqlite")
        before = history(live, run_id)
        done = backup_command("--db", live, "--to", second)
        check(done.returncode == 0, f"backup command: {done.returncode} {done.stderr}")
        second_rows = check_copy(second, live, run_id, before, "the command's copy")
        check(second_rows > first_rows, f"no rows written between the backups: {second_rows}")

        kept = digest(first)
        e2e.expect_problem(server, "POST", "/api/admin/backup", 409, {"file": "first.sqlite"},
                           "file")
        for name in ["../escape.sqlite", "/tmp/escape.sqlite", "sub/x.sqlite", ".hidden", "..",
                     ""]:
            e2e.expect_problem(server, "POST", "/api/admin/backup", 422, {"file": name}, "file")
        e2e.expect_problem(server, "POST", "/api/admin/backup", 422, {}, "file")
        e2e.expect_problem(server, "POST", "/api/admin/backup", 422,
                           {"file": "x.sqlite", "to": "/tmp"}, "to")
        status, _, _ = server.request("POST", "/api/admin/backup", b'{"file": "anonymous.sqlite"}',
                                      anonymous=True)
        check(status == 401, f"a backup without the token: {status}")
        check(sorted(os.listdir(backups)) == ["first.sqlite"] and digest(first) == kept,
              f"a refused backup wrote: {sorted(os.listdir(backups))}")
        check(not os.path.exists(os.path.join(home, "data", "escape.sqlite")),
              "a backup escaped DATA/backups")

        kept = digest(second)
        refusals = [(("--db", live, "--to", second), "--to"),
                    (("--db", os.path.join(home, "none.sqlite"), "--to",
                      os.path.join(home, "third.sqlite")), "--db"),
                    (("--db", live, "--to", os.path.join(home, "none", "third.sqlite")), "--to")]
        for args, option in refusals:
            done = backup_command(*args)
            check(done.returncode != 0 and option in done.stderr,
                  f"backup {args}: {done.returncode}, the error does not name {option}: "
                  f"{done.stderr!r}")
        check(digest(second) == kept, "a refused backup changed the existing file")
        check(not os.path.exists(os.path.join(home, "none.sqlite")) and
              not os.path.exists(os.path.join(home, "third.sqlite")),
              "a refused backup made a file")
        server.post(f"/api/studies/{study['id']}/cancel")
    finally:
        server.stop()


if __name__ == "__main__":
    e2e.run_scenarios({"backup_while_running": test_backup_while_running})
