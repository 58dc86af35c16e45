"""QGIS plugin: the runout Processing provider."""


def classFactory(iface):  # noqa: N802 (QGIS's name)
    from .plugin import RunoutPlugin

    return RunoutPlugin(iface)
