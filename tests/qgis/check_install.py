"""The plugin's first use, in QGIS headless, by a user who has no runout:
reports as JSON in WORK/check.json

- the message of a run when no runout is set, none is in QGIS's Python
  and none is on PATH (`missing`);
- the install offered while a `runout` of the user's own is where pip
  would write: refused, the file kept (`own`);
- the install offered with the folder of wheels as the Processing
  setting: the dialog's words, "Install" clicked as a user would, pip
  installing from that folder alone (`install`);
- the runout then found, which, and its --version (`found`);
- the avaGar sample run with it (`run`);
- the install offered again: refused, runout already there (`again`).

Usage: /usr/bin/python3 check_install.py PLUGIN_ZIP WHEELS REPO WORK
Run with QT_QPA_PLATFORM=offscreen, a PATH without runout and a
PYTHONUSERBASE of the test's own.
"""
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402

plugin_zip, wheels, repo, work = sys.argv[1:5]
plugins = harness.unpack_plugin(plugin_zip, work)

from qgis.core import (  # noqa: E402
    QgsProcessingException,
    QgsProcessingFeedback,
)
from qgis.PyQt.QtCore import QTimer  # noqa: E402
from qgis.PyQt.QtWidgets import QApplication, QMessageBox  # noqa: E402

app = harness.start_qgis(work)
report = {"errors": [], "dialogs": []}


def answer():
    """Clicks through the dialogs as a user would: "Install" where it is
    offered, else the box's first button (OK); records each box's words."""
    box = QApplication.activeModalWidget()
    if not isinstance(box, QMessageBox):
        return
    buttons = {b.text().replace("&", ""): b for b in box.buttons()}
    report["dialogs"].append(
        {"text": box.text(), "informative": box.informativeText(),
         "buttons": sorted(buttons)})
    (buttons.get("Install") or box.buttons()[0]).click()


clicker = QTimer()
clicker.timeout.connect(answer)
clicker.start(200)


def run(params):
    import processing

    try:
        result = processing.run("runout:runout_run", params,
                                feedback=QgsProcessingFeedback())
        return {k: v for k, v in result.items()
                if isinstance(v, (str, int, float))}, None
    except QgsProcessingException as e:
        return None, str(e)


try:
    from processing.core.Processing import Processing
    from processing.core.ProcessingConfig import ProcessingConfig

    Processing.initialize()
    import qgis.utils

    report["plugin_started"] = (
        qgis.utils.loadPlugin("runout_processing")
        and qgis.utils.startProcessingPlugin("runout_processing"))
    from runout_processing import binary, install, install_dialog

    dem, paths, split = harness.sample_layers(repo)
    params = {"DEM": dem, "PATHS": paths, "SPLIT_POINTS": split, "MODEL": 0,
              "PROBABILITIES": "0.5,0.9", "OUTPUT": os.path.join(work, "run"),
              "LOAD": False, "PLOTS": False}

    def parameters_of(alg_id):
        from qgis.core import QgsApplication

        alg = QgsApplication.processingRegistry().algorithmById(alg_id)
        return {p.name(): {"default": p.defaultValue(),
                           "label": p.description()}
                for p in alg.parameterDefinitions()}

    report["before"] = parameters_of("runout:runout_run")
    report["user_scripts"] = install.user_scripts()
    report["located"] = binary.locate()
    report["missing"] = run(params)[1]

    # A runout of the user's own where pip would write.
    own = os.path.join(install.user_scripts(), install.exe_name())
    os.makedirs(os.path.dirname(own), exist_ok=True)
    with open(own, "w") as f:
        f.write("the user's own\n")
    report["own"] = {"offered": install_dialog.offer(),
                     "dialogs": list(report["dialogs"])}
    with open(own) as f:
        report["own"]["kept"] = f.read() == "the user's own\n"
    os.remove(own)
    report["dialogs"].clear()

    ProcessingConfig.setSettingValue(install.WHEELS_SETTING, wheels)
    report["command"] = install.command(install.python(), wheels)
    report["install"] = {"offered": install_dialog.offer(),
                         "dialogs": list(report["dialogs"])}
    report["dialogs"].clear()
    report["after"] = parameters_of("runout:runout_run")
    found = binary.find()
    report["found"] = {"path": found, "described": binary.describe(found),
                       "version": binary.output([found, "--version"])[1]}
    report["run"] = run(params)
    report["again"] = {"offered": install_dialog.offer(),
                       "dialogs": list(report["dialogs"])}
except Exception:
    report["errors"].append(traceback.format_exc())

harness.finish(report, work)
