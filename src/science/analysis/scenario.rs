//! One scenario's results (its run-out, its speeds and zones, whether it
//! stands) and the envelope of a path's scenarios.

use crate::science::analysis::config::{Bound, Config};
use crate::science::beta::BetaPoint;
use crate::science::parabola::Parabola;
use crate::science::profile::Profile;
use crate::science::runout::{Level, OutsideModel, Runout, RunoutError};
use crate::science::speed::{self, Drag, Run, SpeedError, Track};
use crate::science::zones::{envelope, stretches_from, EnvelopeStretch, Stretch};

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
    pub fn of(scenarios: &[Scenario], gammas: &[Vec<f64>], released: &Released, bound: Bound) -> Envelope {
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
