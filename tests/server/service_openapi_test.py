#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The server's /api/openapi.json against the OpenAPI 3.1 specification: it validates with the
official JSON schema of the OpenAPI Initiative (openapi/oas-3.1-schema.json, the schema of
https://spec.openapis.org/oas/3.1/schema/2021-05-20, Apache-2.0, vendored because nothing may be
downloaded at test time), and the same validator refuses documents broken the ways hand-written
documents break, so that a pass means something. Then a live tiny study on a server with a token:
each main route's answers (its JSON, CSV and problem details, 401 included) validate against the
schema that the document declares for their status and media type, the document's component
schemas resolved. Last, after every other service test (a ctest fixture), declared_statuses:
every (method, path, status) that those tests met (service_e2e_test.py records them) matches an
operation of the document that declares the status. Same harness and arguments as
service_e2e_test.py.

Usage: service_openapi_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import json
import os
import re
import sys

import jsonschema

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import service_e2e_test as e2e  # noqa: E402

check = e2e.check
SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "openapi", "oas-3.1-schema.json")


def errors(validator, document):
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message[:200]}"
            for e in validator.iter_errors(document)]


def broken(document, path, change):
    """A copy of `document` with `change` applied to the object at `path`."""
    copy = json.loads(json.dumps(document))
    target = copy
    for key in path:
        target = target[key]
    change(target)
    return copy


def test_openapi_document(home):
    server = e2e.Server(home, workers=0).start()
    try:
        document = server.get("/api/openapi.json")
        validator = jsonschema.Draft202012Validator(json.load(open(SCHEMA)))
        found = errors(validator, document)
        check(not found, f"the document is not OpenAPI 3.1: {found[:5]}")

        health = ["paths", "/api/health", "get"]
        mistakes = {
            "a response without its description":
                (health + ["responses", "200"], lambda o: o.pop("description")),
            "a parameter in the body (OpenAPI 2)":
                (health, lambda o: o.update(parameters=[{"name": "x", "in": "body",
                                                         "schema": {}}])),
            "a status code that is not one": (health + ["responses"],
                                              lambda o: o.update({"2000": o["200"]})),
            "a path that does not start with /": (["paths"],
                                                  lambda o: o.update({"api": o["/api/health"]})),
            "an optional path parameter":
                (["paths", "/api/runs/{id}", "get", "parameters", 0],
                 lambda o: o.update(required=False)),
        }
        for what, (path, change) in mistakes.items():
            check(errors(validator, broken(document, path, change)),
                  f"the validator takes {what}")
    finally:
        server.stop()


def declared(operation, status):
    """The response that `operation` declares for `status`, exact or as NXX, or None."""
    responses = operation["responses"]
    return responses.get(str(status)) or responses.get(f"{str(status)[0]}XX")


def check_answer(document, method, template, answer):
    """`answer` (status, headers, body) to `method template` is declared, and its body is of the
    declared schema for its media type."""
    status, headers, body = answer
    what = f"{method} {template} -> {status}"
    operation = document["paths"][template][method.lower()]
    response = declared(operation, status)
    check(response, f"{what}: the status is not declared")
    content = response.get("content")
    if not content:
        check(not body, f"{what}: a body where the document declares none: {body[:200]!r}")
        return
    media = headers.get("Content-Type", "").split(";")[0].strip()
    check(media in content, f"{what}: {media} is not declared ({list(content)})")
    if media == "text/csv":
        check(body.decode().splitlines()[0].startswith("tau,phi_deg,"), f"{what}: not history.csv")
        return
    # The document's components as the root, so that its references resolve.
    schema = {"components": document["components"], "allOf": [content[media]["schema"]]}
    found = errors(jsonschema.Draft202012Validator(schema), json.loads(body))
    check(not found, f"{what}: the body is not of the declared schema: {found[:5]}")


def test_live_responses(home):
    token = "schema-token"
    server = e2e.Server(home, workers=1, token=token).start()
    try:
        document = server.get("/api/openapi.json")

        def answer(method, template, concrete=None, body=None, anonymous=False):
            got = server.request(method, concrete or template, body, anonymous=anonymous)
            check_answer(document, method, template, got)
            return got

        status, _, text = answer("POST", "/api/studies", body=e2e.vis4_study("schemas", 3, [2.0]))
        check(status == 202, f"submission: {status} {text[:300]!r}")
        study = json.loads(text)
        runs = server.wait_runs(study["id"], lambda rs: rs[0]["state"] == "succeeded",
                                what="the tiny run")
        run = runs[0]["id"]
        concrete = {"{id}": str(run), "{step}": "6"}
        for template in ["/api/health", "/api/bundled-studies", "/api/studies",
                         "/api/studies/{id}", "/api/studies/{id}/runs", "/api/runs",
                         "/api/runs/{id}", "/api/runs/{id}/history", "/api/runs/{id}/checkpoints",
                         "/api/runs/{id}/outcomes", "/api/runs/{id}/snapshots",
                         "/api/runs/{id}/surface-cp", "/api/runs/{id}/points", "/api/outcomes",
                         "/api/events", "/api/databases", "/api/worker/settings"]:
            path = re.sub(r"\{[a-z_]+\}", lambda m: concrete[m.group(0)], template)
            status, _, text = answer("GET", template, path)
            check(status == 200, f"GET {path}: {status} {text[:300]!r}")
        answer("GET", "/api/runs/{id}/history", f"/api/runs/{run}/history?format=csv")
        answer("GET", "/api/runs", "/api/runs?state=succeeded&branch=symmetric&page_size=1000&"
               "param.numerics.dissipation.vis4.ge=1")
        answer("GET", "/api/outcomes", "/api/outcomes?kind=end&classification=settled")
        answer("POST", "/api/runs/{id}/classify", f"/api/runs/{run}/classify", b"")
        # Refusals: problem details of the declared status.
        for method, template, path, body, status in [
                ("GET", "/api/runs/{id}", "/api/runs/999", None, 404),
                ("GET", "/api/runs", "/api/runs?state=sleeping", None, 400),
                ("GET", "/api/runs", "/api/runs?page_size=1001", None, 400),
                ("POST", "/api/runs/{id}/cancel", f"/api/runs/{run}/cancel", b"", 409),
                ("POST", "/api/studies", None, {"name": "bad", "case": {"x": 1}}, 422),
                ("POST", "/api/worker/claim", None, b"[", 400)]:
            got = answer(method, template, path, body)
            check(got[0] == status, f"{method} {path or template}: {got[0]}, expected {status}")
        got = answer("POST", "/api/studies/{id}/cancel", f"/api/studies/{study['id']}/cancel",
                     b"", anonymous=True)
        check(got[0] == 401, f"a write without the token: {got[0]}")
        # Security as the server applies it: writes need the token, reads are public.
        for template, operations in document["paths"].items():
            for method, operation in operations.items():
                needs = operation["security"] == [{"bearer": []}]
                check(needs == (method != "get" or template.startswith("/api/worker/") or
                                template.endswith("/file")),
                      f"{method} {template}: security {operation['security']}")
    finally:
        server.stop()


def template_pattern(template):
    """The paths of an OpenAPI path template, as the server matches them (ids are digits)."""
    return re.compile(re.sub(r"\\\{[a-z_]+\\\}", r"\\d+", re.escape(template)) + "$")


def test_declared_statuses(home):
    """Every answer that the other service tests recorded for a documented operation has a
    status that the operation declares. The document is this build's, of a server with a token
    (the 401s are declared then)."""
    server = e2e.Server(home, workers=0, token="any").start()
    try:
        document = server.get("/api/openapi.json")
    finally:
        server.stop()
    routes = [(template_pattern(t), t, operations) for t, operations in document["paths"].items()]
    build = os.path.getmtime(e2e.SERVER)
    seen = set()
    with open(e2e.REQUEST_LOG) as log:
        for line in log:
            entry = json.loads(line)
            if entry["server"] == build:
                seen.add((entry["method"], entry["path"], entry["status"]))
    missing = set()
    covered = set()
    for method, path, status in seen:
        for pattern, template, operations in routes:
            if pattern.match(path) and method.lower() in operations:
                covered.add((method, template, status))
                if not declared(operations[method.lower()], status):
                    missing.add((method, template, status))
    print(f"{len(seen)} distinct answers recorded, {len(covered)} (method, route, status)")
    check(len(covered) >= 50, f"too few answers recorded ({len(covered)}): run the service tests")
    check(not missing, f"statuses the document does not declare: {sorted(missing)}")


if __name__ == "__main__":
    e2e.run_scenarios({"openapi_document": test_openapi_document,
                       "live_responses": test_live_responses,
                       "declared_statuses": test_declared_statuses})
