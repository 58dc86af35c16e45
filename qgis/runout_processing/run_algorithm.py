"""Processing algorithm: avalanche run-out and speeds (McClung 1990) with
`runout run`."""

import os
import shlex
import shutil
import tempfile

from qgis.core import (
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputFile,
    QgsProcessingOutputFolder,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsProject,
)

from .base import AvalancheAlgorithm
from . import binary, defaults, inputs, job, models, results, runner

HELP = (
    "Runs runout on the layers of the project: each path's long profile from "
    "the DEM, its beta point (where the slope first declines to the beta "
    "angle), the extreme run-out of each scenario (Gumbel run-out ratio for "
    "the probabilities given, or the alpha-beta regression's 0, -1, -2 and +1 "
    "SD), design speeds and impact pressures along the whole path, their "
    "classes and the envelope of the scenarios that stand (classes of "
    "pressure, not hazard zones: a zoning also needs the return period).\n\n"
    "The output folder receives the run whole (the previous run stays until "
    "the new one is complete; Cancel keeps it): runout.gpkg with every map "
    "layer styled, runout.qgs, report.html, the long-profile plots in "
    "profiles/, the CSV tables, and job/runout.toml, the job file of this "
    "run: `runout run job/runout.toml --out DIR` makes it again from the "
    "command line. A layer no file backs (a memory or database layer) or a "
    "selection is exported to job/ for the run.\n\n"
    "The run's layers are added to the project in a group named after the "
    "job; a path's long-profile plot is its map tip and its action "
    '"Open long-profile plot".\n\n'
    "Paths that fail, and scenarios without a result, are listed in the log "
    "with their reasons; the run still gives the others (exit code 2)."
)


def shown_as(parameter, decimals):
    """The number shown in the dialog with `decimals` places, as a user
    types it (10.0 degrees, 30 m), not Qt's six."""
    parameter.setMetadata({"widget_wrapper": {"decimals": decimals}})
    return parameter


class RunoutRunAlgorithm(AvalancheAlgorithm):
    DEM, PATHS, ID_FIELD, SPLIT_POINTS = (
        "DEM", "PATHS", "ID_FIELD", "SPLIT_POINTS"
    )
    BETA_LINES, RANGES = "BETA_LINES", "RANGES"
    MODEL, PROBABILITIES, FIT = "MODEL", "PROBABILITIES", "FIT"
    DS, BETA_ANGLE, BETA_MIN_RUN = "DS", "BETA_ANGLE", "BETA_MIN_RUN"
    ZONE_WIDTH, SPEED_BREAKS, PRESSURE_BREAKS = (
        "ZONE_WIDTH", "SPEED_BREAKS", "PRESSURE_BREAKS"
    )
    OUTPUT, JOB_NAME, LOAD = "OUTPUT", "JOB_NAME", "LOAD"
    # Advanced: job-file keys of runout run, by parameter: (key, label,
    # decimals the dialog shows).
    NUMBERS = {
        "EXTEND_RUNOUT": (
            "extend_runout",
            "Continue each path straight on past its end, into the run-out "
            "zone, by (m; {extend_runout})",
            0,
        ),
        "MU0": (
            "mu0",
            "Friction of the snow at the top of the path (mu0 of eq. 16; "
            "{mu0}, Table I; a path's mu0 attribute wins)",
            3,
        ),
        "N": (
            "n",
            "How fast friction grows down the path (exponent n of eq. 16; "
            "default by the beta angle, Table I; a path's n attribute wins)",
            3,
        ),
        "RHO": (
            "rho",
            "Density of the flowing snow, for the impact pressure "
            "(kg/m3, {rho})",
            0,
        ),
        "LINE_WIDTH": (
            "line_width",
            "Length of the run-out lines drawn across the path "
            "(m, {line_width})",
            0,
        ),
        "SPLIT_MAX_DIST": (
            "split_max_dist",
            "Farthest a split point may lie from its path "
            "(m, {split_max_dist})",
            0,
        ),
    }
    # The map sheet's texts on every atlas page: parameter -> (job-file
    # key, label).
    SHEET = {
        "MAP_TITLE": ("map_title", "Map title, on every atlas page"),
        "MAP_PROJECT": ("map_project", "Project, in the pages' signing block"),
        "MAP_CLIENT": ("map_client", "Client, in the signing block"),
        "MAP_AUTHOR": ("map_author", "Author, in the signing block"),
        "MAP_CHECKED_BY": (
            "map_checked_by", "Checked by, in the signing block"
        ),
        "MAP_DISCLAIMER": (
            "map_disclaimer", "Disclaimer at the foot of every page"
        ),
    }
    MAP_SCENARIO, PLOTS, THREADS, EXTRA = (
        "MAP_SCENARIO", "PLOTS", "THREADS", "EXTRA"
    )
    ZONE_BOUND, PLOT_FORMATS, ADD_ATLAS = (
        "ZONE_BOUND", "PLOT_FORMATS", "ADD_ATLAS"
    )
    # Choices: (label, job-file value).
    BOUNDS = [
        ("no air drag (the design speeds, the upper bound)", "no-drag"),
        ("maximum air drag (the lower bound)", "max-drag"),
    ]
    FORMATS = [("SVG", "svg"), ("PNG", "png")]

    def __init__(self):
        super().__init__()
        self._choices = None
        self._loaded = None
        self._atlas = None

    NAME = "runout_run"
    TITLE = "Avalanche run-out and speeds (McClung 1990)"
    HELP = HELP

    def choices(self):
        if self._choices is None:
            try:
                path = binary.find()
            except QgsProcessingException:
                path = None
            self._choices = models.choices(path)
        return self._choices

    def default_model(self):
        """The index of runout's default model among the choices (the
        Gumbel ratio with its default range), or None."""
        want = {"model": defaults.value("model"),
                "range": defaults.value("range")}
        for i, (_, settings) in enumerate(self.choices()):
            if settings == want:
                return i
        return None

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(
            QgsProcessingParameterRasterLayer(
                self.DEM, "Elevation model (DEM, in a projected CRS in metres)"
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.PATHS,
                "Avalanche paths (centrelines, top down)",
                [QgsProcessing.TypeVectorLine],
            )
        )
        self.addParameter(
            QgsProcessingParameterField(
                self.ID_FIELD,
                "Field naming each path (default: id, else the feature id)",
                parentLayerParameterName=self.PATHS,
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.SPLIT_POINTS,
                "Split points (where each path's track ends and its run-out "
                "zone begins)",
                [QgsProcessing.TypeVectorPoint],
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.BETA_LINES,
                "Beta lines (short lines drawn across paths: each crossing is "
                "that path's beta point, instead of the 10 degree rule's)",
                [QgsProcessing.TypeVectorLine],
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFeatureSource(
                self.RANGES,
                "Ranges by region (polygons whose range field names a Gumbel "
                "range or regression set, or a fit.json; each path takes the "
                "range of the polygon its top lies in)",
                [QgsProcessing.TypeVectorPolygon],
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterEnum(
                self.MODEL,
                "Run-out model",
                options=[c[0] for c in self.choices()],
                defaultValue=self.default_model(),
            )
        )
        self.addParameter(
            QgsProcessingParameterString(
                self.PROBABILITIES,
                "Gumbel model: non-exceedance probabilities of the run-out "
                f"(p, comma-separated; {defaults.words('p')})",
                defaultValue=defaults.text("p"),
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFile(
                self.FIT,
                "Fit file (fit.json of the calibration algorithm)",
                extension="json",
                optional=True,
            )
        )
        self.addParameter(
            shown_as(
                QgsProcessingParameterNumber(
                    self.DS,
                    "Spacing of the long profile's points "
                    f"(m; {defaults.words('ds')})",
                    QgsProcessingParameterNumber.Double,
                    optional=True,
                    minValue=0.01,
                ),
                1,
            )
        )
        self.addParameter(
            shown_as(
                QgsProcessingParameterNumber(
                    self.BETA_ANGLE,
                    "Slope angle that marks the beta point (degrees; "
                    f"{defaults.words('beta_angle')})",
                    QgsProcessingParameterNumber.Double,
                    defaultValue=defaults.value("beta_angle"),
                    optional=True,
                    minValue=0.1,
                    maxValue=89.9,
                ),
                1,
            )
        )
        self.addParameter(
            shown_as(
                QgsProcessingParameterNumber(
                    self.BETA_MIN_RUN,
                    "Beta point: the slope must stay below that angle for at "
                    f"least (m; {defaults.words('beta_min_run')})",
                    QgsProcessingParameterNumber.Double,
                    defaultValue=defaults.value("beta_min_run"),
                    optional=True,
                    minValue=0.0,
                ),
                0,
            )
        )
        self.addParameter(
            shown_as(
                QgsProcessingParameterNumber(
                    self.ZONE_WIDTH,
                    "Width of the class polygons along each path (m; a path's "
                    "width attribute wins)",
                    QgsProcessingParameterNumber.Double,
                    optional=True,
                    minValue=0.01,
                ),
                1,
            )
        )
        self.addParameter(
            QgsProcessingParameterString(
                self.SPEED_BREAKS,
                "Speed class breaks "
                f"(m/s, comma-separated; {defaults.words('speed_breaks')})",
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterString(
                self.PRESSURE_BREAKS,
                "Pressure class breaks (kPa, comma-separated; "
                f"{defaults.words('pressure_breaks')}: the Swiss zones' "
                "thresholds)",
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterFolderDestination(
                self.OUTPUT, "Output folder"
            )
        )
        self.addParameter(
            QgsProcessingParameterString(
                self.JOB_NAME,
                "Job name "
                "(the layer group's; default the output folder's name)",
                optional=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterBoolean(
                self.LOAD,
                "Add the run's layers to the project",
                defaultValue=True,
            )
        )
        self.addParameter(
            QgsProcessingParameterBoolean(
                self.ADD_ATLAS,
                "Add the run's terrain (hillshade over the DEM) and its print "
                "atlas to the project",
                defaultValue=False,
            )
        )
        advanced = []
        for key, (name, label, decimals) in self.NUMBERS.items():
            advanced.append(
                shown_as(
                    QgsProcessingParameterNumber(
                        key,
                        label.format(**{name: defaults.words(name)}),
                        QgsProcessingParameterNumber.Double,
                        optional=True,
                    ),
                    decimals,
                )
            )
        advanced += [
            QgsProcessingParameterString(key, label, optional=True)
            for key, (_, label) in self.SHEET.items()
        ]
        advanced += [
            QgsProcessingParameterString(
                self.MAP_SCENARIO,
                "Scenario the per-scenario class layers show when opened "
                "(e.g. p=0.99 or -1 SD; default: the most extreme)",
                optional=True,
            ),
            QgsProcessingParameterBoolean(
                self.PLOTS,
                "Draw each path's long-profile plot",
                defaultValue=True,
            ),
            QgsProcessingParameterEnum(
                self.PLOT_FORMATS,
                "Long-profile plot formats",
                options=[f[0] for f in self.FORMATS],
                allowMultiple=True,
                defaultValue=[0],
            ),
            QgsProcessingParameterEnum(
                self.ZONE_BOUND,
                "Speed bound the classes map",
                options=[b[0] for b in self.BOUNDS],
                defaultValue=next(
                    (i for i, b in enumerate(self.BOUNDS)
                     if b[1] == defaults.value("zone_bound")), None),
                optional=True,
            ),
            QgsProcessingParameterNumber(
                self.THREADS,
                "Worker threads (0: one per core; "
                f"{defaults.words('threads')})",
                QgsProcessingParameterNumber.Integer,
                defaultValue=defaults.value("threads"),
                optional=True,
                minValue=0,
            ),
            QgsProcessingParameterString(
                self.EXTRA,
                "More flags of runout run, as on the command line (e.g. "
                "--zone-bound drag --plot-format svg,png)",
                optional=True,
            ),
        ]
        for p in advanced:
            p.setFlags(
                p.flags() | QgsProcessingParameterDefinition.FlagAdvanced
            )
            self.addParameter(p)
        self.addOutput(QgsProcessingOutputFolder(self.OUTPUT, "Output folder"))
        self.addOutput(QgsProcessingOutputFile("JOB", "Job file of the run"))
        self.addOutput(
            QgsProcessingOutputFile(
                "PROJECT", "QGIS project of the run (runout.qgs)"
            )
        )
        self.addOutput(
            QgsProcessingOutputNumber(
                "EXIT_CODE", "Exit code (0 complete, 2 some results missing)"
            )
        )
        self.addOutput(QgsProcessingOutputNumber("PATHS", "Paths"))
        self.addOutput(
            QgsProcessingOutputNumber("PATHS_FAILED", "Paths without a result")
        )
        self.addOutput(
            QgsProcessingOutputNumber(
                "SCENARIOS_INCOMPLETE", "Scenarios without every result"
            )
        )

    def settings(self, parameters, context, folder):
        """The job's settings (job-file keys), the inputs exported into
        `folder` where they must be."""
        s = {}
        dem = self.parameterAsRasterLayer(parameters, self.DEM, context)
        s["dem"] = inputs.raster_file(dem, "DEM")
        s["dem_crs"] = inputs.dem_crs(dem, s["dem"])
        paths = inputs.vector_file(
            self, parameters, self.PATHS, context, folder, "paths"
        )
        s["paths"], s["paths_layer"] = paths
        s["id_field"] = (
            self.parameterAsString(parameters, self.ID_FIELD, context) or None
        )
        split = inputs.vector_file(
            self,
            parameters,
            self.SPLIT_POINTS,
            context,
            folder,
            "split_points",
        )
        if split:
            s["split_points"], s["split_points_layer"] = split
        beta_lines = inputs.vector_file(
            self, parameters, self.BETA_LINES, context, folder, "beta_lines"
        )
        if beta_lines:
            s["beta_lines"], s["beta_lines_layer"] = beta_lines
        regions = inputs.vector_file(
            self, parameters, self.RANGES, context, folder, "ranges"
        )
        if regions:
            s["ranges"], s["ranges_layer"] = regions
        label, model = self.choices()[
            self.parameterAsEnum(parameters, self.MODEL, context)
        ]
        fit = self.parameterAsFile(parameters, self.FIT, context)
        if model.get("fit") and not fit:
            raise QgsProcessingException(
                f"the model '{label}' takes its figures from a fit file: "
                "give FIT"
            )
        s["model"] = model["model"]
        s["range"] = model.get("range")
        s["fit"] = (
            os.path.abspath(fit)
            if fit and (model.get("fit") or model["model"] == "gumbel")
            else None
        )
        if s["fit"]:
            s["range"] = None
        given = parameters.get(self.PROBABILITIES) not in (None, "")
        if s["model"] == "gumbel" and given:
            s["p"] = job.numbers(
                self.parameterAsString(
                    parameters, self.PROBABILITIES, context
                ),
                "Probabilities",
            )
        if parameters.get(self.DS) not in (None, ""):
            s["ds"] = self.parameterAsDouble(parameters, self.DS, context)
        for key, name in ((self.BETA_ANGLE, "beta_angle"),
                          (self.BETA_MIN_RUN, "beta_min_run")):
            if parameters.get(key) not in (None, ""):
                s[name] = self.parameterAsDouble(parameters, key, context)
        if parameters.get(self.ZONE_WIDTH) not in (None, ""):
            s["zone_width"] = self.parameterAsDouble(
                parameters, self.ZONE_WIDTH, context
            )
        s["speed_breaks"] = job.numbers(
            self.parameterAsString(parameters, self.SPEED_BREAKS, context),
            "Speed class breaks",
        )
        s["pressure_breaks"] = job.numbers(
            self.parameterAsString(parameters, self.PRESSURE_BREAKS, context),
            "Pressure class breaks",
        )
        for key, (name, _, _) in self.NUMBERS.items():
            if parameters.get(key) not in (None, ""):
                s[name] = self.parameterAsDouble(parameters, key, context)
        s["map_scenario"] = (
            self.parameterAsString(parameters, self.MAP_SCENARIO, context)
            or None
        )
        for key, (name, _) in self.SHEET.items():
            s[name] = (
                self.parameterAsString(parameters, key, context) or ""
            ).strip() or None
        s["plots"] = self.parameterAsBool(parameters, self.PLOTS, context)
        formats = (
            self.parameterAsEnums(parameters, self.PLOT_FORMATS, context)
            or [0]
        )
        s["plot_format"] = [self.FORMATS[i][1] for i in sorted(formats)]
        if parameters.get(self.ZONE_BOUND) not in (None, ""):
            s["zone_bound"] = self.BOUNDS[
                self.parameterAsEnum(parameters, self.ZONE_BOUND, context)
            ][1]
        return s

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        exe = binary.find()
        out = os.path.abspath(
            self.parameterAsString(parameters, self.OUTPUT, context)
        )
        staging = tempfile.mkdtemp(prefix="runout-job-")
        try:
            settings = self.settings(parameters, context, staging)
            comment = (
                "runout job written by the QGIS plugin (runout_processing); "
                "run it again with\n"
                "  runout run runout.toml --out DIR"
            )
            job_path = os.path.join(staging, "runout.toml")
            with open(job_path, "w", encoding="utf-8") as f:
                f.write(job.toml(settings, comment))
            args = [exe, "run", job_path, "--out", out, "--progress", "json"]
            threads = self.parameterAsInt(parameters, self.THREADS, context)
            if threads:
                args += ["--threads", str(threads)]
            args += shlex.split(
                self.parameterAsString(parameters, self.EXTRA, context) or ""
            )
            # The job this plugin left in the folder with an earlier run is
            # not runout's file, and runout replaces a folder only when it
            # holds nothing but its own: moved aside for the run, and back
            # where the run fails and the folder keeps the earlier run.
            earlier = os.path.join(out, "job")
            aside = None
            if os.path.isdir(earlier):
                aside = tempfile.mkdtemp(prefix="runout-job-aside-")
                shutil.move(earlier, os.path.join(aside, "job"))
            code = 1
            try:
                code, end, _ = runner.run(args, feedback)
            finally:
                if aside:
                    if (
                        code == 1
                        and os.path.isdir(out)
                        and not os.path.exists(earlier)
                    ):
                        shutil.move(os.path.join(aside, "job"), earlier)
                    shutil.rmtree(aside, ignore_errors=True)
            # The job goes with the run: job/ beside its outputs, inputs
            # exported for it relative to it.
            kept = os.path.join(out, "job")
            os.makedirs(kept, exist_ok=True)
            for name in os.listdir(staging):
                shutil.copy2(
                    os.path.join(staging, name), os.path.join(kept, name)
                )
        finally:
            shutil.rmtree(staging, ignore_errors=True)
        with open(os.path.join(kept, "runout.toml"), encoding="utf-8") as f:
            text = f.read()
        with open(
            os.path.join(kept, "runout.toml"), "w", encoding="utf-8"
        ) as f:
            f.write(text.replace(staging + os.sep, ""))
        end = end or {}
        name = (
            self.parameterAsString(parameters, self.JOB_NAME, context)
            or os.path.basename(out.rstrip(os.sep))
        )
        self._loaded = (
            (out, name, exe)
            if self.parameterAsBool(parameters, self.LOAD, context)
            else None
        )
        self._atlas = (
            (out, name)
            if self.parameterAsBool(parameters, self.ADD_ATLAS, context)
            else None
        )
        feedback.setProgress(100)
        return {
            self.OUTPUT: out,
            "JOB": os.path.join(kept, "runout.toml"),
            "PROJECT": os.path.join(out, "runout.qgs"),
            "EXIT_CODE": code,
            "PATHS": end.get("paths", 0),
            "PATHS_FAILED": end.get("paths_failed", 0),
            "SCENARIOS_INCOMPLETE": (
                end.get("scenarios", 0) - end.get("scenarios_complete", 0)
            ),
        }

    def postProcessAlgorithm(self, context, feedback):  # noqa: N802
        # On the main thread: the layers go into the project here.
        project = context.project() or QgsProject.instance()
        ids = {}
        if self._loaded:
            out, name, exe = self._loaded
            added = results.add_to_project(out, name, project, exe)
            ids = {table: layer.id() for table, layer in added.items()}
            feedback.pushInfo(
                f"added {len(added)} layers to the group '{name}'"
            )
        if self._atlas:
            out, name = self._atlas
            layout = results.add_atlas(out, name, project, ids)
            feedback.pushInfo(
                f"added the terrain and the print layout '{layout}' "
                "(Project > Layouts)"
            )
        return {}
