# SPDX-License-Identifier: MIT
"""The server's problem details (RFC 9457, application/problem+json) as a Python exception."""
import json


class ApiError(Exception):
    """A refused request: `status`, `title`, `detail`, and `errors`, the fields at fault as
    [{"path": ..., "detail": ...}], e.g. the path "method.list_of_points[1][0]" of a study
    value out of range."""

    def __init__(self, status, title, detail, errors=None):
        super().__init__(f"{status} {title}: {detail}")
        self.status = status
        self.title = title
        self.detail = detail
        self.errors = list(errors or [])

    @property
    def paths(self):
        """The JSON paths (or query parameters, headers) the server named."""
        return [e.get("path") for e in self.errors]

    @classmethod
    def from_response(cls, status, content_type, body):
        """From a response that is not a success; a body that is no problem document (a proxy's
        page, say) becomes the detail as it is."""
        if content_type.startswith("application/problem+json") or \
                content_type.startswith("application/json"):
            try:
                problem = json.loads(body)
                return cls(problem.get("status", status), problem.get("title", ""),
                           problem.get("detail", ""), problem.get("errors"))
            except ValueError:
                pass
        return cls(status, "HTTP error", body.decode("utf-8", "replace")[:500])
