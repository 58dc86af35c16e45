"""Opens a run's runout.qgs in QGIS (headless) as a user would and reports
what QGIS makes of it, as JSON in CHECK_DIR/check.json: every layer (valid, CRS, feature
count, renderer, categories or rules, labels), the atlas exported to PDF
(pages) and each page measured (tests/qgis/atlas_pages.py), a render of the map to PNG with the labels QGIS placed, how many
parts each path's envelope polygons dissolve into, and report.html read by
an XML parser.

Usage: /usr/bin/python3 check_project.py RUN_FOLDER CHECK_DIR
(CHECK_DIR also gets atlas.pdf, map.png and page.png, to look at.)
Run with QT_QPA_PLATFORM=offscreen. QGIS 3.22 may crash in exitQgis(), so
the script leaves with os._exit after writing its report.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
import atlas_pages  # noqa: E402
from qgis.core import (  # noqa: E402
    QgsLayoutExporter,
    QgsMapRendererCustomPainterJob,
    QgsGeometry,
    QgsMapSettings,
    QgsProject,
    QgsRasterLayer,
    QgsVectorLayer,
)
from qgis.PyQt.QtCore import QSize  # noqa: E402
from qgis.PyQt.QtGui import QColor, QImage, QPainter  # noqa: E402

run, check = sys.argv[1:3]
pdf, png, page_png = (os.path.join(check, f) for f in ("atlas.pdf", "map.png", "page.png"))
app = harness.start_qgis(check)
report = {"layers": {}, "errors": []}
project = QgsProject.instance()
report["read"] = project.read(os.path.join(run, "runout.qgs"))
report["project_crs"] = project.crs().authid() if project.crs().isValid() else None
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
        # Each field's name as QGIS shows it (its alias, where it has one).
        entry["shown_as"] = {f.name(): layer.attributeDisplayName(i) for i, f in enumerate(layer.fields())}
    elif isinstance(layer, QgsRasterLayer):
        entry["renderer"] = layer.renderer().type() if layer.renderer() else None
        entry["multiply"] = layer.blendMode() == QPainter.CompositionMode_Multiply
        if entry["renderer"] == "singlebandpseudocolor":
            shader = layer.renderer().shader().rasterShaderFunction()
            entry["range"] = [shader.minimumValue(), shader.maximumValue()]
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
    with open(pdf, "rb") as f:
        report["atlas"]["pdf_pages"] = len(re.findall(rb"/Type\s*/Page(?!s)", f.read()))
    # The first page as an image too, to look at.
    atlas.beginRender()
    atlas.first()
    QgsLayoutExporter(lay).exportToImage(page_png, QgsLayoutExporter.ImageExportSettings())
    atlas.endRender()
    report["atlas"].update(atlas_pages.pages(project, lay, check))

# The map as the project opens: visible layers, zoomed to the paths.
parts = {}
# Each path's envelope polygons and each scenario's zone polygons, dissolved:
# one part where they tile the path without gaps.
for name in ("pressure_envelope_polygons", "speed_envelope_polygons", "pressure_zone_polygons", "speed_zone_polygons"):
    layer = project.mapLayer("runout_" + name)
    if layer is None:
        continue
    by_path = {}
    for f in layer.getFeatures():
        key = f["path_id"] if "envelope" in name else f["path_id"] + " " + f["scenario"]
        by_path.setdefault(key, []).append(f.geometry())
    parts[name] = {}
    for p, g in by_path.items():
        union = QgsGeometry.unaryUnion(g)  # kept: constGet() points into it
        parts[name][p] = union.constGet().partCount()
report["dissolved_parts"] = parts

# report.html: well-formed, and the paths it names.
try:
    page = ET.parse(os.path.join(run, "report.html")).getroot()
    ns = "{http://www.w3.org/1999/xhtml}"
    report["report_html"] = {
        "well_formed": True,
        "figures": [fig.findtext(ns + "figcaption") for fig in page.iter(ns + "figure")],
        "plots": sum(1 for _ in page.iter("{http://www.w3.org/2000/svg}svg")),
    }
except ET.ParseError as e:
    report["report_html"] = {"well_formed": False, "error": str(e)}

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
harness.finish(report, check)
