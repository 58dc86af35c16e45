//! A run's settings: from a job file (`runout.toml`) and from flags, the
//! flags winning. Every job-file key is the flag's name with `_` for `-`.

use crate::science::analysis::{Bound, Config, RunoutModel, SpeedConfig, ZoneConfig};
use crate::science::beta::BetaParams;
use crate::app::error::{fatal, FatalError};
use crate::science::ranges;
use crate::science::runout::gumbel::Gumbel;
use crate::io::output::options::{OutputKind, OutputOptions, PlotFormat, VectorFormat};
use crate::science::runout::Level;
use crate::science::zones::Classes;
use clap::{Args, ValueEnum};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelName {
    /// Gumbel run-out ratio (the paper's method), per probability p.
    Gumbel,
    /// Norwegian alpha-beta regression (Lied and Bakkehoi 1980).
    AbNorway,
    /// Austrian standard alpha-beta regression (AvaFrame com2AB).
    AbAustria,
    /// Austrian regression for small avalanches.
    AbAustriaSmall,
    /// The regression fitted by `runout fit`, from the file given with --fit.
    AbFit,
}

impl ModelName {
    pub fn key(self) -> &'static str {
        match self {
            ModelName::Gumbel => "gumbel",
            ModelName::AbNorway => "ab-norway",
            ModelName::AbAustria => "ab-austria",
            ModelName::AbAustriaSmall => "ab-austria-small",
            ModelName::AbFit => "ab-fit",
        }
    }
}

/// Everything a run needs. Each field is a flag of `runout run` and a key of
/// the job file; unset fields take the defaults documented here.
#[derive(Debug, Clone, Default, Args, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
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
    /// Farthest a split point may lie from its path (m). [default: 100]
    #[arg(long, value_name = "M")]
    pub split_max_dist: Option<f64>,
    /// Output directory. [default: out]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Horizontal profile step (m). [default: 10, or the DEM cell size where larger]
    #[arg(long, value_name = "M")]
    pub ds: Option<f64>,
    /// Beta-point threshold slope (degrees). [default: 10]
    #[arg(long, value_name = "DEG")]
    pub beta_angle: Option<f64>,
    /// Shortest unbroken run below the threshold for the beta point (m). [default: 30]
    #[arg(long, value_name = "M")]
    pub beta_min_run: Option<f64>,
    /// Run-out model. [default: gumbel]
    #[arg(long, value_enum)]
    pub model: Option<ModelName>,
    /// Non-exceedance probabilities for the Gumbel model, comma-separated. [default: 0.5,0.8,0.9,0.95,0.99]
    #[arg(long, value_name = "P,...", value_delimiter = ',')]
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
    #[arg(long, value_name = "B")]
    pub b: Option<f64>,
    /// Continue each path straight beyond its last vertex by up to M metres (sampling the DEM), so that a run-out past the drawn end is found; rows that use it say so in extended_m. [default: 0]
    #[arg(long, value_name = "M")]
    pub extend_runout: Option<f64>,
    /// Length of each run-out line across the path (m), at most 10 km. [default: 200]
    #[arg(long, value_name = "M")]
    pub line_width: Option<f64>,
    /// Worker threads; 0 means one per core. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Run only shard K of N: the paths whose id hashes to K-1 modulo N (a Slurm array task, a Kubernetes indexed Job), each shard into its own --out.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The most of the DEM a run holds at once (MB): three quarters as GDAL's block cache, a quarter as the decoded tiles the workers share. [default: 256]
    #[arg(long, value_name = "MB")]
    pub cache_mb: Option<usize>,
    /// Friction at the top, mu0 of eq. 16 (a path's `mu0` attribute wins). [default: 0.2, Table I]
    #[arg(long, value_name = "MU")]
    pub mu0: Option<f64>,
    /// Exponent n of eq. 16, 0 to 1 (a path's `n` attribute wins). [default: Table I by beta: 1 at 20 deg or less, 0.5 at 30, 0 at 40 or more]
    #[arg(long, value_name = "N")]
    pub n: Option<f64>,
    /// Air drag D_air of the maximum-drag bound (1/m). [default: 0.0003, i.e. 1/3333]
    #[arg(long, value_name = "PER_M")]
    pub d_air: Option<f64>,
    /// Add centripetal drag mu_bar / r, r from the parabola fitted to the profile. [default: false]
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub centripetal: Option<bool>,
    /// Flow depth h (m): with --density-ratio and --roughness, D_air comes from eq. 10 instead of --d-air.
    #[arg(long, value_name = "M")]
    pub flow_depth: Option<f64>,
    /// Density ratio rho_t / rho of the turbulent air/dust layer to the flow, for eq. 10.
    #[arg(long, value_name = "RATIO")]
    pub density_ratio: Option<f64>,
    /// Roughness height k (m), for eq. 10.
    #[arg(long, value_name = "M")]
    pub roughness: Option<f64>,
    /// Length of the avalanche flow L0 (m), for eq. 10. [default: 100]
    #[arg(long, value_name = "M")]
    pub flow_length: Option<f64>,
    /// Flow density rho for impact pressure P = rho u^2 (kg/m^3). [default: 300]
    #[arg(long, value_name = "KG_M3")]
    pub rho: Option<f64>,
    /// Speed class breaks for speed zones (m/s), comma-separated. [default: 5,10,20,30,40]
    #[arg(long, value_name = "U,...", value_delimiter = ',')]
    pub speed_breaks: Option<Vec<f64>>,
    /// Pressure class breaks for pressure zones (kPa), comma-separated. [default: 3,30, the Swiss yellow/blue/red]
    #[arg(long, value_name = "P,...", value_delimiter = ',')]
    pub pressure_breaks: Option<Vec<f64>>,
    /// Width of the zone polygons (m) for paths without a `width` attribute; without either, zones are lines only.
    #[arg(long, value_name = "M")]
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
    ($hi:expr, $lo:expr, $($f:ident),*) => {
        Settings { $($f: $hi.$f.or($lo.$f)),* }
    };
}

impl Settings {
    /// Reads a job file; relative input paths are taken from the file's folder.
    pub fn from_job_file(path: &Path) -> Result<Settings, FatalError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| fatal(format!("cannot read job file {}: {e}", path.display())))?;
        let mut s: Settings = toml::from_str(&text).map_err(|e| fatal(format!("job file {}: {e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new(""));
        for p in [&mut s.dem, &mut s.paths, &mut s.split_points, &mut s.fit].into_iter().flatten() {
            if p.is_relative() && !p.to_string_lossy().starts_with("/vsi") {
                *p = base.join(&*p);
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
        overlay!(
            self,
            lower,
            dem,
            dem_crs,
            paths,
            paths_layer,
            id_field,
            split_points,
            split_points_layer,
            split_max_dist,
            out,
            ds,
            beta_angle,
            beta_min_run,
            model,
            p,
            range,
            fit,
            u,
            b,
            extend_runout,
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
            outputs,
            vector_format,
            project
        )
    }

    pub fn has_inputs(&self) -> bool {
        self.dem.is_some() || self.paths.is_some()
    }
}

/// Settings checked and with their defaults in place.
#[derive(Debug, Clone)]
pub struct Job {
    pub dem: String,
    pub dem_crs: Option<String>,
    pub paths: String,
    pub paths_layer: Option<String>,
    pub id_field: String,
    /// --id-field was given: a layer without that field is an error.
    pub id_field_given: bool,
    pub split_points: Option<String>,
    pub split_points_layer: Option<String>,
    pub split_max_dist: f64,
    pub out: PathBuf,
    /// None: 10 m or the DEM cell size where larger, decided once the DEM is open.
    pub ds: Option<f64>,
    /// Beta point, run-out model, speeds and zones.
    pub science: Config,
    pub extend_runout: f64,
    pub threads: usize,
    /// GDAL's block cache (MB).
    pub cache_mb: usize,
    /// Only this shard of the paths.
    pub shard: Option<crate::app::shard::Shard>,
    pub outputs: OutputOptions,
}

fn positive(name: &str, v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(fatal(format!("--{name} must be a positive number, not {v}")))
    }
}

/// A positive number no larger than `max`.
fn bounded(name: &str, v: f64, max: f64, unit: &str) -> Result<f64, FatalError> {
    let v = positive(name, v)?;
    if v > max {
        return Err(fatal(format!("--{name} {v} {unit} has no physical sense: at most {max} {unit}")));
    }
    Ok(v)
}

impl Job {
    pub fn from_settings(s: Settings) -> Result<Job, FatalError> {
        let d_air = d_air(&s)?;
        let model = model(&s)?;
        let path_str = |p: PathBuf| p.to_string_lossy().into_owned();
        let dem =
            s.dem.map(path_str).ok_or_else(|| fatal("no DEM: give --dem RASTER or dem = \"...\" in the job file"))?;
        let paths = s
            .paths
            .map(path_str)
            .ok_or_else(|| fatal("no paths: give --paths LAYER or paths = \"...\" in the job file"))?;
        let beta_angle = s.beta_angle.unwrap_or(10.0);
        if !(beta_angle > 0.0 && beta_angle < 90.0) {
            return Err(fatal(format!("--beta-angle must lie between 0 and 90 degrees, not {beta_angle}")));
        }
        let min_run = s.beta_min_run.unwrap_or(30.0);
        if !(min_run >= 0.0 && min_run.is_finite()) {
            return Err(fatal(format!("--beta-min-run must be 0 or more metres, not {min_run}")));
        }
        let rho = bounded("rho", s.rho.unwrap_or(300.0), 1000.0, "kg/m3")?;
        let speed_breaks = breaks("speed-breaks", s.speed_breaks.unwrap_or_else(|| vec![5.0, 10.0, 20.0, 30.0, 40.0]))?;
        let pressure_breaks = breaks("pressure-breaks", s.pressure_breaks.unwrap_or_else(|| vec![3.0, 30.0]))?;
        let zone_bound = s.zone_bound.unwrap_or(ZoneBound::NoDrag);
        let mu0 = s.mu0.map(check_mu0).transpose()?;
        let science = Config {
            beta: BetaParams { angle_deg: beta_angle, min_run_m: min_run },
            model,
            speed: SpeedConfig {
                mu0,
                n: s.n.map(check_n).transpose()?,
                d_air,
                centripetal: s.centripetal.unwrap_or(false),
            },
            zones: ZoneConfig {
                speed: Classes::speed(&speed_breaks),
                pressure: Classes::pressure(&pressure_breaks, rho),
                bound: match zone_bound {
                    ZoneBound::NoDrag => Bound::Design,
                    ZoneBound::MaxDrag => Bound::Drag,
                },
            },
        };
        let extend_runout = s.extend_runout.unwrap_or(0.0);
        if !(0.0..=100_000.0).contains(&extend_runout) {
            return Err(fatal(format!("--extend-runout must lie between 0 and 100 000 m, not {extend_runout}")));
        }
        let out = s.out.unwrap_or_else(|| PathBuf::from("out"));
        let has_split_points = s.split_points.is_some();
        Ok(Job {
            dem,
            dem_crs: s.dem_crs,
            paths,
            paths_layer: s.paths_layer,
            id_field_given: s.id_field.is_some(),
            id_field: s.id_field.unwrap_or_else(|| "id".into()),
            split_points: s.split_points.map(path_str),
            split_points_layer: s.split_points_layer,
            split_max_dist: positive("split-max-dist", s.split_max_dist.unwrap_or(100.0))?,
            ds: s.ds.map(|v| positive("ds", v)).transpose()?,
            extend_runout,
            threads: s.threads.unwrap_or(0),
            shard: s.shard.as_deref().map(str::parse).transpose().map_err(fatal)?,
            cache_mb: match s.cache_mb.unwrap_or(256) {
                mb @ 16..=65_536 => mb,
                mb => return Err(fatal(format!("--cache-mb must lie between 16 and 65 536 MB, not {mb}"))),
            },
            outputs: OutputOptions {
                model: science.model.name().to_string(),
                line_width: bounded("line-width", s.line_width.unwrap_or(200.0), 10_000.0, "m")?,
                rho,
                speed_breaks,
                pressure_breaks,
                zone_width: s.zone_width.map(|w| bounded("zone-width", w, 10_000.0, "m")).transpose()?,
                plots: s.plots.unwrap_or(true) && wanted(&s.outputs, OutputKind::Plots),
                plot_formats: plot_formats(s.plot_format)?,
                map_scenario: map_scenario(s.map_scenario.as_deref(), &science.model.levels())?,
                levels: science.model.levels(),
                project: s.project.unwrap_or(true) && wanted(&s.outputs, OutputKind::Project),
                outputs: s.outputs.clone().unwrap_or_else(|| OutputKind::value_variants().to_vec()),
                vector_formats: vector_formats(s.vector_format.clone(), &s.outputs, s.project)?,
                inapplicable: inapplicable(&science.model, has_split_points, extend_runout),
            },
            out,
            science,
        })
    }
}

/// Is `kind` among the outputs asked for (all, where none are named)?
fn wanted(outputs: &Option<Vec<OutputKind>>, kind: OutputKind) -> bool {
    outputs.as_ref().is_none_or(|o| o.contains(&kind))
}

/// The vector formats, checked: the project reads runout.gpkg.
fn vector_formats(
    formats: Option<Vec<VectorFormat>>,
    outputs: &Option<Vec<OutputKind>>,
    project: Option<bool>,
) -> Result<Vec<VectorFormat>, FatalError> {
    let mut f = formats.unwrap_or_else(|| vec![VectorFormat::Gpkg, VectorFormat::Geojson]);
    f.sort_by_key(|v| *v as u8);
    f.dedup();
    let explicit_project = outputs.as_ref().is_some_and(|o| o.contains(&OutputKind::Project)) || project == Some(true);
    if !f.contains(&VectorFormat::Gpkg) && explicit_project {
        return Err(fatal("the project (runout.qgs) reads runout.gpkg: add gpkg to --vector-format, or leave project out of --outputs"));
    }
    Ok(f)
}

/// Columns without a value in any row of this run: left out of GeoJSON.
fn inapplicable(model: &RunoutModel, split_points: bool, extend_runout: f64) -> Vec<&'static str> {
    let mut v = vec![match model {
        RunoutModel::Gumbel { .. } => "sd",
        RunoutModel::Regression { .. } => "p",
    }];
    if !split_points {
        v.push("x_split_m");
    }
    if extend_runout == 0.0 {
        v.push("extended_m");
    }
    v
}

fn plot_formats(formats: Option<Vec<PlotFormat>>) -> Result<Vec<PlotFormat>, FatalError> {
    let mut f = formats.unwrap_or_else(|| vec![PlotFormat::Svg]);
    if f.is_empty() {
        return Err(fatal("--plot-format needs at least one of svg, png (or give --plots false)"));
    }
    f.sort_by_key(|p| *p as u8);
    f.dedup();
    Ok(f)
}

impl Job {
    /// The run's settings in effect, for the run report: (name, value).
    pub fn summary(&self, ds: f64) -> Vec<(String, String)> {
        let c = &self.science;
        let o = &self.outputs;
        let list = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ");
        let model = match &c.model {
            RunoutModel::Gumbel { name, distribution, .. } => {
                format!("Gumbel run-out ratio, range {name} (u = {}, b = {})", distribution.u, distribution.b)
            }
            RunoutModel::Regression { name, coefficients } => format!(
                "alpha-beta regression {name}: alpha = {} beta + {} z'' + {} H0 + {} (SD {})",
                coefficients.k1, coefficients.k2, coefficients.k3, coefficients.k4, coefficients.sd
            ),
        };
        let table_i = |v: Option<f64>, what: &str| v.map_or(format!("Table I ({what})"), |v| v.to_string());
        let mut out = vec![
            ("DEM".into(), self.dem.clone()),
            ("paths".into(), self.paths.clone()),
            ("split points".into(), self.split_points.clone().unwrap_or_else(|| "none".into())),
            ("profile step".into(), format!("{ds} m")),
            ("beta point".into(), format!("slope first below {} degrees for {} m", c.beta.angle_deg, c.beta.min_run_m)),
            ("run-out model".into(), model),
            ("scenarios".into(), o.levels.iter().map(|l| l.label()).collect::<Vec<_>>().join(", ")),
            ("mu0".into(), table_i(c.speed.mu0, "0.2")),
            ("n".into(), table_i(c.speed.n, "by beta")),
            ("D_air of the maximum-drag bound".into(), format!("{:.3e} 1/m", c.speed.d_air)),
            ("flow density".into(), format!("{} kg/m3", o.rho)),
            ("speed zone breaks".into(), format!("{} m/s", list(&o.speed_breaks))),
            ("pressure zone breaks".into(), format!("{} kPa", list(&o.pressure_breaks))),
            ("zones map".into(), format!("the {} bound", c.zones.bound.name())),
            ("zone layers show".into(), o.map_scenario.label()),
        ];
        if self.extend_runout > 0.0 {
            out.push(("path extension".into(), format!("{} m", self.extend_runout)));
        }
        out
    }
}

/// The scenario named by --map-scenario among the run's, else the most
/// extreme of them.
fn map_scenario(name: Option<&str>, levels: &[Level]) -> Result<Level, FatalError> {
    let most = crate::science::runout::most_extreme(levels).ok_or_else(|| fatal("the model asks for no scenario"))?;
    let Some(name) = name else { return Ok(most) };
    let bare = name.trim().trim_start_matches("p=").trim_end_matches("SD").trim();
    let found = levels.iter().copied().find(|l| match (l, bare.parse::<f64>()) {
        (Level::P(p), Ok(v)) => (p - v).abs() < 1e-12,
        (Level::Sd(j), Ok(v)) => *j as f64 == v,
        _ => false,
    });
    found.ok_or_else(|| {
        let names: Vec<String> = levels.iter().map(|l| l.label()).collect();
        fatal(format!("--map-scenario {name} is not one of this run's scenarios: {}", names.join(", ")))
    })
}

/// The run-out model: a Gumbel range (a preset, a fit file, or u and b) or
/// a regression set.
fn model(s: &Settings) -> Result<RunoutModel, FatalError> {
    Ok(match s.model.unwrap_or(ModelName::Gumbel) {
        ModelName::Gumbel => {
            let probabilities = s.p.clone().unwrap_or_else(|| vec![0.5, 0.8, 0.9, 0.95, 0.99]);
            if probabilities.is_empty() {
                return Err(fatal("--p needs at least one probability"));
            }
            if let Some(bad) = probabilities.iter().find(|p| !(**p > 0.0 && **p < 1.0)) {
                return Err(fatal(format!("--p: probability {bad} must lie strictly between 0 and 1")));
            }
            let (name, distribution) = match (&s.fit, s.u, s.b, &s.range) {
                (Some(path), None, None, None) => {
                    ("fitted".to_string(), crate::io::input::fit_file::FitFile::read(path)?.gumbel_distribution())
                }
                (Some(_), _, _, _) => {
                    return Err(fatal("--fit gives the Gumbel range: give no --range, --u or --b with it"))
                }
                (None, _, _, _) => gumbel_parameters(s.range.as_deref(), s.u, s.b)?,
            };
            // x_p <= -1 would put the run-out at or above the top.
            for &p in &probabilities {
                let x = distribution.quantile(p);
                if !(x > -1.0) {
                    return Err(fatal(format!(
                        "the Gumbel range u = {}, b = {} gives x_p = {x:.3} at p = {p}: a run-out at or above the top; u must be larger",
                        distribution.u, distribution.b
                    )));
                }
            }
            RunoutModel::Gumbel { name, distribution, probabilities }
        }
        ModelName::AbFit => {
            let path = s
                .fit
                .as_deref()
                .ok_or_else(|| fatal("--model ab-fit needs --fit FILE, a fit.json from `runout fit`"))?;
            let r = crate::io::input::fit_file::FitFile::read(path)?.regression;
            RunoutModel::Regression {
                name: "ab-fit".into(),
                coefficients: crate::science::runout::regression::Regression {
                    k1: r.k1,
                    k2: r.k2,
                    k3: r.k3,
                    k4: r.k4,
                    sd: r.sd,
                },
            }
        }
        other => {
            let set = ranges::regression(other.key()).expect("every regression model has a set");
            RunoutModel::Regression { name: set.name.to_string(), coefficients: set.coefficients }
        }
    })
}

/// mu0 of eq. 16: friction at rest, 0 up to (not including) 1.
fn check_mu0(v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && (0.0..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(fatal(format!("--mu0 {v} has no physical sense: it must lie from 0 up to (not including) 1")))
    }
}

fn non_negative(name: &str, v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(fatal(format!("--{name} must be 0 or more, not {v}")))
    }
}

/// n of eq. 16: the paper's conditions d mu / dS >= 0 and d2 mu / dS2 <= 0
/// give 0 <= n <= 1.
pub fn check_n(n: f64) -> Result<f64, FatalError> {
    if (0.0..=1.0).contains(&n) {
        Ok(n)
    } else {
        Err(fatal(format!("--n must lie between 0 and 1 (McClung 1990, eq. 16), not {n}")))
    }
}

fn breaks(name: &str, b: Vec<f64>) -> Result<Vec<f64>, FatalError> {
    if b.is_empty() || b.iter().any(|v| !(v.is_finite() && *v > 0.0)) || b.windows(2).any(|w| w[1] <= w[0]) {
        return Err(fatal(format!("--{name} must be positive numbers in ascending order, not {b:?}")));
    }
    Ok(b)
}

/// D_air of the maximum-drag bound: eq. 10 from the flow when its inputs
/// are given, else --d-air (default 1/3333 per m).
fn d_air(s: &Settings) -> Result<f64, FatalError> {
    match (s.flow_depth, s.density_ratio, s.roughness) {
        (None, None, None) => {
            let d = non_negative("d-air", s.d_air.unwrap_or(crate::science::speed::D_AIR_MAX))?;
            if d > 0.0 && d < f64::MIN_POSITIVE {
                return Err(fatal(format!(
                    "--d-air {d:e} underflows (below {:e}): give 0 for no drag",
                    f64::MIN_POSITIVE
                )));
            }
            Ok(d)
        }
        (Some(h), Some(r), Some(k)) => {
            if s.d_air.is_some() {
                return Err(fatal(
                    "give either --d-air or the flow (--flow-depth, --density-ratio, --roughness), not both",
                ));
            }
            let (h, r, k) = (positive("flow-depth", h)?, positive("density-ratio", r)?, positive("roughness", k)?);
            let l0 = positive("flow-length", s.flow_length.unwrap_or(100.0))?;
            if l0 <= 4.0 * k {
                return Err(fatal(format!("--flow-length {l0} m must exceed 4 x --roughness ({k} m) for eq. 10")));
            }
            Ok(crate::science::speed::d_air_from_flow(r, h, l0, k))
        }
        _ => Err(fatal("D_air from the flow (eq. 10) needs all of --flow-depth, --density-ratio and --roughness")),
    }
}

fn gumbel_parameters(range: Option<&str>, u: Option<f64>, b: Option<f64>) -> Result<(String, Gumbel), FatalError> {
    match (u, b) {
        (Some(_), Some(_)) if range.is_some() => {
            Err(fatal("--range and --u/--b both choose the Gumbel range: give one of them"))
        }
        (Some(u), Some(b)) => {
            let b = positive("b", b)?;
            if !u.is_finite() {
                return Err(fatal(format!("--u must be a number, not {u}")));
            }
            Ok(("custom".into(), Gumbel { u, b }))
        }
        (Some(_), None) | (None, Some(_)) => Err(fatal("--u and --b go together: give both, or a --range preset")),
        (None, None) => {
            let name = range.unwrap_or("western-norway");
            let preset = ranges::range(name).ok_or_else(|| {
                let known: Vec<&str> = ranges::RANGES.iter().map(|r| r.name).collect();
                fatal(format!(
                    "unknown range '{name}': known ranges are {} (see `runout ranges`), or give --u and --b",
                    known.join(", ")
                ))
            })?;
            Ok((preset.name.into(), preset.gumbel))
        }
    }
}
