"""Finding the runout executable and checking that it is recent enough."""

import re
import shutil
import subprocess

from qgis.core import QgsProcessingException

from processing.core.ProcessingConfig import ProcessingConfig

SETTING = "RUNOUT_BINARY"
# --progress json and `ranges --json` came with 0.1.0.
MIN_VERSION = (0, 1, 0)
INSTALL = (
    "install it with `cargo install --path .` in runout's source folder "
    "(or put the runout binary on PATH), or set its path in "
    "Processing > Options > Providers > runout"
)


def configured():
    value = ProcessingConfig.getSetting(SETTING)
    return value.strip() if isinstance(value, str) else ""


def find():
    """The runout executable to run, checked; QgsProcessingException saying
    what to do when there is none or it is too old."""
    path = configured() or shutil.which("runout")
    if not path:
        raise QgsProcessingException(f"runout was not found on PATH: {INSTALL}")
    try:
        done = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=60)
    except OSError as e:
        raise QgsProcessingException(f"cannot run {path} ({e}): {INSTALL}")
    match = re.search(r"runout (\d+)\.(\d+)\.(\d+)", done.stdout)
    if done.returncode != 0 or not match:
        raise QgsProcessingException(f"{path} is not runout (`{path} --version` says {done.stdout.strip()!r}): {INSTALL}")
    version = tuple(int(g) for g in match.groups())
    if version < MIN_VERSION:
        want = ".".join(map(str, MIN_VERSION))
        raise QgsProcessingException(f"{path} is runout {match.group(0)[7:]}; this plugin needs {want} or later: {INSTALL}")
    return path
