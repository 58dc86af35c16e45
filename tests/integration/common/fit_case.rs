//! A calibration case for `runout fit`: parabolic slopes of growing
//! steepness, each with a path, and observed extreme run-outs drawn from a
//! known Gumbel distribution.

use super::*;

pub const U: f64 = 0.14;
pub const B: f64 = 0.08;
pub const N: usize = 80;
pub const SPACING: f64 = 15.0;
pub const U0: f64 = 10.0;

/// SplitMix64: a small, seeded generator, so the sample is the same every run.
pub struct Rng(pub u64);
impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

/// Parabolic slopes whose steepness grows across the map (beta about 20 to
/// 45 degrees), each with its 10 degree point 800 m down.
pub fn terrain(u: f64, v: f64) -> f64 {
    let b = 0.55 + 0.9 * v / (N as f64 * SPACING);
    let a = (b - tan(10.0)) / 1600.0;
    let x = u - U0;
    2500.0 - b * x + a * x * x
}

pub fn v_of(i: usize) -> f64 {
    10.0 + SPACING * i as f64
}

pub struct Sample {
    pub ratios: Vec<f64>,
}

/// DEM, paths, and observed run-outs at X_beta (1 + x_i) with x_i drawn
/// from Gumbel(U, B) by the inverse distribution function.
pub fn setup(d: &Path, with_ids: bool) -> Sample {
    setup_on(d, with_ids, terrain)
}

/// As `setup`, on the slopes of `terrain` (its 10 degree point 800 m down).
pub fn setup_on(d: &Path, with_ids: bool, terrain: fn(f64, f64) -> f64) -> Sample {
    let spec = DemSpec { cols: 420, rows: (N as f64 * SPACING / 5.0) as usize + 10, ..DemSpec::default() };
    write_dem(&d.join("dem.tif"), &spec, terrain);
    let feats: Vec<LineFeature> =
        (0..N).map(|i| line(&format!("p{i}"), &[(U0, v_of(i)), (U0 + 1500.0, v_of(i))])).collect();
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
    // The tool's own beta points, so that the ratios are the drawn ones.
    let r = run(&d.join("beta"), &["--dem", s(&d.join("dem.tif")), "--paths", s(&d.join("paths.gpkg")), "--p", "0.5"]);
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    let mut rng = Rng(20261213);
    let mut ratios = Vec::new();
    let mut points = Vec::new();
    for i in 0..N {
        let x_beta = num(&r.path(&format!("p{i}")), "x_beta_m");
        let x = U - B * (-(rng.uniform().max(1e-12)).ln()).ln();
        ratios.push(x);
        points.push((format!("p{i}"), map(U0 + x_beta * (1.0 + x), v_of(i))));
    }
    let pts: Vec<(&str, (f64, f64))> =
        points.iter().map(|(id, p)| (if with_ids { id.as_str() } else { "" }, *p)).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &pts);
    Sample { ratios }
}

/// One slope across the whole map: every path has the same profile, so the
/// same beta point and angle.
pub fn one_slope(u: f64, _v: f64) -> f64 {
    let b = 0.8;
    let a = (b - tan(10.0)) / 1600.0;
    let x = u - U0;
    2500.0 - b * x + a * x * x
}
