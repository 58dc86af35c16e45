"""A run's layers into the project, in a group named after the job, styled
as the run styled them (the GeoPackage's default styles)."""

import os

from qgis.core import QgsAction, QgsVectorLayer
from qgis.PyQt.QtCore import QUrl

# Top to bottom, grouped, titled and shown as in the run's runout.qgs
# (runout's src/io/output/project.rs): (table, title, subgroup, shown).
TREE = [
    ("runout_lines", "run-out lines", "Run-out", True),
    ("runout_points", "run-out points", "Run-out", False),
    ("beta_points", "beta points", "Paths", True),
    ("paths", "paths", "Paths", True),
    ("pressure_envelope_polygons", "pressure (envelope)", "Hazard envelope", True),
    ("speed_envelope_polygons", "speed (envelope)", "Hazard envelope", False),
    ("pressure_envelope", "pressure along the path (envelope)", "Hazard envelope", True),
    ("speed_envelope", "speed along the path (envelope)", "Hazard envelope", False),
    ("pressure_zone_polygons", "pressure zones", "Zones per scenario", False),
    ("speed_zone_polygons", "speed zones", "Zones per scenario", False),
    ("pressure_zones", "pressure zones along the path", "Zones per scenario", False),
    ("speed_zones", "speed zones along the path", "Zones per scenario", False),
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


def add_to_project(out, name, project):
    """Adds the map layers of the run in `out` to `project` in a group
    `name` at the top, with runout.qgs's subgroups (the per-scenario zones
    hidden, the envelope's lines shown only where it has no polygons);
    returns the layers added."""
    gpkg = os.path.join(out, "runout.gpkg")
    group = project.layerTreeRoot().insertGroup(0, name)
    found = [(t, title, sub, shown, _layer(gpkg, t, title)) for t, title, sub, shown in TREE]
    found = [f for f in found if f[4] is not None]
    polygons = any(t == "pressure_envelope_polygons" for t, *_ in found)
    added, subgroups = [], {}
    for table, _, sub, shown, layer in found:
        if table == "paths":
            _link_plots(layer, out)
        if sub not in subgroups:
            subgroups[sub] = group.addGroup(sub)
            subgroups[sub].setItemVisibilityChecked(sub != "Zones per scenario")
        project.addMapLayer(layer, False)
        node = subgroups[sub].addLayer(layer)
        node.setItemVisibilityChecked(shown and not (table == "pressure_envelope" and polygons))
        added.append(layer)
    return added
