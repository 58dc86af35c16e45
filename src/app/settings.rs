//! A run's settings: from a job file (`runout.toml`) and from flags, the
//! flags winning. Every job-file key is the flag's name with `_` for `-`.

use crate::app::error::{fatal, FatalError};
use crate::io::output::options::{OutputKind, PlotFormat, VectorFormat};
use clap::{Args, ValueEnum};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `--model`: the science's models (`science::ranges::ModelChoice`), whose
/// names are the flag's values and the job file's.
pub use crate::science::ranges::ModelChoice as ModelName;

impl ValueEnum for ModelName {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::LazyLock<Vec<ModelName>> = std::sync::LazyLock::new(ModelName::all);
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()).help(self.words()))
    }
}

impl Serialize for ModelName {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for ModelName {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        ModelName::named(&name).ok_or_else(|| {
            let names: Vec<&str> = ModelName::all().into_iter().map(ModelName::name).collect();
            serde::de::Error::custom(format!("unknown model '{name}': one of {}", names.join(", ")))
        })
    }
}

/// What `runout run` and `runout fit` both read: the inputs, the profile
/// step, the beta point and the output folder. Each field is a
/// flag and a key of the job file; unset fields take the defaults
/// documented here.
#[derive(Debug, Clone, Default, Args, Deserialize, Serialize)]
pub struct InputSettings {
    /// DEM: any raster GDAL opens (GeoTIFF, .asc, VRT, /vsicurl/...), in a projected CRS in metres.
    #[arg(long, value_name = "RASTER")]
    pub dem: Option<PathBuf>,
    /// CRS of a DEM that carries none (an .asc without .prj), e.g. EPSG:31287.
    #[arg(long, value_name = "CRS")]
    pub dem_crs: Option<String>,
    /// Path centrelines: any line layer GDAL opens (GeoJSON, GeoPackage, Shapefile, FlatGeobuf).
    #[arg(long, value_name = "LAYER")]
    pub paths: Option<PathBuf>,
    /// The layer of --paths to read, where the source holds several (a GeoPackage). [default: the first]
    #[arg(long, value_name = "NAME")]
    pub paths_layer: Option<String>,
    /// Attribute holding the path id; the feature id where a feature lacks it. Named explicitly, the layer must have it. [default: id]
    #[arg(long, value_name = "FIELD")]
    pub id_field: Option<String>,
    /// Split points: a point layer; above a path's split point no beta or run-out point is taken.
    #[arg(long, value_name = "LAYER")]
    pub split_points: Option<PathBuf>,
    /// The layer of --split-points to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub split_points_layer: Option<String>,
    /// Beta points drawn by hand: a line layer; where a short line crosses a path, that crossing is the path's beta point instead of the rule's (a path's `beta_x_m` attribute does the same by distance from the top).
    #[arg(long, value_name = "LAYER")]
    pub beta_lines: Option<PathBuf>,
    /// The layer of --beta-lines to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub beta_lines_layer: Option<String>,
    /// Farthest a split point may lie from its path (m). [default: 100]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub split_max_dist: Option<f64>,
    /// Output directory. [default: out]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Horizontal profile step (m). [default: 10, or the DEM cell size where larger]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub ds: Option<f64>,
    /// Beta-point threshold slope (degrees). [default: 10]
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub beta_angle: Option<f64>,
    /// Shortest unbroken run below the threshold for the beta point (m). [default: 30]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub beta_min_run: Option<f64>,
}

/// Everything a run needs. Each field is a flag of `runout run` and a key of
/// the job file; unset fields take the defaults documented here.
#[derive(Debug, Clone, Default, Args, Deserialize, Serialize)]
pub struct Settings {
    /// The inputs, the profile and the beta point: shared with `runout fit`.
    #[command(flatten)]
    #[serde(flatten)]
    pub inputs: InputSettings,
    /// Run-out model. [default: gumbel]
    #[arg(long, value_enum)]
    pub model: Option<ModelName>,
    /// Non-exceedance probabilities for the Gumbel model, comma-separated. [default: 0.5,0.8,0.9,0.95,0.99]
    #[arg(long, value_name = "P,...", value_delimiter = ',', allow_negative_numbers = true)]
    pub p: Option<Vec<f64>>,
    /// Gumbel range preset (see `runout ranges`). [default: western-norway]
    #[arg(long, value_name = "NAME")]
    pub range: Option<String>,
    /// A fit.json from `runout fit`: its u and b replace --range (model gumbel); model ab-fit takes its regression.
    #[arg(long, value_name = "FILE")]
    pub fit: Option<PathBuf>,
    /// Gumbel location u of the run-out ratio (with --b, instead of --range).
    #[arg(long, value_name = "U", allow_negative_numbers = true)]
    pub u: Option<f64>,
    /// Gumbel scale b of the run-out ratio (with --u).
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    pub b: Option<f64>,
    /// A range per region: a polygon layer whose `range` attribute names a preset (`runout ranges`) or a fit.json (relative to the layer's folder); each path takes the range of the polygon its top lies in (a path's own `range` attribute wins), and a path in no polygon the run's --range, --fit or --u/--b where one is given.
    #[arg(long, value_name = "LAYER")]
    pub ranges: Option<PathBuf>,
    /// The layer of --ranges to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub ranges_layer: Option<String>,
    /// Continue each path straight beyond its last vertex by up to M metres (sampling the DEM), so that a run-out past the drawn end is found; rows that use it say so in extended_m. [default: 0]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub extend_runout: Option<f64>,
    /// How far a run-out point beyond the beta point may lie above it (m) before the scenario is outside the model (a run-out up a valley's far side): such a scenario keeps its numbers but is not ok. [default: 10]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub rise_tolerance: Option<f64>,
    /// Length of each run-out line across the path (m), at most 10 km. [default: 200]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub line_width: Option<f64>,
    /// Worker threads; 0 means one per core; 1 writes runout.gpkg on the one worker too, not on a thread of its own. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Run only shard K of N: the paths whose id hashes to K-1 modulo N (a Slurm array task, a Kubernetes indexed Job), each shard into its own --out.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The most of the DEM a run holds at once (MB): three quarters as GDAL's block cache, a quarter as the decoded tiles the workers share. [default: 256]
    #[arg(long, value_name = "MB")]
    pub cache_mb: Option<usize>,
    /// Friction at the top, mu0 of eq. 16 (a path's `mu0` attribute wins). [default: 0.2, Table I]
    #[arg(long, value_name = "MU", allow_negative_numbers = true)]
    pub mu0: Option<f64>,
    /// Exponent n of eq. 16, 0 to 1 (a path's `n` attribute wins). [default: Table I by beta: 1 at 20 deg or less, 0.5 at 30, 0 at 40 or more]
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub n: Option<f64>,
    /// Air drag D_air of the maximum-drag bound (1/m). [default: 0.0003, i.e. 1/3333]
    #[arg(long, value_name = "PER_M", allow_negative_numbers = true)]
    pub d_air: Option<f64>,
    /// Add centripetal drag mu_bar / r, r from the parabola fitted to the profile. [default: false]
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub centripetal: Option<bool>,
    /// Flow depth h (m): with --density-ratio and --roughness, D_air comes from eq. 10 instead of --d-air.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub flow_depth: Option<f64>,
    /// Density ratio rho_t / rho of the turbulent air/dust layer to the flow, for eq. 10.
    #[arg(long, value_name = "RATIO", allow_negative_numbers = true)]
    pub density_ratio: Option<f64>,
    /// Roughness height k (m), for eq. 10.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub roughness: Option<f64>,
    /// Length of the avalanche flow L0 (m), for eq. 10. [default: 100]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub flow_length: Option<f64>,
    /// Flow density rho for impact pressure P = rho u^2 (kg/m^3). [default: 300]
    #[arg(long, value_name = "KG_M3", allow_negative_numbers = true)]
    pub rho: Option<f64>,
    /// Speed class breaks for speed zones (m/s), comma-separated. [default: 5,10,20,30,40]
    #[arg(long, value_name = "U,...", value_delimiter = ',', allow_negative_numbers = true)]
    pub speed_breaks: Option<Vec<f64>>,
    /// Pressure class breaks for pressure zones (kPa), comma-separated. [default: 3,30, the Swiss yellow/blue/red]
    #[arg(long, value_name = "P,...", value_delimiter = ',', allow_negative_numbers = true)]
    pub pressure_breaks: Option<Vec<f64>>,
    /// Width of the zone polygons (m) for paths without a `width` attribute; without either, zones are lines only.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub zone_width: Option<f64>,
    /// Which speed bound the zones map. [default: no-drag]
    #[arg(long, value_enum)]
    pub zone_bound: Option<ZoneBound>,
    /// Write a long-profile plot of each path (profiles/ID.svg). [default: true]
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub plots: Option<bool>,
    /// Long-profile plot formats, comma-separated: svg, png. [default: svg]
    #[arg(long, value_name = "FORMAT,...", value_delimiter = ',', value_enum)]
    pub plot_format: Option<Vec<PlotFormat>>,
    /// The scenario the zone layers show when opened (the others are one click away in the legend): p=0.99, 0.99, -1 SD or -1. [default: the most extreme requested]
    #[arg(long, value_name = "SCENARIO", allow_hyphen_values = true)]
    pub map_scenario: Option<String>,
    /// The atlas's map scales (the N of 1:N), comma-separated: each page is drawn at the smallest that holds its path with a margin (the overview, past the largest, at the next of 1, 2, 2.5 or 5 times a power of ten). [default: 2500,5000,10000,25000,50000]
    #[arg(long, value_name = "N,...", value_delimiter = ',')]
    pub map_scales: Option<Vec<u32>>,
    /// The map sheet's title, on every atlas page (job file: `title` in a `[map]` table). [default: none]
    #[arg(long, value_name = "TEXT")]
    pub map_title: Option<String>,
    /// The project the map is made for, in the pages' signing block (job file: `[map]` `project`).
    #[arg(long, value_name = "TEXT")]
    pub map_project: Option<String>,
    /// The client, in the signing block (job file: `[map]` `client`).
    #[arg(long, value_name = "TEXT")]
    pub map_client: Option<String>,
    /// Who made the map, in the signing block (job file: `[map]` `author`).
    #[arg(long, value_name = "TEXT")]
    pub map_author: Option<String>,
    /// Who checked it, in the signing block (job file: `[map]` `checked_by`).
    #[arg(long, value_name = "TEXT")]
    pub map_checked_by: Option<String>,
    /// A disclaimer printed at the foot of every page (job file: `[map]` `disclaimer`).
    #[arg(long, value_name = "TEXT")]
    pub map_disclaimer: Option<String>,
    /// Which outputs to write, comma-separated: paths.csv, runout.csv, profiles.csv, speeds.csv, zones (the per-scenario zone layers), envelope, plots, report, project. [default: all]
    #[arg(long, value_name = "OUTPUT,...", value_delimiter = ',', value_enum)]
    pub outputs: Option<Vec<OutputKind>>,
    /// Vector formats of the map layers, comma-separated: gpkg (runout.gpkg, with styles), geojson, fgb (FlatGeobuf, NAME.fgb, for big layers). [default: gpkg,geojson]
    #[arg(long, value_name = "FORMAT,...", value_delimiter = ',', value_enum)]
    pub vector_format: Option<Vec<VectorFormat>>,
    /// Write the QGIS project runout.qgs (layers, styles and a print atlas of one page per path). [default: true]
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub project: Option<bool>,
}

/// The speed bound that speed and pressure zones are drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ZoneBound {
    /// No air drag: the design (upper) bound.
    NoDrag,
    /// Maximum air drag: the lower bound.
    MaxDrag,
}

macro_rules! overlay {
    ($ty:ident, $hi:expr, $lo:expr, { $($extra:tt)* }, $($f:ident),*) => {
        $ty { $($extra)* $($f: $hi.$f.or($lo.$f)),* }
    };
}

impl InputSettings {
    /// These settings, with `lower`'s filling what these leave unset.
    pub fn over(self, lower: InputSettings) -> InputSettings {
        overlay!(
            InputSettings,
            self,
            lower,
            {},
            dem,
            dem_crs,
            paths,
            paths_layer,
            id_field,
            split_points,
            split_points_layer,
            beta_lines,
            beta_lines_layer,
            split_max_dist,
            out,
            ds,
            beta_angle,
            beta_min_run
        )
    }

    pub fn has_inputs(&self) -> bool {
        self.dem.is_some() || self.paths.is_some()
    }
}

impl Settings {
    /// Reads a job file; relative input paths are taken from the file's folder.
    pub fn from_job_file(path: &Path) -> Result<Settings, FatalError> {
        use crate::io::input::small_file::{read_small, JOB_FILE_LIMIT};
        let text =
            read_small(path, JOB_FILE_LIMIT).map_err(|why| fatal(format!("job file {}: {why}", path.display())))?;
        let mut table: toml::Table =
            toml::from_str(&text).map_err(|e| fatal(format!("job file {}: {e}", path.display())))?;
        map_table(&mut table, path)?;
        check_keys(&table, path)?;
        let mut s: Settings = table.clone().try_into().map_err(|e| {
            // Named by its key: the value that cannot be read.
            let culprit = table.iter().find(|(k, v)| {
                let mut one = toml::Table::new();
                one.insert(k.to_string(), (*v).clone());
                one.try_into::<Settings>().is_err()
            });
            match culprit {
                Some((k, v)) => fatal(format!("job file {}: {k} = {v}: {e}", path.display())),
                None => fatal(format!("job file {}: {e}", path.display())),
            }
        })?;
        let base = path.parent().unwrap_or(Path::new(""));
        for p in [
            &mut s.inputs.dem,
            &mut s.inputs.paths,
            &mut s.inputs.split_points,
            &mut s.inputs.beta_lines,
            &mut s.ranges,
            &mut s.fit,
        ]
        .into_iter()
        .flatten()
        {
            if p.is_relative() && !p.to_string_lossy().starts_with("/vsi") {
                *p = crate::io::input::in_folder(base, p);
            }
        }
        Ok(s)
    }

    /// These settings, with `lower`'s filling what these leave unset. The
    /// Gumbel range is one choice made by any of `range`, `fit`, `u` and
    /// `b`: where these settings make it, none of `lower`'s four is kept
    /// (a job's u and b never beat a --range or --fit flag).
    pub fn over(self, mut lower: Settings) -> Settings {
        if self.range.is_some() || self.fit.is_some() || self.u.is_some() || self.b.is_some() {
            (lower.range, lower.fit, lower.u, lower.b) = (None, None, None, None);
        }
        let inputs = self.inputs.over(lower.inputs);
        overlay!(
            Settings,
            self,
            lower,
            { inputs, },
            model,
            p,
            range,
            fit,
            u,
            b,
            ranges,
            ranges_layer,
            extend_runout,
            rise_tolerance,
            line_width,
            threads,
            shard,
            cache_mb,
            mu0,
            n,
            d_air,
            centripetal,
            flow_depth,
            density_ratio,
            roughness,
            flow_length,
            rho,
            speed_breaks,
            pressure_breaks,
            zone_width,
            zone_bound,
            plots,
            plot_format,
            map_scenario,
            map_scales,
            map_title,
            map_project,
            map_client,
            map_author,
            map_checked_by,
            map_disclaimer,
            outputs,
            vector_format,
            project
        )
    }

    pub fn has_inputs(&self) -> bool {
        self.inputs.has_inputs()
    }
}

/// The keys of a job file's `[map]` table, each the flag `--map-KEY`.
pub const MAP_KEYS: [&str; 6] = ["title", "project", "client", "author", "checked_by", "disclaimer"];

/// A job file's `[map]` table (the map sheet's title and signing block)
/// as the `map_*` keys its flags read.
fn map_table(table: &mut toml::Table, path: &Path) -> Result<(), FatalError> {
    let Some(map) = table.remove("map") else { return Ok(()) };
    let toml::Value::Table(map) = map else {
        return Err(fatal(format!(
            "job file {}: map must be a table ([map] with {})",
            path.display(),
            MAP_KEYS.join(", ")
        )));
    };
    for (k, v) in map {
        if !MAP_KEYS.contains(&k.as_str()) {
            return Err(fatal(format!(
                "job file {}: [map] has no key `{k}`: its keys are {}",
                path.display(),
                MAP_KEYS.join(", ")
            )));
        }
        let flat = format!("map_{k}");
        if table.contains_key(&flat) {
            return Err(fatal(format!("job file {}: [map] {k} and {flat} both given: give one", path.display())));
        }
        table.insert(flat, v);
    }
    Ok(())
}

/// The keys a job file may hold: the flags of `runout run`, `_` for `-`.
pub fn job_keys() -> Vec<String> {
    let cmd = <Settings as Args>::augment_args(clap::Command::new("run"));
    cmd.get_arguments().map(|a| a.get_id().to_string()).collect()
}

/// A key no flag has is a typo: named, with the nearest key.
fn check_keys(table: &toml::Table, path: &Path) -> Result<(), FatalError> {
    let known = job_keys();
    for key in table.keys() {
        if !known.iter().any(|k| k == key) {
            let nearest = known
                .iter()
                .map(|k| (strsim::levenshtein(k, key), k))
                .min()
                .filter(|(d, _)| *d <= 3)
                .map_or(String::new(), |(_, k)| format!(" (did you mean `{k}`?)"));
            return Err(fatal(format!(
                "job file {}: unknown field `{key}`{nearest}: job-file keys are the flags of `runout run --help` with '_' for '-'",
                path.display()
            )));
        }
    }
    Ok(())
}
