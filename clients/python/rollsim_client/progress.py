# SPDX-License-Identifier: MIT
"""A study's progress as one line that rewrites itself: in a Jupyter notebook through IPython's
display handles, in a terminal with a carriage return; elsewhere (a log file) nothing, so that
logs do not fill with bars."""
import sys

WIDTH = 30


def line(study, runs):
    """`name [#####.....]  42%  1 running, 1 queued, 3 succeeded, 7 min left`."""
    done = sum(r["progress"] for r in runs) / len(runs) if runs else 0.0
    filled = int(round(done * WIDTH))
    counts = {}
    for r in runs:
        counts[r["state"]] = counts.get(r["state"], 0) + 1
    states = ", ".join(f"{n} {state}" for state, n in sorted(counts.items()))
    # Runs share the workers, so the study ends with its slowest run, not the sum of all.
    left = max((r["eta_s"] or 0.0 for r in runs if r["state"] == "running"), default=0.0)
    eta = f", {left / 60:.1f} min left" if left else ""
    return (f"study {study['id']} {study['name']} [{'#' * filled}{'.' * (WIDTH - filled)}] "
            f"{100 * done:3.0f}%  {states}{eta}")


def _notebook_handle():
    """A display handle when running in a Jupyter kernel, else None."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return None
    shell = ipython.get_ipython()
    if shell is None or type(shell).__name__ != "ZMQInteractiveShell":
        return None
    from IPython.display import Pretty, display
    handle = display(Pretty(""), display_id=True)
    return lambda text: handle.update(Pretty(text))


class Bar:
    """Shows `line(study, runs)` where it can; `enabled` None chooses by where it runs."""

    def __init__(self, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        self.update_notebook = _notebook_handle() if enabled is not False else None
        terminal = self.stream.isatty() if enabled is None else bool(enabled)
        self.terminal = self.update_notebook is None and terminal
        self.width = 0

    def show(self, study, runs):
        text = line(study, runs)
        if self.update_notebook:
            self.update_notebook(text)
        elif self.terminal:
            # Pads over the end of a longer previous line.
            self.stream.write("\r" + text.ljust(self.width))
            self.stream.flush()
            self.width = len(text)

    def close(self):
        if self.terminal and self.width:
            self.stream.write("\n")
            self.stream.flush()
