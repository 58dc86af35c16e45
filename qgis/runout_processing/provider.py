"""The runout Processing provider: its algorithms and its settings, the
runout executable and the folder of wheels to install it from."""

import os

from qgis.core import QgsProcessingProvider
from qgis.PyQt.QtGui import QIcon

from processing.core.ProcessingConfig import ProcessingConfig, Setting

from . import binary, install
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
        ProcessingConfig.addSetting(
            Setting(
                self.name(),
                install.WHEELS_SETTING,
                "Folder of runout wheels to install from (empty: PyPI)",
                "",
                valuetype=Setting.FOLDER,
            )
        )
        ProcessingConfig.readSettings()
        self.refreshAlgorithms()
        return True

    def unload(self):
        ProcessingConfig.removeSetting(binary.SETTING)
        ProcessingConfig.removeSetting(install.WHEELS_SETTING)

    def loadAlgorithms(self):  # noqa: N802
        self.addAlgorithm(RunoutRunAlgorithm())
        self.addAlgorithm(RunoutFitAlgorithm())
