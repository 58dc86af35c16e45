//! Number checks for settings: each names the flag, the value and the
//! sense it lacks.

use crate::app::error::{fatal, FatalError};

pub use crate::science::numbers::shown;

pub fn positive(name: &str, v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(fatal(format!("--{name} must be a positive number, not {}", shown(v))))
    }
}

/// A positive number no larger than `max`.
pub fn bounded(name: &str, v: f64, max: f64, unit: &str) -> Result<f64, FatalError> {
    let v = positive(name, v)?;
    if v > max {
        return Err(fatal(format!("--{name} {} {unit} has no physical sense: at most {max} {unit}", shown(v))));
    }
    Ok(v)
}

/// mu0 of eq. 16: friction at rest, 0 up to (not including) 1.
pub fn check_mu0(v: f64) -> Result<f64, FatalError> {
    if v.is_finite() && (0.0..1.0).contains(&v) {
        Ok(v)
    } else {
        Err(fatal(format!("--mu0 {} has no physical sense: it must lie from 0 up to (not including) 1", shown(v))))
    }
}

pub fn non_negative(name: &str, v: f64) -> Result<f64, FatalError> {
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

pub fn breaks(name: &str, b: Vec<f64>) -> Result<Vec<f64>, FatalError> {
    if b.is_empty() || b.iter().any(|v| !(v.is_finite() && *v > 0.0)) || b.windows(2).any(|w| w[1] <= w[0]) {
        return Err(fatal(format!("--{name} must be positive numbers in ascending order, not {b:?}")));
    }
    Ok(b)
}

/// Most worker threads a command starts: far more than any machine has
/// cores, few enough to start at once.
pub const MAX_THREADS: usize = 1024;

/// --threads: 0 (one per core) up to `MAX_THREADS`.
pub fn threads(n: Option<usize>) -> Result<usize, FatalError> {
    match n.unwrap_or(crate::app::defaults::THREADS) {
        n @ 0..=MAX_THREADS => Ok(n),
        n => Err(fatal(format!(
            "--threads {n} is more than runout starts: give at most {MAX_THREADS}, or 0 for one per core"
        ))),
    }
}

/// The threads a run of `--threads n` keeps busy: n, or one per core for 0.
pub fn busy_threads(n: usize) -> usize {
    match n {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// --cache-mb: 16 to 65 536 MB, 256 by default.
pub fn cache_mb(mb: Option<usize>) -> Result<usize, FatalError> {
    match mb.unwrap_or(crate::app::defaults::CACHE_MB) {
        mb @ 16..=65_536 => Ok(mb),
        mb => Err(fatal(format!("--cache-mb must lie between 16 and 65 536 MB, not {mb}"))),
    }
}
