"""A run's layers into the project, in a group named after the job, styled
as the run styled them (the GeoPackage's default styles)."""

import json
import os
import subprocess

from qgis.core import QgsAction, QgsVectorLayer
from qgis.PyQt.QtCore import QUrl

# The group runout.qgs hides when it opens.
ZONES_GROUP = "Zones per scenario"


def tree(exe):
    """The run's map layers, top to bottom, as runout itself lists them
    (`runout layers --json`: the GeoPackage's tables with their title,
    group and whether shown): [(table, title, group, shown)]. The terrain,
    the scenarios' table and the atlas's pages (layers runout does not
    draw) stay in runout.qgs."""
    try:
        done = subprocess.run([exe, "layers", "--json"], capture_output=True, text=True, timeout=60)
        listed = json.loads(done.stdout)
    except (OSError, ValueError, subprocess.SubprocessError) as e:
        raise RuntimeError(f"{exe} layers --json did not list the layers ({e}): is runout {exe} a runout of this plugin's version?")
    return [
        (l["name"], l["title"], l["group"], l["shown"])
        for l in listed
        if l["source"] == "gpkg" and l["geometry"] in ("point", "line", "polygon") and l["style"] != "none"
    ]


def _layer(gpkg, table, title):
    layer = QgsVectorLayer(f"{gpkg}|layername={table}", title, "ogr")
    return layer if layer.isValid() else None


def _link_plots(layer, out):
    """A path's long-profile plot as its map tip and an action."""
    folder = QUrl.fromLocalFile(out).toString()
    layer.setMapTipTemplate(f'<b>[% "path_id" %]</b> [% "status" %]<br><img src="{folder}/[% "plot" %]" width="640">')
    action = QgsAction(QgsAction.OpenUrl, "Open long-profile plot", f'{folder}/[% "plot" %]', "", False, "Plot", {"Field", "Feature", "Canvas"})
    layer.actions().addAction(action)


def add_to_project(out, name, project, exe):
    """Adds the map layers of the run in `out` to `project` in a group
    `name` at the top, with runout.qgs's subgroups (the per-scenario zones
    hidden, the envelope's lines shown only where it has no polygons);
    `exe` is the runout that lists them. Returns the layers added."""
    gpkg = os.path.join(out, "runout.gpkg")
    listed = tree(exe)
    group = project.layerTreeRoot().insertGroup(0, name)
    found = [(t, title, sub, shown, _layer(gpkg, t, title)) for t, title, sub, shown in listed]
    found = [f for f in found if f[4] is not None]
    polygons = any(t == "pressure_envelope_polygons" for t, *_ in found)
    added, subgroups = [], {}
    for table, _, sub, shown, layer in found:
        if table == "paths":
            _link_plots(layer, out)
        if sub not in subgroups:
            subgroups[sub] = group.addGroup(sub)
            subgroups[sub].setItemVisibilityChecked(sub != ZONES_GROUP)
        project.addMapLayer(layer, False)
        node = subgroups[sub].addLayer(layer)
        node.setItemVisibilityChecked(shown and not (table == "pressure_envelope" and polygons))
        added.append(layer)
    return added
