//! Bad input gets a clear error: per path where one path is at fault (and
//! the other paths still finish), fatal (exit 1) where the run cannot go on.

use crate::common::*;
use std::path::Path;

const T30: f64 = 0.577_350_269_189_625_8;

/// A 30 degree plane meeting a flat at u = 1000, with a nodata hole at
/// u 500..600, v 380..420.
fn plane_dem(path: &Path, spec: &DemSpec) {
    write_dem(path, spec, |u, v| {
        if (500.0..600.0).contains(&u) && (380.0..420.0).contains(&v) {
            -9999.0
        } else {
            2000.0 - T30 * u.min(1000.0)
        }
    });
}

fn setup(dir: &Path) {
    plane_dem(&dir.join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() });
}

fn dem(dir: &Path) -> String {
    s(&dir.join("dem.tif")).to_string()
}

#[test]
fn each_bad_path_gets_its_own_error_and_the_others_finish() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let mut two_parts = line("multi2", &[(20.0, 150.0), (900.0, 150.0)]);
    two_parts.parts.push(vec![map(1000.0, 150.0), map(2000.0, 150.0)]);
    let feats = vec![
        line("good", &[(20.0, 50.0), (2300.0, 50.0)]),
        line("off", &[(20.0, 200.0), (2700.0, 200.0)]),
        line("hole", &[(20.0, 400.0), (2300.0, 400.0)]),
        line("steep", &[(20.0, 250.0), (900.0, 250.0)]),
        two_parts,
        line("short", &[(20.0, 300.0), (1100.0, 300.0)]),
        line("good", &[(20.0, 350.0), (2300.0, 350.0)]),
    ];
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &feats);
    let r = run(&dir.path().join("out"), &["--dem", &dem(dir.path()), "--paths", s(&dir.path().join("paths.gpkg"))]);
    assert_eq!(r.code, 2, "some paths failed: exit code 2\n{}", r.stderr);
    let rows = r.csv("paths.csv");
    assert_eq!(rows.len(), 7, "every path has its row");
    let status = |i: usize| rows[i]["status"].clone();
    assert_eq!(status(0), "ok");
    assert!(status(1).contains("path leaves the DEM at") && status(1).contains("m along the path"), "{}", status(1));
    assert!(status(2).contains("DEM has nodata under the path"), "{}", status(2));
    assert!(
        status(3).contains("slope never declines to 10 degrees") && status(3).contains("extend the path"),
        "{}",
        status(3)
    );
    assert!(status(4).contains("MULTILINESTRING of 2 parts"), "{}", status(4));
    // Beta point found, but the run-outs lie past the end of the short path:
    // the path is ok, its scenarios are not.
    assert_eq!(status(5), "ok");
    assert_eq!((rows[5]["runouts_ok"].as_str(), rows[5]["runouts_failed"].as_str()), ("0", "5"));
    assert!(!rows[5]["beta_deg"].is_empty(), "the short path still has its beta point");
    assert!(status(6).contains("duplicate path id good"), "{}", status(6));
    // Errors name the path on stderr too.
    assert!(r.stderr.contains("error: path off (path off): path leaves the DEM"), "{}", r.stderr);
    // Every requested scenario of the analysed paths has its row, with its status.
    let ro = r.csv("runout.csv");
    assert_eq!(ro.len(), 10);
    assert!(ro[..5].iter().all(|r| r["path_id"] == "good" && r["status"] == "ok"));
    for row in &ro[5..] {
        assert_eq!(row["path_id"], "short");
        assert!(row["status"].contains("m past the end of the path"), "{}", row["status"]);
        assert!(row["alpha_deg"].is_empty() && row["speed_status"].is_empty());
    }
}

#[test]
fn a_single_part_multilinestring_is_a_path() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    // GeoJSON by hand: the writer helper makes a LineString of one part.
    let one = dir.path().join("one.geojson");
    let (x0, y0) = map(20.0, 50.0);
    let (x1, y1) = map(2300.0, 50.0);
    std::fs::write(
        &one,
        format!(
            r#"{{"type":"FeatureCollection","crs":{{"type":"name","properties":{{"name":"urn:ogc:def:crs:EPSG::32632"}}}},"features":[{{"type":"Feature","properties":{{"id":"m"}},"geometry":{{"type":"MultiLineString","coordinates":[[[{x0},{y0}],[{x1},{y1}]]]}}}}]}}"#
        ),
    )
    .unwrap();
    let r = run(&dir.path().join("out"), &["--dem", &dem(dir.path()), "--paths", s(&one)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.path("m")["status"], "ok");
}

#[test]
fn metres_in_a_layer_labelled_wgs84_are_an_error_for_that_path() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    write_lines(&dir.path().join("paths.geojson"), Some(4326), &[line("metres", &[(20.0, 50.0), (2300.0, 50.0)])]);
    let r = run(&dir.path().join("out"), &["--dem", &dem(dir.path()), "--paths", s(&dir.path().join("paths.geojson"))]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let st = &r.path("metres")["status"];
    assert!(st.contains("cannot be longitude/latitude") && st.contains("EPSG:4326") && st.contains("-a_srs"), "{st}");
}

#[test]
fn a_layer_without_crs_is_taken_in_the_dem_crs_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    write_lines(&dir.path().join("paths.shp"), None, &[line("a", &[(20.0, 50.0), (2300.0, 50.0)])]);
    assert!(!dir.path().join("paths.prj").exists());
    let r = run(&dir.path().join("out"), &["--dem", &dem(dir.path()), "--paths", s(&dir.path().join("paths.shp"))]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.contains("has no CRS: taking its coordinates to be in the DEM's CRS"), "{}", r.stderr);
    assert_eq!(r.path("a")["status"], "ok");
}

#[test]
fn split_points_far_from_every_path_are_reported_and_ignored() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    write_lines(&dir.path().join("paths.gpkg"), Some(EPSG), &[line("a", &[(20.0, 50.0), (2300.0, 50.0)])]);
    write_points(
        &dir.path().join("split.gpkg"),
        Some(EPSG),
        &[("far", map(500.0, 500.0)), ("near", map(1500.0, 60.0))],
    );
    let r = run(
        &dir.path().join("out"),
        &[
            "--dem",
            &dem(dir.path()),
            "--paths",
            s(&dir.path().join("paths.gpkg")),
            "--split-points",
            s(&dir.path().join("split.gpkg")),
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("split point far") && r.stderr.contains("farther than --split-max-dist 100 m; ignored"),
        "{}",
        r.stderr
    );
    // The near split point at 1480 m from the top holds the beta point below it
    // (the flat from 980 m would otherwise give it).
    let p = r.path("a");
    assert!((num(&p, "x_split_m") - 1480.0).abs() < 1e-6);
    assert!(num(&p, "x_beta_m") >= 1480.0, "{}", p["x_beta_m"]);
}

fn fatal(dir: &Path, args: &[&str], expect: &[&str]) {
    let out = dir.join("fatal-out");
    let r = run(&out, args);
    assert_eq!(r.code, 1, "fatal error: exit code 1\n{}", r.stderr);
    for e in expect {
        assert!(r.stderr.contains(e), "stderr lacks '{e}':\n{}", r.stderr);
    }
    // A failed run leaves no output file behind.
    let files: Vec<_> =
        std::fs::read_dir(&out).map(|d| d.map(|e| e.unwrap().file_name()).collect()).unwrap_or_default();
    assert!(files.is_empty(), "{files:?}");
}

#[test]
fn fatal_errors_say_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("a", &[(20.0, 50.0), (2300.0, 50.0)])]);
    let paths = s(&d.join("paths.gpkg")).to_string();

    // A DEM in degrees.
    plane_dem(&d.join("geo.tif"), &DemSpec { epsg: Some(4326), cell: 0.0001, ..DemSpec::default() });
    fatal(d, &["--dem", s(&d.join("geo.tif")), "--paths", &paths], &["coordinates in degrees", "gdalwarp -t_srs"]);

    // A broken file.
    std::fs::write(d.join("broken.tif"), b"II*\0 this is not a GeoTIFF").unwrap();
    fatal(
        d,
        &["--dem", s(&d.join("broken.tif")), "--paths", &paths],
        &["DEM ", "broken.tif: not a raster format GDAL reads"],
    );
    std::fs::write(d.join("broken.geojson"), b"{\"type\": \"FeatureColl").unwrap();
    fatal(
        d,
        &["--dem", &dem(d), "--paths", s(&d.join("broken.geojson"))],
        &["paths layer ", "broken.geojson: not a vector format GDAL reads"],
    );

    // A DEM with no CRS needs --dem-crs, and works with it.
    plane_dem(&d.join("nocrs.tif"), &DemSpec { epsg: None, rows: 200, ..DemSpec::default() });
    fatal(d, &["--dem", s(&d.join("nocrs.tif")), "--paths", &paths], &["has no CRS", "--dem-crs EPSG:N"]);
    let ok = run(&d.join("ok"), &["--dem", s(&d.join("nocrs.tif")), "--dem-crs", "EPSG:32632", "--paths", &paths]);
    assert_eq!(ok.code, 0, "{}", ok.stderr);
    assert!(!ok.stderr.contains("warning"), "{}", ok.stderr);
    // Overriding a DEM's own CRS is said.
    let over = run(&d.join("over"), &["--dem", &dem(d), "--dem-crs", "EPSG:32633", "--paths", &paths]);
    assert!(
        over.stderr.contains("carries EPSG:32632") && over.stderr.contains("--dem-crs EPSG:32633 was given"),
        "{}",
        over.stderr
    );

    // Wrong parameters.
    fatal(
        d,
        &["--dem", &dem(d), "--paths", &paths, "--p", "0.5,1.5"],
        &["probability 1.5 must lie strictly between 0 and 1"],
    );
    fatal(d, &["--dem", &dem(d), "--paths", &paths, "--ds", "0"], &["--ds must be a positive number"]);
    fatal(
        d,
        &["--dem", &dem(d), "--paths", &paths, "--range", "atlantis"],
        &["unknown range 'atlantis'", "western-norway"],
    );
    fatal(d, &["--dem", &dem(d), "--paths", &paths, "--u", "0.2"], &["--u and --b go together"]);
    fatal(d, &["--dem", &dem(d), "--paths", &paths, "--dem-crs", "EPSG:999999"], &["cannot understand the CRS"]);

    // A job file with a key it does not know.
    std::fs::write(d.join("job.toml"), format!("dem = '{}'\npaths = '{paths}'\nbeta_angel = 12\n", dem(d))).unwrap();
    fatal(d, &[s(&d.join("job.toml"))], &["job file", "unknown field `beta_angel`"]);
}

#[test]
fn job_file_and_flags_agree_and_flags_win() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("a", &[(20.0, 50.0), (2300.0, 50.0)])]);
    // Relative paths in a job file are taken from its folder.
    std::fs::write(d.join("job.toml"), "dem = 'dem.tif'\npaths = 'paths.gpkg'\np = [0.5, 0.9]\nmodel = 'gumbel'\n")
        .unwrap();
    let job = run(&d.join("job"), &[s(&d.join("job.toml"))]);
    assert_eq!(job.code, 0, "{}", job.stderr);
    assert_eq!(job.csv("runout.csv").len(), 2);
    let flag = run(&d.join("flag"), &[s(&d.join("job.toml")), "--p", "0.8"]);
    assert_eq!(flag.code, 0, "{}", flag.stderr);
    let rows = flag.csv("runout.csv");
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0]["p"], "0.8000");
    // The Gumbel range is one choice: a --range flag sets aside a job's u and b.
    std::fs::write(d.join("ub.toml"), "dem = 'dem.tif'\npaths = 'paths.gpkg'\np = [0.9]\nu = 0.3\nb = 0.1\n").unwrap();
    let job_ub = run(&d.join("ub"), &[s(&d.join("ub.toml"))]);
    let x_p = |r: &Run| r.csv("runout.csv")[0]["x_p"].parse::<f64>().unwrap();
    assert!((x_p(&job_ub) - (0.3 - 0.1 * (-(0.9f64).ln()).ln())).abs() < 1e-5);
    let flag_range = run(&d.join("range"), &[s(&d.join("ub.toml")), "--range", "western-norway"]);
    assert_eq!(flag_range.code, 0, "{}", flag_range.stderr);
    assert!((x_p(&flag_range) - (0.14 - 0.08 * (-(0.9f64).ln()).ln())).abs() < 1e-5, "--range wins");
    // No temporary files are left behind by a successful run.
    assert!(std::fs::read_dir(&flag.out).unwrap().all(|e| !e.unwrap().file_name().to_string_lossy().starts_with('.')));
}
