//! A run's settings: from a job file (`runout.toml`) and from flags, the
//! flags winning. Every job-file key is the flag's name with `_` for `-`.

use crate::analysis::RunoutModel;
use crate::beta::BetaParams;
use crate::input::{fatal, FatalError};
use crate::ranges;
use crate::runout::gumbel::Gumbel;
use clap::{Args, ValueEnum};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Deserialize)]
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
}

impl ModelName {
    pub fn key(self) -> &'static str {
        match self {
            ModelName::Gumbel => "gumbel",
            ModelName::AbNorway => "ab-norway",
            ModelName::AbAustria => "ab-austria",
            ModelName::AbAustriaSmall => "ab-austria-small",
        }
    }
}

/// Everything a run needs. Each field is a flag of `runout run` and a key of
/// the job file; unset fields take the defaults documented here.
#[derive(Debug, Clone, Default, Args, Deserialize)]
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
    /// Attribute holding the path id; the feature id where it is absent or empty. [default: id]
    #[arg(long, value_name = "FIELD")]
    pub id_field: Option<String>,
    /// Split points: a point layer; above a path's split point no beta or run-out point is taken.
    #[arg(long, value_name = "LAYER")]
    pub split_points: Option<PathBuf>,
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
    /// Gumbel location u of the run-out ratio (with --b, instead of --range).
    #[arg(long, value_name = "U", allow_negative_numbers = true)]
    pub u: Option<f64>,
    /// Gumbel scale b of the run-out ratio (with --u).
    #[arg(long, value_name = "B")]
    pub b: Option<f64>,
    /// Length of each run-out line across the path (m). [default: 200]
    #[arg(long, value_name = "M")]
    pub line_width: Option<f64>,
    /// Worker threads; 0 means one per core. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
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
        let mut s: Settings = toml::from_str(&text)
            .map_err(|e| fatal(format!("job file {}: {e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new(""));
        for p in [&mut s.dem, &mut s.paths, &mut s.split_points]
            .into_iter()
            .flatten()
        {
            if p.is_relative() && !p.to_string_lossy().starts_with("/vsi") {
                *p = base.join(&*p);
            }
        }
        Ok(s)
    }

    /// These settings, with `lower`'s filling what these leave unset.
    pub fn over(self, lower: Settings) -> Settings {
        overlay!(
            self,
            lower,
            dem,
            dem_crs,
            paths,
            id_field,
            split_points,
            split_max_dist,
            out,
            ds,
            beta_angle,
            beta_min_run,
            model,
            p,
            range,
            u,
            b,
            line_width,
            threads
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
    pub id_field: String,
    pub split_points: Option<String>,
    pub split_max_dist: f64,
    pub out: PathBuf,
    /// None: 10 m or the DEM cell size where larger, decided once the DEM is open.
    pub ds: Option<f64>,
    pub beta: BetaParams,
    pub model: RunoutModel,
    pub line_width: f64,
    pub threads: usize,
}

fn positive(name: &str, v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(fatal(format!(
            "--{name} must be a positive number, not {v}"
        )))
    }
}

impl Job {
    pub fn from_settings(s: Settings) -> Result<Job, FatalError> {
        let path_str = |p: PathBuf| p.to_string_lossy().into_owned();
        let dem = s
            .dem
            .map(path_str)
            .ok_or_else(|| fatal("no DEM: give --dem RASTER or dem = \"...\" in the job file"))?;
        let paths = s.paths.map(path_str).ok_or_else(|| {
            fatal("no paths: give --paths LAYER or paths = \"...\" in the job file")
        })?;
        let beta_angle = s.beta_angle.unwrap_or(10.0);
        if !(beta_angle > 0.0 && beta_angle < 90.0) {
            return Err(fatal(format!(
                "--beta-angle must lie between 0 and 90 degrees, not {beta_angle}"
            )));
        }
        let min_run = s.beta_min_run.unwrap_or(30.0);
        if !(min_run >= 0.0 && min_run.is_finite()) {
            return Err(fatal(format!(
                "--beta-min-run must be 0 or more metres, not {min_run}"
            )));
        }
        let model = match s.model.unwrap_or(ModelName::Gumbel) {
            ModelName::Gumbel => {
                let probabilities = s.p.unwrap_or_else(|| vec![0.5, 0.8, 0.9, 0.95, 0.99]);
                if probabilities.is_empty() {
                    return Err(fatal("--p needs at least one probability"));
                }
                if let Some(bad) = probabilities.iter().find(|p| !(**p > 0.0 && **p < 1.0)) {
                    return Err(fatal(format!(
                        "--p: probability {bad} must lie strictly between 0 and 1"
                    )));
                }
                let (name, distribution) = gumbel_parameters(s.range.as_deref(), s.u, s.b)?;
                RunoutModel::Gumbel {
                    name,
                    distribution,
                    probabilities,
                }
            }
            other => {
                let set =
                    ranges::regression(other.key()).expect("every regression model has a set");
                RunoutModel::Regression {
                    name: set.name.to_string(),
                    coefficients: set.coefficients,
                }
            }
        };
        Ok(Job {
            dem,
            dem_crs: s.dem_crs,
            paths,
            id_field: s.id_field.unwrap_or_else(|| "id".into()),
            split_points: s.split_points.map(path_str),
            split_max_dist: positive("split-max-dist", s.split_max_dist.unwrap_or(100.0))?,
            out: s.out.unwrap_or_else(|| PathBuf::from("out")),
            ds: s.ds.map(|v| positive("ds", v)).transpose()?,
            beta: BetaParams {
                angle_deg: beta_angle,
                min_run_m: min_run,
            },
            model,
            line_width: positive("line-width", s.line_width.unwrap_or(200.0))?,
            threads: s.threads.unwrap_or(0),
        })
    }
}

fn gumbel_parameters(
    range: Option<&str>,
    u: Option<f64>,
    b: Option<f64>,
) -> Result<(String, Gumbel), FatalError> {
    match (u, b) {
        (Some(u), Some(b)) => {
            let b = positive("b", b)?;
            if !u.is_finite() {
                return Err(fatal(format!("--u must be a number, not {u}")));
            }
            Ok(("custom".into(), Gumbel { u, b }))
        }
        (Some(_), None) | (None, Some(_)) => Err(fatal(
            "--u and --b go together: give both, or a --range preset",
        )),
        (None, None) => {
            let name = range.unwrap_or("western-norway");
            let preset = ranges::range(name).ok_or_else(|| {
                let known: Vec<&str> = ranges::RANGES.iter().map(|r| r.name).collect();
                fatal(format!("unknown range '{name}': known ranges are {} (see `runout ranges`), or give --u and --b", known.join(", ")))
            })?;
            Ok((preset.name.into(), preset.gumbel))
        }
    }
}
