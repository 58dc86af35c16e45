"""Finding the runout executable, checking that it is recent enough, and
running it: always through QProcess with an argument list, never a shell
(the QGIS plugin repository's security rules)."""

import os
import platform
import re
import shutil
import stat

from qgis.core import QgsProcessingException

from processing.core.ProcessingConfig import ProcessingConfig

from . import install
from .process import output  # noqa: F401 (runout's small commands)

SETTING = "RUNOUT_BINARY"
# --progress json and `ranges --json` came with 0.1.0.
MIN_VERSION = (0, 1, 0)
INSTALL = (
    "install it into QGIS's Python with Plugins > runout > Install "
    "runout... (pip, from PyPI or from a folder of wheels), or install it "
    "yourself (`pip install runout`, or its bundled build's `runout "
    "dist`) and put it on PATH or set its path in Processing > Options > "
    "Providers > runout; where nothing may be installed, use the "
    "plugin's zip that carries the binary (runout_processing-PLATFORM.zip,"
    " made by `runout qgis-plugin --with-binary`)"
)
HERE = os.path.dirname(os.path.abspath(__file__))


def platform_name():
    """This machine's platform as runout names it (`runout qgis-plugin
    --with-binary` packs bin/PLATFORM/): linux-x86_64, macos-aarch64,
    ..."""
    system = platform.system().lower()
    system = {"darwin": "macos"}.get(system, system)
    machine = platform.machine().lower()
    machine = {"amd64": "x86_64", "x64": "x86_64", "arm64": "aarch64"}.get(
        machine, machine
    )
    return f"{system}-{machine}"


def packed():
    """The runout binary packed into this plugin for this platform, made
    executable (QGIS unpacks zips without file modes); None if there is
    none."""
    name = "runout.exe" if platform.system() == "Windows" else "runout"
    path = os.path.join(HERE, "bin", platform_name(), name)
    if not os.path.isfile(path):
        return None
    if os.name != "nt":
        mode = os.stat(path).st_mode
        if not mode & stat.S_IXUSR:
            os.chmod(path, mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


def describe(path):
    """Which runout `path` is, in words, for messages."""
    same = os.path.abspath(path)
    if configured() and os.path.abspath(configured()) == same:
        return f"the runout set in the Processing options ({path})"
    if packed() and os.path.abspath(packed()) == same:
        return f"the plugin's own runout ({path})"
    from_pip = install.installed()
    if from_pip and os.path.abspath(from_pip) == same:
        return f"the runout package in QGIS's Python ({path})"
    return f"runout from PATH ({path})"


def configured():
    value = ProcessingConfig.getSetting(SETTING)
    return value.strip() if isinstance(value, str) else ""


def locate():
    """The runout executable to run, unchecked, or None: the one the
    setting names, else the plugin's own (the zip with a binary), else
    the one the runout package installed into QGIS's Python, else the
    one on PATH."""
    return (configured() or packed() or install.installed()
            or shutil.which("runout"))


def find():
    """The runout executable to run (`locate`), checked.
    QgsProcessingException saying what to do when there is none or it is
    too old."""
    path = locate()
    if not path:
        raise QgsProcessingException(
            "runout was not found (not set in the Processing options, not "
            f"in QGIS's Python, not on PATH): {INSTALL}"
        )
    try:
        code, said, _ = output([path, "--version"])
    except OSError as e:
        raise QgsProcessingException(
            f"cannot run {describe(path)}: {e}; {INSTALL}"
        )
    match = re.search(r"runout (\d+)\.(\d+)\.(\d+)", said)
    if code != 0 or not match:
        raise QgsProcessingException(
            f"{describe(path)} is not runout (`{path} --version` says "
            f"{said.strip()!r}): {INSTALL}"
        )
    version = tuple(int(g) for g in match.groups())
    if version < MIN_VERSION:
        want = ".".join(map(str, MIN_VERSION))
        raise QgsProcessingException(
            f"{describe(path)} is runout {match.group(0)[7:]}; this plugin "
            f"needs {want} or later: {INSTALL}"
        )
    return path
