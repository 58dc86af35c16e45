//! Prints u_max / sqrt(S0) on McClung and Lied's parabolic western-Norway
//! paths for beta 20 to 50 degrees and p 0.5 to 0.99, beside the paper's
//! Fig. 4 limits (docs/science.md section 4). `cargo run --example paper_checks`

use runout::science::analysis::{analyse, Bound, Config, PathOverrides, RunoutModel, SpeedConfig};
use runout::science::profile::Profile;
use runout::science::runout::gumbel::Gumbel;

fn main() {
    let probabilities = vec![0.5, 0.8, 0.9, 0.95, 0.99];
    let model = RunoutModel::Gumbel {
        name: "western-norway".into(),
        distribution: Gumbel { u: 0.14, b: 0.08 },
        probabilities: probabilities.clone(),
        resampled: vec![],
    };
    println!("u_max / sqrt(S0), no drag, western Norway u = 0.14, b = 0.08; paper: 1.12-1.28 (beta 20, n = 1), 1.98-2.13 (beta 50, n = 0)");
    print!("{:>8} {:>6}", "beta", "n");
    for p in &probabilities {
        print!(" {:>7}", format!("p={p}"));
    }
    println!();
    for (beta, n) in [(20.0, None), (30.0, None), (40.0, None), (50.0, None), (20.0, Some(1.0)), (50.0, Some(0.0))] {
        let t = |d: f64| f64::to_radians(d).tan();
        let b = 2.0 * t(beta) - t(10.0);
        let a = (b - t(10.0)) / 2000.0;
        let profile = Profile::along_x(|x| 3000.0 - b * x + a * x * x, 2200.0, 5.0);
        let cfg = Config { speed: SpeedConfig { n, ..SpeedConfig::default() }, ..Config::with_model(model.clone()) };
        let r = analyse(&profile, None, &cfg, PathOverrides::default()).unwrap();
        let n_used = r.scenarios[0].speeds().map(|s| s.n).unwrap_or(f64::NAN);
        print!("{:>8} {:>6.3}", beta, n_used);
        for (_, placed) in r.placed() {
            let s0 = placed.runout.s0_m;
            let ratio = placed
                .speeds
                .as_ref()
                .map(|s| s.max(Bound::Design).1.sqrt() / (s0 - s.s_release).sqrt())
                .unwrap_or(f64::NAN);
            print!(" {:>7.3}", ratio);
        }
        println!();
    }
}
