//! Prints u_max / sqrt(S0) on McClung and Lied's parabolic western-Norway
//! paths for beta 20 to 50 degrees and p 0.5 to 0.99, beside the paper's
//! Fig. 4 limits (MODEL.md section 4). `cargo run --example paper_checks`

use runout::analysis::{analyse, PathOverrides, RunoutModel, SpeedConfig};
use runout::beta::BetaParams;
use runout::profile::Profile;
use runout::runout::gumbel::Gumbel;

fn main() {
    let probabilities = vec![0.5, 0.8, 0.9, 0.95, 0.99];
    let model = RunoutModel::Gumbel {
        name: "western-norway".into(),
        distribution: Gumbel { u: 0.14, b: 0.08 },
        probabilities: probabilities.clone(),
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
        let cfg = SpeedConfig { n, ..SpeedConfig::default() };
        let r = analyse(&profile, None, &BetaParams::default(), &model, &cfg, PathOverrides::default()).unwrap();
        let n_used = r.speeds[0].as_ref().map(|s| s.n).unwrap_or(f64::NAN);
        print!("{:>8} {:>6.3}", beta, n_used);
        for (ro, sp) in r.runouts.iter().zip(&r.speeds) {
            let ratio = sp.as_ref().map(|s| s.design_max().1.sqrt() / ro.s0_m.sqrt()).unwrap_or(f64::NAN);
            print!(" {:>7.3}", ratio);
        }
        println!();
    }
}
