"""Runs the QGIS plugin (runout_processing, from the zip `runout qgis-plugin`
writes) in QGIS headless, as a user of the Processing Toolbox would, and
reports what came of it as JSON in WORK/check.json:

- the provider and its two algorithms load;
- the run algorithm on the avaGar sample loaded from its files (A), and
  on a memory layer of its paths with 2 of 3 selected (B): results, the
  feedback log (progress, errors), the layers added to the project;
- a run cancelled part-way into a folder holding a run (C): the folder's
  files before and after;
- the fit algorithm on a made-up case, and its fit.json fed to the run
  algorithm (D);
- the messages when the binary is missing or too old (E).

Usage: /usr/bin/python3 check_plugin.py PLUGIN_ZIP RUNOUT_BIN REPO FIT_CASE WORK
Run with QT_QPA_PLATFORM=offscreen; leaves with os._exit (QGIS 3.22 may
crash in exitQgis()).
"""
import hashlib
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
plugin_zip, runout_bin, repo, fit_case, work = sys.argv[1:6]
plugins = harness.unpack_plugin(plugin_zip, work)

from qgis.core import (  # noqa: E402
    QgsApplication,
    QgsFeature,
    QgsProcessingException,
    QgsProcessingFeatureSourceDefinition,
    QgsProcessingFeedback,
    QgsProcessingParameterNumber,
    QgsProject,
    QgsRasterLayer,
    QgsVectorLayer,
)

app = harness.start_qgis(work)
report = {"errors": []}


def out(name):
    return os.path.join(work, name)


def files(folder):
    """Every file under `folder` with its SHA-256."""
    found = {}
    for base, _, names in os.walk(folder):
        for n in names:
            p = os.path.join(base, n)
            with open(p, "rb") as f:
                found[os.path.relpath(p, folder)] = hashlib.sha256(f.read()).hexdigest()
    return found


class Feedback(QgsProcessingFeedback):
    """Keeps what the algorithm told the user."""

    def __init__(self, cancel_at=None):
        super().__init__()
        self.log = {"errors": [], "warnings": [], "info": [], "progress": []}
        self.cancel_at = cancel_at
        self.progressChanged.connect(self.on_progress)

    def on_progress(self, p):
        self.log["progress"].append(p)
        if self.cancel_at is not None and 0 < p < self.cancel_at:
            self.cancel()

    def reportError(self, error, fatalError=False):  # noqa: N802,N803
        self.log["errors"].append(error)

    def pushWarning(self, warning):  # noqa: N802
        self.log["warnings"].append(warning)

    def pushInfo(self, info):  # noqa: N802
        self.log["info"].append(info)


def group_report(name):
    group = QgsProject.instance().layerTreeRoot().findGroup(name)
    if group is None:
        return None
    layers = []
    for node in group.findLayers():
        layer = node.layer()
        r = layer.renderer()
        layers.append(
            {
                "name": layer.name(),
                "valid": layer.isValid(),
                "features": layer.featureCount(),
                "renderer": r.type() if r else None,
                "visible": node.isVisible(),
                "labels": bool(layer.labelsEnabled() and layer.labeling()),
                "map_tip": layer.mapTipTemplate(),
                "actions": [a.name() for a in layer.actions().actions()],
            }
        )
    return {"layers": layers, "subgroups": [g.name() for g in group.children() if g.nodeType() == 0]}


def run(alg, params, feedback):
    import processing

    try:
        result = processing.run(alg, params, feedback=feedback)
        return {k: v for k, v in result.items() if isinstance(v, (str, int, float))}, None
    except QgsProcessingException as e:
        return None, str(e)


try:
    from processing.core.Processing import Processing
    from processing.core.ProcessingConfig import ProcessingConfig

    Processing.initialize()
    # As QGIS starts an installed plugin with a Processing provider: its
    # package imported, classFactory(iface), initProcessing().
    import qgis.utils

    report["plugin_started"] = qgis.utils.loadPlugin("runout_processing") and qgis.utils.startProcessingPlugin("runout_processing")
    import configparser

    meta = configparser.ConfigParser()
    meta.read(os.path.join(plugins, "runout_processing", "metadata.txt"))
    report["metadata"] = dict(meta["general"])
    ProcessingConfig.setSettingValue("RUNOUT_BINARY", runout_bin)
    # As Processing's options dialog does on OK: the algorithms made anew,
    # their defaults and choices from the runout now set.
    QgsApplication.processingRegistry().providerById("runout").refreshAlgorithms()
    registry = QgsApplication.processingRegistry()
    report["provider"] = registry.providerById("runout") is not None
    report["algorithms"] = sorted(a.id() for a in registry.providerById("runout").algorithms())
    alg = registry.algorithmById("runout:runout_run")
    report["models"] = alg.parameterDefinition("MODEL").options()
    report["decimals"] = {
        p.name(): p.metadata().get("widget_wrapper", {}).get("decimals") for p in alg.parameterDefinitions()
        if p.type() == "number" and p.dataType() == QgsProcessingParameterNumber.Double
    }
    report["labels"] = {p.name(): p.description() for p in alg.parameterDefinitions()}
    report["defaults"] = {p.name(): p.defaultValue() for p in alg.parameterDefinitions()}
    fit_alg = registry.algorithmById("runout:runout_fit")
    report["fit_labels"] = {p.name(): p.description() for p in fit_alg.parameterDefinitions()}
    report["fit_defaults"] = {p.name(): p.defaultValue() for p in fit_alg.parameterDefinitions()}

    gar = os.path.join(repo, "samples", "avagar")
    dem, paths, split = harness.sample_layers(repo)
    base = {"DEM": dem, "SPLIT_POINTS": split, "MODEL": 0, "PROBABILITIES": "0.5,0.8,0.9,0.95"}

    # A: layers from files.
    fb = Feedback()
    result, error = run("runout:runout_run", dict(base, PATHS=paths, OUTPUT=out("a"), JOB_NAME="avaGar Gumbel"), fb)
    report["a"] = {"result": result, "error": error, "log": fb.log, "group": group_report("avaGar Gumbel")}

    # B: a memory layer, 2 of its 3 paths selected.
    mem = QgsVectorLayer(f"LineString?crs={paths.crs().authid()}", "drawn paths", "memory")
    mem.dataProvider().addAttributes(paths.fields())
    mem.updateFields()
    feats = []
    for f in paths.getFeatures():
        g = QgsFeature(mem.fields())
        g.setAttributes(f.attributes())
        g.setGeometry(f.geometry())
        feats.append(g)
    mem.dataProvider().addFeatures(feats)
    QgsProject.instance().addMapLayer(mem)
    ids = [f.id() for f in mem.getFeatures()]
    mem.selectByIds(ids[:2])
    selected = [f["id"] for f in mem.selectedFeatures()]
    fb = Feedback()
    source = QgsProcessingFeatureSourceDefinition(mem.id(), True)
    result, error = run("runout:runout_run", dict(base, PATHS=source, OUTPUT=out("b"), JOB_NAME="selection"), fb)
    report["b"] = {"result": result, "error": error, "log": fb.log, "selected": selected, "group": group_report("selection")}

    # C: cancelled part-way into a folder that holds a run.
    fb = Feedback()
    result, error = run("runout:runout_run", dict(base, PATHS=paths, OUTPUT=out("c"), LOAD=False), fb)
    before = files(out("c"))
    many = QgsVectorLayer(f"LineString?crs={paths.crs().authid()}", "many", "memory")
    many.dataProvider().addAttributes(paths.fields())
    many.updateFields()
    copies = []
    idx = many.fields().indexOf("id")
    for k in range(1500):
        for f in feats:
            g = QgsFeature(f)
            g.setAttribute(idx, f"{f['id']}-{k}")
            copies.append(g)
    many.dataProvider().addFeatures(copies)
    fb = Feedback(cancel_at=100)
    result, error = run("runout:runout_run", dict(base, PATHS=many, OUTPUT=out("c"), LOAD=False, PLOTS=False), fb)
    leftovers = [n for n in os.listdir(work) if ".runout-new-" in n or ".runout-old-" in n]
    report["c"] = {
        "result": result,
        "error": error,
        "progress": fb.log["progress"],
        "unchanged": files(out("c")) == before,
        "files": len(before),
        "leftovers": leftovers,
    }

    # D: the fit, then its fit.json fed to the run.
    fdem = QgsRasterLayer(os.path.join(fit_case, "dem.tif"), "fit dem")
    fpaths = QgsVectorLayer(os.path.join(fit_case, "paths.gpkg"), "fit paths", "ogr")
    obs = QgsVectorLayer(os.path.join(fit_case, "observed.gpkg"), "observed", "ogr")
    fb = Feedback()
    result, error = run("runout:runout_fit", {"DEM": fdem, "PATHS": fpaths, "RUNOUTS": obs, "OUTPUT": out("fit")}, fb)
    report["fit"] = {"result": result, "error": error, "log": fb.log}
    models = report["models"]
    from_fit = [i for i, m in enumerate(models) if m.startswith("Gumbel") and "fit file" in m][0]
    fb = Feedback()
    result, error = run(
        "runout:runout_run",
        {"DEM": fdem, "PATHS": fpaths, "MODEL": from_fit, "FIT": out("fit/fit.json"), "OUTPUT": out("fitted"), "LOAD": False, "PLOTS": False},
        fb,
    )
    report["fitted"] = {"result": result, "error": error}

    # F: a DEM whose file has no CRS (an ESRI ASCII grid without .prj),
    # given its CRS in QGIS; the terrain and print atlas added to the project.
    from osgeo import gdal
    from qgis.PyQt.QtGui import QPainter

    asc = os.path.join(work, "dem-no-crs.asc")
    gdal.Translate(asc, os.path.join(gar, "dem.tif"), format="AAIGrid")
    for ext in (".prj", ".asc.aux.xml"):
        if os.path.exists(asc[:-4] + ext):
            os.remove(asc[:-4] + ext)
    bare = QgsRasterLayer(asc, "dem without CRS")
    bare.setCrs(dem.crs())
    QgsProject.instance().addMapLayer(bare)
    fb = Feedback()
    result, error = run("runout:runout_run", dict(base, DEM=bare, PATHS=paths, OUTPUT=out("f"), JOB_NAME="no crs", ADD_ATLAS=True, PLOTS=True, MAP_PROJECT="Gartal hazard study", MAP_AUTHOR="A. Muster"), fb)
    report["f"] = {"result": result, "error": error, "log": fb.log}
    if result:
        with open(result["JOB"], encoding="utf-8") as f:
            report["f"]["job"] = f.read()
        project = QgsProject.instance()
        layouts = [lay.name() for lay in project.layoutManager().printLayouts()]
        report["f"]["layouts"] = layouts
        lay = project.layoutManager().layoutByName(layouts[-1]) if layouts else None
        if lay is not None:
            atlas = lay.atlas()
            atlas.updateFeatures()
            report["f"]["atlas"] = {"coverage": atlas.coverageLayer().name() if atlas.coverageLayer() else None, "count": atlas.count()}
            import atlas_pages

            report["f"]["pages"] = atlas_pages.pages(project, lay, work)["pages"]
        group = project.layerTreeRoot().findGroup("no crs")
        report["f"]["terrain"] = [
            [n.layer().name(), n.layer().isValid(), n.layer().renderer().type() if n.layer().renderer() else None, n.layer().blendMode() == QPainter.CompositionMode_Multiply, n.layer().crs().authid()]
            for n in group.findGroup("Terrain").findLayers()
        ] if group and group.findGroup("Terrain") else None

    # G: ABKot with its beta line (the sample's worked example).
    kot = os.path.join(repo, "samples", "avakot")
    kdem = QgsRasterLayer(os.path.join(kot, "dem.tif"), "kot dem")
    kpaths = QgsVectorLayer(os.path.join(kot, "paths.geojson"), "kot paths", "ogr")
    ksplit = QgsVectorLayer(os.path.join(kot, "split_points.geojson"), "kot split", "ogr")
    kbeta = QgsVectorLayer(os.path.join(kot, "beta_lines.geojson"), "kot beta lines", "ogr")
    ab_austria = [i for i, m in enumerate(report["models"]) if "ab-austria" in m and "small" not in m][0]
    fb = Feedback()
    result, error = run(
        "runout:runout_run",
        {"DEM": kdem, "PATHS": kpaths, "SPLIT_POINTS": ksplit, "BETA_LINES": kbeta, "MODEL": ab_austria, "OUTPUT": out("g"), "LOAD": False, "PLOTS": False},
        fb,
    )
    report["g"] = {"result": result, "error": error}

    # H: ABKot in a region drawn in QGIS (a memory layer), its range by name.
    from qgis.core import QgsField, QgsGeometry
    from qgis.PyQt.QtCore import QVariant

    regions = QgsVectorLayer(f"Polygon?crs={kdem.crs().authid()}", "regions", "memory")
    regions.dataProvider().addAttributes([QgsField("id", QVariant.String), QgsField("range", QVariant.String)])
    regions.updateFields()
    whole = QgsFeature(regions.fields())
    whole.setAttributes(["tyrol", "western-norway"])
    whole.setGeometry(QgsGeometry.fromRect(kdem.extent()))
    regions.dataProvider().addFeatures([whole])
    QgsProject.instance().addMapLayer(regions)
    fb = Feedback()
    result, error = run(
        "runout:runout_run",
        {"DEM": kdem, "PATHS": kpaths, "SPLIT_POINTS": ksplit, "RANGES": regions, "MODEL": 0, "OUTPUT": out("h"), "LOAD": False, "PLOTS": False},
        fb,
    )
    report["h"] = {"result": result, "error": error}

    # E: no runout on PATH and none set; then one too old.
    ProcessingConfig.setSettingValue("RUNOUT_BINARY", "")
    path = os.environ.get("PATH", "")
    os.environ["PATH"] = work
    result, error = run("runout:runout_run", dict(base, PATHS=paths, OUTPUT=out("e")), Feedback())
    os.environ["PATH"] = path
    report["missing"] = {"result": result, "error": error}
    old = os.path.join(work, "old-runout")
    with open(old, "w") as f:
        f.write("#!/bin/sh\necho runout 0.0.9\n")
    os.chmod(old, 0o755)
    ProcessingConfig.setSettingValue("RUNOUT_BINARY", old)
    result, error = run("runout:runout_run", dict(base, PATHS=paths, OUTPUT=out("e")), Feedback())
    report["old"] = {"result": result, "error": error}
except Exception:  # noqa: BLE001 (the report says what broke)
    report["errors"].append(traceback.format_exc())

harness.finish(report, work)
