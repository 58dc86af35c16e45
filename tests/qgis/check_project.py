"""Opens a run's runout.qgs in QGIS (headless) as a user would and reports
what QGIS makes of it, as JSON on stdout: every layer (valid, CRS, feature
count, renderer, categories or rules, labels), the atlas exported to PDF
(pages), and a render of the map to PNG with the labels QGIS placed.

Usage: /usr/bin/python3 check_project.py RUN_FOLDER OUT_PDF OUT_PNG
Run with QT_QPA_PLATFORM=offscreen. QGIS 3.22 may crash in exitQgis(), so
the script leaves with os._exit after writing its report.
"""
import json
import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
from qgis.core import (  # noqa: E402
    QgsApplication,
    QgsLayoutExporter,
    QgsMapRendererCustomPainterJob,
    QgsMapSettings,
    QgsProject,
    QgsRasterLayer,
    QgsVectorLayer,
)
from qgis.PyQt.QtCore import QSize  # noqa: E402
from qgis.PyQt.QtGui import QColor, QImage, QPainter  # noqa: E402

run, pdf, png = sys.argv[1:4]
app = QgsApplication([], False)
app.initQgis()
report = {"layers": {}, "errors": []}
project = QgsProject.instance()
report["read"] = project.read(os.path.join(run, "runout.qgs"))
for layer in project.mapLayers().values():
    entry = {"valid": layer.isValid(), "crs": layer.crs().authid(), "source": layer.source()}
    if isinstance(layer, QgsVectorLayer):
        r = layer.renderer()
        entry["features"] = layer.featureCount()
        entry["renderer"] = r.type() if r else None
        if r and r.type() == "categorizedSymbol":
            entry["categories"] = [c.label() for c in r.categories()]
        if r and r.type() == "RuleRenderer":
            entry["rules"] = [
                [c.label(), c.active(), [g.label() for g in c.children()]] for c in r.rootRule().children()
            ]
        entry["labels"] = bool(layer.labelsEnabled() and layer.labeling())
    elif isinstance(layer, QgsRasterLayer):
        entry["renderer"] = layer.renderer().type() if layer.renderer() else None
    report["layers"][layer.id()] = entry

layouts = project.layoutManager().printLayouts()
report["layouts"] = [lay.name() for lay in layouts]
if layouts:
    lay = layouts[0]
    atlas = lay.atlas()
    atlas.updateFeatures()
    report["atlas"] = {"enabled": atlas.enabled(), "features": atlas.count()}
    settings = QgsLayoutExporter.PdfExportSettings()
    result, error = QgsLayoutExporter.exportToPdf(atlas, pdf, settings)
    report["atlas"]["export"] = int(result)
    report["atlas"]["error"] = error
    # The first page as an image too, to look at.
    atlas.beginRender()
    atlas.first()
    QgsLayoutExporter(lay).exportToImage(png.replace(".png", "-page.png"), QgsLayoutExporter.ImageExportSettings())
    atlas.endRender()

# The map as the project opens: visible layers, zoomed to the paths.
print(json.dumps(report, indent=1)); sys.stdout.flush()
root = project.layerTreeRoot()
visible = [n.layer() for n in root.findLayers() if n.isVisible() and n.layer() is not None]
paths = project.mapLayer("runout_paths")
ms = QgsMapSettings()
ms.setLayers(visible)
ms.setDestinationCrs(project.crs())
ext = paths.extent() if paths else project.mapLayer("runout_elevation").extent()
ext.scale(1.15)
ms.setExtent(ext)
ms.setOutputSize(QSize(1000, 1000))
ms.setBackgroundColor(QColor("white"))
image = QImage(ms.outputSize(), QImage.Format_ARGB32)
image.fill(QColor("white"))
painter = QPainter(image)
job = QgsMapRendererCustomPainterJob(ms, painter)
job.start()
job.waitForFinished()
painter.end()
image.save(png)
labeling = job.takeLabelingResults()
placed = {}
if labeling is not None:
    for lab in labeling.allLabels():
        placed[lab.layerID] = placed.get(lab.layerID, 0) + 1
report["labels_placed"] = placed
print(json.dumps(report, indent=1))
sys.stdout.flush()
os._exit(0)
