//! What the writers need of a run's settings, and the choices of outputs
//! and formats (`--outputs`, `--vector-format`, `--plot-format`).

use crate::io::output::table::RunColumns;
use clap::ValueEnum;
use serde::{Deserialize, Serialize};

/// What the writers need of a run's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// The run-out model's name, for the `model` column.
    pub model: String,
    /// The model in words, with its parameters and their source, for the
    /// map's page.
    pub model_words: String,
    /// Length of the run-out lines across the path (m).
    pub line_width: f64,
    /// Zone polygon width for paths without a `width` attribute.
    pub zone_width: Option<f64>,
    pub plots: bool,
    pub plot_formats: Vec<PlotFormat>,
    /// The run's scenarios, in model order.
    pub levels: Vec<crate::science::runout::Level>,
    /// The scenario the zone layers show by default.
    pub map_scenario: crate::science::runout::Level,
    /// Write runout.qgs.
    pub project: bool,
    /// The outputs to write (`--outputs`).
    pub outputs: Vec<OutputKind>,
    /// The map layers' formats (`--vector-format`).
    pub vector_formats: Vec<VectorFormat>,
    /// What the run has that some columns apply to (`p` to a Gumbel run,
    /// `sd` to a regression run, the band's to a range with the
    /// bootstrap's fits): the GeoJSON files leave out the columns that do
    /// not apply (`table::Applies`). None: every column is written.
    pub columns: Option<RunColumns>,
    /// The run is kept to one thread (`--threads 1`): runout.gpkg is
    /// written between the other files rather than on a thread of its own.
    /// (GDAL still builds the file's first spatial index on a thread of its
    /// own: without it the file's bytes differ.)
    pub one_thread: bool,
    /// The atlas's scales (1:N, ascending): each page takes the smallest
    /// that holds its path (`pages::STANDARD_SCALES` by default).
    pub map_scales: Vec<u32>,
    /// The paths are continued past their drawn ends (`--extend-runout`):
    /// the `path_extensions` layer.
    pub extension: bool,
    /// The map sheet's title and signing block.
    pub sheet: MapSheet,
}

/// What the atlas pages say of the map itself: its title, and the
/// signing block (project, client, author, checked by) and disclaimer.
/// Empty fields are left off the page.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MapSheet {
    pub title: String,
    pub project: String,
    pub client: String,
    pub author: String,
    pub checked_by: String,
    pub disclaimer: String,
}

impl MapSheet {
    /// The signing block's fields given, as (heading, text).
    ///
    /// ```
    /// use runout::io::output::options::MapSheet;
    /// let s = MapSheet { project: "Lawinenkataster".into(), checked_by: "A. Muster".into(), ..Default::default() };
    /// assert_eq!(s.signing(), vec![("Project", "Lawinenkataster"), ("Checked by", "A. Muster")]);
    /// ```
    pub fn signing(&self) -> Vec<(&'static str, &str)> {
        [
            ("Project", &self.project),
            ("Client", &self.client),
            ("Author", &self.author),
            ("Checked by", &self.checked_by),
        ]
        .into_iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(k, v)| (k, v.as_str()))
        .collect()
    }
}

impl OutputOptions {
    pub fn wants(&self, kind: OutputKind) -> bool {
        self.outputs.contains(&kind)
    }

    pub fn writes(&self, format: VectorFormat) -> bool {
        self.vector_formats.contains(&format)
    }

    /// The run-outs have intervals (a fitted range with the bootstrap's
    /// fits): the map has its `runout_band` layer.
    pub fn runout_band(&self) -> bool {
        self.columns.is_some_and(|c| c.band)
    }

    /// Options of a run of `levels` with every output, for tests.
    #[cfg(test)]
    pub fn for_levels(levels: Vec<crate::science::runout::Level>) -> OutputOptions {
        OutputOptions {
            model: "gumbel".into(),
            model_words: "Gumbel run-out ratio".into(),
            line_width: 200.0,
            zone_width: None,
            plots: true,
            plot_formats: vec![PlotFormat::Svg],
            map_scenario: levels[0],
            levels,
            project: true,
            outputs: OutputKind::value_variants().to_vec(),
            vector_formats: vec![VectorFormat::Gpkg],
            columns: None,
            map_scales: crate::io::output::pages::STANDARD_SCALES.to_vec(),
            extension: false,
            sheet: MapSheet::default(),
            one_thread: false,
        }
    }

    /// A scenario's rank among the run's (`runout::ranks`): 1 for the
    /// shortest run-out, the most extreme last.
    pub fn rank(&self, level: crate::science::runout::Level) -> usize {
        let ranks = crate::science::runout::ranks(&self.levels);
        self.levels.iter().position(|l| *l == level).map_or(0, |i| ranks[i])
    }
}

/// An output a run can write (`--outputs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, ValueEnum, Deserialize, Serialize)]
pub enum OutputKind {
    #[value(name = "paths.csv")]
    #[serde(rename = "paths.csv")]
    PathsCsv,
    #[value(name = "runout.csv")]
    #[serde(rename = "runout.csv")]
    RunoutCsv,
    #[value(name = "profiles.csv")]
    #[serde(rename = "profiles.csv")]
    ProfilesCsv,
    #[value(name = "speeds.csv")]
    #[serde(rename = "speeds.csv")]
    SpeedsCsv,
    /// The per-scenario speed and pressure zone layers.
    #[value(name = "zones")]
    #[serde(rename = "zones")]
    Zones,
    /// The hazard envelope layers.
    #[value(name = "envelope")]
    #[serde(rename = "envelope")]
    Envelope,
    #[value(name = "plots")]
    #[serde(rename = "plots")]
    Plots,
    #[value(name = "report")]
    #[serde(rename = "report")]
    Report,
    #[value(name = "project")]
    #[serde(rename = "project")]
    Project,
}

/// A vector format of the map layers (`--vector-format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum VectorFormat {
    Gpkg,
    Geojson,
    Fgb,
}

/// A file format of the long-profile plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlotFormat {
    Svg,
    Png,
}
