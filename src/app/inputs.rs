//! The settings `runout run` and `runout fit` share, checked once: the
//! inputs, the profile step asked for, the beta point and the output
//! folder.

use crate::app::checks::positive;
use crate::app::defaults;
use crate::app::error::{fatal, FatalError};
use crate::app::settings::InputSettings;
use crate::science::beta::BetaParams;
use std::path::PathBuf;

/// The shared settings, checked and with their defaults in place.
#[derive(Debug, Clone)]
pub struct Inputs {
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
    pub beta_lines: Option<String>,
    pub beta_lines_layer: Option<String>,
    pub out: PathBuf,
    /// The step asked for; None: 10 m or the DEM cell size where larger,
    /// fixed once the DEM is open (`engine::profile_step`).
    pub ds_asked: Option<f64>,
    pub beta: BetaParams,
}

impl Inputs {
    /// Checks the shared settings; `command` names the one that needs them
    /// ("run", "fit") in the message for a missing input.
    pub fn from_settings(s: InputSettings, command: &str) -> Result<Inputs, FatalError> {
        let path_str = |p: PathBuf| p.to_string_lossy().into_owned();
        let dem = s.dem.map(path_str).ok_or_else(|| {
            fatal(format!(
                "no DEM: give --dem RASTER{}",
                if command == "run" { " or dem = \"...\" in the job file" } else { "" }
            ))
        })?;
        let paths = s.paths.map(path_str).ok_or_else(|| {
            fatal(format!(
                "no paths: give --paths LAYER{}",
                if command == "run" { " or paths = \"...\" in the job file" } else { "" }
            ))
        })?;
        let beta_angle = s.beta_angle.unwrap_or(crate::science::beta::BETA_ANGLE_DEG);
        if !(beta_angle > 0.0 && beta_angle < 90.0) {
            return Err(fatal(format!("--beta-angle must lie between 0 and 90 degrees, not {beta_angle}")));
        }
        let min_run = s.beta_min_run.unwrap_or(crate::science::beta::BETA_MIN_RUN_M);
        if !(min_run >= 0.0 && min_run.is_finite()) {
            return Err(fatal(format!("--beta-min-run must be 0 or more metres, not {min_run}")));
        }
        Ok(Inputs {
            dem,
            dem_crs: s.dem_crs,
            paths,
            paths_layer: s.paths_layer,
            id_field_given: s.id_field.is_some(),
            id_field: s.id_field.unwrap_or_else(|| defaults::ID_FIELD.into()),
            split_points: s.split_points.map(path_str),
            split_points_layer: s.split_points_layer,
            beta_lines: s.beta_lines.map(path_str),
            beta_lines_layer: s.beta_lines_layer,
            split_max_dist: positive("split-max-dist", s.split_max_dist.unwrap_or(defaults::SPLIT_MAX_DIST_M))?,
            out: s.out.unwrap_or_else(|| PathBuf::from(defaults::OUT_DIR)),
            ds_asked: s.ds.map(|v| positive("ds", v)).transpose()?,
            beta: BetaParams { angle_deg: beta_angle, min_run_m: min_run },
        })
    }

    /// The DEM, paths, split points and beta lines, for the manifest.
    pub fn files(&self) -> Vec<String> {
        let mut inputs = vec![self.dem.clone(), self.paths.clone()];
        inputs.extend(self.split_points.clone());
        inputs.extend(self.beta_lines.clone());
        inputs
    }
}
