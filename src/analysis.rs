//! One path's science from its profile on: beta point, the fitted parabola
//! and the run-out points of the chosen model. Pure: no files, no GDAL.

use crate::beta::{find_beta, BetaError, BetaParams, BetaPoint};
use crate::parabola::Parabola;
use crate::profile::Profile;
use crate::runout::gumbel::Gumbel;
use crate::runout::regression::{Regression, SD_LEVELS};
use crate::runout::{Runout, RunoutError};
use crate::speed::{self, Drag, Run, SpeedError, Track};

/// The speed model's settings for a run (MODEL.md section 4); None takes
/// Table I's value for the path's beta.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedConfig {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
    /// D_air of the maximum-drag bound (1/m).
    pub d_air: f64,
    /// Add the centripetal drag mu_bar / r of the fitted parabola.
    pub centripetal: bool,
}

impl Default for SpeedConfig {
    fn default() -> Self {
        SpeedConfig { mu0: None, n: None, d_air: speed::D_AIR_MAX, centripetal: false }
    }
}

/// The two speed bounds of one run-out: no air drag (the design bound) and
/// maximum air drag, each stopping at S0.
#[derive(Debug, Clone, PartialEq)]
pub struct RunoutSpeed {
    pub mu0: f64,
    pub n: f64,
    pub design: Run,
    pub drag: Run,
}

impl RunoutSpeed {
    /// Profile index and u^2 of the design bound's highest speed.
    pub fn design_max(&self) -> (usize, f64) {
        self.design.u2.iter().cloned().enumerate().fold((0, 0.0), |a, (i, u2)| if u2 > a.1 { (i, u2) } else { a })
    }

    pub fn drag_max_u2(&self) -> f64 {
        self.drag.u2.iter().cloned().fold(0.0, f64::max)
    }
}

/// Speeds for one run-out: mu_bar found for each bound so that the mass
/// stops at the run-out point.
pub fn runout_speed(
    track: &Track,
    parabola: &Parabola,
    x_end: f64,
    runout: &Runout,
    mu0: f64,
    n: f64,
    cfg: &SpeedConfig,
) -> Result<RunoutSpeed, SpeedError> {
    let radius = cfg.centripetal.then(|| parabola.radius(0.5 * x_end));
    let start = runout.alpha_deg.to_radians().tan();
    let design = speed::solve(track, runout.s0_m, mu0, n, Drag { d_air: 0.0, radius_m: radius }, start)?;
    let drag = speed::solve(track, runout.s0_m, mu0, n, Drag { d_air: cfg.d_air, radius_m: radius }, start)?;
    Ok(RunoutSpeed { mu0, n, design, drag })
}

/// The run-out model of a run (MODEL.md sections 2 and 3).
#[derive(Debug, Clone, PartialEq)]
pub enum RunoutModel {
    Gumbel { name: String, distribution: Gumbel, probabilities: Vec<f64> },
    Regression { name: String, coefficients: Regression },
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
    /// The speeds of each run-out, in the order of `runouts`.
    pub speeds: Vec<Result<RunoutSpeed, SpeedError>>,
    /// The profile as the speed model's segments.
    pub track: Track,
}

/// Per-path values of mu0 and n (from the path's attributes) win over the
/// run's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathOverrides {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
}

pub fn analyse(
    profile: &Profile,
    split_x: Option<f64>,
    beta: &BetaParams,
    model: &RunoutModel,
    speeds: &SpeedConfig,
    overrides: PathOverrides,
) -> Result<Analysis, BetaError> {
    let beta_point = find_beta(profile, beta, split_x)?;
    let parabola = Parabola::fit(&profile.x, &profile.z).expect("a profile has at least three distinct points");
    let zpp = parabola.zpp();
    let h0 = parabola.height_range(0.0, profile.x_end());
    let attempts: Vec<Result<Runout, RunoutError>> = match model {
        RunoutModel::Gumbel { distribution, probabilities, .. } => {
            probabilities.iter().map(|&p| distribution.runout(profile, &beta_point, p, split_x)).collect()
        }
        RunoutModel::Regression { coefficients, .. } => SD_LEVELS
            .iter()
            .map(|&j| {
                let alpha = coefficients.alpha_deg(beta_point.beta_deg, zpp, h0, j);
                coefficients.runout(profile, &beta_point, alpha, j, split_x)
            })
            .collect(),
    };
    let (ok, failed): (Vec<_>, Vec<_>) = attempts.into_iter().partition(|r| r.is_ok());
    let runouts: Vec<Runout> = ok.into_iter().map(Result::unwrap).collect();
    let mu0 = overrides.mu0.or(speeds.mu0).unwrap_or(speed::TABLE_I_MU0);
    let n = overrides.n.or(speeds.n).unwrap_or_else(|| speed::table_i_n(beta_point.beta_deg));
    let track = Track::from_profile(profile);
    let speeds = runouts.iter().map(|r| runout_speed(&track, &parabola, profile.x_end(), r, mu0, n, speeds)).collect();
    Ok(Analysis {
        beta: beta_point,
        parabola,
        zpp,
        h0,
        runouts,
        failures: failed.into_iter().map(|r| r.unwrap_err()).collect(),
        speeds,
        track,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runout::Level;

    fn profile(z: impl Fn(f64) -> f64, len: f64, ds: f64) -> Profile {
        Profile::along_x(z, len, ds)
    }

    fn tan(d: f64) -> f64 {
        d.to_radians().tan()
    }

    /// Equation (1), dx / X_beta = (tan beta - tan alpha) / (tan alpha - tan delta),
    /// is an identity of the geometry: it holds on every run-out, above the
    /// beta point (x_p < 0) as below it, on curved and on broken profiles.
    #[test]
    fn equation_1_is_an_identity() {
        let model = RunoutModel::Gumbel {
            name: "custom".into(),
            distribution: Gumbel { u: 0.05, b: 0.1 },
            probabilities: vec![0.01, 0.05, 0.2, 0.5, 0.8, 0.9, 0.95, 0.99],
        };
        let shapes: Vec<Box<dyn Fn(f64) -> f64>> = vec![
            Box::new(|x| 2000.0 - 0.84 * x + 2.76e-4 * x * x),
            Box::new(|x| 2000.0 - tan(35.0) * x.min(900.0) - tan(5.0) * (x - 900.0).max(0.0)),
            Box::new(|x| 1800.0 - 0.7 * x + 2.0e-4 * x * x + 3.0 * (x / 40.0).sin()),
        ];
        let mut checked = 0;
        for z in shapes {
            let p = profile(z, 2600.0, 10.0);
            let a =
                analyse(&p, None, &BetaParams::default(), &model, &SpeedConfig::default(), PathOverrides::default())
                    .unwrap();
            let tb = tan(a.beta.beta_deg);
            for r in &a.runouts {
                let (ta, td) = (tan(r.alpha_deg), tan(r.delta_deg.unwrap()));
                let eq1 = (tb - ta) / (ta - td);
                assert!((eq1 - r.ratio).abs() < 1e-9, "{:?}: eq. 1 gives {eq1}, ratio {}", r.level, r.ratio);
                assert!(
                    (r.ratio
                        - Gumbel { u: 0.05, b: 0.1 }.quantile(match r.level {
                            Level::P(p) => p,
                            _ => unreachable!(),
                        }))
                    .abs()
                        < 1e-12
                );
                checked += 1;
            }
            assert!(a.runouts.iter().any(|r| r.ratio < 0.0), "small p puts the run-out above the beta point");
        }
        assert_eq!(checked, 24);
    }

    /// Without a split point, a gentle top that dips below the alpha line is
    /// not taken for the run-out: the search starts at the steepest sight line.
    #[test]
    fn regression_ignores_a_gentle_top() {
        // 100 m at 5 degrees, then 35 degrees to 1000 m, then a 3 degree run-out.
        let z = |x: f64| {
            2000.0
                - tan(5.0) * x.min(100.0)
                - tan(35.0) * (x.min(1000.0) - 100.0).max(0.0)
                - tan(3.0) * (x - 1000.0).max(0.0)
        };
        let p = profile(z, 2000.0, 10.0);
        let set = crate::ranges::regression("ab-norway").unwrap();
        let model = RunoutModel::Regression { name: set.name.into(), coefficients: set.coefficients };
        let a = analyse(&p, None, &BetaParams::default(), &model, &SpeedConfig::default(), PathOverrides::default())
            .unwrap();
        assert!(a.failures.is_empty(), "{:?}", a.failures);
        for r in &a.runouts {
            assert!(r.x_m > a.beta.x, "run-out at {} above beta {}", r.x_m, a.beta.x);
            let tan_from_top = (p.z_top() - p.z_at(r.x_m).unwrap()) / r.x_m;
            assert!((tan_from_top - tan(r.alpha_deg)).abs() < 1e-12);
        }
    }
}
