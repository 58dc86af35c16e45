//! The flags of `runout fit` and the bounds it holds them to.

use crate::app::settings::InputSettings;
use clap::Args;
use serde::Serialize;

/// Settings of `runout fit`: the inputs, profile and beta settings of
/// `runout run` (from flags, or a run's job file), and the observations.
#[derive(Debug, Clone, Args, Serialize)]
pub struct FitSettings {
    #[command(flatten)]
    #[serde(flatten)]
    pub inputs: InputSettings,
    /// Observed extreme run-out positions (the farthest reach seen): a point layer. Where it and the paths both carry --id-field, points match paths by it.
    #[arg(long, value_name = "LAYER")]
    pub runouts: String,
    /// The layer of --runouts to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub runouts_layer: Option<String>,
    /// Farthest an observed run-out may lie from its path (m); points are snapped to the nearest path within it when the layers share no id.
    #[arg(long, value_name = "M", default_value_t = crate::app::defaults::FIT_MATCH_MAX_DIST_M, allow_negative_numbers = true)]
    pub match_max_dist: f64,
    /// Also fit z'' in the regression: alpha = k1 beta + k2 z'' + k4.
    #[arg(long)]
    pub with_zpp: bool,
    /// Worker threads; 0 means one per core. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Bootstrap resamples for the 95 % intervals of u, b and x_p (paths drawn with replacement, each resample refitted); 0 for none, else 100 to 100000.
    #[arg(long, value_name = "N", default_value_t = crate::app::defaults::FIT_BOOTSTRAP)]
    pub bootstrap: usize,
    /// Seed of the bootstrap's resampling: the same seed gives the same intervals.
    #[arg(long, value_name = "N", default_value_t = crate::app::defaults::FIT_SEED)]
    pub seed: u64,
}

/// Most bootstrap resamples `runout fit` takes (each refits every path).
pub const MAX_BOOTSTRAP: usize = 100_000;
/// Fewest (other than none): a 95 % percentile interval from fewer
/// resamples rests on a handful of them at each end (from 1, it has no
/// width at all).
pub const MIN_BOOTSTRAP: usize = 100;
