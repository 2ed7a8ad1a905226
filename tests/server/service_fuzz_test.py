#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The study service under generated requests (hypothesis, derandomized so that every run sends
the same ones): every operation of /api/openapi.json with path parameters, query values and
bodies drawn from what breaks servers (huge and negative numbers, text that is not UTF-8,
random bytes, JSON of any shape), and valid studies with one value replaced, deleted or added.
Whatever is sent, the server answers within its time bound with a status below 500, every error
is problem details with that status, a refused study stores nothing, every run of an accepted
one has a case that schema/case.schema.json takes and at most a million steps, and the server is
alive at the end. Same harness and arguments as service_e2e_test.py.

Usage: service_fuzz_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import collections
import http.client
import json
import os
import re
import sys
import time
import urllib.parse

import jsonschema

# hypothesis keeps its files (here only the character tables) in the scratch directory.
os.environ.setdefault("HYPOTHESIS_STORAGE_DIRECTORY", os.path.join(sys.argv[4], ".hypothesis"))
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import service_e2e_test as e2e  # noqa: E402
from service_robustness_test import stored_counts  # noqa: E402

check = e2e.check
TOKEN = "s3cret"
EXAMPLES = 1000
ANSWER_SECONDS = 5.0
MAX_STEPS = 1_000_000
CASE_SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "schema",
                           "case.schema.json")

# Values that have broken servers: bounds of the integer types, non-numbers, separators.
NASTY_TEXT = ["", "0", "-1", "1e999", "NaN", "-0", "9223372036854775808", "18446744073709551616",
              "0x10", "1.5", " 1", "%", "%FF", "%00", "..", "../../etc/passwd", "a,b", "[]", "{}",
              "null", "true", "\u00e9", "\ud7ff\ue000", "\u202e"]
path_ids = st.one_of(st.integers(min_value=-2, max_value=5),
                     st.sampled_from(["0", "-1", "9223372036854775807", "9223372036854775808",
                                      "1e3", "abc", "%FF", "%00", "1%2F2", "..", ""]))
raw_text = st.one_of(st.sampled_from(NASTY_TEXT), st.text(max_size=40),
                     st.binary(max_size=24).map(lambda b: urllib.parse.quote_from_bytes(b)))
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(min_value=-2**70, max_value=2**70),
              st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=20)),
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(st.text(max_size=10), inner, max_size=4)),
    max_leaves=12)


def quoted(text):
    """`text` percent-encoded unless it already is (the raw_text bytes are)."""
    return text if re.fullmatch(r"(%[0-9A-F]{2})*", text) else urllib.parse.quote(text, safe="")


def leaf_paths(value, prefix=()):
    """Every key path of a JSON value, objects and arrays included."""
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from leaf_paths(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from leaf_paths(item, prefix + (index,))


def mutated(study, path, action, value):
    """`study` with the value at `path` replaced, deleted, or given an unknown sibling key."""
    study = json.loads(json.dumps(study))
    if not path:
        return value
    parent = study
    for key in path[:-1]:
        parent = parent[key]
    if action == "replace":
        parent[path[-1]] = value
    elif action == "delete":
        del parent[path[-1]]
    elif isinstance(parent, dict):
        parent["unknown_" + str(path[-1])] = value
    else:
        parent.append(value)
    return study


def study_bodies():
    valid = e2e.vis4_study("fuzz", 3, [2.0, 1.5])
    paths = list(leaf_paths(valid))
    structured = st.builds(lambda path, action, value: json.dumps(mutated(valid, path, action,
                                                                          value)).encode(),
                           st.sampled_from(paths), st.sampled_from(["replace", "delete", "add"]),
                           json_values)
    # JSON's forbidden numbers, which a lenient parser takes.
    numbers = st.builds(lambda text: json.dumps(valid).replace('"dtau": 0.5', '"dtau": ' + text)
                        .encode(), st.sampled_from(["NaN", "Infinity", "-Infinity", "1e999",
                                                    "0.5e-400", "5e-1", "0x1"]))
    return st.one_of(structured, numbers)


def resolved(document, schema):
    """`schema` with a $ref into the document's components followed."""
    while "$ref" in schema:
        schema = document["components"]["schemas"][schema["$ref"].rsplit("/", 1)[1]]
    return schema


def typed_values(document, schema):
    """Query values that the parameter's schema takes, as text: enum members, integers and
    numbers in its bounds (and one step beyond them), digits for a pattern of digits."""
    schema = resolved(document, schema)
    if "enum" in schema:
        return st.sampled_from(schema["enum"])
    if schema.get("type") == "integer":
        low = schema.get("minimum", -1000)
        high = schema.get("maximum", low + 1000)
        return st.one_of(st.integers(min_value=low, max_value=high),
                         st.sampled_from([low - 1, high + 1])).map(str)
    if schema.get("type") == "number":
        low = schema.get("minimum", -1e6)
        high = schema.get("maximum", 1e6)
        return st.floats(min_value=low, max_value=high).map(repr)
    if schema.get("pattern", "").startswith("^[0-9]"):
        return st.integers(min_value=0, max_value=100).map(str)
    return raw_text


def operations(document):
    """(method, path template, parameters, whether it takes a body) of every operation, each
    query parameter with the strategy of its typed values."""
    ops = []
    for template, items in document["paths"].items():
        for method, operation in items.items():
            if template == "/api/events/stream":
                continue  # a stream never ends; its parameters are /api/events'
            parameters = [dict(p, values=typed_values(document, p["schema"]))
                          for p in operation.get("parameters", [])]
            ops.append((method.upper(), template, parameters,
                        "requestBody" in operation or method in ("post", "put")))
    return ops


@st.composite
def requests(draw, ops, study_body):
    # A third of the requests submit a study, where most of the validation is.
    submit = next(op for op in ops if op[:2] == ("POST", "/api/studies"))
    method, template, parameters, has_body = draw(
        st.one_of(st.just(submit), st.sampled_from(ops), st.sampled_from(ops)))
    target = template
    query = []
    for parameter in parameters:
        if parameter["in"] == "path":
            target = target.replace("{" + parameter["name"] + "}", quoted(str(draw(path_ids))))
        elif parameter["in"] == "query" and draw(st.booleans()):
            name = parameter["name"]
            if parameter.get("explode"):
                # The family param.<case path>[.op], one object parameter in the document.
                name = "param." + draw(st.sampled_from(["numerics.dissipation.vis4",
                                                        "schedule.bump_amplitude", "", "x.y"]))
                name += draw(st.sampled_from(["", ".lt", ".ge", ".in", ".zz"]))
            # Two thirds of the values are of the parameter's type, so that requests also get
            # past the parameter checks.
            value = draw(st.one_of(parameter["values"], parameter["values"], raw_text))
            query.append(quoted(name) + "=" + quoted(value))
    if query:
        target += "?" + "&".join(query)
    body = b""
    if has_body:
        if template == "/api/studies" and method == "POST":
            body = draw(st.one_of(study_body, st.binary(max_size=64)))
        else:
            body = draw(st.one_of(st.binary(max_size=64),
                                  json_values.map(lambda v: json.dumps(v).encode())))
    anonymous = draw(st.integers(min_value=0, max_value=9)) == 0
    return method, target, body, anonymous


def send(server, method, target, body, anonymous):
    """(status, headers, body bytes, seconds); the target is sent as it is."""
    host, port = server.url[len("http://"):].split(":")
    headers = {"Content-Type": "application/json"}
    if not anonymous:
        headers["Authorization"] = f"Bearer {TOKEN}"
    connection = http.client.HTTPConnection(host, int(port), timeout=2 * ANSWER_SECONDS)
    start = time.time()
    try:
        connection.putrequest(method, target, skip_accept_encoding=True)
        for name, value in headers.items():
            connection.putheader(name, value)
        connection.putheader("Content-Length", str(len(body)))
        connection.endheaders(body)
        answer = connection.getresponse()
        content = answer.read()
        e2e.record(method, target, answer.status)
        return answer.status, dict(answer.headers), content, time.time() - start
    finally:
        connection.close()


def check_runs_valid(server, study_id, what):
    """Every run of an accepted study has a case that the schema takes and a step count within
    the stated bound."""
    validator = jsonschema.Draft202012Validator(json.load(open(CASE_SCHEMA)))
    runs = server.get(f"/api/studies/{study_id}/runs?page_size=1000")["items"]
    check(runs, f"{what}: accepted with no runs")
    for run in runs[:20]:
        case = server.get(f"/api/runs/{run['id']}")["case"]
        errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}"
                  for e in validator.iter_errors(case)]
        check(not errors, f"{what}: run {run['id']}'s case is not valid: {errors[:3]}")
        steps = round(case["time"]["tau_end"] / case["time"]["dtau"])
        check(1 <= steps <= MAX_STEPS, f"{what}: run {run['id']} has {steps} steps")


def test_fuzz_requests(home):
    server = e2e.Server(home, workers=0, token=TOKEN).start()
    statuses = collections.Counter()
    submitted = collections.Counter()
    try:
        document = server.get("/api/openapi.json")
        ops = operations(document)
        check(len(ops) > 20, f"the document lists {len(ops)} operations")

        @settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
                  suppress_health_check=list(HealthCheck))
        @given(requests(ops, study_bodies()))
        def answers_every_request(request):
            method, target, body, anonymous = request
            what = f"{method} {target[:120]} ({len(body)} bytes{', anonymous' if anonymous else ''})"
            submits = (method, target) == ("POST", "/api/studies")
            before = stored_counts(server) if submits else None
            status, headers, content, elapsed = send(server, method, target, body, anonymous)
            statuses[status] += 1
            if submits:
                submitted["accepted" if status < 300 else "refused"] += 1
            check(server.process.poll() is None, f"{what}: the server ended")
            check(status < 500, f"{what}: {status} {content[:300]!r}")
            check(elapsed < ANSWER_SECONDS, f"{what}: answered after {elapsed:.1f} s")
            if status >= 400 and status != 405:
                check("application/problem+json" in headers.get("Content-Type", ""),
                      f"{what}: {status} as {headers.get('Content-Type')}")
                problem = json.loads(content)
                check(problem.get("status") == status and problem.get("title"),
                      f"{what}: problem details {problem}")
            if before is not None:
                if status >= 400:
                    check(stored_counts(server)[0] == before[0], f"{what}: refused ({status}) "
                          "but stored")
                elif status in (200, 202):
                    check_runs_valid(server, json.loads(content)["id"], what)

        answers_every_request()
        print("statuses:", dict(sorted(statuses.items())), "studies:", dict(submitted))
        # The generator reaches both sides of the validation, or the test proves little.
        check(submitted["accepted"] >= 10 and submitted["refused"] >= 10,
              f"studies accepted and refused: {dict(submitted)}")
        check(statuses[200] >= EXAMPLES // 20, f"too few requests answered: {dict(statuses)}")
        check(server.get("/api/health")["status"] == "ok", "the server does not answer")
    finally:
        server.stop()


if __name__ == "__main__":
    e2e.run_scenarios({"fuzz_requests": test_fuzz_requests})
