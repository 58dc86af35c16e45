//! The beta point set by hand (docs/science.md section 1): a beta line
//! across the path, or a path's `beta_x_m`, replaces the rule's point for
//! the run-out and the speeds, the rule's point reported beside it.

use crate::common::*;

fn tan(deg: f64) -> f64 {
    deg.to_radians().tan()
}

/// 35 degrees down to u = 1000 m, then 8 degrees: the rule's beta point
/// is where the 8 degree slope begins.
fn z(u: f64) -> f64 {
    2000.0 - tan(35.0) * u.min(1000.0) - tan(8.0) * (u - 1000.0).max(0.0)
}

/// Gumbel x_p with western-Norway u, b (docs/science.md section 2).
fn x_p(p: f64) -> f64 {
    0.14 - 0.08 * (-p.ln()).ln()
}

/// A line across the path at v from u - 15 to u + 15 (local metres).
fn across(id: &str, u: f64, v: f64) -> LineFeature {
    line(id, &[(u - 15.0, v - 15.0), (u + 15.0, v + 15.0)])
}

#[test]
fn a_beta_line_or_beta_x_m_replaces_the_rules_point() {
    let dir = tempfile::tempdir().unwrap();
    let spec = DemSpec { rows: 180, ..DemSpec::default() };
    write_dem(&dir.path().join("dem.tif"), &spec, |u, _| z(u));
    let along = |id: &str, v: f64| line(id, &[(20.0, v), (2300.0, v)]);
    // Path a is drawn uphill: the crossing is measured from its top.
    let paths = [
        line("a", &[(2300.0, 100.0), (20.0, 100.0)]),
        along("b", 200.0),
        along("c", 300.0),
        along("d", 400.0),
        along("e", 500.0),
        along("f", 600.0),
        along("g", 700.0),
    ];
    let no = None;
    let values = vec![vec![no], vec![Some(1200.0)], vec![no], vec![no], vec![Some(1500.0)], vec![no], vec![no]];
    write_lines_with(&dir.path().join("paths.gpkg"), Some(EPSG), &paths, &["beta_x_m"], &values);
    let lines = [
        across("La", 1400.0, 100.0),
        // Across c twice: a zig-zag.
        line("Lc", &[(1390.0, 285.0), (1400.0, 315.0), (1410.0, 285.0)]),
        // On d's 35 degree track.
        across("Ld", 500.0, 400.0),
        // e has beta_x_m as well.
        across("Le", 1400.0, 500.0),
        // Two lines across f.
        across("Lf1", 1300.0, 600.0),
        across("Lf2", 1500.0, 600.0),
        // Across nothing.
        across("Lnone", 1400.0, 850.0),
    ];
    write_lines(&dir.path().join("beta.gpkg"), Some(EPSG), &lines);
    let r = run(
        &dir.path().join("out"),
        &[
            "--dem",
            s(&dir.path().join("dem.tif")),
            "--paths",
            s(&dir.path().join("paths.gpkg")),
            "--beta-lines",
            s(&dir.path().join("beta.gpkg")),
        ],
    );
    assert_eq!(r.code, 2, "some paths fail, the others finish: {}", r.stderr);
    assert!(r.stderr.contains("beta line Lnone in"), "{}", r.stderr);
    assert!(r.stderr.contains("crosses no path"), "{}", r.stderr);

    // The top is at u = 20; X from the top is u - 20.
    let z_top = z(20.0);
    for (id, x_given) in [("a", 1380.0), ("b", 1200.0)] {
        let p = r.path(id);
        assert_eq!(p["status"], "ok", "{id}");
        assert_eq!(p["beta_source"], "given", "{id}");
        assert_eq!(num(&p, "x_beta_m"), x_given, "{id}");
        let beta = ((z_top - z(20.0 + x_given)) / x_given).atan().to_degrees();
        assert!((num(&p, "beta_deg") - beta).abs() < 1e-3, "{id}: beta {} against {beta}", p["beta_deg"]);
        // The rule's point: the first point of the 8 degree slope, at
        // X = 980, give or take the two steps over which the DEM's
        // interpolation rounds the break of slope.
        let x_rule = num(&p, "x_beta_rule_m");
        assert!((980.0..=1000.0).contains(&x_rule), "{id}: rule's point at {x_rule}");
        let rule_beta = ((z_top - z(20.0 + x_rule)) / x_rule).atan().to_degrees();
        assert!((num(&p, "beta_rule_deg") - rule_beta).abs() < 1e-3);
        // Every run-out is placed from the given point: X_p = X_beta (1 + x_p).
        let runouts: Vec<_> = r.csv("runout.csv").into_iter().filter(|ro| ro["path_id"] == id).collect();
        assert_eq!(runouts.len(), 5);
        for ro in &runouts {
            let want = x_given * (1.0 + x_p(num(ro, "p")));
            assert!(
                (num(ro, "x_runout_m") - want).abs() < 0.01,
                "{id} p {}: {} against {want}",
                ro["p"],
                ro["x_runout_m"]
            );
            assert_eq!(ro["status"], "ok");
        }
        // The plot marks both points.
        let svg = std::fs::read_to_string(dir.path().join("out/profiles").join(format!("{id}.svg"))).unwrap();
        assert!(svg.contains("beta given = ") && svg.contains("beta by the rule = "), "{id}");
    }
    let g = r.path("g");
    assert_eq!((g["status"].as_str(), g["beta_source"].as_str()), ("ok", "rule"));
    assert_eq!(g["x_beta_m"], g["x_beta_rule_m"]);
    let error = |id: &str| r.path(id)["status"].clone();
    assert!(error("c").starts_with("beta line Lc crosses this path 2 times"), "{}", error("c"));
    assert!(error("d").contains("lies on a 35.0 degree slope, steeper than 30 degrees"), "{}", error("d"));
    assert!(error("e").starts_with("both beta line Le and the attribute beta_x_m"), "{}", error("e"));
    assert!(error("f").starts_with("beta lines Lf1 and Lf2 both cross this path"), "{}", error("f"));

    // Every beta line as drawn is a layer of runout.gpkg (and of the
    // project), the one that crosses nothing too: what the expert put in.
    let gpkg = gdal::Dataset::open(r.out.join("runout.gpkg")).unwrap();
    let mut layer = gpkg.layer_by_name("beta_lines").unwrap();
    use gdal::vector::LayerAccess;
    type Drawn = (String, Vec<(f64, f64, f64)>);
    let mut drawn: Vec<Drawn> = layer
        .features()
        .map(|f| {
            let id = f.field_as_string(f.field_index("line_id").unwrap()).unwrap().unwrap();
            let mut pts = Vec::new();
            f.geometry().unwrap().get_points(&mut pts);
            (id, pts)
        })
        .collect();
    drawn.sort_by(|a, b| a.0.cmp(&b.0));
    let mut given: Vec<(String, Vec<(f64, f64)>)> = lines.iter().map(|l| (l.id.clone(), l.parts[0].clone())).collect();
    given.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(drawn.len(), given.len());
    for ((id, pts), (gid, gpts)) in drawn.iter().zip(&given) {
        assert_eq!(id, gid);
        assert_eq!(pts.len(), gpts.len(), "{id}");
        for (p, g) in pts.iter().zip(gpts) {
            assert!((p.0 - g.0).abs() < 1e-6 && (p.1 - g.1).abs() < 1e-6, "{id}: {p:?} against {g:?}");
        }
    }
    let qgs = std::fs::read_to_string(r.out.join("runout.qgs")).unwrap();
    assert!(qgs.contains("layername=beta_lines") && qgs.contains("beta lines (given)"), "the project shows them");
}

/// A given point above the split point is the path's error.
#[test]
fn a_given_point_above_the_split_point_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    write_dem(&dir.path().join("dem.tif"), &DemSpec::default(), |u, _| z(u));
    write_lines_with(
        &dir.path().join("paths.gpkg"),
        Some(EPSG),
        &[line("a", &[(20.0, 300.0), (2300.0, 300.0)])],
        &["beta_x_m"],
        &[vec![Some(1200.0)]],
    );
    write_points(&dir.path().join("split.gpkg"), Some(EPSG), &[("s", map(1400.0, 300.0))]);
    let r = run(
        &dir.path().join("out"),
        &[
            "--dem",
            s(&dir.path().join("dem.tif")),
            "--paths",
            s(&dir.path().join("paths.gpkg")),
            "--split-points",
            s(&dir.path().join("split.gpkg")),
        ],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    let status = &r.path("a")["status"];
    assert_eq!(
        status,
        "the given beta point at x = 1200.0 m lies above the split point at x = 1380.0 m: move one of them"
    );
}

/// `runout fit` measures each ratio from the given beta point: observed
/// run-outs at X_beta (1 + x_i) from beta lines at X_beta give back x_i.
#[test]
fn the_fit_takes_the_given_beta_points() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = DemSpec { rows: 180, ..DemSpec::default() };
    write_dem(&d.join("dem.tif"), &spec, |u, _| z(u));
    let ratios = [0.05, 0.12, 0.2, 0.31, 0.4, 0.52];
    let v = |i: usize| 100.0 + 100.0 * i as f64;
    let paths: Vec<LineFeature> = (0..6).map(|i| line(&format!("p{i}"), &[(20.0, v(i)), (2300.0, v(i))])).collect();
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &paths);
    // Beta lines at X = 1100 m (u = 1120), and run-outs at X (1 + x_i).
    let lines: Vec<LineFeature> = (0..6).map(|i| across(&format!("L{i}"), 1120.0, v(i))).collect();
    write_lines(&d.join("beta.gpkg"), Some(EPSG), &lines);
    let ids: Vec<String> = (0..6).map(|i| format!("p{i}")).collect();
    let observed: Vec<(&str, (f64, f64))> =
        (0..6).map(|i| (ids[i].as_str(), map(20.0 + 1100.0 * (1.0 + ratios[i]), v(i)))).collect();
    write_points(&d.join("observed.gpkg"), Some(EPSG), &observed);
    let out = d.join("fit");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["fit", "--dem", s(&d.join("dem.tif")), "--paths", s(&d.join("paths.gpkg"))])
        .args(["--runouts", s(&d.join("observed.gpkg")), "--beta-lines", s(&d.join("beta.gpkg"))])
        .args(["--bootstrap", "0", "--out", s(&out)])
        .env("CI", "1")
        .output()
        .unwrap();
    // Every path given the same beta point: the regression is unusable
    // (exit 2), the Gumbel range is fitted.
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("every path has the same beta"), "{stderr}");
    let rows = read_csv(&out.join("fit_paths.csv"));
    assert_eq!(rows.len(), 6);
    for row in &rows {
        let i: usize = row["path_id"][1..].parse().unwrap();
        assert_eq!((row["beta_source"].as_str(), num(row, "x_beta_m")), ("given", 1100.0));
        assert!(
            (num(row, "ratio") - ratios[i]).abs() < 1e-5,
            "{}: {} against {}",
            row["path_id"],
            row["ratio"],
            ratios[i]
        );
    }
}
