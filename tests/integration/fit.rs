//! `runout fit` on observed run-outs drawn from a known Gumbel distribution:
//! the fit recovers the u and b it was given within its sampling error, and
//! the fitted range runs in `runout run`.

use crate::common::*;
use std::path::Path;

use crate::common::fit_case::*;

fn fit(d: &Path, extra: &[&str]) -> Run {
    let out = d.join("fit");
    let (dem, paths, obs) = (d.join("dem.tif"), d.join("paths.gpkg"), d.join("observed.gpkg"));
    let mut args = vec!["fit", "--dem", s(&dem), "--paths", s(&paths)];
    args.extend(["--runouts", s(&obs), "--out", s(&out)]);
    args.extend(extra);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout")).args(&args).env("CI", "1").output().unwrap();
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_fit_recovers_the_gumbel_it_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sample = setup(d, true);
    let r = fit(d, &[]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    println!("{}", r.stdout); // the figures, for `cargo test -- --nocapture`
    let f = json(&r.out.join("fit.json"));
    let (u, b) = (f["gumbel"]["u"].as_f64().unwrap(), f["gumbel"]["b"].as_f64().unwrap());
    assert_eq!(f["gumbel"]["n"], N);
    // Sampling error of the least-squares fit for N = 80: about 0.0095 in u
    // and 0.008 in b (b sqrt(1.1 / N), b sqrt(0.8 / N)); three of them.
    assert!((u - U).abs() < 0.03, "u = {u}");
    assert!((b - B).abs() < 0.025, "b = {b}");
    assert!(f["gumbel"]["r"].as_f64().unwrap() > 0.97);
    let (um, bm) = (f["gumbel_mle"]["u"].as_f64().unwrap(), f["gumbel_mle"]["b"].as_f64().unwrap());
    assert!((um - U).abs() < 0.03 && (bm - B).abs() < 0.025, "MLE u = {um}, b = {bm}");
    // The bootstrap's 95 % intervals (1000 resamples, seed 1): about the
    // sampling error wide (1.96 x 0.0095 either side of u), holding the
    // fit, and x_0.9's interval holding the x_0.9 the sample was drawn from.
    let bs = &f["gumbel_bootstrap"];
    assert_eq!((bs["resamples"].as_u64(), bs["seed"].as_u64()), (Some(1000), Some(1)), "{bs}");
    let interval = |v: &serde_json::Value| (v["low"].as_f64().unwrap(), v["high"].as_f64().unwrap());
    let (ul, uh) = interval(&bs["u"]);
    let (bl, bh) = interval(&bs["b"]);
    assert!(ul < u && u < uh && (0.02..0.07).contains(&(uh - ul)), "u {u} in {ul} to {uh}");
    assert!(bl < b && b < bh && (0.015..0.07).contains(&(bh - bl)), "b {b} in {bl} to {bh}");
    let x90 = bs["x_p"].as_array().unwrap().iter().find(|e| e[0].as_f64() == Some(0.9)).unwrap();
    let (xl, xh) = interval(&x90[1]);
    let truth = U - B * (-(0.9f64.ln())).ln();
    assert!(xl < truth && truth < xh, "x_0.9 {truth} in {xl} to {xh}");
    assert!(r.stdout.contains("95 % intervals (percentile bootstrap, 1000 resamples, seed 1)"), "{}", r.stdout);
    let gof = &f["goodness_of_fit"];
    assert!(gof["ks_p"].as_f64().unwrap() > 0.05, "a Gumbel sample fits a Gumbel: {gof}");
    // The regression of alpha on beta over paths of 20 to 45 degrees.
    let reg = &f["regression"];
    assert!(reg["r"].as_f64().unwrap() > 0.9 && reg["k1"].as_f64().unwrap() > 0.5, "{reg}");

    // fit_paths.csv: each path's ratio is the one drawn for it.
    let rows = read_csv(&r.out.join("fit_paths.csv"));
    assert_eq!(rows.len(), N);
    for (row, want) in rows.iter().zip(&sample.ratios) {
        assert!((num(row, "ratio") - want).abs() < 1e-3, "{} vs {want}", row["ratio"]);
        let k: usize = row["rank"].parse().unwrap();
        assert!((num(row, "plotting_position") - k as f64 / (N as f64 + 1.0)).abs() < 1e-5);
    }
    let svg = std::fs::read_to_string(r.out.join("fit_gumbel.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<circle").count() == N);

    // The fitted range runs directly.
    let (dem, paths, fit_json) = (d.join("dem.tif"), d.join("paths.gpkg"), r.out.join("fit.json"));
    let with_fit = |out: &str, extra: &[&str]| {
        let base = ["--dem", s(&dem), "--paths", s(&paths), "--fit", s(&fit_json)];
        run(&d.join(out), &[&base[..], extra].concat())
    };
    let run_fit = with_fit("with-fit", &["--p", "0.5"]);
    assert!(run_fit.code == 0 || run_fit.code == 2, "{}", run_fit.stderr);
    let x50 = u - b * (-(0.5f64).ln()).ln();
    // Each run-out's band: X_beta (1 + x_p) at the 2.5 and 97.5 percentiles
    // of x_p over fit.json's resampled fits, worked out here.
    let pairs = f["gumbel_bootstrap"]["resampled"].as_array().unwrap();
    assert_eq!(pairs.len() as u64, f["gumbel_bootstrap"]["fitted"].as_u64().unwrap());
    let mut xs: Vec<f64> =
        pairs.iter().map(|g| g["u"].as_f64().unwrap() - g["b"].as_f64().unwrap() * (-(0.5f64).ln()).ln()).collect();
    xs.sort_by(f64::total_cmp);
    let percentile = |q: f64| {
        let h = (xs.len() - 1) as f64 * q;
        let k = h.floor() as usize;
        xs[k] + (h - k as f64) * (xs[(k + 1).min(xs.len() - 1)] - xs[k])
    };
    let (low, high) = (percentile(0.025), percentile(0.975));
    let rows = run_fit.csv("runout.csv");
    assert!(!rows.is_empty());
    for ro in rows {
        assert!((num(&ro, "x_p") - x50).abs() < 1e-4, "{} vs {x50}", ro["x_p"]);
        if ro["status"] != "ok" {
            continue;
        }
        let x_beta = num(&run_fit.path(&ro["path_id"]), "x_beta_m");
        let (lo, hi, x) = (num(&ro, "x_runout_low_m"), num(&ro, "x_runout_high_m"), num(&ro, "x_runout_m"));
        assert!((lo - x_beta * (1.0 + low)).abs() < 0.02, "{lo} vs {}", x_beta * (1.0 + low));
        assert!((hi - x_beta * (1.0 + high)).abs() < 0.02, "{hi} vs {}", x_beta * (1.0 + high));
        assert!(lo < x && x < hi, "{lo} < {x} < {hi}");
    }
    // The band on the map: each scenario's stretch of its (straight, 1500 m)
    // path from x_runout_low_m to x_runout_high_m, cut at the path's ends.
    {
        use gdal::vector::LayerAccess;
        let ds = gdal::Dataset::open(run_fit.out.join("runout.gpkg")).unwrap();
        let mut layer = ds.layer_by_name("runout_band").unwrap();
        let mut features = 0;
        for f in layer.features() {
            let field = |name: &str| f.field_as_double(f.field_index(name).unwrap()).unwrap().unwrap();
            let (lo, hi) = (field("x_runout_low_m"), field("x_runout_high_m"));
            let want = hi.min(1500.0) - lo.max(0.0);
            let got = f.geometry().unwrap().length();
            assert!((got - want).abs() < 0.01, "band {got} m against {want} m");
            features += 1;
        }
        assert!(features > 0);
    }
    assert!(run_fit.out.join("runout_band.geojson").exists() && run_fit.out.join("runout_band.qml").exists());
    assert!(std::fs::read_to_string(run_fit.out.join("runout.qgs")).unwrap().contains("runout_band"));
    // A job file's `fit` (relative to its folder) gives the same band.
    std::fs::write(
        d.join("job.toml"),
        "dem = \"dem.tif\"\npaths = \"paths.gpkg\"\nfit = \"fit/fit.json\"\np = [0.5]\n",
    )
    .unwrap();
    let by_job = run(&d.join("with-fit-job"), &[s(&d.join("job.toml"))]);
    assert_eq!(by_job.csv("runout.csv"), run_fit.csv("runout.csv"), "{}", by_job.stderr);
    let run_reg = with_fit("with-reg", &["--model", "ab-fit"]);
    assert!(run_reg.code == 0 || run_reg.code == 2, "{}", run_reg.stderr);
    assert!(!run_reg.out.join("runout_band.geojson").exists(), "a regression has no band");
    let (k1, k4) = (reg["k1"].as_f64().unwrap(), reg["k4"].as_f64().unwrap());
    let ros = run_reg.csv("runout.csv");
    assert!(!ros.is_empty());
    for ro in ros.iter().filter(|r| r["sd"] == "0") {
        let beta = num(&run_reg.path(&ro["path_id"]), "beta_deg");
        assert!((num(ro, "alpha_deg") - (k1 * beta + k4)).abs() < 1e-3);
    }
}

#[test]
fn points_without_ids_are_snapped_to_the_nearest_path() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, false);
    let a = fit(d, &[]);
    assert_eq!(a.code, 0, "{}", a.stderr);
    assert_eq!(json(&a.out.join("fit.json"))["gumbel"]["n"], N);
}

#[test]
fn bad_observations_are_reported_and_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, true);
    // Rewrite the observations: p0 above its beta point, p1 twice, p2 far off,
    // an id no path has, and the rest as drawn.
    let rows = read_csv(&d.join("beta/paths.csv"));
    let xb = |i: usize| num(&rows[i], "x_beta_m");
    let mut pts: Vec<(String, (f64, f64))> = vec![
        ("p0".into(), map(U0 + 0.5 * xb(0), v_of(0))),
        ("p1".into(), map(U0 + 1.1 * xb(1), v_of(1))),
        ("p1".into(), map(U0 + 1.2 * xb(1), v_of(1))),
        ("p2".into(), map(U0 + 1.1 * xb(2), v_of(2) + 5000.0)),
        ("nowhere".into(), map(U0 + 1.1 * xb(3), v_of(3))),
    ];
    for i in 3..N {
        pts.push((format!("p{i}"), map(U0 + (1.1 + 0.02 * (i % 7) as f64) * xb(i), v_of(i))));
    }
    let refs: Vec<(&str, (f64, f64))> = pts.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &refs);
    let r = fit(d, &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    for want in [
        "path p0 (path p0): its observed run-out at",
        "lies above the beta point",
        "path p1 has 2 observed run-outs",
        "path p2 (path p2): its observed run-out lies",
        "m off the path; left out",
        "observed run-out nowhere: no path has id nowhere; left out",
    ] {
        assert!(r.stderr.contains(want), "stderr lacks '{want}':\n{}", r.stderr);
    }
    assert_eq!(json(&r.out.join("fit.json"))["gumbel"]["n"], N - 3);

    // Fewer than 5 paths is an error.
    let few: Vec<(&str, (f64, f64))> = refs[5..9].to_vec();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &few);
    std::fs::remove_dir_all(d.join("fit")).unwrap();
    let r = fit(d, &[]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("a fit needs at least 5 paths") && r.stderr.contains("4 qualify"), "{}", r.stderr);
    assert!(!d.join("fit").join("fit.json").exists(), "a failed fit writes no fit.json");

    // Degenerate data: every ratio the same is no Gumbel range (exit 1, no NaN written).
    let same: Vec<(String, (f64, f64))> = (3..N).map(|i| (format!("p{i}"), map(U0 + 1.15 * xb(i), v_of(i)))).collect();
    let refs: Vec<(&str, (f64, f64))> = same.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &refs);
    let r = fit(d, &[]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("take only 1 distinct value: a Gumbel range needs at least 3"), "{}", r.stderr);
    assert!(!d.join("fit").join("fit.json").exists());

    // Run-outs that reach farther the steeper the path, so much that alpha
    // falls as beta grows: no alpha-beta regression, the Gumbel range kept
    // (exit 2: partly done).
    let falling: Vec<(String, (f64, f64))> =
        (3..N).map(|i| (format!("p{i}"), map(U0 + (1.05 + 1.2 * i as f64 / N as f64) * xb(i), v_of(i)))).collect();
    let refs: Vec<(&str, (f64, f64))> = falling.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &refs);
    let r = fit(d, &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("the alpha-beta regression of these paths is unusable: alpha falls as beta grows (k1 = -"),
        "{}",
        r.stderr
    );
    let f = json(&r.out.join("fit.json"));
    assert!(f["regression"]["k1"].as_f64().unwrap() < 0.0, "the statistics are kept: {}", f["regression"]);
    assert!(f["regression"]["unusable"].as_str().unwrap().starts_with("alpha falls as beta grows"));
    assert!(f["gumbel"]["b"].as_f64().unwrap() > 0.0);
}

/// `runout fit --progress json`: every path counted, the end says how many
/// were fitted.
#[test]
fn fit_says_its_progress_as_json_lines() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, true);
    let r = fit(d, &["--progress", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let ev: Vec<serde_json::Value> = r.stderr.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(ev[0]["event"], "start");
    assert_eq!(ev[0]["paths"], N);
    let last = ev.iter().rev().find(|e| e["event"] == "progress").unwrap();
    assert_eq!((last["done"].as_u64(), last["total"].as_u64()), (Some(N as u64), Some(N as u64)));
    let end = ev.last().unwrap();
    assert_eq!((end["event"].as_str(), end["exit_code"].as_u64()), (Some("end"), Some(0)));
    assert_eq!(end["paths_fitted"], N);
    assert!(end["files"].as_array().unwrap().iter().any(|f| f == "fit.json"));
}

/// Paths that share one slope give a clean Gumbel range and no regression
/// (every beta alike): the fit keeps the range, marks the regression
/// unusable and says why (exit 2); the regression then refuses to run.
#[test]
fn a_degenerate_regression_keeps_the_gumbel_range() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup_on(d, true, one_slope);
    let r = fit(d, &[]);
    assert_eq!(r.code, 2, "{}\n{}", r.stdout, r.stderr);
    // Their beta angles agree to the last digits: R is nil.
    assert!(
        r.stderr.contains("the alpha-beta regression of these paths is unusable: R = 0.000, below the 0.3"),
        "{}",
        r.stderr
    );
    let f = json(&r.out.join("fit.json"));
    let (u, b) = (f["gumbel"]["u"].as_f64().unwrap(), f["gumbel"]["b"].as_f64().unwrap());
    // As for the fit on many slopes: within three sampling errors.
    assert!((u - U).abs() < 0.03 && (b - B).abs() < 0.025, "u = {u}, b = {b}");
    let reg = &f["regression"];
    assert!(reg["unusable"].as_str().unwrap().contains("beta angles are too alike"), "{reg}");
    assert!(reg["r"].as_f64().unwrap().abs() < 5e-4, "the statistics are kept: {reg}");
    assert_eq!(reg["n"], N);

    let (dem, paths, fit_json) = (d.join("dem.tif"), d.join("paths.gpkg"), r.out.join("fit.json"));
    let base = ["--dem", s(&dem), "--paths", s(&paths), "--fit", s(&fit_json)];
    // The range runs: x_p from the fitted u and b.
    let gumbel = run(&d.join("gumbel"), &[&base[..], &["--p", "0.5"]].concat());
    assert!(gumbel.code == 0 || gumbel.code == 2, "{}", gumbel.stderr);
    let x50 = u - b * (-(0.5f64).ln()).ln();
    let rows = gumbel.csv("runout.csv");
    assert_eq!(rows.len(), N);
    assert!(rows.iter().all(|ro| (num(ro, "x_p") - x50).abs() < 1e-4));
    // The regression does not: exit 1, naming why, nothing written.
    let reg_run = run(&d.join("regression"), &[&base[..], &["--model", "ab-fit"]].concat());
    assert_eq!(reg_run.code, 1, "{}", reg_run.stderr);
    assert!(
        reg_run.stderr.contains("its alpha-beta regression is unusable (R = 0.000, below the 0.3"),
        "{}",
        reg_run.stderr
    );
    assert!(!d.join("regression").exists());
}

/// `runout fit` takes the run's own checks of the inputs it shares with it,
/// in the same words, and leaves out a path whose id another has.
#[test]
fn fit_checks_its_inputs_as_run_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, true);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    for (flag, value, words) in [
        ("--split-max-dist", "0", "--split-max-dist must be a positive number, not 0"),
        ("--beta-min-run", "NaN", "--beta-min-run must be 0 or more metres, not NaN"),
        ("--ds", "NaN", "--ds must be a positive number, not NaN"),
        ("--beta-angle", "95", "--beta-angle must lie between 0 and 90 degrees, not 95"),
    ] {
        let f = fit(d, &[flag, value]);
        let r = run(&d.join("run"), &["--dem", s(&dem), "--paths", s(&paths), flag, value]);
        assert_eq!((f.code, r.code), (1, 1), "{flag} {value}: {}\n{}", f.stderr, r.stderr);
        assert!(f.stderr.contains(words) && r.stderr.contains(words), "{flag}: {}\n{}", f.stderr, r.stderr);
    }
    // A second path named p3 is left out as run fails it.
    let mut feats: Vec<LineFeature> =
        (0..N).map(|i| line(&format!("p{i}"), &[(U0, v_of(i)), (U0 + 1500.0, v_of(i))])).collect();
    feats[10] = line("p3", &[(U0, v_of(10)), (U0 + 1500.0, v_of(10))]);
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &feats);
    let f = fit(d, &["--match-max-dist", "100"]);
    assert_eq!(f.code, 2, "{}", f.stderr);
    assert!(f.stderr.contains("duplicate path id p3 (feature 3 has it too)"), "{}", f.stderr);
}

/// In JSON mode a path the fit leaves out is a `path_error` event naming
/// it, and an observation matched to no path a `warning`.
#[test]
fn left_out_paths_are_path_error_events() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, true);
    let mut pts: Vec<(String, (f64, f64))> = Vec::new();
    for i in 0..N {
        // The first path's observation lies above its beta point; one point
        // names no path.
        let x = if i == 0 { U0 + 100.0 } else { U0 + 800.0 * (1.1 + 0.002 * i as f64) };
        pts.push((format!("p{i}"), map(x, v_of(i))));
    }
    pts.push(("nowhere".into(), map(U0 + 900.0, v_of(3))));
    let refs: Vec<(&str, (f64, f64))> = pts.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &refs);
    let r = fit(d, &["--progress", "json"]);
    let ev: Vec<serde_json::Value> =
        r.stderr.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|_| panic!("not JSON: {l}"))).collect();
    let errors: Vec<&serde_json::Value> = ev.iter().filter(|e| e["event"] == "path_error").collect();
    assert!(
        errors
            .iter()
            .any(|e| e["path_id"] == "p0" && e["message"].as_str().unwrap().contains("lies above the beta point")),
        "{}",
        r.stderr
    );
    assert!(
        ev.iter()
            .any(|e| e["event"] == "warning" && e["message"].as_str().unwrap().contains("observed run-out nowhere")),
        "{}",
        r.stderr
    );
    assert!(ev.iter().all(|e| e["event"] != "left out"));
}

/// The bootstrap is the seed's: the same seed gives the same fit.json, another
/// seed other intervals; none with `--bootstrap 0`; too many is refused.
#[test]
fn the_bootstrap_follows_its_seed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d, true);
    let interval_of = |extra: &[&str]| {
        let r = fit(d, extra);
        assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
        json(&r.out.join("fit.json"))["gumbel_bootstrap"].clone()
    };
    let a = interval_of(&["--bootstrap", "300", "--seed", "5"]);
    assert_eq!(a, interval_of(&["--bootstrap", "300", "--seed", "5"]));
    assert_ne!(a["u"], interval_of(&["--bootstrap", "300", "--seed", "6"])["u"]);
    assert!(interval_of(&["--bootstrap", "0"]).is_null());
    // From 1 resample the interval would have no width: refused below 100.
    let r = fit(d, &["--bootstrap", "1"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("--bootstrap 1 gives no 95 % interval worth the name") && r.stderr.contains("at least 100"),
        "{}",
        r.stderr
    );
    let r = fit(d, &["--bootstrap", "1000000"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("--bootstrap 1000000 is more than the 100000 resamples"), "{}", r.stderr);
}
