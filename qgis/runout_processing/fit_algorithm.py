"""Processing algorithm: calibrate a mountain range from observed extreme
run-outs with `runout fit`."""

import os
import tempfile
import json
import shutil

from qgis.core import (
    QgsProcessing,
    QgsProcessingOutputFile,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)

from .base import AvalancheAlgorithm
from . import binary, defaults, inputs, runner

HELP = (
    "Fits a mountain range's Gumbel run-out-ratio distribution (u, b) and its "
    "alpha-beta regression from observed extreme run-outs: one point per "
    "path, where the largest avalanche on record stopped.\n\n"
    "The output folder receives fit.json (give it as FIT to "
    '"Avalanche run-out and speeds" '
    "to map the range's own scenarios: Gumbel from the fit, or the fitted "
    "regression with ab-fit), fit_paths.csv and the Gumbel plot "
    "fit_gumbel.svg. BOOTSTRAP resamples of the paths (runout's default "
    "where left empty, seeded by SEED) give the 95 % intervals of u, b and "
    "of the run-out ratio x_p at p = 0.5 to 0.99: in fit.json, in the "
    "outputs U_LOW to B_HIGH, and "
    "shaded on the Gumbel plot. Paths whose run-out lies above their beta "
    "point or off the path are left out and listed in the log; a fit needs at "
    "least 5 paths."
)


class RunoutFitAlgorithm(AvalancheAlgorithm):
    DEM, PATHS, RUNOUTS, ID_FIELD, SPLIT_POINTS = (
        "DEM", "PATHS", "RUNOUTS", "ID_FIELD", "SPLIT_POINTS"
    )
    BETA_LINES = "BETA_LINES"
    MATCH_MAX_DIST, WITH_ZPP, OUTPUT = "MATCH_MAX_DIST", "WITH_ZPP", "OUTPUT"
    BOOTSTRAP, SEED = "BOOTSTRAP", "SEED"

    NAME = "runout_fit"
    TITLE = "Calibrate a range from observed run-outs (runout fit)"
    HELP = HELP

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(
            QgsProcessingParameterRasterLayer(
                self.DEM, "DEM (projected CRS in metres)"
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.PATHS, "Avalanche paths", [QgsProcessing.TypeVectorLine]
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.RUNOUTS,
                "Observed extreme run-outs",
                [QgsProcessing.TypeVectorPoint],
            )
        )
        self.addParameter(
            QgsProcessingParameterField(
                self.ID_FIELD,
                "Id field of paths and run-outs (default: id; a run-out "
                "without one goes to the nearest path)",
                parentLayerParameterName=self.PATHS,
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.SPLIT_POINTS,
                "Split points",
                [QgsProcessing.TypeVectorPoint],
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.BETA_LINES,
                "Beta lines (drawn across paths: each crossing is that path's "
                "beta point)",
                [QgsProcessing.TypeVectorLine],
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterNumber(
                self.MATCH_MAX_DIST,
                "Farthest a run-out may lie from its path "
                f"(m; {defaults.words('match_max_dist')})",
                QgsProcessingParameterNumber.Double,
                optional=True,
                minValue=0.01,
            )
        )
        self.addParameter(
            QgsProcessingParameterBoolean(
                self.WITH_ZPP,
                "Regression with z'' (curvature)",
                defaultValue=False,
            )
        )
        self.addParameter(
            QgsProcessingParameterNumber(
                self.BOOTSTRAP,
                "Bootstrap resamples for the 95 % intervals (0: none; else at "
                f"least 100; {defaults.words('bootstrap')})",
                QgsProcessingParameterNumber.Integer,
                defaultValue=defaults.value("bootstrap"),
                optional=True,
                minValue=0,
                maxValue=100000,
            )
        )
        self.addParameter(
            QgsProcessingParameterNumber(
                self.SEED,
                "Bootstrap seed (the same seed gives the same intervals; "
                f"{defaults.words('seed')})",
                QgsProcessingParameterNumber.Integer,
                defaultValue=defaults.value("seed"),
                optional=True,
                minValue=0,
            )
        )
        self.addParameter(
            QgsProcessingParameterFolderDestination(
                self.OUTPUT, "Output folder"
            )
        )
        self.addOutput(QgsProcessingOutputFile("FIT", "Fit file (fit.json)"))
        self.addOutput(
            QgsProcessingOutputFile(
                "GUMBEL_PLOT", "Gumbel plot (fit_gumbel.svg)"
            )
        )
        self.addOutput(QgsProcessingOutputNumber("U", "Gumbel u"))
        self.addOutput(QgsProcessingOutputNumber("B", "Gumbel b"))
        self.addOutput(
            QgsProcessingOutputNumber("PATHS_FITTED", "Paths fitted")
        )
        for name, title in [
            ("U_LOW", "u, 95 % interval's low end"),
            ("U_HIGH", "u, 95 % interval's high end"),
            ("B_LOW", "b, 95 % interval's low end"),
            ("B_HIGH", "b, 95 % interval's high end"),
        ]:
            self.addOutput(QgsProcessingOutputNumber(name, title))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        exe = binary.find()
        out = os.path.abspath(
            self.parameterAsString(parameters, self.OUTPUT, context)
        )
        staging = tempfile.mkdtemp(prefix="runout-fit-")
        try:
            args = [
                exe,
                "fit",
                "--dem",
                inputs.raster_file(
                    self.parameterAsRasterLayer(parameters, self.DEM, context),
                    "DEM",
                ),
            ]
            for name, flag, stem in [
                (self.PATHS, "--paths", "paths"),
                (self.RUNOUTS, "--runouts", "runouts"),
                (self.SPLIT_POINTS, "--split-points", "split_points"),
                (self.BETA_LINES, "--beta-lines", "beta_lines"),
            ]:
                found = inputs.vector_file(
                    self, parameters, name, context, staging, stem
                )
                if found:
                    path, layer = found
                    args += [flag, path] + (
                        [f"{flag}-layer", layer] if layer else []
                    )
            id_field = self.parameterAsString(
                parameters, self.ID_FIELD, context
            )
            if id_field:
                args += ["--id-field", id_field]
            if parameters.get(self.MATCH_MAX_DIST) not in (None, ""):
                args += [
                    "--match-max-dist",
                    str(
                        self.parameterAsDouble(
                            parameters, self.MATCH_MAX_DIST, context
                        )
                    ),
                ]
            if self.parameterAsBool(parameters, self.WITH_ZPP, context):
                args.append("--with-zpp")
            for key, flag in ((self.BOOTSTRAP, "--bootstrap"),
                              (self.SEED, "--seed")):
                if parameters.get(key) not in (None, ""):
                    value = self.parameterAsInt(parameters, key, context)
                    args += [flag, str(value)]
            args += ["--out", out, "--progress", "json"]
            _, end, _ = runner.run(args, feedback)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
        with open(os.path.join(out, "fit.json"), encoding="utf-8") as f:
            fit = json.load(f)
        gumbel = fit.get("gumbel", {})
        interval = fit.get("gumbel_bootstrap") or {}
        feedback.setProgress(100)
        return {
            "FIT": os.path.join(out, "fit.json"),
            "GUMBEL_PLOT": os.path.join(out, "fit_gumbel.svg"),
            "U": gumbel.get("u"),
            "B": gumbel.get("b"),
            "PATHS_FITTED": (end or {}).get(
                "paths_fitted", gumbel.get("n")
            ),
            "U_LOW": interval.get("u", {}).get("low"),
            "U_HIGH": interval.get("u", {}).get("high"),
            "B_LOW": interval.get("b", {}).get("low"),
            "B_HIGH": interval.get("b", {}).get("high"),
        }
