//! Design speeds along the incline (docs/science.md section 4): the mass starts at
//! rest at the top and stops at the run-out point S0; friction grows down
//! the path as eq. (16), its mean found by bisection; the speed is the exact
//! solution of eq. (4) segment by segment (Perla, Cheng and McClung 1980, as
//! corrected in docs/science.md).

use crate::science::profile::Profile;

mod forecast;
use forecast::Forecast;

/// Gravity (m/s^2).
pub const G: f64 = 9.81;
/// Maximum air/dust drag of the paper, 1/3333 per metre.
pub const D_AIR_MAX: f64 = 1.0 / 3333.0;

/// Table I: n from path steepness beta, linear between the rows
/// (1 at 20 degrees or less, 0.5 at 30, 0 at 40 or more).
pub fn table_i_n(beta_deg: f64) -> f64 {
    if beta_deg <= 20.0 {
        1.0
    } else if beta_deg >= 40.0 {
        0.0
    } else {
        1.0 - (beta_deg - 20.0) / 20.0
    }
}

/// Table I: mu0 is 0.2 throughout.
pub const TABLE_I_MU0: f64 = 0.2;

/// Air/dust drag from the flow (eq. 10): `D_air = 0.5 (rho_t / rho) C_f / h`
/// with `C_f = [1.89 + 1.69 log10(L0 / (4 k))]^-2.5`.
pub fn d_air_from_flow(density_ratio: f64, flow_depth_m: f64, flow_length_m: f64, roughness_m: f64) -> f64 {
    let cf = (1.89 + 1.69 * (flow_length_m / (4.0 * roughness_m)).log10()).powf(-2.5);
    0.5 * density_ratio * cf / flow_depth_m
}

/// The friction law of eq. (16) for one run-out.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Friction {
    pub mu0: f64,
    pub n: f64,
    pub mu_bar: f64,
    /// Slope distance of the run-out point (m).
    pub s0: f64,
}

impl Friction {
    /// mu(S) = mu0 + (mu_bar - mu0) (n + 1) (S / S0)^n  (eq. 16).
    pub fn at(&self, s: f64) -> f64 {
        self.mu0 + (self.mu_bar - self.mu0) * (self.n + 1.0) * (s / self.s0).powf(self.n)
    }

    /// The exact mean of mu(S) over [s_a, s_b] (`GammaLaw` takes the same
    /// mean, linear in mu_bar):
    /// mu0 + (mu_bar - mu0) (S_b^(n+1) - S_a^(n+1)) / (S0^n (S_b - S_a)).
    pub fn mean(&self, s_a: f64, s_b: f64) -> f64 {
        let e = self.n + 1.0;
        self.mu0
            + (self.mu_bar - self.mu0) * ((s_b / self.s0).powf(e) - (s_a / self.s0).powf(e)) * self.s0 / (s_b - s_a)
    }
}

/// Where the drag constant D0 comes from (docs/science.md section 4):
/// `D0 = D_air + mu_bar / r`, never below 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    pub d_air: f64,
    /// Radius of curvature for the centripetal term; None leaves it out.
    pub radius_m: Option<f64>,
}

impl Drag {
    pub fn d0(&self, mu_bar: f64) -> f64 {
        let centripetal = match self.radius_m {
            Some(r) if r.is_finite() && r != 0.0 => mu_bar / r,
            _ => 0.0,
        };
        (self.d_air + centripetal).max(0.0)
    }
}

/// Speed squared at the foot of a segment of slope length `len` from the
/// exact solution of eq. (4) with constant gamma and D0; negative when the
/// mass stops inside the segment. `1 - exp(-2 D0 L)` is taken through
/// `expm1`, so that a tiny D0 (down to 1e-308) keeps its precision.
pub fn segment_u2(u2_top: f64, gamma: f64, d0: f64, len: f64) -> f64 {
    if d0 > 0.0 {
        let x = -2.0 * d0 * len;
        -gamma / d0 * x.exp_m1() + u2_top * x.exp()
    } else {
        u2_top + 2.0 * gamma * len
    }
}

/// `exp(-2 D0 L)` and `expm1(-2 D0 L)` of every segment of a track for one
/// D0, as `segment_u2` takes them: where D0 does not depend on mu_bar (no
/// centripetal term) they are the same in every trial of a solve, and the
/// trials then need no exponential but at their stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Decay {
    d0: f64,
    exp: Vec<f64>,
    exp_m1: Vec<f64>,
}

impl Decay {
    /// The factors for `d0`; None where `segment_u2` takes none (D0 = 0).
    pub fn new(track: &Track, d0: f64) -> Option<Decay> {
        (d0 > 0.0).then(|| {
            let x: Vec<f64> = (0..track.sin.len()).map(|i| -2.0 * d0 * track.len(i)).collect();
            Decay { d0, exp: x.iter().map(|x| x.exp()).collect(), exp_m1: x.iter().map(|x| x.exp_m1()).collect() }
        })
    }

    /// `segment_u2(u2_top, gamma, d0, track.len(i))`, bit for bit.
    fn segment_u2(&self, i: usize, u2_top: f64, gamma: f64) -> f64 {
        -gamma / self.d0 * self.exp_m1[i] + u2_top * self.exp[i]
    }
}

/// Distance into a segment at which the mass stops (gamma < 0).
pub fn stop_length(u2_top: f64, gamma: f64, d0: f64) -> f64 {
    if d0 > 0.0 {
        (-d0 * u2_top / gamma).ln_1p() / (2.0 * d0)
    } else {
        -u2_top / (2.0 * gamma)
    }
}

/// Distance into a segment at which u^2 reaches `target` (u^2 is monotone
/// within a segment); None if it does not within `len`.
pub fn reach_length(u2_top: f64, gamma: f64, d0: f64, len: f64, target: f64) -> Option<f64> {
    let l = if d0 > 0.0 {
        // u^2 - T = (u2_top - T) exp(-2 D0 l) with T = gamma / D0, so
        // -2 D0 l = ln(1 + (target - u2_top) / (u2_top - T)).
        let terminal = gamma / d0;
        let q = (target - u2_top) / (u2_top - terminal);
        if !(q > -1.0) {
            return None;
        }
        -q.ln_1p() / (2.0 * d0)
    } else {
        if gamma == 0.0 {
            return None;
        }
        (target - u2_top) / (2.0 * gamma)
    };
    (l >= 0.0 && l <= len).then_some(l)
}

/// The profile as segments of constant slope, from the release point down.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Slope distance of each point from the release point.
    pub s: Vec<f64>,
    pub sin: Vec<f64>,
    pub cos: Vec<f64>,
}

impl Track {
    /// The whole profile, released at its top.
    pub fn from_profile(p: &Profile) -> Track {
        Track::from_point(p, 0)
    }

    /// The profile from point `start` down, slope distances measured from it.
    pub fn from_point(p: &Profile, start: usize) -> Track {
        let mut sin = Vec::with_capacity(p.len() - start - 1);
        let mut cos = Vec::with_capacity(p.len() - start - 1);
        for i in start + 1..p.len() {
            let (dx, dz) = (p.x[i] - p.x[i - 1], p.z[i - 1] - p.z[i]);
            let l = dx.hypot(dz);
            sin.push(dz / l);
            cos.push(dx / l);
        }
        let s0 = p.s[start];
        Track { s: p.s[start..].iter().map(|s| s - s0).collect(), sin, cos }
    }

    pub fn len(&self, i: usize) -> f64 {
        self.s[i + 1] - self.s[i]
    }

    pub fn gamma(&self, i: usize, f: &Friction) -> f64 {
        G * (self.sin[i] - f.mean(self.s[i], self.s[i + 1]) * self.cos[i])
    }
}

/// The release point (docs/science.md section 4): the first profile point whose
/// next step is steeper than atan(mu0), a mass at rest moving only where
/// `tan psi > mu0`. Searched above `before` (the beta point's index); None
/// when no step there is steep enough.
pub fn release_point(p: &Profile, mu0: f64, before: usize) -> Option<usize> {
    (0..before.min(p.len() - 1)).find(|&i| (p.z[i] - p.z[i + 1]) > mu0 * (p.x[i + 1] - p.x[i]))
}

/// A mass run down the track with one friction law.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Run {
    pub friction: Friction,
    pub d0: f64,
    /// u^2 at each profile point the mass passed, from the top.
    pub u2: Vec<f64>,
    /// Slope distance where the mass stopped; None if it ran off the end.
    pub s_stop: Option<f64>,
}

/// The segments' gamma as a function of mu_bar, for one run-out: eq. 16's
/// segment means are linear in mu_bar, mean_i = mu0 + (mu_bar - mu0) w_i
/// with w_i = ((S_b/S0)^(n+1) - (S_a/S0)^(n+1)) S0 / (S_b - S_a), so
/// gamma_i = g (sin - mu0 cos) - (mu_bar - mu0) g w_i cos. The powers are
/// taken once per run-out, not once per trial of the bisection.
#[derive(Debug, Clone, PartialEq)]
pub struct GammaLaw {
    mu0: f64,
    n: f64,
    s0: f64,
    /// (S / S0)^(n+1) at each point.
    scaled: Vec<f64>,
    base: Vec<f64>,
    slope: Vec<f64>,
}

impl GammaLaw {
    pub fn new(track: &Track, mu0: f64, n: f64, s0: f64) -> GammaLaw {
        let e = n + 1.0;
        let scaled: Vec<f64> = track.s.iter().map(|s| (s / s0).powf(e)).collect();
        let (mut base, mut slope) = (Vec::with_capacity(track.sin.len()), Vec::with_capacity(track.sin.len()));
        for i in 0..track.sin.len() {
            let w = (scaled[i + 1] - scaled[i]) * s0 / (track.s[i + 1] - track.s[i]);
            base.push(G * (track.sin[i] - mu0 * track.cos[i]));
            slope.push(G * w * track.cos[i]);
        }
        GammaLaw { mu0, n, s0, scaled, base, slope }
    }

    /// gamma of segment i for this mu_bar.
    pub fn gamma(&self, i: usize, mu_bar: f64) -> f64 {
        self.base[i] - (mu_bar - self.mu0) * self.slope[i]
    }

    /// `run.gammas(track)` bit for bit, for a run of this law (its mu0, n
    /// and S0), from the powers taken once: `Friction::mean` of each
    /// segment in the same order of operations.
    pub fn gammas_of(&self, track: &Track, run: &Run) -> Vec<f64> {
        let f = &run.friction;
        debug_assert!(f.mu0 == self.mu0 && f.n == self.n && f.s0 == self.s0, "a run of this law");
        (0..run.crossed(track))
            .map(|i| {
                let (s_a, s_b) = (track.s[i], track.s[i + 1]);
                let mean = f.mu0 + (f.mu_bar - f.mu0) * (self.scaled[i + 1] - self.scaled[i]) * f.s0 / (s_b - s_a);
                G * (track.sin[i] - mean * track.cos[i])
            })
            .collect()
    }
}

impl Run {
    pub fn simulate(track: &Track, friction: Friction, d0: f64) -> Run {
        let law = GammaLaw::new(track, friction.mu0, friction.n, friction.s0);
        Run::simulate_with(track, &law, friction, d0)
    }

    /// As `simulate`, with the run-out's gamma law made once (`GammaLaw`).
    pub fn simulate_with(track: &Track, law: &GammaLaw, friction: Friction, d0: f64) -> Run {
        Run::simulate_until(track, law, friction, d0, None, f64::INFINITY)
    }

    /// As `simulate_with`, with the segments' factors for this D0 where
    /// they were made (`Decay`), and given up once the mass is still moving
    /// past slope distance `limit` (then `s_stop` is None and `u2` ends
    /// there): a trial that runs past S0 and its tolerance needs no more.
    pub fn simulate_until(
        track: &Track,
        law: &GammaLaw,
        friction: Friction,
        d0: f64,
        decay: Option<&Decay>,
        limit: f64,
    ) -> Run {
        let decay = decay.filter(|d| d.d0.to_bits() == d0.to_bits());
        let mut u2 = Vec::with_capacity(track.s.len());
        u2.push(0.0);
        for i in 0..track.sin.len() {
            let gamma = law.gamma(i, friction.mu_bar);
            let top = *u2.last().unwrap();
            let foot = match decay {
                Some(d) => d.segment_u2(i, top, gamma),
                None => segment_u2(top, gamma, d0, track.len(i)),
            };
            if foot <= 0.0 {
                let l = if top <= 0.0 { 0.0 } else { stop_length(top, gamma, d0) };
                return Run { friction, d0, u2, s_stop: Some(track.s[i] + l.min(track.len(i))) };
            }
            u2.push(foot);
            if track.s[i + 1] > limit {
                break;
            }
        }
        Run { friction, d0, u2, s_stop: None }
    }

    /// How many segments the mass entered (those with a speed at their top).
    fn crossed(&self, track: &Track) -> usize {
        self.u2.len().min(track.sin.len())
    }

    /// gamma of each segment the mass entered, for this run's friction
    /// (`GammaLaw::gammas_of` gives the same without the powers).
    pub fn gammas(&self, track: &Track) -> Vec<f64> {
        (0..self.crossed(track)).map(|i| track.gamma(i, &self.friction)).collect()
    }

    /// The segments the mass crossed, with (s_top, len, gamma, u2_top);
    /// the last one ends at the stop. `gammas` are the run's (`gammas`).
    pub fn segments<'a>(
        &'a self,
        track: &'a Track,
        gammas: &'a [f64],
    ) -> impl Iterator<Item = (f64, f64, f64, f64)> + 'a {
        let stop = self.s_stop.unwrap_or(f64::INFINITY);
        (0..track.sin.len()).take_while(move |&i| track.s[i] < stop).map(move |i| {
            let len = (stop.min(track.s[i + 1])) - track.s[i];
            (track.s[i], len, gammas[i], self.u2[i])
        })
    }

    /// The highest u^2 between slope distances `a` and `b` (a <= b): u^2 is
    /// monotone within a segment, so it is the larger of the ends and of the
    /// track points passed between them. `gammas` are the run's (`gammas`).
    pub fn u2_max_between(&self, track: &Track, gammas: &[f64], a: f64, b: f64) -> f64 {
        let at = |s: f64| self.u2_with(track, s, |i| gammas[i]);
        let ends = at(a).max(at(b));
        let lo = track.s.partition_point(|&s| s <= a);
        let hi = track.s.partition_point(|&s| s < b);
        self.u2.get(lo..hi.min(self.u2.len())).unwrap_or_default().iter().fold(ends, |m, &u2| m.max(u2))
    }

    /// Speed at slope distance s (0 at and past the stop).
    pub fn u_at(&self, track: &Track, s: f64) -> f64 {
        self.u2_at(track, s).sqrt()
    }

    /// u^2 at slope distance s (0 at and past the stop): the exact segment
    /// solution in the segment holding s, found by bisection.
    pub fn u2_at(&self, track: &Track, s: f64) -> f64 {
        self.u2_with(track, s, |i| track.gamma(i, &self.friction))
    }

    /// As `u2_at`, with segment i's gamma from `gamma(i)`.
    fn u2_with(&self, track: &Track, s: f64, gamma: impl Fn(usize) -> f64) -> f64 {
        if self.s_stop.is_some_and(|stop| s > stop) || track.sin.is_empty() {
            return 0.0;
        }
        // The first segment whose foot is at or below s (a point on a
        // boundary takes the foot of the segment above: u^2 is continuous).
        let i = track.s.partition_point(|&t| t < s).saturating_sub(1).min(track.sin.len() - 1);
        match self.u2.get(i) {
            Some(&u2_top) if s <= track.s[i + 1] || self.s_stop.is_some() => {
                segment_u2(u2_top, gamma(i), self.d0, s.max(0.0) - track.s[i]).max(0.0)
            }
            _ => 0.0,
        }
    }
}

/// Why the speed model has no solution for a run-out (docs/science.md section 4).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SpeedError {
    /// No step above the beta point is steeper than atan(mu0): a mass at
    /// rest never starts.
    NoRelease { mu0: f64 },
    /// The run-out lies at or above the release point.
    AboveRelease { s0: f64, s_release: f64 },
    /// The stop jumps over S0 as friction changes, farther than one profile
    /// step from it: with a little more friction the mass stalls at
    /// `s_stall`, with a little less it runs on to `s_beyond` (infinite: off
    /// the end of the path). Distances from the top.
    Stalls { s_stall: f64, s_beyond: f64, s0: f64 },
}

impl std::fmt::Display for SpeedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpeedError::NoRelease { mu0 } => write!(
                f,
                "no step above the beta point is steeper than atan(mu0) = {:.1} degrees: a mass at rest never starts (check the path's top, or lower mu0)",
                mu0.atan().to_degrees()
            ),
            SpeedError::AboveRelease { s0, s_release } => write!(
                f,
                "the run-out at S = {s0:.0} m lies above the release point at S = {s_release:.0} m"
            ),
            SpeedError::Stalls { s_stall, s_beyond, s0 } if s_beyond.is_finite() => write!(
                f,
                "no friction stops the avalanche at S0 = {s0:.0} m: it stalls at S = {s_stall:.0} m (a bench or counter-slope) or runs on to S = {s_beyond:.0} m"
            ),
            SpeedError::Stalls { s_stall, s0, .. } => write!(
                f,
                "no friction stops the avalanche at S0 = {s0:.0} m: it stalls at S = {s_stall:.0} m (a bench or counter-slope) or runs off the end of the path"
            ),
        }
    }
}

impl std::error::Error for SpeedError {}

/// A run that stops at S0: within the tolerance (`stop_gap` 0), or, where a
/// counter-slope makes the stop jump over S0, on the nearer side of the jump
/// within one profile step (`stop_gap` its signed distance from S0).
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    pub run: Run,
    pub stop_gap: f64,
}

/// Finds mu_bar so that the mass stops at `s0` (within 0.1 m or 0.01 % of
/// S0, whichever is larger), by bisection from `start` (tan alpha, eq. 9):
/// the stop position falls monotonically as mu_bar grows. Where it jumps
/// over S0, the nearer side is taken if within `max_gap` (one profile step).
pub fn solve(
    track: &Track,
    s0: f64,
    mu0: f64,
    n: f64,
    drag: Drag,
    start: f64,
    max_gap: f64,
) -> Result<Solved, SpeedError> {
    solve_with(track, &GammaLaw::new(track, mu0, n, s0), s0, drag, start, max_gap)
}

/// As `solve`, with the run-out's gamma law made once for the bounds that
/// share it (`GammaLaw::new(track, mu0, n, s0)`).
pub fn solve_with(
    track: &Track,
    law: &GammaLaw,
    s0: f64,
    drag: Drag,
    start: f64,
    max_gap: f64,
) -> Result<Solved, SpeedError> {
    let (mu0, n) = (law.mu0, law.n);
    let tol = (1e-4 * s0).max(0.1);
    // Without the centripetal term D0 is the same in every trial.
    let decay = if drag.radius_m.is_none() { Decay::new(track, drag.d0(0.0)) } else { None };
    let run_to = |mu_bar: f64, limit: f64| {
        let f = Friction { mu0, n, mu_bar, s0 };
        Run::simulate_until(track, law, f, drag.d0(mu_bar), decay.as_ref(), limit)
    };
    let run = |mu_bar: f64| run_to(mu_bar, f64::INFINITY);
    // The stop position, infinite when the mass runs off the end.
    let stop = |r: &Run| r.s_stop.unwrap_or(f64::INFINITY);
    let exact = |run: Run| Ok(Solved { run, stop_gap: 0.0 });
    let start = start.max(1e-6);
    // A trial still moving past S0 and its tolerance is given up there: it
    // is too long, wherever it would stop.
    let long = s0 + tol;
    // The bisection's mids are each known too long or too short where a
    // run at a mid beyond it was (the stop falls monotonically as mu_bar
    // grows), and run only where not. With D0 fixed the forecast
    // (`Forecast`) foretells every mid: runs at its last too-long and last
    // too-short mids settle all the others, and the bisection runs once
    // more, at the mid it takes.
    let mut known = Known { long: f64::NEG_INFINITY, short: f64::INFINITY, probes: Vec::new() };
    let forecast = drag.radius_m.is_none().then(|| Forecast::new(track, law, drag.d0(0.0), decay.as_ref(), long));
    let probe = |lo: f64, hi: f64, known: &mut Known| {
        if let Some(forecast) = &forecast {
            let foretold = bisect(lo, hi, |mid| classify(forecast.stop(track, law, mid), s0, tol));
            for mu_bar in [foretold.last_long, foretold.last_short].into_iter().flatten() {
                let r = run_to(mu_bar, long);
                known.learn(mu_bar, classify(stop(&r), s0, tol), r);
            }
        }
    };
    // Where the forecast has the mass stop short of S0 at `start`, the
    // bisection goes down from it, and the probes may show what the two
    // runs below would: `start` at or above a too-short mid is too short,
    // and no friction at all, below a too-long mid, too long.
    let foretold_short = forecast.as_ref().is_some_and(|f| classify(f.stop(track, law, start), s0, tol) == Side::Short);
    if foretold_short {
        probe(0.0, start, &mut known);
    }
    let (lo, hi) = if foretold_short && start >= known.short && 0.0 <= known.long {
        (0.0, start)
    } else {
        let (mut lo, mut hi) = (start, start);
        let r = run_to(lo, long);
        match classify(stop(&r), s0, tol) {
            Side::Within => return exact(r),
            Side::Long => {
                // Too little friction: raise it until the mass stops short of S0.
                while stop(&run_to(hi, long)) > s0 {
                    lo = hi;
                    hi *= 2.0;
                    if hi > 1e6 {
                        return Err(SpeedError::Stalls { s_stall: 0.0, s_beyond: stop(&run(lo)), s0 });
                    }
                }
            }
            Side::Short => {
                // Too much: lower it towards no friction at all. Without
                // friction the mass need only be seen to pass S0 less the
                // tolerance: a run that gets beyond S0 and its tolerance is
                // given up there.
                lo = 0.0;
                let free = run_to(lo, long);
                if stop(&free) < s0 - tol {
                    return Err(SpeedError::Stalls { s_stall: stop(&free), s_beyond: stop(&free), s0 });
                }
            }
        }
        if !foretold_short {
            probe(lo, hi, &mut known);
        }
        (lo, hi)
    };
    let mut taken = None;
    let ended = bisect(lo, hi, |mid| {
        if mid <= known.long {
            return Side::Long;
        }
        if mid >= known.short {
            return Side::Short;
        }
        let r = match known.probes.iter().position(|(mu_bar, _)| *mu_bar == mid) {
            Some(k) => known.probes.swap_remove(k).1,
            None => run_to(mid, long),
        };
        let side = classify(stop(&r), s0, tol);
        if side == Side::Within {
            taken = Some(r);
        }
        side
    });
    if let Some(r) = taken {
        return exact(r);
    }
    // The stop jumps over S0 between lo and hi: take the nearer side.
    let (short, beyond) = (run(ended.hi), run(ended.lo));
    let (gap_short, gap_long) = (stop(&short) - s0, stop(&beyond) - s0);
    let (s_stall, s_beyond) = (stop(&short), stop(&beyond));
    let (nearer, gap) = if gap_long.abs() < gap_short.abs() { (beyond, gap_long) } else { (short, gap_short) };
    if gap.abs() <= max_gap {
        return Ok(Solved { run: nearer, stop_gap: gap });
    }
    Err(SpeedError::Stalls { s_stall, s_beyond, s0 })
}

/// Where a trial's stop lies against S0 and its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    Long,
    Within,
    Short,
}

fn classify(stop: f64, s0: f64, tol: f64) -> Side {
    if (stop - s0).abs() <= tol {
        Side::Within
    } else if stop > s0 {
        Side::Long
    } else {
        Side::Short
    }
}

/// What runs have shown: every mu_bar at or below `long` stops beyond S0
/// and its tolerance, every one at or above `short` short of it; the runs
/// made ahead of the bisection, to be taken when it reaches them.
struct Known {
    long: f64,
    short: f64,
    probes: Vec<(f64, Run)>,
}

impl Known {
    fn learn(&mut self, mu_bar: f64, side: Side, run: Run) {
        match side {
            Side::Long => self.long = self.long.max(mu_bar),
            Side::Short => self.short = self.short.min(mu_bar),
            Side::Within => self.probes.push((mu_bar, run)),
        }
    }
}

/// Where a bisection ended: its bracket, and its last mid found too long
/// and last found too short (the nearest each side).
struct Bisected {
    lo: f64,
    hi: f64,
    last_long: Option<f64>,
    last_short: Option<f64>,
}

/// The bisection of `solve`: halves [lo, hi] until a mid is within the
/// tolerance, or the bracket is down to 1e-13 of hi (a jump over S0).
fn bisect(mut lo: f64, mut hi: f64, mut side: impl FnMut(f64) -> Side) -> Bisected {
    let (mut last_long, mut last_short) = (None, None);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        match side(mid) {
            Side::Within => break,
            Side::Long => {
                lo = mid;
                last_long = Some(mid);
            }
            Side::Short => {
                hi = mid;
                last_short = Some(mid);
            }
        }
        if hi - lo <= 1e-13 * hi.max(1.0) {
            break;
        }
    }
    Bisected { lo, hi, last_long, last_short }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_i_interpolates_n_linearly() {
        assert_eq!(table_i_n(15.0), 1.0);
        assert_eq!(table_i_n(20.0), 1.0);
        assert!((table_i_n(25.0) - 0.75).abs() < 1e-12);
        assert!((table_i_n(30.0) - 0.5).abs() < 1e-12);
        assert!((table_i_n(35.0) - 0.25).abs() < 1e-12);
        assert_eq!(table_i_n(40.0), 0.0);
        assert_eq!(table_i_n(51.0), 0.0);
    }

    /// The gamma law gives each segment's gamma of eq. 16's exact mean, for
    /// any mu_bar.
    #[test]
    fn gamma_law_is_the_segment_mean() {
        let p = crate::science::profile::Profile::along_x(|x| 2000.0 - 0.8 * x + 2.5e-4 * x * x, 1500.0, 10.0);
        let track = Track::from_profile(&p);
        let law = GammaLaw::new(&track, 0.2, 0.5, 1400.0);
        for mu_bar in [0.05, 0.3, 0.61] {
            let f = Friction { mu0: 0.2, n: 0.5, mu_bar, s0: 1400.0 };
            for i in 0..track.sin.len() {
                assert!((law.gamma(i, mu_bar) - track.gamma(i, &f)).abs() < 1e-12, "segment {i}");
            }
        }
    }

    /// The segments' factors made once give the trial runs bit for bit;
    /// a run given up past a limit is the whole run's start, still moving.
    #[test]
    fn decay_and_limit_change_no_bit() {
        let p = crate::science::profile::Profile::along_x(|x| 2000.0 - 0.8 * x + 2.5e-4 * x * x, 1500.0, 10.0);
        let track = Track::from_profile(&p);
        let law = GammaLaw::new(&track, 0.2, 0.5, 1400.0);
        let d0 = 1.0 / 3333.0;
        let decay = Decay::new(&track, d0).unwrap();
        assert_eq!(Decay::new(&track, 0.0), None);
        for mu_bar in [0.05, 0.3, 0.45, 0.61] {
            let f = Friction { mu0: 0.2, n: 0.5, mu_bar, s0: 1400.0 };
            let whole = Run::simulate_with(&track, &law, f, d0);
            let fast = Run::simulate_until(&track, &law, f, d0, Some(&decay), f64::INFINITY);
            assert_eq!(whole, fast, "mu_bar {mu_bar}");
            // Another D0 does not take these factors.
            assert_eq!(
                Run::simulate_with(&track, &law, f, 2.0 * d0),
                Run::simulate_until(&track, &law, f, 2.0 * d0, Some(&decay), f64::INFINITY)
            );
            let cut = Run::simulate_until(&track, &law, f, d0, Some(&decay), 500.0);
            match whole.s_stop {
                Some(stop) if stop <= 500.0 => assert_eq!(cut, whole),
                _ => {
                    assert_eq!(cut.s_stop, None);
                    let k = cut.u2.len() - 1;
                    assert!(track.s[k] > 500.0 && track.s[k - 1] <= 500.0, "given up at the first point past 500 m");
                    assert_eq!(cut.u2[..], whole.u2[..=k]);
                }
            }
        }
    }

    /// The law's gammas of a run are the track's, bit for bit, for the
    /// segments the mass entered, whether it stopped or ran off the end.
    #[test]
    fn law_gammas_are_the_tracks() {
        let p = crate::science::profile::Profile::along_x(|x| 2000.0 - 0.8 * x + 2.5e-4 * x * x, 1500.0, 10.0);
        let track = Track::from_profile(&p);
        for (n, s0) in [(0.0, 900.0), (0.37, 1234.5), (1.0, 1400.0)] {
            let law = GammaLaw::new(&track, 0.2, n, s0);
            for mu_bar in [0.05, 0.3, 0.61] {
                let run = Run::simulate_with(&track, &law, Friction { mu0: 0.2, n, mu_bar, s0 }, 1.0 / 3333.0);
                let (fast, slow) = (law.gammas_of(&track, &run), run.gammas(&track));
                assert_eq!(fast.len(), run.u2.len().min(track.sin.len()));
                assert!(fast.iter().zip(&slow).all(|(a, b)| a.to_bits() == b.to_bits()), "n {n}, mu_bar {mu_bar}");
                assert_eq!(fast.len(), slow.len());
            }
        }
    }

    #[test]
    fn segment_mean_friction_is_the_integral_mean() {
        let f = Friction { mu0: 0.2, n: 0.5, mu_bar: 0.45, s0: 1500.0 };
        let (a, b) = (300.0, 340.0);
        let k = 100_000;
        let num: f64 = (0..k).map(|j| f.at(a + (j as f64 + 0.5) * (b - a) / k as f64)).sum::<f64>() / k as f64;
        assert!((f.mean(a, b) - num).abs() < 1e-9);
        // n = 0: mu is mu_bar everywhere, whatever mu0.
        let f0 = Friction { n: 0.0, ..f };
        assert_eq!(f0.at(10.0), 0.45);
        assert!((f0.mean(10.0, 20.0) - 0.45).abs() < 1e-15);
        // The mean of mu over the whole path is mu_bar.
        assert!((f.mean(0.0, 1500.0) - 0.45).abs() < 1e-12);
    }

    /// On a uniform slope gamma is constant: u^2 = 2 gamma S without drag,
    /// and with drag u^2 = (gamma / D0)(1 - exp(-2 D0 S)), tending to the
    /// terminal speed sqrt(gamma / D0); segment by segment gives the same.
    #[test]
    fn segment_solution_on_a_uniform_slope() {
        let psi = 35f64.to_radians();
        let mu: f64 = 0.3;
        let gamma = G * (psi.sin() - mu * psi.cos());
        let d0 = 1.0 / 3333.0;
        let mut u2 = 0.0;
        let mut u2_drag = 0.0;
        for k in 1..=5000 {
            u2 = segment_u2(u2, gamma, 0.0, 10.0);
            u2_drag = segment_u2(u2_drag, gamma, d0, 10.0);
            let s = 10.0 * k as f64;
            assert!((u2 - 2.0 * gamma * s).abs() < 1e-8 * s);
            let exact = gamma / d0 * (1.0 - (-2.0 * d0 * s).exp());
            assert!((u2_drag - exact).abs() < 1e-8 * exact);
        }
        assert!((u2_drag.sqrt() - (gamma / d0).sqrt()).abs() < 1e-3, "terminal speed");
    }

    #[test]
    fn stop_inside_a_segment() {
        // Decelerating: gamma < 0. Without drag the stop is at u^2 / (2 |gamma|).
        let (u2, gamma) = (400.0, -2.0);
        assert!((stop_length(u2, gamma, 0.0) - 100.0).abs() < 1e-12);
        assert!(segment_u2(u2, gamma, 0.0, 100.0).abs() < 1e-12);
        let d0 = 1e-3;
        let l = stop_length(u2, gamma, d0);
        assert!(segment_u2(u2, gamma, d0, l).abs() < 1e-9, "u^2 vanishes at the stop");
        assert!(l < 100.0, "drag stops it sooner");
        // reach_length inverts segment_u2.
        let half = reach_length(u2, gamma, d0, 200.0, 100.0).unwrap();
        assert!((segment_u2(u2, gamma, d0, half) - 100.0).abs() < 1e-9);
    }

    /// A tiny D0 (1e-16 to 1e-308) must act as no drag, not stop the
    /// acceleration: 1 - exp(-2 D0 L) is taken through expm1.
    #[test]
    fn a_tiny_drag_is_almost_no_drag() {
        let (gamma, len) = (3.0, 10.0);
        for d0 in [1e-16, 1e-100, 1e-300] {
            let u2 = segment_u2(100.0, gamma, d0, len);
            assert!((u2 - (100.0 + 2.0 * gamma * len)).abs() < 1e-9, "D0 {d0}: {u2}");
            let stop = stop_length(100.0, -2.0, d0);
            assert!((stop - 25.0).abs() < 1e-9, "D0 {d0}: {stop}");
            let reach = reach_length(100.0, gamma, d0, len, 130.0).unwrap();
            assert!((reach - 5.0).abs() < 1e-9, "D0 {d0}: {reach}");
        }
    }

    #[test]
    fn eq_10_drag_from_the_flow() {
        // L0 = 100 m, k = 0.25 m: log10(100) = 2, C_f = (1.89 + 3.38)^-2.5.
        let cf = (1.89f64 + 3.38).powf(-2.5);
        assert!((d_air_from_flow(0.01, 2.0, 100.0, 0.25) - 0.5 * 0.01 * cf / 2.0).abs() < 1e-15);
    }

    /// The solver as it was before the forecast: bisection, every mid run.
    fn bisection_only(
        track: &Track,
        law: &GammaLaw,
        s0: f64,
        drag: Drag,
        start: f64,
        max_gap: f64,
    ) -> Result<Solved, SpeedError> {
        let (mu0, n) = (law.mu0, law.n);
        let tol = (1e-4 * s0).max(0.1);
        // Without the centripetal term D0 is the same in every trial.
        let decay = if drag.radius_m.is_none() { Decay::new(track, drag.d0(0.0)) } else { None };
        let run_to = |mu_bar: f64, limit: f64| {
            let f = Friction { mu0, n, mu_bar, s0 };
            Run::simulate_until(track, law, f, drag.d0(mu_bar), decay.as_ref(), limit)
        };
        let run = |mu_bar: f64| run_to(mu_bar, f64::INFINITY);
        // The stop position, infinite when the mass runs off the end.
        let stop = |r: &Run| r.s_stop.unwrap_or(f64::INFINITY);
        let exact = |run: Run| Ok(Solved { run, stop_gap: 0.0 });
        let (mut lo, mut hi) = (start.max(1e-6), start.max(1e-6));
        // A trial still moving past S0 and its tolerance is given up there: it
        // is too long, wherever it would stop.
        let long = s0 + tol;
        let r = run_to(lo, long);
        match classify(stop(&r), s0, tol) {
            Side::Within => return exact(r),
            Side::Long => {
                // Too little friction: raise it until the mass stops short of S0.
                while stop(&run_to(hi, long)) > s0 {
                    lo = hi;
                    hi *= 2.0;
                    if hi > 1e6 {
                        return Err(SpeedError::Stalls { s_stall: 0.0, s_beyond: stop(&run(lo)), s0 });
                    }
                }
            }
            Side::Short => {
                // Too much: lower it towards no friction at all. Without
                // friction the mass need only be seen to pass S0 less the
                // tolerance: a run that gets beyond S0 and its tolerance is
                // given up there.
                lo = 0.0;
                let free = run_to(lo, long);
                if stop(&free) < s0 - tol {
                    return Err(SpeedError::Stalls { s_stall: stop(&free), s_beyond: stop(&free), s0 });
                }
            }
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let r = run_to(mid, long);
            let s = stop(&r);
            if (s - s0).abs() <= tol {
                return exact(r);
            }
            if s > s0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-13 * hi.max(1.0) {
                break;
            }
        }
        // The stop jumps over S0 between lo and hi: take the nearer side.
        let (short, beyond) = (run(hi), run(lo));
        let (gap_short, gap_long) = (stop(&short) - s0, stop(&beyond) - s0);
        let (s_stall, s_beyond) = (stop(&short), stop(&beyond));
        let (nearer, gap) = if gap_long.abs() < gap_short.abs() { (beyond, gap_long) } else { (short, gap_short) };
        if gap.abs() <= max_gap {
            return Ok(Solved { run: nearer, stop_gap: gap });
        }
        Err(SpeedError::Stalls { s_stall, s_beyond, s0 })
    }

    /// The forecast changes which trials are run, never a result: every
    /// solve gives the plain bisection's run bit for bit (or its error),
    /// over run-outs along smooth paths and paths with a bench or a
    /// counter-slope near the run-out, with and without drag.
    #[test]
    fn forecast_gives_the_bisections_result() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(17);
        let (mut solved, mut gaps, mut errors) = (0, 0, 0);
        for case in 0..60 {
            let (c1, c2) = (rng.random_range(0.5..1.0), rng.random_range(1.0e-4..3.0e-4));
            let (bench_at, bench_h) =
                (rng.random_range(600.0..1400.0), if case % 2 == 0 { 0.0 } else { rng.random_range(5.0..40.0) });
            let p = crate::science::profile::Profile::along_x(
                |x| 2000.0 - c1 * x + c2 * x * x + bench_h * (-((x - bench_at) / 30.0).powi(2)).exp(),
                1800.0,
                5.0,
            );
            let track = Track::from_profile(&p);
            for _ in 0..10 {
                let s0 = rng.random_range(600.0..track.s[track.s.len() - 1] - 10.0);
                let n = rng.random_range(0.0..1.0);
                let law = GammaLaw::new(&track, 0.2, n, s0);
                let start = rng.random_range(0.1..0.8);
                for d_air in [0.0, D_AIR_MAX] {
                    let drag = Drag { d_air, radius_m: None };
                    let new = solve_with(&track, &law, s0, drag, start, 5.0);
                    let old = bisection_only(&track, &law, s0, drag, start, 5.0);
                    assert_eq!(new, old, "case {case}, S0 {s0}, n {n}, D_air {d_air}");
                    match new {
                        Ok(s) if s.stop_gap == 0.0 => solved += 1,
                        Ok(_) => gaps += 1,
                        Err(_) => errors += 1,
                    }
                }
            }
        }
        assert!(solved > 600 && gaps + errors > 0, "solved {solved}, gaps {gaps}, errors {errors}");
    }
}
