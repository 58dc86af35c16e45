//! End-to-end runs on DEMs with known answers: a plane meeting a flat
//! run-out, and a parabola whose beta point is known in closed form.

use crate::common;
use crate::common::*;

const DS: f64 = 10.0;
const V: f64 = 300.0; // the paths run east along v = 300 m
/// Where the parabola's paths start: inside the DEM's outer half cell the
/// edge value holds, so a path starting at u = 0 would see a flattened top.
const U0: f64 = 10.0;

fn tan(deg: f64) -> f64 {
    deg.to_radians().tan()
}

/// Gumbel x_p with western-Norway u, b (docs/science.md section 2).
fn x_p(p: f64) -> f64 {
    0.14 - 0.08 * (-p.ln()).ln()
}

/// Asserts that `value` lies within the range `f` takes for X in
/// [x_true - DS, x_true + DS]: "to within one step".
fn within_one_step(what: &str, value: f64, x_true: f64, f: impl Fn(f64) -> f64) {
    let (a, b) = (f(x_true - DS), f(x_true + DS));
    // 1e-3 degrees of slack: the outputs carry four decimals, and bilinear
    // interpolation of a curved surface is off by up to a h^2 / 8.
    let (lo, hi) = (a.min(b) - 1e-3, a.max(b) + 1e-3);
    assert!(value >= lo && value <= hi, "{what} = {value}, outside [{lo}, {hi}] (one step around X = {x_true})");
}

#[test]
fn plane_meeting_a_flat_run_out() {
    let dir = tempfile::tempdir().unwrap();
    let t = tan(30.0);
    let z = move |u: f64| 2000.0 - t * u.min(1000.0);
    write_dem(&dir.path().join("dem.tif"), &DemSpec::default(), move |u, _| z(u));
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &[line("plane", &[(20.0, V), (2300.0, V)])]);
    let r = run(
        &dir.path().join("out"),
        &["--dem", s(&dir.path().join("dem.tif")), "--paths", s(&dir.path().join("paths.gpkg"))],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let p = r.path("plane");
    assert_eq!(p["status"], "ok");
    assert_eq!(p["reversed"], "false");
    // The top is at u = 20; the slope meets the flat at X = 980 from the top.
    let x_kink = 980.0;
    let z_top = z(20.0);
    let tan_from_top = |x: f64| (z_top - z(20.0 + x)) / x;
    let x_beta = num(&p, "x_beta_m");
    assert!((x_beta - x_kink).abs() <= DS, "beta point at {x_beta}, the flat starts at {x_kink}");
    within_one_step("beta", num(&p, "beta_deg"), x_kink, |x| tan_from_top(x).atan().to_degrees());
    let runouts = r.csv("runout.csv");
    assert_eq!(runouts.len(), 5);
    for ro in &runouts {
        let pv = num(ro, "p");
        let xp = x_p(pv);
        within_one_step(&format!("alpha at p {pv}"), num(ro, "alpha_deg"), x_kink, |xb| {
            tan_from_top(xb * (1.0 + xp)).atan().to_degrees()
        });
        // On the flat, beta point and run-out point lie level.
        assert!(num(ro, "delta_deg").abs() < 1e-3, "delta {}", ro["delta_deg"]);
        assert!((num(ro, "x_p") - xp).abs() < 1e-5);
    }
}

/// z = c - b x + a x^2: the slope declines to 10 degrees at
/// x10 = (b - tan 10) / (2a), and tan beta = (b + tan 10) / 2 exactly.
struct Parabola {
    a: f64,
    b: f64,
    c: f64,
}

impl Parabola {
    fn new() -> Parabola {
        let b = tan(40.0);
        Parabola { a: (b - tan(10.0)) / (2.0 * 1200.0), b, c: 2500.0 }
    }
    /// Elevation at x from the parabola's origin.
    fn z(&self, x: f64) -> f64 {
        self.c - self.b * x + self.a * x * x
    }
    /// Elevation at DEM position u: the origin lies at u = U0, the top of the paths.
    fn at(&self, u: f64) -> f64 {
        self.z(u - U0)
    }
    fn x10(&self) -> f64 {
        (self.b - tan(10.0)) / (2.0 * self.a)
    }
}

/// The parabola's DEM and one path along `pts`, run with `extra` flags.
fn parabola_run_along(dir: &std::path::Path, pts: &[(f64, f64)], extra: &[&str]) -> Run {
    let par = Parabola::new();
    write_dem(&dir.join("dem.tif"), &DemSpec::default(), move |u, _| par.at(u));
    write_lines(&dir.join("paths.gpkg"), Some(EPSG), &[line("par", pts)]);
    let mut args: Vec<String> =
        vec!["--dem".into(), s(&dir.join("dem.tif")).into(), "--paths".into(), s(&dir.join("paths.gpkg")).into()];
    args.extend(extra.iter().map(|a| a.to_string()));
    let args: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
    run(&dir.join("out"), &args)
}

fn parabola_run(dir: &std::path::Path, extra: &[&str]) -> Run {
    parabola_run_along(dir, &[(U0, V), (1000.0, V + 40.0), (2200.0, V)], extra)
}

/// A straight path, so that horizontal distance is u - U0.
const STRAIGHT: [(f64, f64); 2] = [(U0, V), (U0 + 2400.0, V)];

#[test]
fn parabola_beta_matches_the_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let par = Parabola::new();
    let r = parabola_run_along(dir.path(), &STRAIGHT, &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let p = r.path("par");
    let x10 = par.x10();
    let tan_beta = (par.b + tan(10.0)) / 2.0;
    let x_beta = num(&p, "x_beta_m");
    assert!((x_beta - x10).abs() <= DS, "beta point {x_beta}, closed form {x10}");
    // Closed form at x10, and within one step along the profile.
    let beta_at = |x: f64| ((par.z(0.0) - par.z(x)) / x).atan().to_degrees();
    assert!((beta_at(x10) - tan_beta.atan().to_degrees()).abs() < 1e-9);
    within_one_step("beta", num(&p, "beta_deg"), x10, beta_at);
    // The least-squares parabola through the profile is the terrain's.
    assert!((num(&p, "zpp_per_m") - 2.0 * par.a).abs() < 1e-6);
    for ro in r.csv("runout.csv") {
        let xp = x_p(num(&ro, "p"));
        within_one_step("alpha", num(&ro, "alpha_deg"), x10, |xb| beta_at(xb * (1.0 + xp)));
    }
}

#[test]
fn regression_run_out_meets_the_alpha_line_on_a_parabola() {
    let dir = tempfile::tempdir().unwrap();
    let par = Parabola::new();
    let r = parabola_run_along(dir.path(), &STRAIGHT, &["--model", "ab-norway"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let beta = num(&r.path("par"), "beta_deg");
    let rows = r.csv("runout.csv");
    let sds: Vec<&str> = rows.iter().map(|r| r["sd"].as_str()).collect();
    assert_eq!(sds, ["0", "-1", "-2", "1"]);
    for ro in &rows {
        let j: f64 = ro["sd"].parse().unwrap();
        let alpha = 0.96 * beta - 1.4 + j * 2.3;
        assert!((num(ro, "alpha_deg") - alpha).abs() < 1e-3, "alpha {} for {alpha}", ro["alpha_deg"]);
        // (z0 - z(X)) / X = b - a X = tan alpha on the parabola.
        let x_exact = (par.b - tan(alpha)) / par.a;
        assert!((num(ro, "x_runout_m") - x_exact).abs() < 0.5, "run-out {} vs {x_exact}", ro["x_runout_m"]);
    }
}

#[test]
fn equation_1_holds_on_every_run_out_of_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let r = parabola_run(dir.path(), &["--p", "0.2,0.5,0.9,0.99"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let beta = num(&r.path("par"), "beta_deg");
    let rows = r.csv("runout.csv");
    assert_eq!(rows.len(), 4);
    for ro in rows {
        let (a, d) = (tan(num(&ro, "alpha_deg")), tan(num(&ro, "delta_deg")));
        let ratio = (tan(beta) - a) / (a - d);
        assert!((ratio - num(&ro, "x_p")).abs() < 2e-3, "eq. 1: {ratio} vs {}", ro["x_p"]);
    }
}

#[test]
fn a_path_drawn_uphill_is_turned_round_and_gives_the_same_profile() {
    let dir = tempfile::tempdir().unwrap();
    let par = Parabola::new();
    write_dem(&dir.path().join("dem.tif"), &DemSpec::default(), move |u, _| par.at(u));
    let pts = [(U0, V), (1000.0, V + 40.0), (2200.0, V)];
    let mut up: Vec<(f64, f64)> = pts.to_vec();
    up.reverse();
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &[line("down", &pts), line("up", &up)]);
    let r = run(
        &dir.path().join("out"),
        &["--dem", s(&dir.path().join("dem.tif")), "--paths", s(&dir.path().join("paths.gpkg"))],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.path("down")["reversed"], "false");
    assert_eq!(r.path("up")["reversed"], "true");
    assert!(r.stderr.contains("path up (path up) was drawn uphill and has been turned round"), "{}", r.stderr);
    let prof = r.csv("profiles.csv");
    let of = |id: &str| {
        prof.iter().filter(|p| p["path_id"] == id).map(|p| (num(p, "x_m"), num(p, "z_m"))).collect::<Vec<_>>()
    };
    let (down, up) = (of("down"), of("up"));
    assert_eq!(down.len(), up.len());
    // Both start at the same top; stations are laid from the top, so they coincide.
    for (d, u) in down.iter().zip(&up) {
        assert!((d.0 - u.0).abs() < 1e-6 && (d.1 - u.1).abs() < 1e-6, "{d:?} vs {u:?}");
    }
    let cols = ["x_beta_m", "beta_deg", "z_beta_m"];
    for c in cols {
        assert_eq!(r.path("down")[c], r.path("up")[c], "{c}");
    }
}

#[test]
fn paths_in_wgs84_give_the_profile_of_paths_in_the_dem_crs() {
    let dir = tempfile::tempdir().unwrap();
    let par = Parabola::new();
    write_dem(&dir.path().join("dem.tif"), &DemSpec::default(), move |u, v| par.at(u) + 0.05 * v);
    let pts: Vec<(f64, f64)> = [(U0, V), (1000.0, V + 40.0), (2200.0, V)].iter().map(|&(u, v)| map(u, v)).collect();
    write_lines(
        &dir.path().join("utm.gpkg"),
        Some(EPSG),
        &[LineFeature { id: "p".into(), name: "".into(), parts: vec![pts.clone()] }],
    );
    let lonlat = reproject(&pts, EPSG, 4326);
    write_lines(
        &dir.path().join("wgs84.geojson"),
        Some(4326),
        &[LineFeature { id: "p".into(), name: "".into(), parts: vec![lonlat] }],
    );
    let dem = dir.path().join("dem.tif");
    let a = run(&dir.path().join("a"), &["--dem", s(&dem), "--paths", s(&dir.path().join("utm.gpkg"))]);
    let b = run(&dir.path().join("b"), &["--dem", s(&dem), "--paths", s(&dir.path().join("wgs84.geojson"))]);
    assert_eq!((a.code, b.code), (0, 0), "{}{}", a.stderr, b.stderr);
    let (pa, pb) = (a.csv("profiles.csv"), b.csv("profiles.csv"));
    assert_eq!(pa.len(), pb.len());
    for (ra, rb) in pa.iter().zip(&pb) {
        for c in ["x_m", "z_m", "map_x", "map_y"] {
            assert!((num(ra, c) - num(rb, c)).abs() < 2e-3, "{c}: {} vs {}", ra[c], rb[c]);
        }
    }
    assert_eq!(a.path("p")["x_beta_m"], b.path("p")["x_beta_m"]);
}

/// More paths than one chunk of the streaming writers (`pipeline::CHUNK`):
/// every file is the same with 1 and 2 threads, rows in input order.
#[test]
fn outputs_are_byte_identical_with_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let par = Parabola::new();
    let spec = DemSpec { rows: 400, ..DemSpec::default() };
    write_dem(&dir.path().join("dem.tif"), &spec, move |u, v| par.at(u) + 0.1 * (v / 50.0).sin() * 10.0);
    let n = runout::app::engine::CHUNK + 44;
    let feats: Vec<LineFeature> = (0..n)
        .map(|i| {
            let v = 50.0 + 6.0 * i as f64;
            line(&format!("p{i}"), &[((i % 12) as f64 * 5.0, v), (2300.0, v + 3.0)])
        })
        .collect();
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &feats);
    let args = |t: &'static str| {
        vec![
            "--dem".to_string(),
            s(&dir.path().join("dem.tif")).into(),
            "--paths".into(),
            s(&dir.path().join("paths.gpkg")).into(),
            "--threads".into(),
            t.into(),
        ]
    };
    let a_args = args("1");
    let b_args = args("2");
    let a = run(&dir.path().join("one"), &a_args.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let b = run(&dir.path().join("two"), &b_args.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert_eq!(a.code, b.code);
    // Every file, the long-profile plots in profiles/ too.
    let mut names: Vec<String> = Vec::new();
    for sub in ["", "profiles"] {
        for e in std::fs::read_dir(a.out.join(sub)).unwrap() {
            let e = e.unwrap();
            if e.file_type().unwrap().is_file() {
                names.push(format!("{sub}/{}", e.file_name().to_string_lossy()).trim_start_matches('/').to_string());
            }
        }
    }
    names.sort();
    for want in [
        "paths.csv",
        "runout.csv",
        "profiles.csv",
        "speeds.csv",
        "runout.gpkg",
        "speed_zones.geojson",
        "speed_zones.qml",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    assert_eq!(names.iter().filter(|n| n.starts_with("profiles/")).count(), n);
    // The manifest records when and how the run was made (and runout.qgs
    // when, for its pages); every other file depends on the inputs alone.
    assert!(names.iter().any(|n| n == "runout-run.json"));
    assert!(!names.iter().any(|n| n.ends_with(".part")), "no part file left");
    for name in names.into_iter().filter(|n| n != "runout-run.json") {
        let read = |dir: &std::path::Path| common::comparable(&name, std::fs::read(dir.join(&name)).unwrap());
        let (fa, fb) = (read(&a.out), read(&b.out));
        assert!(fa == fb, "{name:?} differs between 1 and 2 threads");
    }
    let ids: Vec<String> = a.csv("paths.csv").iter().map(|r| r["path_id"].clone()).collect();
    assert_eq!(ids, (0..n).map(|i| format!("p{i}")).collect::<Vec<_>>(), "input order");
    let report = std::fs::read_to_string(a.out.join("report.html")).unwrap();
    assert_eq!(report.matches("<figcaption>").count(), n);
    assert!(report.contains(&format!("<p>{n} paths, 0 failed;")), "the summary counts every chunk");
}

/// A valley whose far side rises (docs/science.md section 2, "Where the
/// model stops"): 30 degrees down to u = 1000, a flat floor to u = 1300,
/// then 15 degrees up the far side. With western Norway's range and the
/// beta point where the floor starts (X_beta = 980 m from the top at
/// u = 20), p = 0.5 to 0.9 stop on the floor or within the 10 m tolerance
/// of it (p = 0.9 about 3.6 m up), p = 0.95 and 0.99 about 19 m and 53 m up
/// the far side: those two are outside the model, exit 2, their rise
/// the terrain's height there minus the beta point's.
#[test]
fn a_run_out_up_the_valleys_far_side_is_outside_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let (t30, t15) = (tan(30.0), tan(15.0));
    let z = move |u: f64| 2000.0 - t30 * u.min(1000.0) + t15 * (u - 1300.0).max(0.0);
    write_dem(&dir.path().join("dem.tif"), &DemSpec::default(), move |u, _| z(u));
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &[line("valley", &[(20.0, V), (2400.0, V)])]);
    let r = run(
        &dir.path().join("out"),
        &["--dem", s(&dir.path().join("dem.tif")), "--paths", s(&dir.path().join("paths.gpkg"))],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    let p = r.path("valley");
    assert_eq!(p["status"], "ok");
    assert_eq!((p["runouts_ok"].as_str(), p["runouts_failed"].as_str()), ("3", "2"));
    let z_beta = num(&p, "z_beta_m");
    assert!((z_beta - z(1000.0)).abs() < 0.5, "beta point at z {z_beta}, the floor at {}", z(1000.0));
    for ro in r.csv("runout.csv") {
        let pv = num(&ro, "p");
        let u = 20.0 + num(&ro, "x_runout_m");
        // The far slope is a plane: bilinear interpolation is exact on it.
        let rise = z(u) - z_beta;
        assert!((num(&ro, "rise_m") - rise).abs() < 0.02, "p {pv}: rise {} against {rise}", ro["rise_m"]);
        if pv >= 0.95 {
            assert!(rise > 10.0, "p {pv} stops {rise} m up");
            assert_eq!(ro["standing"], "outside-model");
            let words = format!("p = {pv}: outside the model: the run-out point lies {rise:.0} m above the beta point");
            assert!(ro["status"].starts_with(&words), "{} does not start with {words}", ro["status"]);
            // Its numbers are still there, marked.
            assert!(num(&ro, "umax_ms") > 0.0 && num(&ro, "delta_deg") < 0.0);
            assert!(r.stderr.contains(&words), "{}", r.stderr);
        } else {
            assert!(rise <= 10.0, "p {pv} stops {rise} m up");
            assert_eq!((ro["standing"].as_str(), ro["status"].as_str()), ("ok", "ok"), "p {pv}");
        }
    }
    // The speeds resting on those stops say so; the envelope maps the
    // scenarios that stand.
    let speeds = r.csv("speeds.csv");
    assert!(speeds.iter().any(|x| x["scenario"] == "p=0.99"));
    assert!(speeds.iter().all(|x| (x["standing"] == "outside-model") == (num(x, "p") >= 0.95)));
    let envelope: serde_json::Value =
        serde_json::from_slice(&std::fs::read(r.out.join("pressure_envelope.geojson")).unwrap()).unwrap();
    let governing: Vec<&str> = envelope["features"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["properties"]["governing"].as_str().unwrap())
        .collect();
    assert!(
        !governing.is_empty() && governing.iter().all(|g| ["p=0.5", "p=0.8", "p=0.9"].contains(g)),
        "{governing:?}"
    );

    // The map's contours lie on the terrain: every vertex at its line's
    // elevation (GDAL interpolates between cell centres: exact on the
    // planes, off by up to half a cell's rise at the breaks of slope).
    use gdal::vector::LayerAccess;
    let gpkg = gdal::Dataset::open(r.out.join("runout.gpkg")).unwrap();
    let mut layer = gpkg.layer_by_name("contours").unwrap();
    let (mut offs, mut levels) = (Vec::new(), std::collections::BTreeSet::new());
    for f in layer.features() {
        let elev = f.field_as_double(f.field_index("elev_m").unwrap()).unwrap().unwrap();
        levels.insert(elev as i64);
        let mut pts = Vec::new();
        f.geometry().unwrap().get_points(&mut pts);
        for (x, _, _) in pts {
            offs.push((z(x - X0) - elev).abs());
        }
    }
    offs.sort_by(f64::total_cmp);
    assert!(
        !offs.is_empty() && offs[offs.len() - 1] < 0.5 * 5.0 * t30 + 1e-6,
        "a contour {} m off",
        offs[offs.len() - 1]
    );
    assert!(offs[offs.len() / 2] < 1e-6, "the median vertex {} m off", offs[offs.len() / 2]);
    // The page is at 1:25 000 (2.4 km of path): 20 m contours, down to the
    // floor at z(1000) = 1422.6 m and up the far side.
    assert!(levels.contains(&1440) && levels.contains(&1600) && !levels.contains(&1430), "{levels:?}");
}
