"""A run's layers into the project, in a group named after the job, styled
as the run styled them (the GeoPackage's default styles); and on request
its terrain and print atlas, as runout.qgs has them."""

import html
import json
import os
import re

from qgis.core import (
    QgsAction,
    QgsPrintLayout,
    QgsRasterLayer,
    QgsReadWriteContext,
    QgsVectorLayer,
)
from qgis.PyQt.QtCore import QUrl
from qgis.PyQt.QtXml import QDomDocument

from . import binary

# The group runout.qgs hides when it opens.
ZONES_GROUP = "Zones per scenario"


def tree(exe):
    """The run's map layers, top to bottom, as runout itself lists them
    (`runout layers --json`: the GeoPackage's tables with their title,
    group and whether shown): [(table, title, group, shown)]. The terrain,
    the scenarios' table and the atlas's pages (layers runout does not
    draw) stay in runout.qgs."""
    try:
        _, said, _ = binary.output([exe, "layers", "--json"])
        listed = json.loads(said)
    except (OSError, ValueError) as e:
        raise RuntimeError(
            f"{exe} layers --json did not list the layers ({e}): is runout "
            f"{exe} a runout of this plugin's version?"
        )
    return [
        (entry["name"], entry["title"], entry["group"], entry["shown"])
        for entry in listed
        if entry["source"] == "gpkg"
        and entry["geometry"] in ("point", "line", "polygon")
        and entry["style"] != "none"
    ]


def _layer(gpkg, table, title):
    layer = QgsVectorLayer(f"{gpkg}|layername={table}", title, "ogr")
    return layer if layer.isValid() else None


def _link_plots(layer, out):
    """A path's long-profile plot as its map tip and an action."""
    folder = QUrl.fromLocalFile(out).toString()
    layer.setMapTipTemplate(
        '<b>[% "path_id" %]</b> [% "status" %]<br>'
        f'<img src="{folder}/[% "plot" %]" width="640">'
    )
    action = QgsAction(
        QgsAction.OpenUrl,
        "Open long-profile plot",
        f'{folder}/[% "plot" %]',
        "",
        False,
        "Plot",
        {"Field", "Feature", "Canvas"},
    )
    layer.actions().addAction(action)


def add_to_project(out, name, project, exe):
    """Adds the map layers of the run in `out` to `project` in a group
    `name` at the top, with runout.qgs's subgroups (the per-scenario zones
    hidden, the envelope's lines shown only where it has no polygons);
    `exe` is the runout that lists them. Returns the layers added, by
    table."""
    gpkg = os.path.join(out, "runout.gpkg")
    listed = tree(exe)
    group = project.layerTreeRoot().insertGroup(0, name)
    found = [
        (t, title, sub, shown, _layer(gpkg, t, title))
        for t, title, sub, shown in listed
    ]
    found = [f for f in found if f[4] is not None]
    polygons = any(t == "pressure_envelope_polygons" for t, *_ in found)
    added, subgroups = {}, {}
    for table, _, sub, shown, layer in found:
        if table == "paths":
            _link_plots(layer, out)
        if sub not in subgroups:
            subgroups[sub] = group.addGroup(sub)
            subgroups[sub].setItemVisibilityChecked(sub != ZONES_GROUP)
        project.addMapLayer(layer, False)
        node = subgroups[sub].addLayer(layer)
        node.setItemVisibilityChecked(
            shown and not (table == "pressure_envelope" and polygons)
        )
        added[table] = layer
    return added


def _xml(text):
    return (
        text.replace("&", "&amp;")
        .replace("<", "&lt;")
        .replace(">", "&gt;")
        .replace('"', "&quot;")
        .replace("'", "&apos;")
    )


def _maplayer(qgs, layer_id):
    """The <maplayer> element of runout.qgs with this id, as text."""
    for m in re.finditer(r"<maplayer .*?</maplayer>", qgs, re.S):
        if f"<id>{layer_id}</id>" in m.group(0):
            return m.group(0)
    return None


def _styled(layer, maplayer_xml):
    """The layer styled as runout.qgs styles it (its renderer, pipe, blend
    mode and conditional styles)."""
    doc = QDomDocument()
    doc.setContent(
        "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'><qgis>"
        + maplayer_xml
        + "</qgis>"
    )
    element = doc.documentElement().firstChildElement("maplayer")
    layer.readSymbology(element, "", QgsReadWriteContext())
    return layer


def _variables(qgs):
    """runout.qgs's project variables (name -> value)."""
    names = re.search(
        r'<variableNames type="QStringList">(.*?)</variableNames>', qgs, re.S
    )
    values = re.search(
        r'<variableValues type="QStringList">(.*?)</variableValues>',
        qgs,
        re.S,
    )
    if not names or not values:
        return {}
    value = re.compile(r"<value>(.*?)</value>", re.S)
    return {
        html.unescape(n): html.unescape(v)
        for n, v in zip(
            value.findall(names.group(1)), value.findall(values.group(1))
        )
    }


def add_atlas(out, name, project, ids=None):
    """Adds the run's terrain (the DEM's hillshade multiplied over its
    colours, as runout.qgs draws them), its atlas pages and scenarios'
    tables (hidden), and runout.qgs's print layout with its atlas, to
    `project`, in the group `name`. `ids`: the layer ids the run's layers
    got in this project, by table (from add_to_project), so that the
    layout's legend and tables find them. Returns the layout's name."""
    with open(os.path.join(out, "runout.qgs"), encoding="utf-8") as f:
        qgs = f.read()
    ids = dict(ids or {})
    root = project.layerTreeRoot()
    group = root.findGroup(name) or root.insertGroup(0, name)
    gpkg = os.path.join(out, "runout.gpkg")
    # The run's CRS, which its layers carry: the DEM's, or the one QGIS
    # gave a DEM file that has none (kept on the terrain drawn from it).
    pages = _layer(gpkg, "atlas_pages", "atlas pages")
    run_crs = pages.crs() if pages is not None else None
    terrain = group.findGroup("Terrain") or group.addGroup("Terrain")
    for table, title in (("hillshade", "hillshade"), ("elevation", "DEM")):
        element = _maplayer(qgs, f"runout_{table}")
        source = re.search(r"<datasource>(.*?)</datasource>", element).group(1)
        source = html.unescape(source)
        if not source.startswith("/vsi") and not os.path.isabs(source):
            source = os.path.normpath(os.path.join(out, source))
        layer = _styled(QgsRasterLayer(source, title, "gdal"), element)
        if (
            run_crs is not None
            and run_crs.isValid()
            and not layer.crs().isValid()
        ):
            layer.setCrs(run_crs)
        project.addMapLayer(layer, False)
        terrain.addLayer(layer)
        ids[table] = layer.id()
    tables = group.addGroup("Tables")
    tables.setItemVisibilityChecked(False)
    for table, title in (
        ("runout", "scenarios (table)"),
        ("atlas_pages", "atlas pages"),
    ):
        layer = _layer(gpkg, table, title)
        if layer is None:
            continue
        element = _maplayer(qgs, f"runout_{table}")
        if element:
            _styled(layer, element)
        project.addMapLayer(layer, False)
        tables.addLayer(layer).setItemVisibilityChecked(False)
        ids[table] = layer.id()
    text = re.search(r"<Layout .*?</Layout>", qgs, re.S).group(0)
    text = text.replace("./runout.gpkg|layername=", _xml(gpkg) + "|layername=")
    text = text.replace(
        "@project_folder", "&apos;" + _xml(out.replace("'", "''")) + "&apos;"
    )
    # Longest first: runout_runout is the start of runout_runout_lines.
    for table in sorted(ids, key=len, reverse=True):
        for before, after in (('"', '"'), ("&apos;", "&apos;"), (">", "<")):
            text = text.replace(
                f"{before}runout_{table}{after}",
                f"{before}{ids[table]}{after}",
            )
    # The run's time and runout's version are variables of runout.qgs, not
    # of this project: the pages get their values.
    for variable, value in _variables(qgs).items():
        text = text.replace(
            "@" + variable,
            "&apos;" + _xml(value.replace("'", "''")) + "&apos;",
        )
    doc = QDomDocument()
    doc.setContent(text)
    layout = QgsPrintLayout(project)
    layout.readXml(doc.documentElement(), doc, QgsReadWriteContext())
    title = layout.name()
    if project.layoutManager().layoutByName(title) is not None:
        title = f"{title}: {name}"
    layout.setName(title)
    project.layoutManager().addLayout(layout)
    return title
