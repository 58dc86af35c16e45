"""What each page of a run's atlas shows, measured in QGIS: for every page
the map item's scale and the scale its extent and frame size give, which of
its path's features lie outside the map, where the tables end and in which
order their rows are, which items are left out of the export, the labels
placed and whose features they belong to; and on the first path's page a
render of the terrain alone (on the first page of a path with results), with the spread of its grey values and the
strength of any periodic striping.

Used by check_project.py; `pages(project, layout, folder)` returns a dict.
"""
import numpy as np
from qgis.core import (
    QgsExpression,
    QgsExpressionContextUtils,
    QgsSymbolLayer,
    QgsFeatureRequest,
    QgsLayoutItemMap,
    QgsLayoutObject,
    QgsMapRendererSequentialJob,
    QgsProperty,
)
from qgis.PyQt.QtCore import QSizeF

# The layers whose features belong to one path and must be on its page.
PATH_LAYERS = ("paths", "beta_points", "runout_lines", "runout_points", "pressure_envelope_polygons", "pressure_envelope")


def _exported(item):
    """Is the item in the exported page (its data-defined exclusion false)?"""
    prop = item.dataDefinedProperties().property(QgsLayoutObject.ExcludeFromExports)
    if not prop or not prop.isActive():
        return not item.excludeFromExports()
    value, ok = prop.valueAsBool(item.createExpressionContext(), False)
    return not value


def _box(item):
    p, s = item.positionWithUnits(), item.sizeWithUnits()
    return [p.x(), p.y(), p.x() + s.width(), p.y() + s.height()]


def _table(layout, uuid):
    """A table's frame on the page, its content width and its rows."""
    frame = layout.itemByUuid("{" + uuid + "-frame}")
    table = frame.multiFrame()
    table.refreshAttributes()
    rows = [[str(cell) for cell in row] for row in table.contents()]
    box = _box(frame)
    return {
        "exported": _exported(frame),
        "frame": box,
        "right_edge_mm": box[0] + table.totalWidth(),
        "bottom_edge_mm": box[1] + table.totalHeight(),
        "rows": rows,
    }


def _terrain(project, mapitem, path):
    """The terrain alone (hillshade over the DEM) as the page prints it at
    300 dpi: the spread of its grey values, and striping: the strongest
    peak of the spectrum of the columns' (and rows') mean gradient over the
    spectrum's median. Cells drawn nearest-neighbour put a step every cell
    width, a peak of about 110 on the avaGar sample; terrain resampled
    smoothly gives about 20."""
    dpi = 300.0
    size_mm = mapitem.sizeWithUnits()
    px = QSizeF(size_mm.width() / 25.4 * dpi, size_mm.height() / 25.4 * dpi)
    ms = mapitem.mapSettings(mapitem.extent(), px, dpi, False)
    ms.setLayers([project.mapLayer("runout_hillshade"), project.mapLayer("runout_elevation")])
    job = QgsMapRendererSequentialJob(ms)
    job.start()
    job.waitForFinished()
    image = job.renderedImage()
    image.save(path)
    w, h = image.width(), image.height()
    ptr = image.constBits()
    ptr.setsize(image.byteCount())
    a = np.frombuffer(ptr, np.uint8).reshape(h, image.bytesPerLine() // 4, 4)[:, :w, :3].astype(float)
    grey = a @ np.array([0.299, 0.587, 0.114])
    alpha_ok = (a.sum(axis=2) > 0) & (a.sum(axis=2) < 3 * 254)
    g = grey[alpha_ok]

    def peak(axis):
        # Only pixels with terrain on both sides.
        inside = (alpha_ok[:, 1:] & alpha_ok[:, :-1]) if axis == 1 else (alpha_ok[1:, :] & alpha_ok[:-1, :])
        d = np.where(inside, np.abs(np.diff(grey, axis=axis)), 0)
        mean = d.sum(axis=1 - axis) / np.maximum(inside.sum(axis=1 - axis), 1)
        spectrum = np.abs(np.fft.rfft(mean - mean.mean()))[4:]
        return float(spectrum.max() / np.median(spectrum)) if spectrum.size else 0.0

    def seam(axis):
        # A row (or column) whose mean grey stands off its two neighbours'
        # mean: a line across the terrain that the terrain does not have.
        # Only rows with terrain across most of their width count.
        full = alpha_ok.mean(axis=1 - axis) > 0.5
        sums = np.where(alpha_ok, grey, 0).sum(axis=1 - axis)
        counts = np.maximum(alpha_ok.sum(axis=1 - axis), 1)
        m = sums / counts
        off = np.abs(m[1:-1] - (m[:-2] + m[2:]) / 2)
        ok = full[1:-1] & full[:-2] & full[2:]
        return float(off[ok].max()) if ok.any() else 0.0

    return {
        "row_seam": max(seam(0), seam(1)),
        "pixels": int(g.size),
        "grey_std": float(g.std()) if g.size else 0.0,
        "grey_p5_p95": [float(np.percentile(g, 5)), float(np.percentile(g, 95))] if g.size else [0, 0],
        "stripe_peak": max(peak(0), peak(1)),
    }


def _labels(project, mapitem):
    """The labels the page's map places: (layer, the feature's path_id)."""
    ms = mapitem.mapSettings(mapitem.extent(), QSizeF(1200, 1260), 150, True)
    job = QgsMapRendererSequentialJob(ms)
    job.start()
    job.waitForFinished()
    out = []
    results = job.takeLabelingResults()
    for lab in results.allLabels() if results else []:
        layer = project.mapLayer(lab.layerID)
        f = layer.getFeature(lab.featureId)
        out.append([layer.id(), f["path_id"] if "path_id" in f.fields().names() else None])
    return out


def _colours(project, mapitem, pid):
    """The run-out lines' colours on this page as QGIS evaluates their
    style: [(feature's path_id, "#rrggbb")]."""
    layer = project.mapLayer("runout_runout_lines")
    out = []
    if layer is None:
        return out
    ctx = mapitem.createExpressionContext()
    ctx.appendScope(QgsExpressionContextUtils.layerScope(layer))
    # Clones: a category's symbol lives only as long as its category.
    by_rank = {str(c.value()): c.symbol().clone() for c in layer.renderer().categories()}
    for f in layer.getFeatures():
        ctx.setFeature(f)
        symbol_layer = by_rank[str(f["scenario_rank"])].symbolLayer(0)
        prop = symbol_layer.dataDefinedProperties().property(QgsSymbolLayer.PropertyStrokeColor)
        colour, _ = prop.valueAsColor(ctx, symbol_layer.color())
        out.append([f["path_id"], colour.name()])
    return out


def _text_needs(label):
    """A label's text's widest line and the height of its lines wrapped
    at the box's width (mm), each line measured by QGIS at the label's font."""
    import math
    text, box_w = label.text(), label.sizeWithUnits().width()
    widest, lines, line_h = 0.0, 0, 0.0
    for line in label.currentText().split("\n"):
        label.setText(line or " ")
        need = label.sizeForText()
        widest, line_h = max(widest, need.width()), need.height()
        # sizeForText's width runs up to some 10 % over what Qt draws: a
        # line that just fits is not counted twice.
        lines += max(1, math.ceil(need.width() / (box_w * 1.1)))
    label.setText(text)
    return [widest, lines * line_h]


def _legend_needs(legend):
    """The size the legend's entries need on this page (mm): QGIS sizes
    the box to its contents, and the item's own size is put back."""
    size = legend.sizeWithUnits()
    legend.setResizeToContents(True)
    legend.adjustBoxSize()
    need = legend.sizeWithUnits()
    legend.setResizeToContents(False)
    legend.attemptResize(size)
    return [need.width(), need.height()]


def pages(project, layout, folder):
    atlas = layout.atlas()
    mapitem = layout.itemById("runout-map")
    out = {"pages": []}
    atlas.beginRender()
    terrain_done = False
    for i in range(atlas.count()):
        atlas.seekTo(i)
        f = atlas.layout().reportContext().feature()
        kind, pid = f["kind"], f["path_id"]
        ext = mapitem.extent()
        w_mm = mapitem.sizeWithUnits().width()
        page = {
            "kind": kind,
            "path_id": pid,
            "status": f["status"],
            "scale": mapitem.scale(),
            # The scale the extent and the frame give: metres of map over
            # metres of paper.
            "scale_from_extent": ext.width() / (w_mm / 1000.0),
            "crs": mapitem.crs().authid(),
            "extent": [ext.xMinimum(), ext.yMinimum(), ext.xMaximum(), ext.yMaximum()],
            "outside": [],
            "items": {},
        }
        lines = project.mapLayer("runout_runout_lines")
        page["runout_lines"] = sum(1 for _ in lines.getFeatures()) if lines else 0
        if kind == "path":
            request = QgsFeatureRequest().setFilterExpression('"path_id" = ' + QgsExpression.quotedValue(pid))
            lines = project.mapLayer("runout_runout_lines")
            page["runout_lines"] = sum(1 for _ in lines.getFeatures(request)) if lines else 0
            page["page_scale"] = f["scale"]
            for name in PATH_LAYERS:
                layer = project.mapLayer("runout_" + name)
                if layer is None:
                    continue
                for feat in layer.getFeatures(request):
                    if not ext.contains(feat.geometry().boundingBox()):
                        page["outside"].append(name)
        for item in layout.items():
            if hasattr(item, "id") and item.id().startswith("runout-") and not item.id().endswith("-frame"):
                entry = {"exported": _exported(item), "box": _box(item)}
                if hasattr(item, "currentText"):
                    entry["text"] = item.currentText()
                    # The size the text needs at its font (mm): its widest
                    # line, and the height of its lines as they wrap in the box.
                    entry["needed"] = _text_needs(item)
                if item.id() == "runout-legend":
                    entry["needed"] = _legend_needs(item)
                page["items"][item.id()] = entry
        page["scenarios"] = _table(layout, "runout-table")
        page["overview"] = _table(layout, "runout-overview")
        page["overview_scenarios"] = _table(layout, "runout-overview-scenarios")
        page["labels"] = _labels(project, mapitem)
        page["runout_line_colours"] = _colours(project, mapitem, pid)
        if kind == "path" and f["status"] == "ok" and not terrain_done:
            out["terrain"] = _terrain(project, mapitem, folder + "/terrain.png")
            terrain_done = True
        out["pages"].append(page)
    atlas.endRender()
    out["page_size_mm"] = [layout.pageCollection().page(0).pageSize().width(), layout.pageCollection().page(0).pageSize().height()]
    return out
