"""The algorithms' input layers as files runout can read: a layer backed by
a file GDAL reads is passed as it is; a memory or database layer, or a
selection of features, is exported to a GeoPackage for the run."""

import os

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsProcessingException,
    QgsProcessingFeatureSourceDefinition,
    QgsProviderRegistry,
    QgsRasterLayer,
    QgsVectorFileWriter,
)


def raster_file(layer, what):
    """The file (or GDAL path: /vsicurl/..., a VRT) behind a raster layer."""
    if not isinstance(layer, QgsRasterLayer) or layer.providerType() != "gdal":
        raise QgsProcessingException(
            f"the {what} must be a raster layer GDAL reads (a GeoTIFF, a "
            "VRT, ...): save it as a GeoTIFF first"
        )
    parts = QgsProviderRegistry.instance().decodeUri("gdal", layer.source())
    path = parts.get("path") or layer.source()
    # A local file made absolute (the job file is written elsewhere); a
    # GDAL path such as /vsicurl/... as it is.
    return os.path.abspath(path) if os.path.exists(path) else path


def dem_crs(layer, path):
    """The CRS QGIS gives the DEM layer, as `dem_crs` for runout, where the
    file has none or another: QGIS's word wins (a user who set the layer's
    CRS meant it). None where the file's own CRS is the layer's."""
    crs = layer.crs()
    if not crs.isValid():
        return None
    own = ""
    try:
        from osgeo import gdal

        ds = gdal.Open(path)
        own = ds.GetProjection() if ds is not None else ""
    except Exception:  # noqa: BLE001 (no GDAL bindings: say the layer's CRS)
        own = ""
    if own and QgsCoordinateReferenceSystem.fromWkt(own) == crs:
        return None
    return crs.authid() or crs.toWkt()


def _selected_only(parameters, name):
    value = parameters.get(name)
    return (
        isinstance(value, QgsProcessingFeatureSourceDefinition)
        and value.selectedFeaturesOnly
    )


def vector_file(alg, parameters, name, context, folder, stem):
    """(path, layer name or None) of the vector input `name`, exporting it
    into `folder` as STEM.gpkg where runout could not read it as it is.
    None when the optional input is not given."""
    if parameters.get(name) in (None, ""):
        return None
    layer = alg.parameterAsVectorLayer(parameters, name, context)
    if (
        layer is not None
        and layer.providerType() == "ogr"
        and not _selected_only(parameters, name)
    ):
        parts = QgsProviderRegistry.instance().decodeUri("ogr", layer.source())
        # Absolute: the job file is written elsewhere (a layer loaded by a
        # script from a relative path keeps it relative).
        path = os.path.abspath(parts["path"]) if parts.get("path") else ""
        if path and os.path.exists(path) and not parts.get("subset"):
            return path, parts.get("layerName") or None
    source = alg.parameterAsSource(parameters, name, context)
    if source is None:
        raise QgsProcessingException(f"cannot read the layer given as {name}")
    path = os.path.join(folder, f"{stem}.gpkg")
    options = QgsVectorFileWriter.SaveVectorOptions()
    options.driverName = "GPKG"
    options.layerName = stem
    writer = QgsVectorFileWriter.create(
        path,
        source.fields(),
        source.wkbType(),
        source.sourceCrs(),
        context.transformContext(),
        options,
    )
    if writer.hasError() != QgsVectorFileWriter.NoError:
        raise QgsProcessingException(
            f"cannot write {path}: {writer.errorMessage()}"
        )
    for feature in source.getFeatures():
        writer.addFeature(feature)
    del writer
    return path, stem
