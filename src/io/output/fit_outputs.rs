//! What `runout fit` writes beside its fit.json (`io::fit_file`): the
//! observed paths as fit_paths.csv, through a column table as the run's
//! CSVs are, and the fit on Gumbel paper as fit_gumbel.svg.

use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::gumbel_plot;
use crate::io::output::table::{col, values, Column, Kind, Table, Value};
use crate::science::beta::BetaSource;
use crate::science::calibration::{self, Interval, LeastSquaresFit};
use crate::science::runout::Runout;
use std::path::Path;

/// The observed paths, one row each.
pub const FIT_PATHS: &str = "fit_paths.csv";
/// The fit on Gumbel paper.
pub const FIT_GUMBEL: &str = "fit_gumbel.svg";

/// One path's observed extreme run-out, as the fit took it.
#[derive(Debug, Clone)]
pub struct Observed {
    pub id: String,
    pub name: String,
    pub beta_deg: f64,
    pub x_beta_m: f64,
    /// The rule's beta point, or one given by hand.
    pub beta_source: BetaSource,
    pub zpp: f64,
    pub runout: Runout,
}

/// A row of fit_paths.csv: an observed path with its rank among the
/// observed run-out ratios (1 the shortest; ties in input order) out of `n`.
pub struct FitPathRow<'a> {
    pub observed: &'a Observed,
    pub rank: usize,
    pub n: usize,
}

/// fit_paths.csv's columns.
pub fn fit_path_columns<'a>() -> Vec<Column<FitPathRow<'a>>> {
    const USER: Kind = Kind::UserText;
    const TEXT: Kind = Kind::Text;
    vec![
        col("path_id", USER, |r| r.observed.id.clone().into()),
        col("name", USER, |r| r.observed.name.clone().into()),
        col("beta_deg", Kind::Real(4), |r| r.observed.beta_deg.into()),
        col("beta_source", TEXT, |r| r.observed.beta_source.name().into()),
        col("alpha_deg", Kind::Real(4), |r| r.observed.runout.alpha_deg.into()),
        col("delta_deg", Kind::Real(4), |r| r.observed.runout.delta_deg.into()),
        col("x_beta_m", Kind::Real(2), |r| r.observed.x_beta_m.into()),
        col("x_runout_m", Kind::Real(2), |r| r.observed.runout.x_m.into()),
        col("dx_m", Kind::Real(2), |r| r.observed.runout.dx_m.into()),
        col("ratio", Kind::Real(5), |r| r.observed.runout.ratio.into()),
        col("rank", Kind::Int, |r| Value::Int(r.rank as i64)),
        col("plotting_position", Kind::Real(5), |r| calibration::weibull_position(r.rank, r.n).into()),
        col("zpp_per_m", Kind::Real(8), |r| r.observed.zpp.into()),
    ]
}

/// The observed paths as fit_paths.csv's table, in input order.
pub fn fit_paths(observed: &[Observed]) -> Table {
    // Ranks by ratio, ties in input order: the plotting positions of the fit.
    let mut order: Vec<usize> = (0..observed.len()).collect();
    order.sort_by(|&a, &b| observed[a].runout.ratio.total_cmp(&observed[b].runout.ratio));
    let mut rank = vec![0; order.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r + 1;
    }
    let columns = fit_path_columns();
    let mut table = Table::of("fit_paths", &columns, None);
    for (o, &rank) in observed.iter().zip(&rank) {
        table.push(values(&columns, &FitPathRow { observed: o, rank, n: observed.len() }), None);
    }
    table
}

/// Writes fit_paths.csv and fit_gumbel.svg into `dir` (the fit's staging
/// folder); `out` is where they will be, for messages.
pub fn write(
    observed: &[Observed],
    least_squares: &LeastSquaresFit,
    band: &[(f64, Interval)],
    dir: &Path,
    out: &Path,
) -> Result<(), OutputError> {
    let failed = |name: &str, e: WriteError| OutputError::write(out.join(name), e);
    let svg = gumbel_plot::gumbel_paper(least_squares, band);
    crate::io::output::csv::write(&fit_paths(observed), &dir.join(FIT_PATHS)).map_err(|e| failed(FIT_PATHS, e))?;
    std::fs::write(dir.join(FIT_GUMBEL), &svg).map_err(|e| failed(FIT_GUMBEL, e.into()))?;
    Ok(())
}
