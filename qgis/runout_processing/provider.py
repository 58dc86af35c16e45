"""The runout Processing provider: its algorithms and its one setting, the
runout executable."""

import os

from qgis.core import QgsProcessingProvider
from qgis.PyQt.QtGui import QIcon

from processing.core.ProcessingConfig import ProcessingConfig, Setting

from . import binary
from .fit_algorithm import RunoutFitAlgorithm
from .run_algorithm import RunoutRunAlgorithm


class RunoutProvider(QgsProcessingProvider):
    def id(self):
        return "runout"

    def name(self):
        return "runout (snow avalanches)"

    def longName(self):  # noqa: N802
        return "runout: snow-avalanche run-out, speeds and pressures"

    def icon(self):
        return QIcon(os.path.join(os.path.dirname(__file__), "icon.svg"))

    def load(self):
        ProcessingConfig.settingIcons[self.name()] = self.icon()
        ProcessingConfig.addSetting(
            Setting(
                self.name(),
                binary.SETTING,
                "runout executable (empty: runout on PATH)",
                "",
                valuetype=Setting.FILE,
            )
        )
        ProcessingConfig.readSettings()
        self.refreshAlgorithms()
        return True

    def unload(self):
        ProcessingConfig.removeSetting(binary.SETTING)

    def loadAlgorithms(self):  # noqa: N802
        self.addAlgorithm(RunoutRunAlgorithm())
        self.addAlgorithm(RunoutFitAlgorithm())
