//! End to end: speeds, pressures and zones written for every path and
//! run-out, with per-path attributes winning over the run's settings.

use crate::common::*;
use std::collections::HashMap;

fn tan(d: f64) -> f64 {
    d.to_radians().tan()
}

/// A parabolic slope with its 10 degree point 1000 m down: beta is 35 degrees.
fn z(u: f64) -> f64 {
    let x = u - 10.0;
    let b = 2.0 * tan(35.0) - tan(10.0);
    let a = (b - tan(10.0)) / 2000.0;
    2500.0 - b * x + a * x * x
}

fn key(r: &HashMap<String, String>) -> (String, String) {
    (r["path_id"].clone(), r["p"].clone())
}

#[test]
fn speeds_and_zones_for_every_path_and_probability() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec { rows: 200, ..DemSpec::default() }, |u, _| z(u));
    let feats = [
        line("plain", &[(10.0, 50.0), (2000.0, 50.0)]),
        line("wide", &[(10.0, 250.0), (2000.0, 250.0)]),
        line("own", &[(10.0, 450.0), (2000.0, 450.0)]),
    ];
    let values = vec![vec![None, None, None], vec![None, None, Some(80.0)], vec![Some(0.25), Some(0.0), None]];
    write_lines_with(&d.join("paths.gpkg"), Some(EPSG), &feats, &["mu0", "n", "width"], &values);
    let r = run(&d.join("out"), &["--dem", s(&d.join("dem.tif")), "--paths", s(&d.join("paths.gpkg")), "--n", "0.5"]);
    // The parabola's far limb rises: p = 0.95 and 0.99 stop 13 and 53 m
    // above the beta point, outside the model, with every number computed.
    assert_eq!(r.code, 2, "{}", r.stderr);

    let runouts = r.csv("runout.csv");
    assert_eq!(runouts.len(), 15);
    for ro in &runouts {
        let outside = num(ro, "p") >= 0.95;
        assert_eq!(ro["standing"], if outside { "outside-model" } else { "ok" }, "{ro:?}");
        assert_eq!(num(ro, "rise_m") > 10.0, outside, "{ro:?}");
        for c in ["mu_bar", "mu_bar_drag", "umax_ms", "umax_drag_ms", "s_umax_m", "umax_x", "umax_y", "pmax_kpa"] {
            assert!(!ro[c].is_empty(), "{c} empty in {ro:?}");
        }
        let (u, ud) = (num(ro, "umax_ms"), num(ro, "umax_drag_ms"));
        assert!(ud <= u, "drag bound {ud} above design {u}");
        assert!((num(ro, "umax_over_sqrt_s0") - u / num(ro, "s0_m").sqrt()).abs() < 1e-3);
        assert!((num(ro, "pmax_kpa") - 300.0 * u * u / 1000.0).abs() < 0.05 * u);
        assert!((num(ro, "d0_drag_per_m") - 0.0003).abs() < 1e-7);
        let (mu0, n) = (num(ro, "mu0"), num(ro, "n"));
        if ro["path_id"] == "own" {
            assert_eq!((mu0, n), (0.25, 0.0), "the path's attributes win");
        } else {
            assert_eq!((mu0, n), (0.2, 0.5), "--n 0.5 over Table I");
        }
    }

    // speeds.csv: from the top (u = 0) down to the run-out point (u = 0).
    let speeds = r.csv("speeds.csv");
    for ro in &runouts {
        let rows: Vec<_> = speeds.iter().filter(|s| key(s) == key(ro)).collect();
        assert!(rows.len() > 100, "{:?}", key(ro));
        assert_eq!(num(rows[0], "s_m"), 0.0);
        assert_eq!(num(rows[0], "u_ms"), 0.0);
        let last = rows.last().unwrap();
        assert_eq!(last["s_m"], ro["s0_m"]);
        assert_eq!((num(last, "u_ms"), num(last, "u_drag_ms")), (0.0, 0.0));
        assert!(rows.windows(2).all(|w| num(w[1], "s_m") > num(w[0], "s_m")));
        let peak = rows.iter().map(|s| num(s, "u_ms")).fold(0.0, f64::max);
        assert!((peak - num(ro, "umax_ms")).abs() < 0.01);
        if ro["path_id"] == "own" {
            // n = 0: mu is mu_bar everywhere.
            assert!(rows.iter().all(|s| (num(s, "mu") - num(ro, "mu_bar")).abs() < 1e-5));
        }
    }

    // Zones tile each path and run-out from the top to the run-out point.
    let zones = |name: &str| -> Vec<serde_json::Value> {
        let text = std::fs::read_to_string(r.out.join(name)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["features"].as_array().unwrap().clone()
    };
    for layer in ["speed_zones.geojson", "pressure_zones.geojson"] {
        let feats = zones(layer);
        for ro in &runouts {
            let mine: Vec<_> = feats
                .iter()
                .filter(|f| {
                    f["properties"]["path_id"] == ro["path_id"].as_str()
                        && f["properties"]["p"].as_f64() == ro["p"].parse().ok()
                })
                .collect();
            assert!(mine.len() >= 2, "{layer} {:?}", key(ro));
            assert_eq!(mine[0]["properties"]["s_from_m"].as_f64(), Some(0.0));
            for w in mine.windows(2) {
                assert_eq!(w[0]["properties"]["s_to_m"], w[1]["properties"]["s_from_m"]);
            }
            let end = mine.last().unwrap()["properties"]["s_to_m"].as_f64().unwrap();
            assert!((end - num(ro, "s0_m")).abs() <= 0.2 + 1e-4 * num(ro, "s0_m"));
            assert!(mine.iter().all(|f| f["geometry"]["type"] == "LineString"));
        }
    }
    let names: Vec<String> =
        zones("pressure_zones.geojson").iter().map(|f| f["properties"]["zone"].as_str().unwrap().to_string()).collect();
    for z in ["yellow", "blue", "red"] {
        assert!(names.iter().any(|n| n == z), "{z} missing");
    }
    // Polygons only for the path that has a width.
    let polys = zones("speed_zone_polygons.geojson");
    assert!(!polys.is_empty());
    assert!(polys.iter().all(|f| f["properties"]["path_id"] == "wide" && f["geometry"]["type"] == "MultiPolygon"));
    // RFC 7946: outer rings run anticlockwise (positive signed area).
    for f in &polys {
        let ring = f["geometry"]["coordinates"][0][0].as_array().unwrap();
        let pts: Vec<(f64, f64)> = ring.iter().map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())).collect();
        let area2: f64 = pts.windows(2).map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1).sum();
        assert!(area2 > 0.0, "outer ring wound clockwise");
    }

    // A long-profile plot per path: terrain, beta point, each run-out and its speeds.
    for id in ["plain", "wide", "own"] {
        let svg = std::fs::read_to_string(r.out.join("profiles").join(format!("{id}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("beta = 35.") || svg.contains("beta = 34."), "beta label");
        // Terrain, 5 alpha lines, 5 x 2 speed curves.
        assert_eq!(svg.matches("<polyline").count(), 1 + 5 + 10, "{id}");
        assert_eq!(svg.matches("<circle").count(), 1 + 5);
    }

    let ds = gdal::Dataset::open(r.out.join("runout.gpkg")).unwrap();
    let layers: Vec<String> = ds.layers().map(|l| gdal::vector::LayerAccess::name(&l)).collect();
    for want in ["speed_zones", "pressure_zones", "speed_zone_polygons", "pressure_zone_polygons"] {
        assert!(layers.iter().any(|l| l == want), "{want} not in {layers:?}");
    }
}

#[test]
fn a_zone_width_gives_every_path_polygons_of_that_width() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec::default(), |u, _| z(u));
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("a", &[(10.0, 50.0), (2000.0, 50.0)])]);
    let r = run(
        &d.join("out"),
        &["--dem", s(&d.join("dem.tif")), "--paths", s(&d.join("paths.gpkg")), "--zone-width", "60", "--p", "0.9"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let ds = gdal::Dataset::open(r.out.join("runout.gpkg")).unwrap();
    let mut layer = ds.layer_by_name("speed_zone_polygons").unwrap();
    assert!(r.out.join("profiles/a.svg").exists());
    let quiet = run(
        &d.join("no-plots"),
        &["--dem", s(&d.join("dem.tif")), "--paths", s(&d.join("paths.gpkg")), "--plots", "false", "--p", "0.9"],
    );
    assert_eq!(quiet.code, 0, "{}", quiet.stderr);
    assert!(!quiet.out.join("profiles").exists(), "--plots false writes no plots");
    let mut area = 0.0;
    let mut length = 0.0;
    use gdal::vector::LayerAccess;
    for f in layer.features() {
        let g = f.geometry().unwrap();
        area += g.area();
        length += f.field_as_double(f.field_index("s_to_m").unwrap()).unwrap().unwrap()
            - f.field_as_double(f.field_index("s_from_m").unwrap()).unwrap().unwrap();
    }
    // Flat ends: the bands add up to width x the (horizontal) length.
    let ro = &r.csv("runout.csv")[0];
    let x = num(ro, "x_runout_m");
    assert!((area - 60.0 * x).abs() < 0.01 * area, "area {area} vs {}", 60.0 * x);
    assert!(length > x);
}

#[test]
fn a_mass_that_stalls_on_a_bench_is_an_error_naming_the_probability() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 200 m at 30 degrees, 250 m climbing at 10 degrees, 900 m at 38, then flat.
    let zb = |u: f64| {
        let seg = |a: f64, b: f64| u.clamp(a, b) - a;
        2500.0 - tan(30.0) * seg(10.0, 210.0) + tan(10.0) * seg(210.0, 460.0) - tan(38.0) * seg(460.0, 1360.0)
    };
    write_dem(&d.join("dem.tif"), &DemSpec::default(), |u, _| zb(u));
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("bench", &[(10.0, 50.0), (2400.0, 50.0)])]);
    // The split point below the bench keeps the beta point off it.
    write_points(&d.join("split.gpkg"), Some(EPSG), &[("s", map(1200.0, 50.0))]);
    let r = run(
        &d.join("out"),
        &[
            "--dem",
            s(&d.join("dem.tif")),
            "--paths",
            s(&d.join("paths.gpkg")),
            "--split-points",
            s(&d.join("split.gpkg")),
            "--p",
            "0.5",
        ],
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    // The path itself is fine: its beta point was found.
    let path = r.path("bench");
    assert_eq!(path["status"], "ok");
    assert_eq!((path["runouts_ok"].as_str(), path["runouts_failed"].as_str()), ("0", "1"));
    // The scenario says why it has no speeds, and where the mass stalls.
    let ro = &r.csv("runout.csv")[0];
    let st = &ro["speed_status"];
    assert!(st.starts_with("no friction stops the avalanche at S0 = "), "{st}");
    assert!(ro["status"].starts_with("p = 0.5: no friction stops"), "{}", ro["status"]);
    let stall: f64 =
        st.split("stalls at S = ").nth(1).and_then(|t| t.split(' ').next()).and_then(|v| v.parse().ok()).unwrap();
    // It stalls on the climb, between 200 and 450 m from the top.
    assert!(stall > 230.0 && stall < 520.0, "{st}");
    // The run-out point itself is still reported, without speeds.
    assert!(!ro["alpha_deg"].is_empty() && ro["umax_ms"].is_empty());
    assert!(r.csv("speeds.csv").is_empty());
    assert!(r.stderr.contains("error: path bench (path bench): p = 0.5: no friction stops"), "{}", r.stderr);
}

#[test]
fn drag_from_the_flow_and_centripetal_drag() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_dem(&d.join("dem.tif"), &DemSpec::default(), |u, _| z(u));
    write_lines(&d.join("paths.gpkg"), Some(EPSG), &[line("a", &[(10.0, 50.0), (2000.0, 50.0)])]);
    let (dem, paths) = (d.join("dem.tif"), d.join("paths.gpkg"));
    let base = ["--dem", s(&dem), "--paths", s(&paths), "--p", "0.9"];
    // Eq. 10: D_air = 0.5 (rho_t / rho) C_f / h, C_f = [1.89 + 1.69 log10(L0 / 4k)]^-2.5.
    let flow = ["--flow-depth", "2", "--density-ratio", "0.01", "--roughness", "0.25", "--flow-length", "100"];
    let r = run(&d.join("flow"), &[&base[..], &flow[..]].concat());
    assert_eq!(r.code, 0, "{}", r.stderr);
    let cf = (1.89f64 + 1.69 * (100.0f64 / 1.0).log10()).powf(-2.5);
    let ro = &r.csv("runout.csv")[0];
    assert!((num(ro, "d0_drag_per_m") - 0.5 * 0.01 * cf / 2.0).abs() < 1e-7, "{}", ro["d0_drag_per_m"]);
    assert_eq!(num(ro, "d0_per_m"), 0.0);
    let partial = run(&d.join("partial"), &[&base[..], &["--flow-depth", "2"][..]].concat());
    assert_eq!(partial.code, 1);
    assert!(
        partial.stderr.contains("needs all of --flow-depth, --density-ratio and --roughness"),
        "{}",
        partial.stderr
    );

    // Centripetal drag mu_bar / r, r of the fitted parabola at the path's middle.
    let c = run(&d.join("centripetal"), &[&base[..], &["--centripetal"][..]].concat());
    assert_eq!(c.code, 0, "{}", c.stderr);
    let ro = &c.csv("runout.csv")[0];
    let x = 995.0; // the middle of the 1990 m path, from its top
    let b = 2.0 * (35f64).to_radians().tan() - (10f64).to_radians().tan();
    let a = (b - (10f64).to_radians().tan()) / 2000.0;
    let slope = -b + 2.0 * a * x;
    let r_mid = (1.0 + slope * slope).powf(1.5) / (2.0 * a);
    let want = num(ro, "mu_bar") / r_mid;
    assert!((num(ro, "d0_per_m") - want).abs() < 0.02 * want, "{} vs {want}", ro["d0_per_m"]);
    assert!((num(ro, "d0_drag_per_m") - (0.0003 + num(ro, "mu_bar_drag") / r_mid)).abs() < 0.02 * want);
    // Drag slows the avalanche: a higher mu_bar is not needed, a lower speed results.
    let plain = run(&d.join("plain"), &base);
    let p0 = &plain.csv("runout.csv")[0];
    assert!(num(ro, "umax_ms") < num(p0, "umax_ms"));
}

/// The hazard envelope (docs/science.md section 5) against the scenarios' own
/// speeds in speeds.csv: at every profile point, the envelope's class is the
/// class of the highest design speed any scenario has there (pressure
/// classes 3 and 30 kPa at rho = 300, speed classes 5 to 40 m/s); it tiles
/// the path from the top to the farthest run-out; its highest speed is the
/// highest of speeds.csv on it; and on the real ABKot path it reaches the
/// -2 SD run-out.
#[test]
fn the_envelope_is_the_highest_class_any_scenario_reaches() {
    let dir = tempfile::tempdir().unwrap();
    let job = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/avakot/runout.toml");
    let r = run(&dir.path().join("out"), &[s(&job)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let runouts = r.csv("runout.csv");
    let speeds = r.csv("speeds.csv");
    let farthest = runouts.iter().map(|ro| num(ro, "s0_m")).fold(0.0, f64::max);
    let most_extreme = runouts.iter().max_by(|a, b| num(a, "s0_m").total_cmp(&num(b, "s0_m"))).unwrap();
    assert_eq!(most_extreme["scenario"], "-2 SD");
    assert_eq!(most_extreme["scenario_rank"], "4");
    let features = |name: &str| -> Vec<serde_json::Value> {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(r.out.join(name)).unwrap()).unwrap();
        v["features"].as_array().unwrap().iter().map(|f| f["properties"].clone()).collect()
    };
    let breaks_kpa = [3.0, 30.0];
    let breaks_ms = [5.0, 10.0, 20.0, 30.0, 40.0];
    let class = |v: f64, breaks: &[f64]| breaks.iter().filter(|&&b| b <= v).count();
    for (layer, breaks, to_value) in [
        ("pressure_envelope.geojson", &breaks_kpa[..], (|u: f64| 300.0 * u * u / 1000.0) as fn(f64) -> f64),
        ("speed_envelope.geojson", &breaks_ms[..], (|u: f64| u) as fn(f64) -> f64),
    ] {
        let env = features(layer);
        assert!(env.iter().all(|f| f["scenario"] == "envelope"));
        assert_eq!(env[0]["s_from_m"].as_f64(), Some(0.0), "{layer}: from the top");
        for w in env.windows(2) {
            assert_eq!(w[0]["s_to_m"], w[1]["s_from_m"], "{layer}: no gap, no overlap");
            assert_ne!(w[0]["class_index"], w[1]["class_index"], "{layer}: neighbours differ in class");
        }
        let end = env.last().unwrap()["s_to_m"].as_f64().unwrap();
        assert!(
            (end - farthest).abs() <= 0.2 + 1e-4 * farthest,
            "{layer}: to the farthest run-out {farthest}, not {end}"
        );
        let mut checked = 0;
        for f in &env {
            let (a, b) = (f["s_from_m"].as_f64().unwrap(), f["s_to_m"].as_f64().unwrap());
            // Profile points well inside the stretch (the cuts are rounded to cm).
            let inside: Vec<&HashMap<String, String>> = speeds
                .iter()
                .filter(|p| !p["i"].is_empty() && num(p, "s_m") > a + 0.05 && num(p, "s_m") < b - 0.05)
                .collect();
            let mut s_values: Vec<String> = inside.iter().map(|p| p["s_m"].clone()).collect();
            s_values.dedup();
            let mut top = 0.0f64;
            for sv in s_values {
                let u = inside.iter().filter(|p| p["s_m"] == sv).map(|p| num(p, "u_ms")).fold(0.0, f64::max);
                let c = class(to_value(u), breaks);
                // Exactly on a break, rounding may tip it either way.
                if breaks.iter().all(|&br| (to_value(u) - br).abs() > 0.01 * br) {
                    assert_eq!(f["class_index"].as_u64(), Some(c as u64), "{layer} at S = {sv}: u = {u}");
                    checked += 1;
                }
                top = top.max(u);
            }
            let u_max = f["u_max_ms"].as_f64().unwrap();
            assert!(u_max >= top - 0.01, "{layer} [{a}, {b}]: u_max {u_max} below the {top} of speeds.csv");
        }
        assert!(checked > 150, "{layer}: {checked} points checked");
    }
    // Each envelope stretch names the scenario governing it, one of the run's.
    let names: Vec<&str> = runouts.iter().map(|ro| ro["scenario"].as_str()).collect();
    for f in features("pressure_envelope.geojson") {
        assert!(names.contains(&f["governing"].as_str().unwrap()), "{f}");
    }
}
