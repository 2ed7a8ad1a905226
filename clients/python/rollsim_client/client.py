# SPDX-License-Identifier: MIT
"""rollsim-server's REST API from Python: submit a study, wait for its runs, read their roll
histories and equilibrium outcomes, cancel and resume. The routes and their documents are those
of /api/openapi.json; this module only walks pages, sends the token and raises problems."""
import json
import os
import time
import urllib.error
import urllib.parse
import urllib.request

from .errors import ApiError
from .progress import Bar

ACTIVE = ("queued", "running")


def _id(thing):
    """A study or a run as its id, whether given as the document or the number."""
    return thing["id"] if isinstance(thing, dict) else int(thing)


def _query(filters, params):
    """Query pairs: the route's own filters (None left out) and case values as
    `param.<case path>[.op]`, e.g. params={"numerics.dissipation.vis4.lt": 2}."""
    pairs = {k: v for k, v in filters.items() if v is not None}
    pairs.update({"param." + path: v for path, v in (params or {}).items()})
    return {k: json.dumps(v) if isinstance(v, bool) else v for k, v in pairs.items()}


class Client:
    """A rollsim-server at `url`. The token (default: $ROLLSIM_TOKEN) goes with every request as
    `Authorization: Bearer`; a server without one needs none."""

    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=30.0):
        self.url = url.rstrip("/")
        self.token = token if token is not None else os.environ.get("ROLLSIM_TOKEN") or None
        self.timeout = timeout

    # ---- transport ---------------------------------------------------------------------------

    def request(self, method, path, query=None, body=None, headers=None):
        """The response's (status, headers, body bytes); a status of 400 or more raises ApiError."""
        url = self.url + path
        if query:
            url += "?" + urllib.parse.urlencode(query)
        headers = dict(headers or {})
        if self.token:
            headers["Authorization"] = "Bearer " + self.token
        if method == "POST" and body is None:
            body = b""  # the server wants a Content-Length on every POST
        req = urllib.request.Request(url, data=body, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as r:
                return r.status, r.headers, r.read()
        except urllib.error.HTTPError as e:
            raise ApiError.from_response(e.code, e.headers.get("Content-Type", ""), e.read()) from None

    def _json(self, method, path, query=None, body=None, headers=None):
        return json.loads(self.request(method, path, query, body, headers)[2])

    def _pages(self, path, query):
        """Every item of a paginated collection."""
        query = dict(query, page_size=1000)
        while True:
            page = self._json("GET", path, query)
            yield from page["items"]
            if not page.get("next_page_token"):
                return
            query["page_token"] = page["next_page_token"]

    # ---- studies -----------------------------------------------------------------------------

    def submit(self, study, idempotency_key=None):
        """Submits a study (a dict, or the path of a study file) and returns the study document,
        with `created` False when the key named an earlier submission of the same study (the
        server then queues nothing). A refused study raises ApiError with the paths at fault."""
        if isinstance(study, dict):
            body = json.dumps(study).encode()
        else:
            with open(study, "rb") as f:
                body = f.read()
        headers = {"Content-Type": "application/json"}
        if idempotency_key:
            headers["Idempotency-Key"] = idempotency_key
        status, _, text = self.request("POST", "/api/studies", body=body, headers=headers)
        return dict(json.loads(text), created=status == 202)

    def study(self, study):
        """The study document: counts by state, progress, the submitted document."""
        return self._json("GET", f"/api/studies/{_id(study)}")

    def studies(self):
        return list(self._pages("/api/studies", {}))

    def wait(self, study, poll=2.0, timeout=None, progress=None, on_update=None):
        """Polls until none of the study's runs is queued or running and returns its runs.
        `progress`: a bar in a terminal or notebook (None: when there is one to draw on);
        `on_update(runs)` is called after each poll. Raises TimeoutError after `timeout` s;
        the runs go on either way."""
        document = self.study(study)
        bar = Bar(progress)
        deadline = None if timeout is None else time.monotonic() + timeout
        try:
            while True:
                runs = self.runs(study=document)
                bar.show(document, runs)
                if on_update:
                    on_update(runs)
                if not any(r["state"] in ACTIVE for r in runs):
                    return runs
                if deadline is not None and time.monotonic() > deadline:
                    raise TimeoutError(f"study {document['id']} still has runs after {timeout} s")
                time.sleep(poll)
        finally:
            bar.close()

    def cancel(self, study):
        """Cancels the study's unfinished runs; returns how many."""
        return self._json("POST", f"/api/studies/{_id(study)}/cancel")["cancelled_runs"]

    def resume(self, study):
        """Re-queues the study's cancelled runs (they resume from their checkpoints)."""
        return self._json("POST", f"/api/studies/{_id(study)}/resume")["requeued_runs"]

    # ---- runs and results --------------------------------------------------------------------

    def runs(self, study=None, state=None, outcome=None, branch=None, params=None):
        """Runs, of one study or across studies, filtered by state, outcome, branch and case
        values (`params={"numerics.dissipation.vis4.lt": 2}`)."""
        query = _query({"state": state, "outcome": outcome, "branch": branch}, params)
        if study is not None:
            return list(self._pages(f"/api/studies/{_id(study)}/runs", query))
        return list(self._pages("/api/runs", query))

    def run(self, run):
        """One run: state, progress, its resolved case, attempts."""
        return self._json("GET", f"/api/runs/{_id(run)}")

    def cancel_run(self, run):
        return self._json("POST", f"/api/runs/{_id(run)}/cancel")

    def history(self, run, after_step=None, frame=None):
        """The run's roll history, one row per physical step (tau, phi_deg, Cl, ...): a pandas
        DataFrame when pandas is installed (or `frame` is True), else a list of dicts."""
        query = {} if after_step is None else {"after_step": after_step}
        rows = self._json("GET", f"/api/runs/{_id(run)}/history", query)["rows"]
        if frame is False:
            return rows
        try:
            import pandas
        except ImportError:
            if frame:
                raise
            return rows
        return pandas.DataFrame(rows)

    def history_csv(self, run):
        """The run's roll history as history.csv's bytes (the layout `rollsim run` writes)."""
        return self.request("GET", f"/api/runs/{_id(run)}/history", {"format": "csv"})[2]

    def outcomes(self, run=None, kind=None, classification=None, branch=None, study=None,
                 state=None, params=None):
        """Equilibrium outcomes (one per hold of the schedule and one of kind `end` per run): of
        one run, or across studies filtered like `outcomes(kind="end", branch="port-burst",
        params={"numerics.dissipation.vis4.lt": 2})`."""
        if run is not None:
            if any(v is not None for v in (kind, classification, branch, study, state, params)):
                raise ValueError("a run's outcomes take no filters")
            return self._json("GET", f"/api/runs/{_id(run)}/outcomes")["outcomes"]
        query = _query({"kind": kind, "classification": classification, "branch": branch,
                        "study_id": None if study is None else _id(study), "state": state},
                       params)
        return list(self._pages("/api/outcomes", query))
