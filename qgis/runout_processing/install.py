"""The runout command in QGIS's own Python: finding the one the `runout`
package installed there, and installing it with the user's consent
(`python -m pip install --user runout`, or from a folder of wheels on a
machine without network). pip runs through QProcess with an argument
list, never a shell."""

import importlib.metadata
import os
import site
import sys
import sysconfig

from . import process

PACKAGE = "runout"
# The Processing setting that names a folder of wheels to install from
# instead of PyPI (offline machines).
WHEELS_SETTING = "RUNOUT_WHEELS"
# pip may download the wheel (about 30 MB) on a slow line.
PIP_TIMEOUT_S = 900


def exe_name():
    return "runout.exe" if os.name == "nt" else "runout"


def _site_folders():
    """Where QGIS's Python looks for packages, the user's own folder too
    (it may have been made after QGIS started, by an install)."""
    folders = [p for p in sys.path if p and os.path.isdir(p)]
    try:
        user = site.getusersitepackages()
    except AttributeError:  # a Python whose site module lacks it
        user = ""
    if user and os.path.isdir(user) and user not in folders:
        folders.append(user)
    return folders


def installed():
    """The executable that the `runout` package put into QGIS's Python
    environment (its own site-packages or the user's), or None. Read
    from the package's own list of files, so a runout that pip did not
    install is never taken for it."""
    for dist in importlib.metadata.distributions(path=_site_folders()):
        if (dist.metadata.get("Name") or "").lower() != PACKAGE:
            continue
        for f in dist.files or []:
            if f.name.lower() != exe_name():
                continue
            path = os.path.abspath(str(dist.locate_file(f)))
            if os.path.isfile(path):
                return path
    return None


def user_scripts():
    """The folder where `pip install --user` puts programs for this
    Python (~/.local/bin on Linux, %APPDATA%/Python/PythonXY/Scripts on
    Windows, ~/Library/Python/X.Y/bin on macOS)."""
    scheme = f"{os.name}_user"
    if sys.platform == "darwin" and getattr(sys, "_framework", ""):
        scheme = "osx_framework_user"
    return sysconfig.get_path("scripts", scheme)


def python():
    """QGIS's own Python interpreter as a program: inside QGIS,
    sys.executable is often QGIS itself. None where none is found that
    is this very Python (same prefix, same version)."""
    version = f"{sys.version_info[0]}.{sys.version_info[1]}"
    if os.name == "nt":
        guesses = [os.path.join(sys.exec_prefix, n)
                   for n in ("python.exe", "python3.exe")]
    else:
        guesses = [os.path.join(sys.exec_prefix, "bin", n)
                   for n in (f"python{version}", "python3")]
    candidates = [sys.executable, getattr(sys, "_base_executable", "")]
    for path in candidates + guesses:
        name = os.path.basename(path or "").lower()
        if name.startswith("python") and os.path.isfile(path):
            if _is_this_python(path, version):
                return path
    return None


def _is_this_python(path, version):
    probe = ("import sys; print(sys.exec_prefix); "
             "print('%d.%d' % sys.version_info[:2])")
    code, out, _ = _output([path, "-c", probe], 60)
    lines = out.splitlines()
    return (code == 0 and len(lines) >= 2
            and os.path.normcase(lines[0].strip())
            == os.path.normcase(sys.exec_prefix)
            and lines[1].strip() == version)


def _externally_managed():
    """Whether this Python refuses pip installs (PEP 668, as Debian's
    does). The runout wheel holds no Python module, only the runout
    program and its data files, so a --user install of it changes no
    package this Python imports: pip is told so."""
    stdlib = sysconfig.get_path("stdlib") or ""
    return os.path.isfile(os.path.join(stdlib, "EXTERNALLY-MANAGED"))


def command(py, wheels=None):
    """The pip command that installs runout for this user: from PyPI, or
    from the folder `wheels` alone (no network)."""
    args = [py, "-m", "pip", "install", "--user",
            "--disable-pip-version-check", "--no-warn-script-location",
            "--no-input"]
    if _externally_managed():
        args.append("--break-system-packages")
    if wheels:
        args += ["--no-index", "--find-links", wheels]
    return args + [PACKAGE]


def refusal():
    """Why runout must not be installed here, in words, or None: a
    runout package already in QGIS's Python (pip would replace it), or a
    `runout` in the folder pip would write to that pip did not put there
    (the user's own, which an install would overwrite)."""
    have = installed()
    if have:
        py = python() or "python"
        return (f"the runout package is already in QGIS's Python "
                f"({have}): the plugin uses it; to upgrade it, run "
                f"`{py} -m pip install --user --upgrade runout`")
    target = os.path.join(user_scripts(), exe_name())
    if os.path.exists(target):
        return (f"{target} exists and is not from the runout package: "
                f"installing would replace it; set its path in "
                f"Processing > Options > Providers > runout instead")
    return None


class InstallError(Exception):
    pass


def install(wheels=None, tick=None):
    """Installs the runout wheel into QGIS's Python for this user, then
    checks that the runout it installed runs. Returns (path, its
    `--version`). InstallError, in words, where it is refused or fails.
    `tick` is called while pip runs (to keep a dialog alive)."""
    why = refusal()
    if why:
        raise InstallError(why)
    py = python()
    if not py:
        raise InstallError(
            f"QGIS's Python interpreter was not found under "
            f"{sys.exec_prefix}; install runout yourself "
            f"(`pip install runout`) and set its path in Processing > "
            f"Options > Providers > runout")
    if wheels and not os.path.isdir(wheels):
        raise InstallError(f"the folder of wheels {wheels} does not exist")
    args = command(py, wheels)
    code, out, err = _output(args, PIP_TIMEOUT_S, tick)
    if code != 0:
        said = (err.strip() or out.strip()).splitlines()[-12:]
        hint = ""
        if "No module named pip" in err:
            hint = ("; QGIS's Python has no pip: install it (Debian and "
                    "Ubuntu: the python3-pip package)")
        raise InstallError(
            f"`{' '.join(args)}` failed (exit code {code}): "
            + " / ".join(said) + hint)
    path = installed()
    if not path:
        raise InstallError(
            f"pip installed runout, but QGIS's Python does not list its "
            f"program: {out.strip()[-500:]}")
    code, said, err = _output([path, "--version"], 60)
    if code != 0 or not said.startswith("runout "):
        raise InstallError(
            f"the runout pip installed ({path}) does not run: "
            f"{(err or said).strip()[-500:]}")
    return path, said.strip()


def _output(args, timeout_s, tick=None):
    """(exit code, stdout, stderr) of `args`; (-1, "", words) where it
    cannot start or does not end in time."""
    try:
        return process.output(args, timeout_s, tick)
    except OSError as e:
        return -1, "", str(e)
