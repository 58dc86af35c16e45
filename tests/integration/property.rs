//! Property test of the numeric core (profile, beta point, run-out, speed
//! model) on random terrain and random settings: nothing panics, and what
//! is computed obeys the model's invariants (docs/science.md sections 1 to 4).

use proptest::prelude::*;
use runout::science::analysis::{analyse, Bound, Config, PathOverrides, RunoutModel, SpeedConfig};
use runout::science::profile::Profile;
use runout::science::runout::gumbel::Gumbel;
use runout::science::runout::regression::Regression;

/// A falling profile: a concave fall, random waves and random benches.
fn terrain(fall: f64, curve: f64, waves: &[(f64, f64)], len: f64, ds: f64) -> Profile {
    let waves = waves.to_vec();
    Profile::along_x(
        move |x| {
            let base = 3000.0 - fall * x + curve * x * x / len;
            base + waves.iter().map(|(a, l)| a * (x / l).sin()).sum::<f64>()
        },
        len,
        ds,
    )
}

fn model(gumbel: bool, u: f64, b: f64) -> RunoutModel {
    if gumbel {
        RunoutModel::Gumbel {
            name: "random".into(),
            distribution: Gumbel { u, b },
            probabilities: vec![0.05, 0.5, 0.9, 0.99],
            resampled: vec![],
        }
    } else {
        RunoutModel::Regression {
            name: "ab-norway".into(),
            coefficients: Regression { k1: 0.96, k2: 0.0, k3: 0.0, k4: -1.4, sd: 2.3 },
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    #[test]
    fn the_core_never_panics_and_keeps_its_invariants(
        fall in 0.05f64..1.5,
        curve in 0.0f64..0.9,
        waves in proptest::collection::vec((0.0f64..25.0, 5.0f64..400.0), 0..4),
        len in 200.0f64..4000.0,
        ds in 2.0f64..25.0,
        gumbel in any::<bool>(),
        u in 0.0f64..0.4,
        b in 0.02f64..0.25,
        mu0 in 0.0f64..0.6,
        n in 0.0f64..1.0,
        d_air in 0.0f64..0.002,
        split in proptest::option::of(0.0f64..1.0),
    ) {
        let p = terrain(fall, curve.min(fall * 0.9), &waves, len, ds);
        let cfg = Config {
            speed: SpeedConfig { mu0: Some(mu0), n: Some(n), d_air, centripetal: false },
            ..Config::with_model(model(gumbel, u, b))
        };
        let split_x = split.map(|f| f * len);
        let Ok(a) = analyse(&p, split_x, &cfg, PathOverrides::default()) else { return Ok(()) };
        // The beta point lies below the top, on the profile, below any split.
        prop_assert!(a.beta.x > 0.0 && a.beta.x <= p.x_end());
        prop_assert!(a.beta.beta_deg.is_finite());
        if let Some(sx) = split_x {
            prop_assert!(a.beta.x >= sx - 1e-9);
        }
        prop_assert_eq!(a.scenarios.len(), cfg.model.levels().len());
        for (s, placed) in a.placed() {
            let r = &placed.runout;
            prop_assert!(r.x_m > 0.0 && r.x_m <= p.x_end() + 1e-9);
            prop_assert!(r.alpha_deg.is_finite() && r.s0_m > 0.0);
            if r.ratio > 0.0 {
                prop_assert!(r.x_m > a.beta.x, "{:?}: x_p > 0 lies beyond the beta point", s.level);
            }
            if let Ok(sp) = &placed.speeds {
                prop_assert!(sp.s_release < r.s0_m);
                for bound in [Bound::Design, Bound::Drag] {
                    let run = &sp.bound(bound).run;
                    prop_assert!(run.u2.iter().all(|u2| u2.is_finite() && *u2 >= 0.0));
                    let stop = run.s_stop.expect("a solved run stops") + sp.s_release;
                    let tol = (1e-4 * (r.s0_m - sp.s_release)).max(0.1);
                    prop_assert!((stop - r.s0_m - sp.bound(bound).stop_gap).abs() <= tol + 1e-6);
                    prop_assert!(sp.bound(bound).stop_gap.abs() <= ds + 1e-9);
                }
                // u = 0 above the release point and at the stop.
                prop_assert!((0..sp.release).all(|i| sp.u2_at(Bound::Design, i) == 0.0));
                let last = (0..p.len()).take_while(|&i| p.s[i] < r.s0_m).last().unwrap_or(0);
                prop_assert!(sp.u2_at(Bound::Design, last + 2) == 0.0 || last + 2 >= p.len() || sp.design.stop_gap > 0.0);
                // The zones tile the path from the top to the stop.
                for zones in [&sp.speed_zones, &sp.pressure_zones] {
                    prop_assert!(zones.first().map(|z| z.s_from) == Some(0.0));
                    prop_assert!(zones.windows(2).all(|w| (w[0].s_to - w[1].s_from).abs() < 1e-9));
                }
            }
        }
    }
}

/// The kinds of bad cell a DEM can hold under a path.
#[derive(Debug, Clone, Copy)]
enum Artefact {
    /// A hole the DEM declares (its nodata value).
    Hole,
    /// An undeclared nodata value or an absurd elevation.
    Value(f64),
    /// A spike of this height (m) above the slope, within the plausible range.
    Spike(f64),
}

fn artefact() -> impl Strategy<Value = Artefact> {
    prop_oneof![
        Just(Artefact::Hole),
        prop::sample::select(vec![-9999.0, -32768.0, f32::MAX as f64, 1e38, -1e6, 12_000.0]).prop_map(Artefact::Value),
        (300.0f64..5000.0).prop_map(Artefact::Spike),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, ..ProptestConfig::default() })]

    /// A spike or a hole on a path's profile (docs/science.md section 1) is never
    /// terrain: the path gets an error naming the place, and so no scenario
    /// of it is `ok`. A path beside it, clear of it, is unharmed.
    #[test]
    fn no_result_rests_on_a_spike_or_a_hole(
        slope_deg in 20.0f64..45.0,
        at in 0.05f64..0.95,
        kind in artefact(),
        cell in prop::sample::select(vec![5.0, 10.0, 25.0]),
    ) {
        use geo::Coord;
        use runout::science::grid::{Grid, GridGeometry};
        // A plane falling along x; the path runs along the middle row, its
        // stations on cell centres.
        let (cols, rows) = (200usize, 9usize);
        let g = GridGeometry { origin_x: 0.0, origin_y: rows as f64 * cell, cell_x: cell, cell_y: -cell, cols, rows };
        let fall = slope_deg.to_radians().tan();
        let mut cells: Vec<f64> = (0..rows * cols).map(|i| 8000.0 - fall * cell * (i % cols) as f64).collect();
        let row = rows / 2;
        let col = 1 + (at * (cols - 3) as f64) as usize;
        let nodata = -1.0e5;
        let bad = &mut cells[row * cols + col];
        *bad = match kind {
            Artefact::Hole => nodata,
            Artefact::Value(v) => v,
            Artefact::Spike(h) => *bad + h,
        };
        let grid = Grid::new(g, Some(nodata), cells);
        let y = g.origin_y - (row as f64 + 0.5) * cell;
        let line = [Coord { x: 0.5 * cell, y }, Coord { x: (cols as f64 - 1.5) * cell, y }];
        let e = Profile::extract(&line, cell, &grid);
        let spike_x = (col as f64 + 0.5) * cell;
        match &e {
            Err(err) => {
                let words = err.to_string();
                prop_assert!(words.contains("along the path") || words.contains("along it"), "{}", words);
            }
            Ok(p) => {
                // No scenario may be placed on such a profile.
                let a = analyse(p, None, &Config::with_model(model(true, 0.14, 0.08)), PathOverrides::default());
                prop_assert!(a.is_err(), "{:?} at x = {}: a profile was accepted", kind, spike_x);
            }
        }
        // A path three rows away never reads the bad cell.
        let y_clear = g.origin_y - 0.5 * cell;
        let clear = [Coord { x: 0.5 * cell, y: y_clear }, Coord { x: (cols as f64 - 1.5) * cell, y: y_clear }];
        let ok = Profile::extract(&clear, cell, &grid);
        prop_assert!(ok.is_ok(), "{:?}", ok.err());
    }
}
