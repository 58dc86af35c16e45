"""What every QGIS check script here shares: a QGIS with a settings profile
of its own (the user's QGIS settings are never touched), and the end that
writes the report and leaves before QGIS 3.22 can crash in exitQgis()."""

import json
import os
import sys
import zipfile

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def unpack_plugin(plugin_zip, folder):
    """The plugin's zip unpacked into FOLDER/plugins, as QGIS installs it,
    importable, with QGIS's own plugins (Processing); the plugins folder."""
    plugins = os.path.join(folder, "plugins")
    with zipfile.ZipFile(plugin_zip) as z:
        z.extractall(plugins)
    sys.path.insert(0, plugins)
    sys.path.append("/usr/share/qgis/python/plugins")
    return plugins


def sample_layers(repo):
    """The avaGar sample's DEM, paths and split points, added to the
    project as a user adds them from their files."""
    from qgis.core import QgsProject, QgsRasterLayer, QgsVectorLayer

    gar = os.path.join(repo, "samples", "avagar")
    dem = QgsRasterLayer(os.path.join(gar, "dem.tif"), "dem")
    paths = QgsVectorLayer(os.path.join(gar, "paths.geojson"), "paths", "ogr")
    split = QgsVectorLayer(
        os.path.join(gar, "split_points.geojson"), "split", "ogr")
    for layer in (dem, paths, split):
        QgsProject.instance().addMapLayer(layer)
    return dem, paths, split


def start_qgis(folder):
    """A headless QgsApplication whose settings live in FOLDER/profile."""
    from qgis.core import QgsApplication

    app = QgsApplication([], False, os.path.join(folder, "profile"))
    app.initQgis()
    return app


def finish(report, folder):
    """Writes `report` as FOLDER/check.json and ends the process."""
    with open(os.path.join(folder, "check.json"), "w") as f:
        json.dump(report, f, indent=1)
    sys.stdout.flush()
    os._exit(0)
