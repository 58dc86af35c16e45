"""Runs the runout binary with `--progress json` and turns its JSON lines
into the Processing dialog's progress bar and log."""

import json
import os
import shlex
import signal
import subprocess
import threading
import time

from qgis.core import QgsProcessingException

from . import binary


def label(event):
    pid, name = event.get("path_id", ""), event.get("name", "")
    return f"path {pid} ({name})" if name and name != pid else f"path {pid}"


def run(args, feedback):
    """Runs `args` (a runout command with --progress json). Returns (exit
    code, end event or None, stdout). Cancel in the dialog stops the run
    with SIGTERM: runout removes its partial folder, --out keeps the previous
    run, and QgsProcessingException says so."""
    feedback.pushCommandInfo(" ".join(shlex.quote(a) for a in args))
    # On Windows a process of its own group, so that Cancel can send it
    # CTRL_BREAK (terminate() there would kill it before it tidies up).
    group = {"creationflags": subprocess.CREATE_NEW_PROCESS_GROUP} if os.name == "nt" else {}
    with subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1, **group) as proc:
        return _follow(proc, feedback)


def _stop(proc):
    """Asks runout to stop: SIGTERM on Unix, CTRL_BREAK on Windows; runout
    removes its partial folder either way."""
    if os.name == "nt":
        proc.send_signal(signal.CTRL_BREAK_EVENT)
    else:
        proc.terminate()


def _follow(proc, feedback):
    stopped = threading.Event()

    def watch():
        while proc.poll() is None:
            if feedback.isCanceled():
                stopped.set()
                _stop(proc)
                return
            time.sleep(0.05)

    threading.Thread(target=watch, daemon=True).start()
    end, error = None, None
    for line in proc.stderr:
        line = line.rstrip("\n")
        try:
            event = json.loads(line)
        except ValueError:
            if line:
                feedback.pushInfo(line)
            continue
        kind = event.get("event")
        if kind == "start":
            scenarios = ", ".join(event.get("scenarios", []))
            feedback.pushInfo(f"{event['paths']} paths" + (f"; scenarios {scenarios}" if scenarios else ""))
        elif kind == "progress":
            total = max(event.get("total", 0), 1)
            feedback.setProgress(100.0 * event.get("done", 0) / total)
            feedback.setProgressText(f"{event.get('done')}/{event.get('total')} paths, {event.get('paths_per_second')} paths/s")
        elif kind == "warning":
            feedback.pushWarning(event.get("message", ""))
        elif kind == "note":
            where = f"{label(event)}: " if "path_id" in event else ""
            feedback.pushInfo(where + event.get("message", ""))
        elif kind == "path_error":
            feedback.reportError(f"{label(event)}: {event.get('message', '')}", False)
        elif kind == "error":
            error = event.get("message", "")
        elif kind == "end":
            end = event
        else:
            feedback.pushInfo(f"{kind}: {event.get('message', '')}")
    stdout = proc.stdout.read()
    code = proc.wait()
    which = binary.describe(proc.args[0])
    if stopped.is_set():
        raise QgsProcessingException("cancelled: the run stopped and its partial output was removed; the output folder keeps the previous run")
    if code == 1:
        raise QgsProcessingException(f"{error or 'runout failed (exit code 1)'} [ran {which}]" + (f": {stdout.strip()}" if not error and stdout.strip() else ""))
    if stdout.strip():
        feedback.pushInfo(stdout.strip())
    return code, end, stdout

