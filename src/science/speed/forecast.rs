//! Where the mass stops, for any mu_bar, from one pass down the track.
//!
//! With D0 fixed (no centripetal term) each segment's exact solution
//! (docs/science.md section 4) is affine in the speed squared at its top
//! and in its gamma, and gamma is affine in mu_bar (`GammaLaw`); so u^2 at
//! every profile point is an affine function of mu_bar,
//! `u2_k = a_k - mu_bar b_k`, and one pass finds every a_k and b_k. The
//! mass passes point k while mu_bar is below the smallest root of the
//! points above it, so where it stops for a given mu_bar is a binary
//! search and one segment's stop length.
//!
//! The forecast is the same arithmetic in another order, so it can differ
//! from a run in the last bits: `solve_with` uses it only to choose which
//! trials to run, and takes every result from runs.

use super::{stop_length, Decay, GammaLaw, Track};

/// The affine coefficients of u^2 down to the first point past a limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Forecast {
    /// u^2 at point k + 1 is `a[k] - mu_bar b[k]` (point 0, the top, is at rest).
    a: Vec<f64>,
    b: Vec<f64>,
    /// The mu_bar at or above which the mass stops at or above point
    /// k + 1: the running minimum of the points' roots `a / b`.
    stops_by: Vec<f64>,
    d0: f64,
}

impl Forecast {
    /// The coefficients for a fixed `d0`, point by point until the first
    /// point past slope distance `limit` (as `Run::simulate_until` goes).
    pub fn new(track: &Track, law: &GammaLaw, d0: f64, decay: Option<&Decay>, limit: f64) -> Forecast {
        let n = track.sin.len();
        let mut f =
            Forecast { a: Vec::with_capacity(n), b: Vec::with_capacity(n), stops_by: Vec::with_capacity(n), d0 };
        let (mut a, mut b, mut stops_by) = (0.0, 0.0, f64::INFINITY);
        for i in 0..n {
            // u2_foot = c gamma + e u2_top, gamma = (base + mu0 slope) - mu_bar slope.
            let (c, e) = match decay {
                Some(d) => (-d.exp_m1[i] / d.d0, d.exp[i]),
                None if d0 > 0.0 => {
                    let x = -2.0 * d0 * track.len(i);
                    (-x.exp_m1() / d0, x.exp())
                }
                None => (2.0 * track.len(i), 1.0),
            };
            a = c * (law.base[i] + law.mu0 * law.slope[i]) + e * a;
            b = c * law.slope[i] + e * b;
            let root = if b > 0.0 {
                a / b
            } else if a > 0.0 {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            };
            stops_by = stops_by.min(root);
            f.a.push(a);
            f.b.push(b);
            f.stops_by.push(stops_by);
            if track.s[i + 1] > limit {
                break;
            }
        }
        f
    }

    /// The slope distance where the mass stops for `mu_bar`; infinite when
    /// it is still moving at the last point forecast.
    pub fn stop(&self, track: &Track, law: &GammaLaw, mu_bar: f64) -> f64 {
        // The first segment whose foot the mass does not reach.
        let i = self.stops_by.partition_point(|&m| m > mu_bar);
        if i == self.stops_by.len() {
            return f64::INFINITY;
        }
        let top = if i == 0 { 0.0 } else { self.a[i - 1] - mu_bar * self.b[i - 1] };
        let l = if top <= 0.0 { 0.0 } else { stop_length(top, law.gamma(i, mu_bar), self.d0) };
        track.s[i] + l.min(track.len(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::science::profile::Profile;
    use crate::science::speed::{Friction, Run};

    /// The forecast stop agrees with a run's stop to a micrometre, with
    /// and without drag, on a smooth path and on one with a bench.
    #[test]
    fn forecast_is_the_run() {
        let smooth = Profile::along_x(|x| 2000.0 - 0.8 * x + 2.5e-4 * x * x, 1500.0, 10.0);
        let bench = Profile::along_x(
            |x| 2000.0 - 0.7 * x + 2.0e-4 * x * x + 30.0 * (-((x - 900.0) / 40.0).powi(2)).exp(),
            1500.0,
            5.0,
        );
        for p in [smooth, bench] {
            let track = Track::from_profile(&p);
            let law = GammaLaw::new(&track, 0.2, 0.5, 1400.0);
            for d0 in [0.0, 1.0 / 3333.0] {
                let decay = Decay::new(&track, d0);
                let forecast = Forecast::new(&track, &law, d0, decay.as_ref(), f64::INFINITY);
                let mut stopped = 0;
                for k in 0..400 {
                    let mu_bar = 0.2 + 0.5 * k as f64 / 400.0;
                    let f = Friction { mu0: 0.2, n: 0.5, mu_bar, s0: 1400.0 };
                    let run = Run::simulate_with(&track, &law, f, d0);
                    let forecast = forecast.stop(&track, &law, mu_bar);
                    match run.s_stop {
                        Some(s) => {
                            stopped += 1;
                            assert!(
                                (s - forecast).abs() < 1e-6,
                                "mu_bar {mu_bar} D0 {d0}: run {s}, forecast {forecast}"
                            )
                        }
                        None => assert_eq!(forecast, f64::INFINITY, "mu_bar {mu_bar} D0 {d0}"),
                    }
                }
                assert!(stopped > 100, "most trials stop on the path");
            }
        }
    }

    /// Past the limit the forecast says only that the mass is still moving.
    #[test]
    fn forecast_stops_at_its_limit() {
        let p = Profile::along_x(|x| 2000.0 - 0.8 * x + 2.5e-4 * x * x, 1500.0, 10.0);
        let track = Track::from_profile(&p);
        let law = GammaLaw::new(&track, 0.2, 0.5, 1400.0);
        let forecast = Forecast::new(&track, &law, 0.0, None, 500.0);
        assert_eq!(forecast.stop(&track, &law, 0.0), f64::INFINITY);
        let f = Friction { mu0: 0.2, n: 0.5, mu_bar: 2.0, s0: 1400.0 };
        let short = Run::simulate_with(&track, &law, f, 0.0).s_stop.unwrap();
        assert!(short < 500.0, "{short}");
        assert!((forecast.stop(&track, &law, 2.0) - short).abs() < 1e-6);
    }
}
