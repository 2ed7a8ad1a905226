#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The level-2 engines through the service: a database study on the tiny grid (steady sweeps up
and down, the roll damping), its database stored and queried by id, then a comparison study of
level 3, level 2 and level 2 with hysteresis on the same schedule whose level-2 cases get the
database's table by naming its id. Every level-2 history must be byte-identical to `rollsim run`
of its stored case. A database run also goes through workers on "another machine": one killed
mid-run, the next resuming from the checkpoint it downloads and uploading the database file.

Usage: service_models_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import csv
import hashlib
import json
import os
import subprocess

import service_e2e_test as e2e
from service_e2e_test import Server, check

# A small database: 3 roll angles, 2 deflections, both sweeps, a short forced oscillation.
DATABASE_CASE = {
    "name": "tiny database", "grid": {"preset": "tiny"},
    "steady": {"max_cycles": 60, "residual_drop": 3.0},
    "time": {"dtau": 0.5, "inner_max_cycles": 4},
    "model": {"engine": "database"},
    "database": {"phi_min_deg": -10, "phi_max_deg": 10, "phi_step_deg": 10, "delta_deg": [0, 5],
                 "damping_amplitude_deg": 4, "damping_reduced_frequency": 0.4,
                 "damping_periods": 2},
    "output": {"progress_every": 10}}


def run_database_study(server, name):
    study, _, _ = server.submit({"name": name, "description": "tiny sweeps",
                                 "case": DATABASE_CASE})
    runs = server.wait_runs(study["id"], lambda rs: rs[0]["state"] in ("succeeded", "failed",
                                                                        "dead"),
                            timeout=300, what="the database run")
    run = server.get(f"/api/runs/{runs[0]['id']}")
    check(run["state"] == "succeeded", f"database run: {run['state']} {run['error']}")
    check(run["engine"] == "database" and run["step"] == run["steps_total"] == 13,
          f"13 items (12 points and the damping): {run['step']}/{run['steps_total']}")
    points = server.get(f"/api/runs/{run['id']}/points")["points"]
    check([p["item"] for p in points] == list(range(1, 13)), f"points {points}")
    check([(p["sweep"], p["delta_deg"], p["phi_deg"]) for p in points[:6]] ==
          [("up", 0, -10), ("up", 0, 0), ("up", 0, 10), ("down", 0, 10), ("down", 0, 0),
           ("down", 0, -10)], "the sweeps' order")
    databases = [d for d in server.get("/api/databases")["databases"] if d["run_id"] == run["id"]]
    check(len(databases) == 1, f"one database of run {run['id']}: {databases}")
    return run, points, server.get(f"/api/databases/{databases[0]['id']}")


def check_database(server, database, points):
    table = database["table"]
    check(table["phi_deg"] == [-10, 0, 10], f"table angles {table['phi_deg']}")
    check(database["damping"]["clp"] < 0 and database["damping"]["r_squared"] > 0.9,
          f"roll damping {database['damping']}")
    check(table["clp"] == database["damping"]["clp"], "the table carries C_lp")
    # Mirror symmetry at neutral elevons: up at phi is down at -phi, to the convergence of the
    # points (3 orders here; the two sweeps start from different solutions).
    cl = {(p["sweep"], p["delta_deg"], p["phi_deg"]): p["Cl"] for p in points}
    for phi in (-10, 0, 10):
        a, b = cl[("up", 0, phi)], cl[("down", 0, -phi)]
        check(abs(a + b) <= 0.02 * abs(a) + 1e-4, f"C_l({phi}) {a} vs -C_l({-phi}) {b}")
    check(cl[("up", 0, 10)] < 0 < cl[("up", 0, -10)], "rolled, the wing is pushed back")
    check(table["up"]["cl"] == [cl[("up", 0, p)] for p in (-10, 0, 10)], "table = points at 0")
    # Each point keeps the four breakdown criteria per side (null: not met over the wing).
    keys = {f"breakdown_{side}_{c}" for side in ("port", "starboard")
            for c in ("x", "deceleration_x", "total_pressure_x", "helicity_x")}
    check(all(keys <= p.keys() for p in points), f"the breakdown criteria of {points[0]}")
    check(database["points"] == points, "the database's points are the run's")
    with open(database["path"], "rb") as f:
        check(hashlib.sha256(f.read()).hexdigest() == database["sha256"], "database file SHA")
    equilibria = server.get(f"/api/databases/{database['id']}/equilibria?delta_deg=0")
    check({e["branch"] for e in equilibria["equilibria"]} <= {"up", "down", "outward"},
          f"equilibria {equilibria}")


def test_models(home):
    server = Server(home, workers=1).start()
    try:
        e2e.expect_problem(server, "GET", "/api/databases/1", 404)
        run, points, database = run_database_study(server, "database")
        check_database(server, database, points)
        e2e.expect_problem(server, "GET", f"/api/databases/{database['id']}/equilibria?delta_deg=20",
                           400, error_path="delta_deg")

        # Three engines on one schedule; the level-2 cases name the database.
        case = e2e.tiny_case(30)
        case["model"] = {"engine": "level3", "database": database["id"]}
        study, _, _ = server.submit({
            "name": "models", "description": "level 3 against the table models", "case": case,
            "method": {"type": "list", "variables": [{"path": "model.engine", "values": [
                "level3", "level2", "level2-hysteresis"]}],
                "list_of_points": [["level3"], ["level2"], ["level2-hysteresis"]]}})
        check(study["engine"] == "level3, level2, level2-hysteresis", f"engines {study['engine']}")
        runs = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                timeout=300, what="the three engines")
        taus = None
        for r in runs:
            full = server.get(f"/api/runs/{r['id']}")
            check(full["case"]["model"]["table"] == database["table"],
                  f"run {r['id']} does not carry the database's table")
            history = server.get(f"/api/runs/{r['id']}/history")["rows"]
            check(len(history) == 61, f"run {r['id']}: {len(history)} rows")
            tau = [h["tau"] for h in history]
            check(taus is None or tau == taus, "the same time grid for every engine")
            taus = tau
            outcomes = server.get(f"/api/runs/{r['id']}/outcomes")["outcomes"]
            check(outcomes and outcomes[-1]["kind"] == "end", f"run {r['id']} outcomes")
            if full["engine"] != "level3":
                check(e2e.stored_csv(server, r["id"]) == e2e.reference_csv(full, f"m-{r['id']}"),
                      f"run {r['id']}: the stored level-2 history is not rollsim run's")
                check(history[-1]["phi_deg"] > 0, "the +5 deg elevon rolls it starboard-up")
    finally:
        server.stop()


def test_database_remote(home):
    """A remote worker killed mid-database; another, with an empty disk, resumes from the
    checkpoint it downloads, and the database is the one `rollsim database` builds unstopped."""
    token = "models-test-token"
    server = Server(home, workers=0, token=token).start()
    workers = []
    case = dict(DATABASE_CASE, database=dict(DATABASE_CASE["database"], phi_min_deg=-20,
                                             phi_max_deg=20))
    try:
        study, _, _ = server.submit({"name": "remote database", "description": "killed",
                                     "case": case})
        run_id = server.get(f"/api/studies/{study['id']}/runs")["items"][0]["id"]
        workers.append(e2e.remote_worker(server, os.path.join(home, "machine-b"), "b", token))
        e2e.wait_step(server, run_id, 4)
        workers[0].kill()
        workers[0].wait()
        workers.append(e2e.remote_worker(server, os.path.join(home, "machine-c"), "c", token))
        server.wait_runs(study["id"], lambda rs: rs[0]["state"] == "succeeded", timeout=300,
                         what="the resumed database run")
        run = server.get(f"/api/runs/{run_id}")
        check([a["result"] for a in run["attempt_log"]] == ["expired", "succeeded"],
              f"attempts {run['attempt_log']}")
        check(run["attempt_log"][1]["resumed_from_step"] >= 4, "resumed from a checkpoint")
        points = server.get(f"/api/runs/{run_id}/points")["points"]
        check([p["item"] for p in points] == list(range(1, 21)), f"points {points}")
        database = [d for d in server.get("/api/databases")["databases"]
                    if d["run_id"] == run_id][0]
        database = server.get(f"/api/databases/{database['id']}")
        server_data = os.path.realpath(os.path.join(home, "data"))
        check(os.path.realpath(database["path"]).startswith(server_data),
              f"the database file {database['path']} is not on the server's disk")

        reference = os.path.join(home, "reference")
        os.makedirs(reference)
        with open(os.path.join(reference, "case.json"), "w") as f:
            json.dump(run["case"], f)
        subprocess.run([e2e.ROLLSIM, "database", os.path.join(reference, "case.json"), "--out",
                        os.path.join(reference, "out")], check=True, stdout=subprocess.DEVNULL,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
        with open(os.path.join(reference, "out", "table.json")) as f:
            check(json.load(f) == database["table"],
                  "the resumed database's table is not that of an unstopped build")
        # The points' breakdown criteria, through the checkpoint and the uploads, too.
        with open(os.path.join(reference, "out", "points.csv")) as f:
            rows = list(csv.DictReader(f))
        for side in ("port", "starboard"):
            for c in ("reversed_flow_x", "deceleration_x", "total_pressure_x", "helicity_x"):
                key = f"breakdown_{side}_x" if c == "reversed_flow_x" else f"breakdown_{side}_{c}"
                expected = [float(r[f"{side}_{c}"]) if r[f"{side}_{c}"] else None for r in rows]
                check([p[key] for p in points] == expected,
                      f"{key} of the resumed build is not that of an unstopped build")
    finally:
        for w in workers:
            if w.poll() is None:
                w.kill()
                w.wait()
        server.stop()


if __name__ == "__main__":
    e2e.run_scenarios({"models": test_models, "database_remote": test_database_remote})
