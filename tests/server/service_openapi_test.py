#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The server's /api/openapi.json against the OpenAPI 3.1 specification: it validates with the
official JSON schema of the OpenAPI Initiative (openapi/oas-3.1-schema.json, the schema of
https://spec.openapis.org/oas/3.1/schema/2021-05-20, Apache-2.0, vendored because nothing may be
downloaded at test time), and the same validator refuses documents broken the ways hand-written
documents break, so that a pass means something. Same harness and arguments as
service_e2e_test.py.

Usage: service_openapi_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import json
import os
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


if __name__ == "__main__":
    e2e.run_scenarios({"openapi_document": test_openapi_document})
