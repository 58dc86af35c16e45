"""Registers the runout Processing provider with QGIS, and in QGIS's
window the Plugins > runout > Install runout... action, offered at start
when no runout is found."""

from qgis.core import Qgis, QgsApplication
from qgis.PyQt.QtWidgets import QAction, QPushButton

from . import binary, install_dialog
from .provider import RunoutProvider

MENU = "&runout"


class RunoutPlugin:
    def __init__(self, iface=None):
        self.iface = iface
        self.provider = None
        self.action = None

    def initProcessing(self):  # noqa: N802
        self.provider = RunoutProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()
        if self.iface is None:
            return
        window = self.iface.mainWindow()
        self.action = QAction("Install runout...", window)
        self.action.triggered.connect(self.install)
        self.iface.addPluginToMenu(MENU, self.action)
        if binary.locate() is None:
            bar = self.iface.messageBar()
            message = bar.createMessage(
                "runout", "the runout program was not found")
            button = QPushButton("Install runout...")
            button.clicked.connect(self.install)
            message.layout().addWidget(button)
            bar.pushWidget(message, Qgis.Warning)

    def install(self):
        parent = self.iface.mainWindow() if self.iface else None
        install_dialog.offer(parent)

    def unload(self):
        if self.action is not None and self.iface is not None:
            self.iface.removePluginMenu(MENU, self.action)
            self.action = None
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
