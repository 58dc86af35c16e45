"""Runs the runout binary with `--progress json` (through QProcess, with
an argument list) and turns its JSON lines into the Processing dialog's
progress bar and log."""

import json
import shlex
import time

from qgis.core import QgsProcessingException
from qgis.PyQt.QtCore import QProcess

from . import binary

# Milliseconds between looks at the process, the dialog's Cancel and the
# lines runout wrote.
TICK_MS = 50


def label(event):
    pid, name = event.get("path_id", ""), event.get("name", "")
    return f"path {pid} ({name})" if name and name != pid else f"path {pid}"


def run(args, feedback):
    """Runs `args` (a runout command with --progress json). Returns (exit
    code, end event or None, stdout). Cancel in the dialog closes runout's
    standard input (it runs with --cancel-on-stdin-close), which ends it as
    Ctrl+C does on every system, Windows included, where QProcess has no
    signal to send a console program: runout removes its partial folder,
    --out keeps the previous run, and QgsProcessingException says so."""
    args = list(args) + ["--cancel-on-stdin-close"]
    feedback.pushCommandInfo(" ".join(shlex.quote(a) for a in args))
    proc = QProcess()
    proc.setProgram(args[0])
    proc.setArguments(args[1:])
    proc.start()
    if not proc.waitForStarted(30000):
        raise QgsProcessingException(
            f"cannot start {binary.describe(args[0])}: {proc.errorString()}"
        )
    return _follow(proc, args[0], feedback)


# Seconds a cancelled runout has to remove its partial folder and end
# before it is killed (its next run then removes what it left).
STOP_GRACE_S = 30


def _stop(proc):
    """Asks runout to stop: its standard input closed."""
    proc.closeWriteChannel()


class _Lines:
    """Bytes as they come, handed on a whole line at a time."""

    def __init__(self):
        self.pending = b""

    def feed(self, data):
        self.pending += data
        *lines, self.pending = self.pending.split(b"\n")
        return [line.decode("utf-8", "replace") for line in lines]

    def rest(self):
        last, self.pending = self.pending, b""
        return [last.decode("utf-8", "replace")] if last else []


def _follow(proc, exe, feedback):
    lines, stdout, stopped = _Lines(), b"", None
    state = {"end": None, "error": None}
    while True:
        running = not proc.waitForFinished(TICK_MS)
        running = running and proc.state() != QProcess.NotRunning
        stdout += bytes(proc.readAllStandardOutput())
        for line in lines.feed(bytes(proc.readAllStandardError())):
            _event(line, feedback, state)
        if running and stopped is None and feedback.isCanceled():
            stopped = time.monotonic()
            _stop(proc)
        elif running and stopped and time.monotonic() - stopped > STOP_GRACE_S:
            proc.kill()
        if not running:
            break
    for line in lines.rest():
        _event(line, feedback, state)
    stdout = stdout.decode("utf-8", "replace")
    code = proc.exitCode()
    if proc.exitStatus() == QProcess.CrashExit and stopped is None:
        code = 1
    which = binary.describe(exe)
    if stopped is not None:
        raise QgsProcessingException(
            "cancelled: the run stopped and its partial output was "
            "removed; the output folder keeps the previous run"
        )
    if code == 1:
        error = state["error"]
        raise QgsProcessingException(
            f"{error or 'runout failed (exit code 1)'} [ran {which}]"
            + (f": {stdout.strip()}" if not error and stdout.strip() else "")
        )
    if stdout.strip():
        feedback.pushInfo(stdout.strip())
    return code, state["end"], stdout


def _event(line, feedback, state):
    """One line of runout's stderr: a JSON event, or text said as is."""
    line = line.rstrip("\r")
    try:
        event = json.loads(line)
    except ValueError:
        if line:
            feedback.pushInfo(line)
        return
    kind = event.get("event")
    if kind == "start":
        scenarios = ", ".join(event.get("scenarios", []))
        feedback.pushInfo(
            f"{event['paths']} paths"
            + (f"; scenarios {scenarios}" if scenarios else "")
        )
    elif kind == "progress":
        total = max(event.get("total", 0), 1)
        feedback.setProgress(100.0 * event.get("done", 0) / total)
        feedback.setProgressText(
            f"{event.get('done')}/{event.get('total')} paths, "
            f"{event.get('paths_per_second')} paths/s"
        )
    elif kind == "warning":
        feedback.pushWarning(event.get("message", ""))
    elif kind == "note":
        where = f"{label(event)}: " if "path_id" in event else ""
        feedback.pushInfo(where + event.get("message", ""))
    elif kind == "path_error":
        feedback.reportError(
            f"{label(event)}: {event.get('message', '')}", False
        )
    elif kind == "error":
        state["error"] = event.get("message", "")
    elif kind == "end":
        state["end"] = event
    else:
        feedback.pushInfo(f"{kind}: {event.get('message', '')}")
