//! A range per region: each path's run-out comes from the range of the
//! polygon its top lies in (or its own `range` attribute), with paths on
//! both sides of a border, and the errors of paths no range reaches.

use crate::common::*;
use std::path::Path;

fn tan(deg: f64) -> f64 {
    deg.to_radians().tan()
}

/// 35 degrees down to u = 1000 m, then 5 degrees.
fn z(u: f64) -> f64 {
    2000.0 - tan(35.0) * u.min(1000.0) - tan(5.0) * (u - 1000.0).max(0.0)
}

/// Gumbel x_p = u - b ln(-ln p) (docs/science.md section 2).
fn x_p(u: f64, b: f64, p: f64) -> f64 {
    u - b * (-p.ln()).ln()
}

const CRS: &str = r#""crs": { "type": "name", "properties": { "name": "urn:ogc:def:crs:EPSG::32632" } }"#;

fn geojson(features: &[String]) -> String {
    format!("{{ \"type\": \"FeatureCollection\", {CRS}, \"features\": [\n{}\n] }}\n", features.join(",\n"))
}

/// A path east along v from u = 20 to 2300 (or drawn back uphill), with
/// its `range` attribute where given.
fn path(id: &str, v: f64, uphill: bool, range: Option<&str>) -> String {
    let (a, b) = (map(20.0, v), map(2300.0, v));
    let (a, b) = if uphill { (b, a) } else { (a, b) };
    let range = range.map_or("null".to_string(), |r| format!("\"{r}\""));
    format!(
        r#"{{ "type": "Feature", "properties": {{ "id": "{id}", "range": {range} }}, "geometry": {{ "type": "LineString", "coordinates": [[{}, {}], [{}, {}]] }} }}"#,
        a.0, a.1, b.0, b.1
    )
}

/// The region from v0 to v1 (south of the DEM's corner) across the map.
fn region(id: &str, range: &str, v0: f64, v1: f64) -> String {
    let ring: Vec<String> = [(-100.0, v0), (2600.0, v0), (2600.0, v1), (-100.0, v1), (-100.0, v0)]
        .iter()
        .map(|&(u, v)| {
            let (x, y) = map(u, v);
            format!("[{x}, {y}]")
        })
        .collect();
    format!(
        r#"{{ "type": "Feature", "properties": {{ "id": "{id}", "range": "{range}" }}, "geometry": {{ "type": "Polygon", "coordinates": [[{}]] }} }}"#,
        ring.join(", ")
    )
}

/// A fit.json of u, b as `runout fit` writes it, its regression unusable.
fn fit_file(path: &Path, u: f64, b: f64) {
    let json = format!(
        r#"{{ "gumbel": {{ "u": {u}, "b": {b}, "n": 40, "r": 0.99, "method": "least squares on Weibull plotting positions" }},
  "regression": {{ "k1": null, "k2": null, "k3": null, "k4": null, "sd": null, "r": null, "n": 40, "with_zpp": false, "unusable": "every path has the same beta" }},
  "inputs": {{}} }}"#
    );
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, json).unwrap();
}

struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new() -> Case {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        write_dem(&d.join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, |u, _| z(u));
        // North of v = 350: western Norway; south to v = 700: a fitted range.
        fit_file(&d.join("regions/south/fit.json"), 0.3, 0.1);
        let regions = [region("north", "western-norway", 0.0, 350.0), region("south", "south/fit.json", 350.0, 700.0)];
        std::fs::write(d.join("regions/ranges.geojson"), geojson(&regions)).unwrap();
        let paths = [
            path("a", 100.0, false, None),
            path("b", 300.0, false, None),
            // South of the border, drawn uphill: its top is its last vertex.
            path("c", 400.0, true, None),
            // In the south, its own range wins.
            path("d", 600.0, false, Some("western-norway")),
            // In no region.
            path("e", 800.0, false, None),
            path("f", 650.0, false, Some("nonsense")),
        ];
        std::fs::write(d.join("paths.geojson"), geojson(&paths)).unwrap();
        Case { dir }
    }

    fn run(&self, out: &str, extra: &[&str]) -> Run {
        let d = self.dir.path();
        let (dem, paths, ranges) =
            (d.join("dem.tif"), d.join("paths.geojson"), d.join("regions").join("ranges.geojson"));
        let mut args = vec!["--dem", s(&dem), "--paths", s(&paths)];
        args.extend(["--ranges", s(&ranges), "--p", "0.5,0.9,0.99"]);
        args.extend(extra);
        run(&d.join(out), &args)
    }
}

#[test]
fn each_path_takes_the_range_of_the_region_its_top_lies_in() {
    let case = Case::new();
    let r = case.run("out", &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let runouts = r.csv("runout.csv");
    let mut checked = 0;
    for (id, range, (u, b)) in [
        ("a", "western-norway", (0.14, 0.08)),
        ("b", "western-norway", (0.14, 0.08)),
        ("c", "south/fit.json", (0.3, 0.1)),
        ("d", "western-norway", (0.14, 0.08)),
    ] {
        let p = r.path(id);
        assert_eq!((p["status"].as_str(), p["range"].as_str()), ("ok", range), "{id}");
        let x_beta = num(&p, "x_beta_m");
        for ro in runouts.iter().filter(|ro| ro["path_id"] == id) {
            assert_eq!(ro["range"], range, "{id}");
            let want = x_p(u, b, num(ro, "p"));
            assert!((num(ro, "x_p") - want).abs() < 1e-5, "{id} p {}: x_p {} against {want}", ro["p"], ro["x_p"]);
            assert!((num(ro, "x_runout_m") - x_beta * (1.0 + want)).abs() < 0.01, "{id}");
            checked += 1;
        }
    }
    assert_eq!(checked, 12);
    let e = r.path("e");
    assert!(
        e["status"].starts_with("its top (500020.0, 5199200.0) lies in no polygon of the ranges layer"),
        "{}",
        e["status"]
    );
    assert_eq!(e["range"], "");
    let f = r.path("f");
    assert!(
        f["status"].starts_with("its range attribute 'nonsense' is no range: known ranges are western-norway"),
        "{}",
        f["status"]
    );
    // Each path's own model in words, with the fit's N and r where a fit
    // file gives it, in paths.csv, runout.csv and the report.
    let fitted = format!(
        "Gumbel run-out ratio, range south/fit.json (u = 0.3, b = 0.1); fitted to 40 paths (r = 0.990) in {}",
        case.dir.path().join("regions").join("south").join("fit.json").display()
    );
    assert_eq!(r.path("c")["range_model"], fitted);
    assert_eq!(r.path("a")["range_model"], "Gumbel run-out ratio, range western-norway (u = 0.14, b = 0.08)");
    assert!(runouts.iter().filter(|ro| ro["path_id"] == "c").all(|ro| ro["range_model"] == fitted));
    let report = std::fs::read_to_string(r.out.join("report.html")).unwrap();
    let cell = format!("<td class=\"t\" rowspan=\"3\">{fitted}</td>");
    assert!(report.contains(&cell), "the report names c's range and its fit");
    assert!(report.contains("a range per region from"), "the settings name the ranges layer");
    // The regions as given are a layer of runout.gpkg, each with its range.
    use gdal::vector::LayerAccess;
    let gpkg = gdal::Dataset::open(r.out.join("runout.gpkg")).unwrap();
    let mut regions: Vec<(String, String)> = gpkg
        .layer_by_name("range_regions")
        .unwrap()
        .features()
        .map(|f| {
            let text = |name: &str| f.field_as_string(f.field_index(name).unwrap()).unwrap().unwrap();
            (text("region_id"), text("range"))
        })
        .collect();
    regions.sort();
    assert_eq!(
        regions,
        [("north".to_string(), "western-norway".to_string()), ("south".to_string(), "south/fit.json".to_string())]
    );

    // With the run's own range, the path in no region takes it.
    let r = case.run("out-fallback", &["--range", "western-norway"]);
    let e = r.path("e");
    assert_eq!((e["status"].as_str(), e["range"].as_str()), ("ok", "western-norway"));
    assert_eq!(r.path("c")["range"], "south/fit.json");
}

#[test]
fn a_region_whose_range_does_not_resolve_stops_the_run() {
    let case = Case::new();
    let d = case.dir.path();
    let regions = [region("north", "western-norway", 0.0, 350.0), region("south", "south/missing.json", 350.0, 700.0)];
    std::fs::write(d.join("regions/ranges.geojson"), geojson(&regions)).unwrap();
    let r = case.run("out", &[]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("polygon south names the range 'south/missing.json', which fit file"), "{}", r.stderr);
    assert!(r.stderr.contains("no such file"), "{}", r.stderr);
    assert!(!d.join("out").exists(), "nothing is written");
    // A regression set in a Gumbel run: named for what it is.
    let regions = [region("north", "ab-austria", 0.0, 700.0)];
    std::fs::write(d.join("regions/ranges.geojson"), geojson(&regions)).unwrap();
    let r = case.run("out", &[]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("is an alpha-beta regression, and this run's model is gumbel"), "{}", r.stderr);
}

/// A regression run takes regression sets by region.
#[test]
fn a_regression_run_takes_a_set_per_region() {
    let case = Case::new();
    let d = case.dir.path();
    let regions = [region("north", "ab-norway", 0.0, 350.0), region("south", "ab-austria", 350.0, 900.0)];
    std::fs::write(d.join("regions/ranges.geojson"), geojson(&regions)).unwrap();
    let paths = [path("a", 100.0, false, None), path("c", 400.0, false, None)];
    std::fs::write(d.join("paths.geojson"), geojson(&paths)).unwrap();
    let dd = |p: &str| d.join(p).to_string_lossy().into_owned();
    let r = run(
        &d.join("out"),
        &[
            "--dem",
            &dd("dem.tif"),
            "--paths",
            &dd("paths.geojson"),
            "--ranges",
            &dd("regions/ranges.geojson"),
            "--model",
            "ab-norway",
        ],
    );
    assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
    // alpha = k1 beta + k4 at 0 SD: ab-norway 0.96 beta - 1.4, ab-austria 1.05 beta - 3130 z'' - 2.38.
    for (id, range) in [("a", "ab-norway"), ("c", "ab-austria")] {
        let p = r.path(id);
        assert_eq!(p["range"], range);
        let (beta, zpp) = (num(&p, "beta_deg"), num(&p, "zpp_per_m"));
        let alpha = match range {
            "ab-norway" => 0.96 * beta - 1.4,
            _ => 1.05 * beta - 3130.0 * zpp - 2.38,
        };
        let ro = r.csv("runout.csv").into_iter().find(|ro| ro["path_id"] == id && ro["scenario"] == "0 SD").unwrap();
        assert!((num(&ro, "alpha_deg") - alpha).abs() < 1e-3, "{id}: alpha {} against {alpha}", ro["alpha_deg"]);
    }
}

/// Regions of different ranges that overlap at a path's top: that path's
/// error, naming both; the paths elsewhere run.
#[test]
fn overlapping_regions_are_the_error_of_the_path_in_both() {
    let case = Case::new();
    let d = case.dir.path();
    let regions = [region("north", "western-norway", 0.0, 450.0), region("south", "south/fit.json", 350.0, 700.0)];
    std::fs::write(d.join("regions/ranges.geojson"), geojson(&regions)).unwrap();
    let r = case.run("out", &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(
        r.path("c")["status"],
        "its top lies in polygons north (range western-norway) and south (range south/fit.json) of the ranges layer: the polygons overlap there; make them meet edge to edge"
    );
    assert_eq!((r.path("b")["status"].as_str(), r.path("b")["range"].as_str()), ("ok", "western-norway"));
}

/// The job file takes `ranges` (relative to its folder) as the flag does.
#[test]
fn a_job_file_gives_the_ranges() {
    let case = Case::new();
    let d = case.dir.path();
    std::fs::write(
        d.join("runout.toml"),
        "dem = \"dem.tif\"\npaths = \"paths.geojson\"\nranges = \"regions/ranges.geojson\"\np = [0.5, 0.9, 0.99]\n",
    )
    .unwrap();
    let by_job = run(&d.join("out-job"), &[s(&d.join("runout.toml"))]);
    let by_flags = case.run("out-flags", &[]);
    assert_eq!(by_job.code, 2, "{}", by_job.stderr);
    for name in ["paths.csv", "runout.csv"] {
        assert_eq!(by_job.csv(name), by_flags.csv(name), "{name}");
    }
    assert_eq!(by_job.path("c")["range"], "south/fit.json");
}
