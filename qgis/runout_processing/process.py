"""Running a program to its end through QProcess, with an argument list,
never a shell (the QGIS plugin repository's security rules): runout's
small commands, and pip for runout's install."""

from qgis.PyQt.QtCore import QCoreApplication, QProcess


def output(args, timeout_s=60, tick=None):
    """Runs `args` (a list: the program, then its arguments) to its end.
    Returns (exit code, stdout, stderr) as text; OSError where it cannot
    be started or does not end within `timeout_s` seconds. While it runs,
    `tick` is called (else Qt's events are processed), so that a dialog
    stays alive."""
    proc = QProcess()
    proc.setProgram(args[0])
    proc.setArguments(list(args[1:]))
    proc.start()
    if not proc.waitForStarted(30000):
        raise OSError(f"cannot start {args[0]}: {proc.errorString()}")
    waited = 0
    while not proc.waitForFinished(100):
        if proc.state() == QProcess.NotRunning:
            break
        waited += 100
        (tick or QCoreApplication.processEvents)()
        if waited > timeout_s * 1000:
            proc.kill()
            proc.waitForFinished(5000)
            raise OSError(f"{args[0]} gave no answer within {timeout_s} s")
    out = bytes(proc.readAllStandardOutput()).decode("utf-8", "replace")
    err = bytes(proc.readAllStandardError()).decode("utf-8", "replace")
    return proc.exitCode(), out, err
