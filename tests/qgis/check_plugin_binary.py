"""QGIS 3.22 headless: the plugin's zip made with `runout qgis-plugin
--with-binary`, unpacked as QGIS's installer unpacks it (no file modes),
runs the avaKot sample with its own binary: none on PATH, none set.

Run by tests/integration/bundled/ with Debian's /usr/bin/python3:
    check_plugin_binary.py ZIP SAMPLE_DIR WORK
Writes WORK/check.json. QGIS's settings live in WORK/profile.
"""

import os
import shutil
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
plugin_zip, sample, work = sys.argv[1:4]
plugins = harness.unpack_plugin(plugin_zip, work)

from qgis.core import QgsApplication, QgsProcessingException, QgsProcessingFeedback, QgsProject, QgsRasterLayer, QgsVectorLayer  # noqa: E402

app = harness.start_qgis(work)
report = {"errors": [], "runout_on_path": shutil.which("runout") is not None}

try:
    from processing.core.Processing import Processing
    from processing.core.ProcessingConfig import ProcessingConfig

    Processing.initialize()
    import qgis.utils

    report["plugin_started"] = qgis.utils.loadPlugin("runout_processing") and qgis.utils.startProcessingPlugin("runout_processing")
    ProcessingConfig.setSettingValue("RUNOUT_BINARY", "")
    from runout_processing import binary

    exe = binary.find()
    report["binary"] = binary.describe(exe)
    import subprocess

    report["version"] = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout

    registry = QgsApplication.processingRegistry()
    alg = registry.algorithmById("runout:runout_run")
    options = alg.parameterDefinition("MODEL").options()
    model = next(i for i, o in enumerate(options) if "ab-austria" in o and "small" not in o)
    dem = QgsRasterLayer(os.path.join(sample, "dem.tif"), "dem")
    paths = QgsVectorLayer(os.path.join(sample, "paths.geojson"), "paths", "ogr")
    split = QgsVectorLayer(os.path.join(sample, "split_points.geojson"), "split", "ogr")
    for layer in (dem, paths, split):
        QgsProject.instance().addMapLayer(layer)
    import processing

    params = {"DEM": dem, "PATHS": paths, "SPLIT_POINTS": split, "MODEL": model, "ZONE_WIDTH": 80, "OUTPUT": os.path.join(work, "out"), "LOAD": False}
    try:
        result = processing.run("runout:runout_run", params, feedback=QgsProcessingFeedback())
        report["result"] = {k: v for k, v in result.items() if isinstance(v, (str, int, float))}
        report["error"] = None
    except QgsProcessingException as e:
        report["result"], report["error"] = None, str(e)
except Exception:  # noqa: BLE001 (the report says what broke)
    report["errors"].append(traceback.format_exc())

harness.finish(report, work)
