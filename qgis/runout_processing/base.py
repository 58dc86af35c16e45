"""What the provider's algorithms share: their group, and their help and
names as class attributes."""

from qgis.core import QgsProcessingAlgorithm


class AvalancheAlgorithm(QgsProcessingAlgorithm):
    """Set NAME, TITLE and HELP in a subclass."""

    NAME = TITLE = HELP = ""

    def createInstance(self):  # noqa: N802
        return type(self)()

    def name(self):
        return self.NAME

    def displayName(self):  # noqa: N802
        return self.TITLE

    def group(self):
        return "Snow avalanches"

    def groupId(self):  # noqa: N802
        return "avalanches"

    def shortHelpString(self):  # noqa: N802
        return self.HELP
