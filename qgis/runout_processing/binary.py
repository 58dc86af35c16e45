"""Finding the runout executable and checking that it is recent enough."""

import os
import platform
import re
import shutil
import stat
import subprocess

from qgis.core import QgsProcessingException

from processing.core.ProcessingConfig import ProcessingConfig

SETTING = "RUNOUT_BINARY"
# --progress json and `ranges --json` came with 0.1.0.
MIN_VERSION = (0, 1, 0)
INSTALL = (
    "install the plugin's zip that carries the binary (runout_processing-PLATFORM.zip, "
    "made by `runout qgis-plugin --with-binary`), or install runout with "
    "`cargo install --path .` in its source folder (or put the runout binary on PATH), "
    "or set its path in Processing > Options > Providers > runout"
)
HERE = os.path.dirname(os.path.abspath(__file__))


def platform_name():
    """This machine's platform as runout names it (`runout qgis-plugin
    --with-binary` packs bin/PLATFORM/): linux-x86_64, macos-aarch64, ..."""
    system = {"darwin": "macos"}.get(platform.system().lower(), platform.system().lower())
    machine = platform.machine().lower()
    machine = {"amd64": "x86_64", "x64": "x86_64", "arm64": "aarch64"}.get(machine, machine)
    return f"{system}-{machine}"


def packed():
    """The runout binary packed into this plugin for this platform, made
    executable (QGIS unpacks zips without file modes); None if there is none."""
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
    if configured() and os.path.abspath(configured()) == os.path.abspath(path):
        return f"the runout set in the Processing options ({path})"
    if packed() and os.path.abspath(packed()) == os.path.abspath(path):
        return f"the plugin's own runout ({path})"
    return f"runout from PATH ({path})"


def configured():
    value = ProcessingConfig.getSetting(SETTING)
    return value.strip() if isinstance(value, str) else ""


def find():
    """The runout executable to run, checked: the one the setting names,
    else the plugin's own, else the one on PATH. QgsProcessingException
    saying what to do when there is none or it is too old."""
    path = configured() or packed() or shutil.which("runout")
    if not path:
        raise QgsProcessingException(f"runout was not found on PATH: {INSTALL}")
    try:
        done = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=60)
    except OSError as e:
        raise QgsProcessingException(f"cannot run {describe(path)}: {e}; {INSTALL}")
    match = re.search(r"runout (\d+)\.(\d+)\.(\d+)", done.stdout)
    if done.returncode != 0 or not match:
        raise QgsProcessingException(f"{describe(path)} is not runout (`{path} --version` says {done.stdout.strip()!r}): {INSTALL}")
    version = tuple(int(g) for g in match.groups())
    if version < MIN_VERSION:
        want = ".".join(map(str, MIN_VERSION))
        raise QgsProcessingException(f"{describe(path)} is runout {match.group(0)[7:]}; this plugin needs {want} or later: {INSTALL}")
    return path
