//! One path's science from its profile on: beta point, the fitted parabola,
//! and for each scenario of the run-out model (one p, or one SD level) its
//! run-out point, its speeds and its zones. Pure: no files, no GDAL. The
//! run's settings are in [`config`], a scenario's results and the path's
//! envelope in [`scenario`]; this module runs the pipeline.

pub mod config;
pub mod scenario;

pub use config::{Bound, Config, RunoutModel, SpeedConfig, ZoneConfig};
pub use scenario::{runout_speeds, BoundRun, Envelope, Mapped, Placed, Released, Scenario, Speeds, Standing};

pub use crate::science::beta::BetaSource;
use crate::science::beta::{BetaChoice, BetaError, BetaPoint};
use crate::science::parabola::Parabola;
use crate::science::profile::Profile;
use crate::science::runout::{Band, Level, OutsideModel, Runout, RunoutError};
use crate::science::speed;

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Analysis {
    /// The beta point everything downstream uses.
    pub beta: BetaPoint,
    pub beta_source: BetaSource,
    /// The rule's beta point, reported beside a given one (the same as
    /// `beta` where the rule is the source); None where the rule finds none.
    pub beta_rule: Option<BetaPoint>,
    pub parabola: Parabola,
    /// z'' of the fitted parabola (1/m).
    pub zpp: f64,
    /// Height range of the fitted parabola over the profile (m).
    pub h0: f64,
    /// One per scenario of the model, in model order.
    pub scenarios: Vec<Scenario>,
    /// The envelope of the scenarios' zones.
    pub envelope: Envelope,
}

impl Analysis {
    /// The scenarios whose run-out point was found, with it.
    pub fn placed(&self) -> impl Iterator<Item = (&Scenario, &Placed)> {
        self.scenarios.iter().filter_map(|s| s.placed().map(|p| (s, p)))
    }

    pub fn complete(&self) -> usize {
        self.scenarios.iter().filter(|s| s.complete()).count()
    }
}

/// Per-path values of mu0 and n (from the path's attributes) win over the
/// run's; a given beta point (horizontal distance from the top) replaces
/// the rule's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathOverrides {
    pub mu0: Option<f64>,
    pub n: Option<f64>,
    pub beta_x: Option<f64>,
}

/// The science of one path. Only the beta point (and the parabola, which
/// always fits a profile) can fail the path; each scenario has its own
/// outcome.
pub fn analyse(
    profile: &Profile,
    split_x: Option<f64>,
    cfg: &Config,
    overrides: PathOverrides,
) -> Result<Analysis, BetaError> {
    place(profile, split_x, cfg, overrides).map(|placement| with_speeds(profile, placement, cfg))
}

/// A path's beta point and the run-out of each scenario (docs/science.md
/// sections 1 to 3): the first stage of `analyse`.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    pub beta: BetaPoint,
    pub beta_source: BetaSource,
    pub beta_rule: Option<BetaPoint>,
    pub parabola: Parabola,
    pub zpp: f64,
    pub h0: f64,
    /// The speed model's mu0 and n for this path (its attributes, the
    /// run's, or Table I).
    pub mu0: f64,
    pub n: f64,
    /// One per scenario of the model, in model order.
    pub runouts: Vec<(Level, Result<Runout, RunoutError>)>,
}

/// The first stage of `analyse`: beta point and run-outs.
pub fn place(
    profile: &Profile,
    split_x: Option<f64>,
    cfg: &Config,
    overrides: PathOverrides,
) -> Result<Placement, BetaError> {
    let BetaChoice { point: beta_point, source: beta_source, rule: beta_rule } =
        BetaChoice::find(profile, &cfg.beta, split_x, overrides.beta_x)?;
    // The parabola of section 3 is the drawn path's, whatever extension the
    // profile carries.
    let drawn = profile.x.partition_point(|&x| x <= profile.x_drawn_end + 1e-9).max(3);
    let parabola =
        Parabola::fit(&profile.x[..drawn], &profile.z[..drawn]).expect("a profile has at least three distinct points");
    let zpp = parabola.zpp();
    let h0 = parabola.height_range(0.0, profile.x_drawn_end);
    let mu0 = overrides.mu0.or(cfg.speed.mu0).unwrap_or(speed::TABLE_I_MU0);
    let n = overrides.n.or(cfg.speed.n).unwrap_or_else(|| speed::table_i_n(beta_point.beta_deg));
    let place = |level: Level| -> Result<Runout, RunoutError> {
        match (&cfg.model, level) {
            (RunoutModel::Gumbel { distribution, resampled, .. }, Level::P(p)) => {
                let band = crate::science::calibration::x_p_interval(resampled, p)
                    .map(|i| Band { x_low_m: beta_point.x * (1.0 + i.low), x_high_m: beta_point.x * (1.0 + i.high) });
                distribution.runout(profile, &beta_point, p, split_x).map(|r| Runout { band, ..r })
            }
            (RunoutModel::Regression { coefficients, .. }, Level::Sd(j)) => {
                let alpha = coefficients.alpha_deg(beta_point.beta_deg, zpp, h0, j);
                coefficients.runout(profile, &beta_point, alpha, j, split_x)
            }
            _ => unreachable!("a model's levels are its own"),
        }
    };
    let runouts = cfg.model.levels().into_iter().map(|level| (level, place(level))).collect();
    Ok(Placement { beta: beta_point, beta_source, beta_rule, parabola, zpp, h0, mu0, n, runouts })
}

/// The second stage of `analyse`: from the release point (docs/science.md
/// section 4), each placed run-out's speeds and zones, and their envelope
/// (section 5).
pub fn with_speeds(profile: &Profile, placement: Placement, cfg: &Config) -> Analysis {
    let Placement { beta, beta_source, beta_rule, parabola, zpp, h0, mu0, n, runouts } = placement;
    let released = Released::find(profile, mu0, &beta);
    let speeds = |runout: &Runout| {
        released
            .as_ref()
            .map_err(Clone::clone)
            .and_then(|r| runout_speeds(profile, r, &parabola, runout, (mu0, n), cfg))
    };
    // The mapped runs' gammas by scenario, for the envelope.
    let mut gammas = Vec::new();
    let scenarios: Vec<Scenario> = runouts
        .into_iter()
        .map(|(level, placed)| {
            let outcome = placed.map(|runout| {
                let outside = OutsideModel::of(runout.dx_m, runout.z_m, beta.z, cfg.rise_tolerance_m);
                let speeds = speeds(&runout).map(|m| {
                    // The envelope maps the scenarios that stand.
                    if outside.is_none() {
                        gammas.push(m.gammas);
                    }
                    m.speeds
                });
                Placed { runout, outside, speeds }
            });
            Scenario { level, outcome }
        })
        .collect();
    let envelope = released
        .as_ref()
        .map_or_else(|_| Envelope::default(), |r| Envelope::of(&scenarios, &gammas, r, cfg.zones.bound));
    Analysis { beta, beta_source, beta_rule, parabola, zpp, h0, scenarios, envelope }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::runout::gumbel::Gumbel;
    use crate::science::runout::Level;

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
            resampled: vec![],
        };
        let shapes: Vec<Box<dyn Fn(f64) -> f64>> = vec![
            Box::new(|x| 2000.0 - 0.84 * x + 2.76e-4 * x * x),
            Box::new(|x| 2000.0 - tan(35.0) * x.min(900.0) - tan(5.0) * (x - 900.0).max(0.0)),
            Box::new(|x| 1800.0 - 0.7 * x + 2.0e-4 * x * x + 3.0 * (x / 40.0).sin()),
        ];
        let mut checked = 0;
        for z in shapes {
            let p = profile(z, 2600.0, 10.0);
            let a = analyse(&p, None, &Config::with_model(model.clone()), PathOverrides::default()).unwrap();
            let tb = tan(a.beta.beta_deg);
            for r in a.placed().map(|(_, p)| &p.runout) {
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
            assert!(a.placed().any(|(_, p)| p.runout.ratio < 0.0), "small p puts the run-out above the beta point");
        }
        assert_eq!(checked, 24);
    }

    /// A given beta point replaces the rule's for the run-out (X_p =
    /// X_beta (1 + x_p), section 2) and the speeds, and the rule's point
    /// is kept beside it.
    #[test]
    fn given_beta_point_places_the_runout() {
        // 35 degrees to 1000 m, then 8 degrees: the rule's point is at 1010 m.
        let z = |x: f64| 2000.0 - tan(35.0) * x.min(1000.0) - tan(8.0) * (x - 1000.0).max(0.0);
        let p = profile(z, 3000.0, 10.0);
        let g = Gumbel { u: 0.14, b: 0.08 };
        let model = RunoutModel::Gumbel {
            name: "western-norway".into(),
            distribution: g,
            probabilities: vec![0.5, 0.9],
            resampled: vec![],
        };
        let cfg = Config::with_model(model);
        let rule = analyse(&p, None, &cfg, PathOverrides::default()).unwrap();
        assert_eq!((rule.beta_source, rule.beta.x), (BetaSource::Rule, 1010.0));
        assert_eq!(rule.beta_rule, Some(rule.beta));
        let given = analyse(&p, None, &cfg, PathOverrides { beta_x: Some(1198.0), ..Default::default() }).unwrap();
        assert_eq!((given.beta_source, given.beta.x), (BetaSource::Given, 1200.0));
        assert_eq!(given.beta_rule, Some(rule.beta));
        let tan_beta = (2000.0 - z(1200.0)) / 1200.0;
        assert!((given.beta.beta_deg - tan_beta.atan().to_degrees()).abs() < 1e-12);
        for (s, placed) in given.placed() {
            let Level::P(prob) = s.level else { unreachable!() };
            assert!((placed.runout.x_m - 1200.0 * (1.0 + g.quantile(prob))).abs() < 1e-9);
            assert!(s.complete(), "{}", s.status());
        }
        // A given point where the rule finds none still places the run-out.
        let steep = |x: f64| 2000.0 - tan(35.0) * x.min(1000.0) - tan(20.0) * (x - 1000.0).max(0.0);
        let p = profile(steep, 2000.0, 10.0);
        assert!(analyse(&p, None, &cfg, PathOverrides::default()).is_err());
        let a = analyse(&p, None, &cfg, PathOverrides { beta_x: Some(1300.0), ..Default::default() }).unwrap();
        assert_eq!((a.beta.x, a.beta_rule), (1300.0, None));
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
        let set = crate::science::ranges::regression("ab-norway").unwrap();
        let model = RunoutModel::Regression { name: set.name.into(), coefficients: set.coefficients };
        let a = analyse(&p, None, &Config::with_model(model), PathOverrides::default()).unwrap();
        assert!(a.scenarios.iter().all(|s| s.placed().is_some()), "{:?}", a.scenarios);
        for r in a.placed().map(|(_, p)| &p.runout) {
            assert!(r.x_m > a.beta.x, "run-out at {} above beta {}", r.x_m, a.beta.x);
            let tan_from_top = (p.z_top() - p.z_at(r.x_m).unwrap()) / r.x_m;
            assert!((tan_from_top - tan(r.alpha_deg)).abs() < 1e-12);
        }
    }
}
