//! One path's science from its profile on: beta point, the fitted parabola,
//! and for each scenario of the run-out model (one p, or one SD level) its
//! run-out point, its speeds and its zones. Pure: no files, no GDAL.

pub use crate::science::beta::BetaSource;
use crate::science::beta::{BetaChoice, BetaError, BetaParams, BetaPoint};
use crate::science::parabola::Parabola;
use crate::science::profile::Profile;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::regression::{Regression, SD_LEVELS};
use crate::science::runout::{Band, Level, OutsideModel, Runout, RunoutError, RISE_TOLERANCE_M};
use crate::science::speed::{self, Drag, Run, SpeedError, Track};
use crate::science::zones::{self, envelope, stretches_from, Classes, EnvelopeStretch, Stretch};

/// The speed model's settings for a run (docs/science.md section 4); None takes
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

/// Which speed bound the zones map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// No air drag: the design (upper) bound.
    Design,
    /// Maximum air drag: the lower bound.
    Drag,
}

impl Bound {
    pub fn name(self) -> &'static str {
        match self {
            Bound::Design => "no-drag",
            Bound::Drag => "max-drag",
        }
    }
}

/// Zone classes of a run (docs/science.md section 5).
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneConfig {
    pub speed: Classes,
    pub pressure: Classes,
    /// Flow density of the impact pressure (kg/m^3).
    pub rho: f64,
    pub bound: Bound,
}

impl Default for ZoneConfig {
    fn default() -> Self {
        ZoneConfig {
            speed: Classes::speed(&zones::SPEED_BREAKS_MS),
            pressure: Classes::pressure(&zones::PRESSURE_BREAKS_KPA, zones::SNOW_DENSITY_KG_M3),
            rho: zones::SNOW_DENSITY_KG_M3,
            bound: Bound::Design,
        }
    }
}

/// Everything the science of one path needs besides its profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub beta: BetaParams,
    pub model: RunoutModel,
    pub speed: SpeedConfig,
    pub zones: ZoneConfig,
    /// How far a run-out point beyond the beta point may lie above it
    /// before the scenario is outside the model (m; `OutsideModel`).
    pub rise_tolerance_m: f64,
}

impl Config {
    /// The defaults of `runout run` with this model.
    pub fn with_model(model: RunoutModel) -> Config {
        Config {
            beta: BetaParams::default(),
            model,
            speed: SpeedConfig::default(),
            zones: ZoneConfig::default(),
            rise_tolerance_m: RISE_TOLERANCE_M,
        }
    }
}

/// One speed bound of a run-out: the run that stops at S0, and how far from
/// S0 it stops (0 within the tolerance; see `speed::solve`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoundRun {
    pub run: Run,
    pub stop_gap: f64,
}

/// The speeds of one run-out: both bounds, each stopping at S0, released at
/// the release point (docs/science.md section 4), and the zones of the bound mapped.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Speeds {
    pub mu0: f64,
    pub n: f64,
    /// Profile index of the release point; speeds are zero above it.
    pub release: usize,
    /// Slope distance of the release point from the top (m).
    pub s_release: f64,
    pub design: BoundRun,
    pub drag: BoundRun,
    pub speed_zones: Vec<Stretch>,
    pub pressure_zones: Vec<Stretch>,
}

impl Speeds {
    /// u^2 of a bound at profile point i (0 above the release point and
    /// past the stop).
    pub fn u2_at(&self, bound: Bound, i: usize) -> f64 {
        let run = &self.bound(bound).run;
        i.checked_sub(self.release).and_then(|k| run.u2.get(k)).copied().unwrap_or(0.0)
    }

    pub fn bound(&self, bound: Bound) -> &BoundRun {
        match bound {
            Bound::Design => &self.design,
            Bound::Drag => &self.drag,
        }
    }

    /// Profile index and u^2 of a bound's highest speed.
    pub fn max(&self, bound: Bound) -> (usize, f64) {
        let run = &self.bound(bound).run;
        run.u2
            .iter()
            .enumerate()
            .fold((self.release, 0.0), |a, (k, &u2)| if u2 > a.1 { (self.release + k, u2) } else { a })
    }

    /// mu(S) of eq. 16 (design bound) at slope distance `s` from the top;
    /// None above the release point, where the mass is at rest.
    pub fn mu_at(&self, s: f64) -> Option<f64> {
        (s >= self.s_release).then(|| self.design.run.friction.at(s - self.s_release))
    }
}

/// A scenario whose run-out point was found.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Placed {
    pub runout: Runout,
    /// Where the run-out point lies outside the model's domain (up the far
    /// side of a valley): its speeds are still computed, but rest on it.
    pub outside: Option<OutsideModel>,
    pub speeds: Result<Speeds, SpeedError>,
}

/// What stands of a scenario, for maps and tables: one word each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standing {
    /// Run-out, speeds and pressures all computed, inside the model.
    Ok,
    /// Computed, but the run-out point lies outside the model.
    OutsideModel,
    /// The run-out stands; no friction stops the mass there (no speeds).
    NoSpeeds,
    /// No run-out point could be placed.
    NoRunout,
}

impl Standing {
    /// The word in the tables' `standing` column, which the styles read.
    pub fn word(self) -> &'static str {
        match self {
            Standing::Ok => "ok",
            Standing::OutsideModel => "outside-model",
            Standing::NoSpeeds => "no-speeds",
            Standing::NoRunout => "no-runout",
        }
    }
}

/// One scenario of the run-out model and what became of it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scenario {
    pub level: Level,
    pub outcome: Result<Placed, RunoutError>,
}

impl Scenario {
    pub fn placed(&self) -> Option<&Placed> {
        self.outcome.as_ref().ok()
    }

    pub fn speeds(&self) -> Option<&Speeds> {
        self.placed().and_then(|p| p.speeds.as_ref().ok())
    }

    /// Every result this scenario asks for was computed, inside the model.
    pub fn complete(&self) -> bool {
        self.standing() == Standing::Ok
    }

    /// Which of the scenario's results stand.
    pub fn standing(&self) -> Standing {
        match &self.outcome {
            Err(_) => Standing::NoRunout,
            Ok(Placed { outside: Some(_), .. }) => Standing::OutsideModel,
            Ok(Placed { speeds: Err(_), .. }) => Standing::NoSpeeds,
            Ok(_) => Standing::Ok,
        }
    }

    /// "ok", or why the scenario lacks a result: its run-out, its place
    /// outside the model, else its speeds.
    pub fn status(&self) -> String {
        match &self.outcome {
            Err(e) => e.to_string(),
            Ok(Placed { outside: Some(o), speeds: Err(e), .. }) => format!("{}: {o}; {e}", self.level),
            Ok(Placed { outside: Some(o), .. }) => format!("{}: {o}", self.level),
            Ok(Placed { speeds: Err(e), .. }) => format!("{}: {e}", self.level),
            Ok(_) => "ok".into(),
        }
    }
}

/// Where the design avalanche of a path starts (docs/science.md section 4): the
/// release point and the speed model's track from it down. The same for
/// every scenario of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Released {
    /// Profile index of the release point.
    pub index: usize,
    /// Its slope distance from the top (m).
    pub s: f64,
    pub track: Track,
}

impl Released {
    /// The release point above the beta point for friction `mu0`.
    pub fn find(profile: &Profile, mu0: f64, beta: &BetaPoint) -> Result<Released, SpeedError> {
        let index = speed::release_point(profile, mu0, beta.index).ok_or(SpeedError::NoRelease { mu0 })?;
        Ok(Released { index, s: profile.s[index], track: Track::from_point(profile, index) })
    }
}

/// Speeds for one run-out of a path released at `released`: mu_bar found
/// for each bound so that the mass stops at the run-out point.
pub fn runout_speeds(
    profile: &Profile,
    released: &Released,
    parabola: &Parabola,
    runout: &Runout,
    (mu0, n): (f64, f64),
    cfg: &Config,
) -> Result<Mapped, SpeedError> {
    let (release, s_release, track) = (released.index, released.s, &released.track);
    let s0 = runout.s0_m - s_release;
    if s0 <= 0.0 {
        return Err(SpeedError::AboveRelease { s0: runout.s0_m, s_release });
    }
    let radius = cfg.speed.centripetal.then(|| parabola.radius(0.5 * profile.x_drawn_end));
    let start = runout.alpha_deg.to_radians().tan();
    // One profile step: how far the stop may fall from S0 where it jumps.
    let step = profile.ds;
    let from_top = |e: SpeedError| match e {
        SpeedError::Stalls { s_stall, s_beyond, s0 } => {
            SpeedError::Stalls { s_stall: s_stall + s_release, s_beyond: s_beyond + s_release, s0: s0 + s_release }
        }
        e => e,
    };
    // Both bounds stop at S0 with the same friction law.
    let law = speed::GammaLaw::new(track, mu0, n, s0);
    let solve = |d_air: f64| {
        speed::solve_with(track, &law, s0, Drag { d_air, radius_m: radius }, start, step)
            .map(|s| BoundRun { run: s.run, stop_gap: s.stop_gap })
            .map_err(from_top)
    };
    let design = solve(0.0)?;
    let drag = solve(cfg.speed.d_air)?;
    let mapped = match cfg.zones.bound {
        Bound::Design => &design.run,
        Bound::Drag => &drag.run,
    };
    let gammas = law.gammas_of(track, mapped);
    let speed_zones = stretches_from(mapped, track, &gammas, &cfg.zones.speed, s_release);
    let pressure_zones = stretches_from(mapped, track, &gammas, &cfg.zones.pressure, s_release);
    Ok(Mapped { speeds: Speeds { mu0, n, release, s_release, design, drag, speed_zones, pressure_zones }, gammas })
}

/// A run-out's speeds, and the segments' gamma of the bound mapped
/// (`Run::gammas`), which its envelope reads.
pub struct Mapped {
    pub speeds: Speeds,
    pub gammas: Vec<f64>,
}

/// The run-out model of a run (docs/science.md sections 2 and 3).
#[derive(Debug, Clone, PartialEq)]
pub enum RunoutModel {
    /// `resampled`: the bootstrap's fits of a fitted range (empty for a
    /// preset), from which each run-out's band is taken.
    Gumbel {
        name: String,
        distribution: Gumbel,
        probabilities: Vec<f64>,
        resampled: Vec<Gumbel>,
    },
    Regression {
        name: String,
        coefficients: Regression,
    },
}

impl RunoutModel {
    pub fn name(&self) -> &str {
        match self {
            RunoutModel::Gumbel { .. } => crate::science::ranges::GUMBEL_MODEL,
            RunoutModel::Regression { name, .. } => name,
        }
    }

    /// The range's name: the preset or regression set, "custom" for a
    /// given u and b, "fitted" for a fit file, or the name a region gave.
    pub fn range_name(&self) -> &str {
        match self {
            RunoutModel::Gumbel { name, .. } | RunoutModel::Regression { name, .. } => name,
        }
    }

    /// The model in words, with its parameters and where they come from.
    ///
    /// ```
    /// use runout::science::analysis::RunoutModel;
    /// use runout::science::runout::gumbel::Gumbel;
    /// let m = RunoutModel::Gumbel { name: "western-norway".into(), distribution: Gumbel { u: 0.14, b: 0.08 }, probabilities: vec![0.9], resampled: vec![] };
    /// assert_eq!(m.describe(), "Gumbel run-out ratio, range western-norway (u = 0.14, b = 0.08)");
    /// // A fitted range to the three decimals a range's u and b carry.
    /// let f = RunoutModel::Gumbel { name: "fitted".into(), distribution: Gumbel { u: 0.202344301938594, b: 0.0902152143143819 }, probabilities: vec![0.9], resampled: vec![] };
    /// assert_eq!(f.describe(), "Gumbel run-out ratio, range fitted (u = 0.202, b = 0.09)");
    /// ```
    pub fn describe(&self) -> String {
        use crate::science::numbers::shown;
        // u and b of the paper's ranges have two decimals; a fit's third
        // is within its sampling error.
        let digits = |v: f64| shown((v * 1e3).round() / 1e3);
        match self {
            RunoutModel::Gumbel { name, distribution, .. } => format!(
                "Gumbel run-out ratio, range {name} (u = {}, b = {})",
                digits(distribution.u),
                digits(distribution.b)
            ),
            RunoutModel::Regression { name, coefficients } => {
                format!("alpha-beta regression {name}: {}", coefficients.formula())
            }
        }
    }

    /// The scenarios the model asks for, in output order.
    pub fn levels(&self) -> Vec<Level> {
        match self {
            RunoutModel::Gumbel { probabilities, .. } => probabilities.iter().map(|&p| Level::P(p)).collect(),
            RunoutModel::Regression { .. } => SD_LEVELS.iter().map(|&j| Level::Sd(j)).collect(),
        }
    }
}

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

/// The hazard envelope of a path's scenarios (docs/science.md section 5), for
/// speed and for pressure; `governing` indexes `Analysis::scenarios`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Envelope {
    pub speed: Vec<EnvelopeStretch>,
    pub pressure: Vec<EnvelopeStretch>,
}

impl Envelope {
    /// Over every scenario with speeds inside the model (a run-out up a
    /// valley's far side maps nothing), from the zones of the bound mapped;
    /// `gammas` are those scenarios' mapped runs' (`Mapped`), in order.
    fn of(scenarios: &[Scenario], gammas: &[Vec<f64>], released: &Released, bound: Bound) -> Envelope {
        let mapped: Vec<(usize, &Speeds)> = scenarios
            .iter()
            .enumerate()
            .filter(|(_, s)| s.placed().is_some_and(|p| p.outside.is_none()))
            .filter_map(|(i, s)| s.speeds().map(|sp| (i, sp)))
            .collect();
        debug_assert_eq!(mapped.len(), gammas.len());
        let u2_max = |k: usize, a: f64, b: f64| {
            let (rel, run) = (released.s, &mapped[k].1.bound(bound).run);
            run.u2_max_between(&released.track, &gammas[k], (a - rel).max(0.0), (b - rel).max(0.0))
        };
        let one = |zones: &dyn Fn(&Speeds) -> &[Stretch]| -> Vec<EnvelopeStretch> {
            let z: Vec<&[Stretch]> = mapped.iter().map(|(_, sp)| zones(sp)).collect();
            let mut e = envelope(&z, u2_max);
            for st in &mut e {
                st.governing = mapped[st.governing].0;
            }
            e
        };
        Envelope { speed: one(&|sp| &sp.speed_zones), pressure: one(&|sp| &sp.pressure_zones) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
