"""Asking the user whether runout may be installed into QGIS's Python,
and doing it (install.py), from the Plugins menu or the message QGIS
shows at start when no runout is found."""

from qgis.core import QgsApplication
from qgis.PyQt.QtCore import QCoreApplication, Qt
from qgis.PyQt.QtWidgets import QFileDialog, QMessageBox, QProgressDialog

from processing.core.ProcessingConfig import ProcessingConfig

from . import install

TITLE = "Install runout"


def configured_wheels():
    value = ProcessingConfig.getSetting(install.WHEELS_SETTING)
    return value.strip() if isinstance(value, str) else ""


def offer(parent=None):
    """Explains what an install does and, with the user's consent, runs
    it. Returns the runout installed (or already there), or None."""
    why = install.refusal()
    if why:
        QMessageBox.information(parent, TITLE, why[0].upper() + why[1:])
        return install.installed()
    wheels = configured_wheels()
    py = install.python() or "python"
    box = QMessageBox(parent)
    box.setWindowTitle(TITLE)
    box.setIcon(QMessageBox.Question)
    box.setText(
        "The runout algorithms need the runout program. Install it into "
        "QGIS's own Python, for this user?")
    source = (f"from the folder of wheels {wheels} (no network)"
              if wheels else "from PyPI (the network)")
    box.setInformativeText(
        f"This runs\n\n{' '.join(install.command(py, wheels or None))}\n\n"
        f"which installs the runout program {source} into "
        f"{install.user_scripts()}, with its GDAL and PROJ data. Nothing "
        f"else is changed, and no runout installed otherwise is replaced.")
    go = box.addButton("Install", QMessageBox.AcceptRole)
    folder = box.addButton("From a folder of wheels...",
                           QMessageBox.ActionRole)
    box.addButton(QMessageBox.Cancel)
    box.exec_()
    if box.clickedButton() is folder:
        wheels = QFileDialog.getExistingDirectory(
            parent, "The folder holding runout-*.whl")
        if not wheels:
            return None
    elif box.clickedButton() is not go:
        return None
    progress = QProgressDialog("Installing runout...", None, 0, 0, parent)
    progress.setWindowTitle(TITLE)
    progress.setWindowModality(Qt.WindowModal)
    progress.show()
    try:
        path, version = install.install(
            wheels or None, tick=QCoreApplication.processEvents)
    except install.InstallError as e:
        progress.close()
        QMessageBox.warning(parent, TITLE, f"runout was not installed: {e}.")
        return None
    progress.close()
    # The algorithms' parameters take their defaults and choices from the
    # runout now installed.
    provider = QgsApplication.processingRegistry().providerById("runout")
    if provider is not None:
        provider.refreshAlgorithms()
    QMessageBox.information(
        parent, TITLE,
        f"Installed {version} at {path}. The runout algorithms in the "
        f"Processing Toolbox use it.")
    return path
