//! The speed model (docs/science.md section 4) against exact and independent
//! solutions, and the paper's calibration checks.

use runout::science::analysis::{
    analyse, Analysis, Bound, Config, PathOverrides, Released, RunoutModel, SpeedConfig, Speeds,
};
use runout::science::profile::Profile;
use runout::science::runout::gumbel::Gumbel;
use runout::science::runout::Runout;
use runout::science::speed::{self, Drag, Friction, Run, SpeedError, Track, G};
use runout::science::zones::{stretches, Classes};

fn profile(z: impl Fn(f64) -> f64, len: f64, ds: f64) -> Profile {
    Profile::along_x(z, len, ds)
}

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

/// A smooth concave path: z = 2000 - 0.9 x + 2.2e-4 x^2.
fn curve(x: f64) -> f64 {
    2000.0 - 0.9 * x + 2.2e-4 * x * x
}
fn curve_slope(x: f64) -> f64 {
    -0.9 + 4.4e-4 * x
}

/// Eq. (4) integrated with classical Runge-Kutta along the exact curve, in x:
/// d(u^2)/dx = 2 [g (-z' - mu(S)) - D0 u^2 sqrt(1 + z'^2)], dS/dx = sqrt(1 + z'^2).
/// Returns u at slope distance `s_target`.
fn rk4_speed_at(f: &Friction, d0: f64, s_target: f64) -> f64 {
    let rhs = |x: f64, u2: f64, s: f64| {
        let zp = curve_slope(x);
        let k = (1.0 + zp * zp).sqrt();
        (2.0 * (G * (-zp - f.at(s.max(0.0))) - d0 * u2 * k), k)
    };
    let h = 0.01;
    let (mut x, mut u2, mut s) = (0.0, 0.0, 0.0);
    loop {
        let (a1, b1) = rhs(x, u2, s);
        let (a2, b2) = rhs(x + h / 2.0, u2 + h / 2.0 * a1, s + h / 2.0 * b1);
        let (a3, b3) = rhs(x + h / 2.0, u2 + h / 2.0 * a2, s + h / 2.0 * b2);
        let (a4, b4) = rhs(x + h, u2 + h * a3, s + h * b3);
        let (nu2, ns) = (u2 + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4), s + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4));
        if ns >= s_target {
            let t = (s_target - s) / (ns - s);
            return (u2 + t * (nu2 - u2)).max(0.0).sqrt();
        }
        (x, u2, s) = (x + h, nu2, ns);
    }
}

#[test]
fn segment_solution_converges_to_runge_kutta_as_the_step_shrinks() {
    let f = Friction { mu0: 0.2, n: 0.5, mu_bar: 0.5, s0: 1600.0 };
    let stations: Vec<f64> = (1..=14).map(|k| 100.0 * k as f64).collect();
    for d0 in [0.0, 1.0 / 3333.0] {
        let exact: Vec<f64> = stations.iter().map(|&s| rk4_speed_at(&f, d0, s)).collect();
        // The largest error over the stations, for each step.
        let errors: Vec<f64> = [40.0, 20.0, 10.0, 5.0, 2.5]
            .iter()
            .map(|&ds| {
                let track = Track::from_profile(&profile(curve, 1500.0, ds));
                let run = Run::simulate(&track, f, d0);
                stations.iter().zip(&exact).map(|(&s, &u)| (run.u_at(&track, s) - u).abs()).fold(0.0, f64::max)
            })
            .collect();
        for w in errors.windows(2) {
            assert!(w[1] < w[0], "D0 {d0}: errors {errors:?} do not shrink with the step");
        }
        assert!(errors[4] < 0.01, "D0 {d0}: {errors:?}");
        // Faster than first order: a quarter of the step cuts the error more
        // than fourfold.
        assert!(errors[2] / errors[4] > 4.0, "{errors:?}");
    }
}

fn western_norway() -> RunoutModel {
    RunoutModel::Gumbel {
        name: "western-norway".into(),
        distribution: Gumbel { u: 0.14, b: 0.08 },
        probabilities: vec![0.5, 0.8, 0.9, 0.95, 0.99],
        resampled: vec![],
    }
}

/// A parabolic path of McClung and Lied's western-Norway geometry: its
/// beta point is at the 10 degree point x10 = 1000 m, so that
/// tan beta = (b + tan 10) / 2, i.e. b = 2 tan beta - tan 10 (initial slope
/// 29 degrees at beta 20, 66 degrees at beta 50, as the paper says).
fn parabolic_path(beta_deg: f64) -> Profile {
    let b = 2.0 * tan(beta_deg) - tan(10.0);
    let a = (b - tan(10.0)) / 2000.0;
    profile(move |x| 3000.0 - b * x + a * x * x, 2200.0, 5.0)
}

/// The western-Norway analysis of a profile with these speed settings.
/// The paper's checks run on whole parabolas, whose far limb rises: the
/// longer run-outs lie tens of metres above the beta point, which the
/// run's domain check (docs/science.md section 2) marks outside the model.
/// The speed model is checked here on them all, with no rise limit.
fn analysed(p: &Profile, speed: SpeedConfig) -> Analysis {
    let cfg = Config { speed, rise_tolerance_m: f64::INFINITY, ..Config::with_model(western_norway()) };
    analyse(p, None, &cfg, PathOverrides::default()).unwrap()
}

/// Each scenario's run-out and speeds, all of which must be there.
fn solved(a: &Analysis) -> Vec<(&Runout, &Speeds)> {
    a.scenarios.iter().map(|s| (&s.placed().expect("placed").runout, s.speeds().expect("speeds"))).collect()
}

fn ratios(beta_deg: f64, n: Option<f64>) -> Vec<f64> {
    let p = parabolic_path(beta_deg);
    let a = analysed(&p, SpeedConfig { n, ..SpeedConfig::default() });
    assert!((a.beta.beta_deg - beta_deg).abs() < 0.3, "beta {} for {beta_deg}", a.beta.beta_deg);
    assert_eq!(a.complete(), 5, "{:?}", a.scenarios);
    solved(&a).iter().map(|(r, s)| s.max(Bound::Design).1.sqrt() / (r.s0_m - s.s_release).sqrt()).collect()
}

#[test]
fn the_papers_checks_on_parabolic_paths() {
    // beta 20 with n = 1: u_max / sqrt(S0) near 1.12 to 1.28.
    let gentle = ratios(20.0, Some(1.0));
    assert!(gentle.iter().all(|r| (1.1..=1.3).contains(r)), "beta 20, n = 1: {gentle:?}");
    // beta 50 with n = 0: near 1.98 to 2.13.
    let steep = ratios(50.0, Some(0.0));
    assert!(steep.iter().all(|r| (1.9..=2.3).contains(r)), "beta 50, n = 0: {steep:?}");
    // Under Table I, u_max / sqrt(S0) grows with beta at every p.
    let by_beta: Vec<Vec<f64>> = [20.0, 30.0, 40.0, 50.0].iter().map(|&b| ratios(b, None)).collect();
    for w in by_beta.windows(2) {
        for (lo, hi) in w[0].iter().zip(&w[1]) {
            assert!(hi > lo, "{by_beta:?}");
        }
    }
}

#[test]
fn every_run_stops_at_s0_and_n_0_means_constant_friction() {
    for beta in [20.0, 30.0, 45.0] {
        for n in [None, Some(0.0), Some(0.75)] {
            let p = parabolic_path(beta);
            let a = analysed(&p, SpeedConfig { n, ..SpeedConfig::default() });
            for (r, s) in solved(&a) {
                let tol = (1e-4 * r.s0_m).max(0.1);
                assert_eq!(s.s_release, 0.0, "a parabolic path's top is steep enough to start");
                for run in [&s.design.run, &s.drag.run] {
                    let stop = run.s_stop.expect("stops");
                    assert!((stop - r.s0_m).abs() <= tol, "stop {stop} vs S0 {}", r.s0_m);
                }
                // The drag bound needs less friction to stop at the same place,
                // and its highest speed lies at or below the design bound's.
                assert!(s.drag.run.friction.mu_bar < s.design.run.friction.mu_bar);
                assert!(s.max(Bound::Drag).1 <= s.max(Bound::Design).1);
                if n == Some(0.0) {
                    for &st in &p.s {
                        assert!((s.design.run.friction.at(st) - s.design.run.friction.mu_bar).abs() < 1e-12);
                    }
                }
            }
        }
    }
}

/// From the design bound's peak down to the run-out, the drag bound lies at
/// or below it. Above the peak it can run a little faster: stopping at the
/// same S0 with drag takes a smaller mu_bar, and drag, growing with u^2, is
/// still small while the avalanche gathers speed. The last metres before
/// the stop are left out: each bound stops within its own tolerance of S0.
#[test]
fn the_drag_bound_lies_below_the_design_bound_from_its_peak_on() {
    let p = parabolic_path(35.0);
    let a = analysed(&p, SpeedConfig::default());
    let track = Track::from_profile(&p);
    for (r, s) in solved(&a) {
        let (i_peak, u2_peak) = s.max(Bound::Design);
        assert!(s.max(Bound::Drag).1 < u2_peak);
        let mut checked = 0;
        for (i, &st) in p.s.iter().enumerate().skip(i_peak).take_while(|(_, &st)| st < r.s0_m - 5.0) {
            let (u, ud) = (s.design.run.u_at(&track, st), s.drag.run.u_at(&track, st));
            assert!(ud <= u + 1e-9, "point {i}: drag {ud} above design {u}");
            checked += 1;
        }
        assert!(checked > 50);
    }
}

#[test]
fn the_mean_friction_with_no_drag_is_near_tan_alpha() {
    // Eq. (9): with no drag, mu_bar is tan alpha on a path whose stop the
    // friction alone sets; on a profile of chords it agrees closely.
    let p = parabolic_path(30.0);
    let a = analysed(&p, SpeedConfig { n: Some(0.0), ..SpeedConfig::default() });
    for (r, s) in solved(&a) {
        let mu = s.design.run.friction.mu_bar;
        assert!((mu - tan(r.alpha_deg)).abs() < 2e-3, "mu_bar {mu} vs tan alpha {}", tan(r.alpha_deg));
    }
}

#[test]
fn a_bench_that_stalls_the_mass_is_an_error_naming_where() {
    // 300 m at 35 degrees, 150 m climbing at 12 degrees, 700 m at 35, then flat.
    let z = |x: f64| {
        let seg = |x: f64, a: f64, b: f64| x.clamp(a, b) - a;
        2500.0 - tan(35.0) * seg(x, 0.0, 300.0) + tan(12.0) * seg(x, 300.0, 450.0) - tan(35.0) * seg(x, 450.0, 1150.0)
    };
    let p = profile(z, 2500.0, 10.0);
    let track = Track::from_profile(&p);
    // Run-out 40 m out on the flat.
    let i0 = p.x.iter().position(|&x| x >= 1190.0).unwrap();
    let s0 = p.s[i0];
    let err = speed::solve(&track, s0, 0.2, 0.0, Drag { d_air: 0.0, radius_m: None }, 0.6, 10.0).unwrap_err();
    let SpeedError::Stalls { s_stall, .. } = err.clone() else { panic!("{err}") };
    let (s_bench_top, s_bench_foot) = (p.s_at(300.0).unwrap(), p.s_at(450.0).unwrap());
    assert!(
        s_stall > s_bench_top && s_stall < s_bench_foot,
        "stalls at {s_stall}, bench {s_bench_top}..{s_bench_foot}"
    );
    assert!(err.to_string().contains(&format!("stalls at S = {s_stall:.0} m")), "{err}");
}

#[test]
fn zones_tile_the_path_and_hold_their_class() {
    let p = parabolic_path(35.0);
    let a = analysed(&p, SpeedConfig::default());
    let track = Track::from_profile(&p);
    let speed_classes = Classes::speed(&[5.0, 10.0, 20.0, 30.0, 40.0]);
    let pressure_classes = Classes::pressure(&[3.0, 30.0], 300.0);
    for (_, s) in solved(&a) {
        for run in [&s.design.run, &s.drag.run] {
            for classes in [&speed_classes, &pressure_classes] {
                let st = stretches(run, &track, classes);
                assert!(st.len() >= 3, "{st:?}");
                assert_eq!(st[0].s_from, 0.0, "zones start at the top");
                assert_eq!(st.last().unwrap().s_to, run.s_stop.unwrap(), "zones end at the run-out point");
                for w in st.windows(2) {
                    assert_eq!(w[0].s_to, w[1].s_from, "no gap, no overlap");
                    assert_ne!(w[0].class, w[1].class, "neighbours differ in class");
                }
                for z in &st {
                    let (lo, hi) = (z.s_from, z.s_to);
                    for k in 1..20 {
                        let u2 = run.u_at(&track, lo + (hi - lo) * k as f64 / 20.0).powi(2);
                        let c = classes.of(u2);
                        // Allow for rounding right at a break.
                        let at_break = classes.u2_breaks.iter().any(|b| (b - u2).abs() < 1e-6 * b.max(1.0));
                        assert!(c == z.class || at_break, "u^2 {u2} of class {c} in a stretch of class {}", z.class);
                    }
                    assert!(classes.of(z.u2_max * (1.0 - 1e-9)) <= z.class);
                }
            }
        }
    }
}

/// docs/science.md section 4, release point: a flat 20 m crest ahead of a path
/// gives the same speeds as the path without it, shifted by the crest: the
/// mass is released where the first step steeper than atan(mu0) begins.
#[test]
fn a_flat_crest_gives_the_same_speeds_shifted() {
    let plain = parabolic_path(35.0);
    let crest_len = 20.0;
    let b = 2.0 * tan(35.0) - tan(10.0);
    let a = (b - tan(10.0)) / 2000.0;
    let z = move |x: f64| 3000.0 - b * x + a * x * x;
    let crest = profile(move |x: f64| z((x - crest_len).max(0.0)), 2200.0 + crest_len, 5.0);
    let cfg = Config::with_model(western_norway());
    let (pa, ca) = (
        analyse(&plain, None, &cfg, PathOverrides::default()).unwrap(),
        analyse(&crest, None, &cfg, PathOverrides::default()).unwrap(),
    );
    let parabola_plain = pa.parabola;
    // The same run-out points on both (the crest's shifted by 20 m).
    for (_, placed) in pa.placed() {
        let x = placed.runout.x_m;
        let mine = placed.speeds.as_ref().unwrap();
        let ro_c = Runout::at(&crest, &ca.beta, placed.runout.level, x + crest_len).unwrap();
        let released = Released::find(&crest, mine.mu0, &ca.beta).expect("a step steeper than atan(mu0)");
        let theirs = runout::science::analysis::runout_speeds(
            &crest,
            &released,
            &parabola_plain,
            &ro_c,
            (mine.mu0, mine.n),
            &cfg,
        )
        .expect("released below the crest")
        .speeds;
        assert_eq!(theirs.release, 4, "released at the crest's end, x = 20 m (5 m steps)");
        assert!((theirs.s_release - crest_len).abs() < 1e-9);
        assert!((theirs.design.run.friction.mu_bar - mine.design.run.friction.mu_bar).abs() < 2e-4);
        for i in 0..4 {
            assert_eq!(theirs.u2_at(Bound::Design, i), 0.0, "at rest on the crest");
        }
        // Both runs stop at S0 within its tolerance (0.1 m or 0.01 %), so
        // their mu_bar, and hence their speeds, agree to about that.
        for i in (0..plain.len()).take_while(|&i| plain.s[i] < placed.runout.s0_m - 10.0) {
            let (u, uc) = (mine.u2_at(Bound::Design, i).sqrt(), theirs.u2_at(Bound::Design, i + 4).sqrt());
            assert!((u - uc).abs() < 0.2, "point {i}: {u} vs {uc} shifted");
        }
        let (um, umc) = (mine.max(Bound::Design).1.sqrt(), theirs.max(Bound::Design).1.sqrt());
        assert!((um - umc).abs() < 0.05, "u_max {um} vs {umc}");
    }
    // Without a step steeper than atan(mu0) above the beta point, no release.
    let flat_top = profile(|x: f64| 2000.0 - 0.15 * x.min(600.0) - 0.02 * (x - 600.0).max(0.0), 1500.0, 10.0);
    let beta =
        runout::science::beta::BetaPoint { index: 60, x: 600.0, s: flat_top.s[60], z: flat_top.z[60], beta_deg: 8.5 };
    let err = Released::find(&flat_top, 0.2, &beta).unwrap_err();
    assert_eq!(err, SpeedError::NoRelease { mu0: 0.2 });
    assert!(err.to_string().contains("11.3 degrees"), "{err}");
}

/// docs/science.md section 4, a counter-slope at the run-out: the stop jumps over
/// S0 as mu_bar changes; within one profile step the nearer side is taken
/// and its signed distance reported; farther, it is an error naming both.
#[test]
fn a_bump_just_above_s0_gives_the_nearer_stop_and_its_gap() {
    // 35 degrees for 700 m, then flat to x = 1100, a counter-slope rising
    // 1 m to a crest at x = 1120, 40 m dropping at 35 degrees, then flat.
    let path = profile(
        |x: f64| {
            let seg = |a: f64, b: f64| x.clamp(a, b) - a;
            2000.0 - tan(35.0) * seg(0.0, 700.0) + seg(1100.0, 1120.0) / 20.0 - tan(35.0) * seg(1120.0, 1160.0)
        },
        1600.0,
        10.0,
    );
    let drag = Drag { d_air: 0.0, radius_m: None };
    let track = Track::from_profile(&path);
    // S0 5 m down the drop: a mass cannot stop on 35 degrees; with a little
    // more friction it stalls at the crest, 5 m short, with a little less it
    // runs down onto the flat.
    let s0 = path.s_at(1124.0).unwrap();
    let solved = speed::solve(&track, s0, 0.2, 0.0, drag, 0.5, 10.0).expect("the nearer side lies within one step");
    let stop = solved.run.s_stop.unwrap();
    assert!(solved.stop_gap < -1.0 && solved.stop_gap >= -10.0, "{}", solved.stop_gap);
    assert!((stop - s0 - solved.stop_gap).abs() < 1e-9);
    assert!((stop - path.s_at(1120.0).unwrap()).abs() < 1.0, "it stalls at the crest, {stop}");
    // Farther down the drop, the jump is more than a step from S0.
    let s0 = path.s_at(1150.0).unwrap();
    match speed::solve(&track, s0, 0.2, 0.0, drag, 0.5, 10.0) {
        Err(SpeedError::Stalls { s_stall, s_beyond, .. }) => {
            assert!(s_stall < s0 - 10.0 && s_beyond > s0 + 10.0, "{s_stall} .. {s_beyond} around {s0}");
        }
        other => panic!("expected a stall, got {other:?}"),
    }
}
