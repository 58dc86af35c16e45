//! One path's science from its profile on: beta point, the fitted parabola
//! and the run-out points of the chosen model. Pure: no files, no GDAL.

use crate::beta::{find_beta, BetaError, BetaParams, BetaPoint};
use crate::parabola::Parabola;
use crate::profile::Profile;
use crate::runout::gumbel::Gumbel;
use crate::runout::regression::{Regression, SD_LEVELS};
use crate::runout::{Runout, RunoutError};

/// The run-out model of a run (MODEL.md sections 2 and 3).
#[derive(Debug, Clone, PartialEq)]
pub enum RunoutModel {
    Gumbel {
        name: String,
        distribution: Gumbel,
        probabilities: Vec<f64>,
    },
    Regression {
        name: String,
        coefficients: Regression,
    },
}

impl RunoutModel {
    pub fn name(&self) -> &str {
        match self {
            RunoutModel::Gumbel { .. } => "gumbel",
            RunoutModel::Regression { name, .. } => name,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub beta: BetaPoint,
    pub parabola: Parabola,
    /// z'' of the fitted parabola (1/m).
    pub zpp: f64,
    /// Height range of the fitted parabola over the profile (m).
    pub h0: f64,
    /// Run-outs that could be placed, in model order.
    pub runouts: Vec<Runout>,
    /// Levels that could not.
    pub failures: Vec<RunoutError>,
}

pub fn analyse(
    profile: &Profile,
    split_x: Option<f64>,
    beta: &BetaParams,
    model: &RunoutModel,
) -> Result<Analysis, BetaError> {
    let beta_point = find_beta(profile, beta, split_x)?;
    let parabola = Parabola::fit(&profile.x, &profile.z)
        .expect("a profile has at least three distinct points");
    let zpp = parabola.zpp();
    let h0 = parabola.height_range(0.0, profile.x_end());
    let attempts: Vec<Result<Runout, RunoutError>> = match model {
        RunoutModel::Gumbel {
            distribution,
            probabilities,
            ..
        } => probabilities
            .iter()
            .map(|&p| distribution.runout(profile, &beta_point, p, split_x))
            .collect(),
        RunoutModel::Regression { coefficients, .. } => SD_LEVELS
            .iter()
            .map(|&j| {
                let alpha = coefficients.alpha_deg(beta_point.beta_deg, zpp, h0, j);
                coefficients.runout(profile, &beta_point, alpha, j, split_x)
            })
            .collect(),
    };
    let (ok, failed): (Vec<_>, Vec<_>) = attempts.into_iter().partition(|r| r.is_ok());
    Ok(Analysis {
        beta: beta_point,
        parabola,
        zpp,
        h0,
        runouts: ok.into_iter().map(Result::unwrap).collect(),
        failures: failed.into_iter().map(|r| r.unwrap_err()).collect(),
    })
}
