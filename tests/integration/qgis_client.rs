//! The maps as a QGIS user gets them, checked in QGIS itself (Debian's QGIS
//! 3.22, headless, as `.ci/setup` installs it): the bundled sample jobs are
//! run, then `tests/qgis/check_project.py` opens each run's `runout.qgs`,
//! exports its atlas to PDF, renders the map and reads report.html; GDAL's
//! own validator checks runout.gpkg.
//!
//! Without QGIS the test fails, naming the setup command (set
//! RUNOUT_SKIP_QGIS=1 to skip it on a machine without QGIS).
//!
//! Unix only: it drives Debian's QGIS through Debian's /usr/bin/python3;
//! the Windows build's tests (under Wine, `.ci/windows --test`) have no
//! QGIS for Windows to drive.
#![cfg(unix)]

use crate::common;
use crate::common::{qgis_present, read_csv, run, s, QGIS_PYTHON};
use serde_json::Value;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// What QGIS makes of the run in `run_dir` (check.json of the script).
fn check(run_dir: &Path, check_dir: &Path) -> Value {
    std::fs::create_dir_all(check_dir).unwrap();
    let o = Command::new(QGIS_PYTHON)
        .arg(root().join("tests/qgis/check_project.py"))
        .arg(run_dir)
        .arg(check_dir)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", check_dir)
        .output()
        .unwrap();
    let json = std::fs::read_to_string(check_dir.join("check.json"))
        .unwrap_or_else(|_| panic!("QGIS check wrote nothing: {}", String::from_utf8_lossy(&o.stderr)));
    serde_json::from_str(&json).unwrap()
}

fn layer<'a>(c: &'a Value, name: &str) -> &'a Value {
    c["layers"].get(format!("runout_{name}")).unwrap_or_else(|| panic!("no layer {name} in {}", c["layers"]))
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|x| x.as_str().unwrap().to_string()).collect()
}

/// Checks one run of a sample job whose scenarios, in rank order, are
/// `scenarios` and whose zones show `shown` by default.
fn check_run(out: &Path, check_dir: &Path, scenarios: &[&str], shown: &str, dem_range: (f64, f64)) {
    let paths = read_csv(&out.join("paths.csv"));
    let runouts = read_csv(&out.join("runout.csv"));
    let placed = runouts.iter().filter(|r| !r["x_runout_m"].is_empty()).count();
    let c = check(out, check_dir);
    assert_eq!(c["read"], true, "the project opens");

    // Every layer valid, in the DEM's CRS, styled.
    let crs: HashSet<&str> = c["layers"].as_object().unwrap().values().map(|l| l["crs"].as_str().unwrap()).collect();
    // Both samples' DEMs are in MGI / Austria Lambert.
    assert_eq!(crs, HashSet::from(["EPSG:31287"]), "every layer in the DEM's CRS");
    for (id, l) in c["layers"].as_object().unwrap() {
        assert_eq!(l["valid"], true, "{id} valid");
        assert!(!l["source"].as_str().unwrap().is_empty(), "{id}");
    }
    assert_eq!(layer(&c, "hillshade")["renderer"], "hillshade");
    assert_eq!(layer(&c, "hillshade")["multiply"], true, "the hillshade multiplied over the DEM");
    // The DEM's colours span its elevations (`gdalinfo -mm` of the sample's
    // dem.tif), to GDAL's approximate statistics (within 2 % of the range).
    let elevation = layer(&c, "elevation");
    assert_eq!(elevation["renderer"], "singlebandpseudocolor");
    let (lo, hi) = (elevation["range"][0].as_f64().unwrap(), elevation["range"][1].as_f64().unwrap());
    let near = 0.02 * (dem_range.1 - dem_range.0);
    assert!((lo - dem_range.0).abs() < near && (hi - dem_range.1).abs() < near, "{lo} to {hi}, not {dem_range:?}");
    assert_eq!(layer(&c, "paths")["features"], paths.len());
    assert_eq!(layer(&c, "beta_points")["features"], paths.iter().filter(|p| p["status"] == "ok").count());
    assert_eq!(layer(&c, "runout")["features"], runouts.len(), "every scenario in the atlas table's layer");
    for name in ["runout_lines", "runout_points"] {
        let l = layer(&c, name);
        assert_eq!(l["features"], placed, "{name}");
        assert_eq!(l["renderer"], "categorizedSymbol");
        assert_eq!(strings(&l["categories"]), scenarios, "{name}: one category per scenario, by rank");
    }
    // Every column in words with its unit, as the guide says it.
    for (id, l) in c["layers"].as_object().unwrap() {
        for (field, shown) in l["shown_as"].as_object().into_iter().flatten() {
            if field != "fid" {
                let want =
                    runout::io::output::layers::alias(field).unwrap_or_else(|| panic!("{id}: {field} has no alias"));
                assert_eq!(shown, want, "{id}: {field}");
            }
        }
    }
    assert_eq!(layer(&c, "runout_lines")["shown_as"]["p"], "non-exceedance probability p");
    // Contours on the terrain, index contours labelled.
    assert_eq!(layer(&c, "contours")["renderer"], "RuleRenderer");
    assert!(layer(&c, "contours")["features"].as_u64().unwrap() > 10, "{}", layer(&c, "contours"));
    for name in ["paths", "beta_points", "runout_lines", "contours"] {
        assert_eq!(layer(&c, name)["labels"], true, "{name} labelled");
        assert!(
            c["labels_placed"][format!("runout_{name}")].as_u64().unwrap_or(0) > 0,
            "{name}: labels drawn {}",
            c["labels_placed"]
        );
    }
    for name in ["pressure_envelope", "pressure_envelope_polygons"] {
        let l = layer(&c, name);
        assert_eq!(l["renderer"], "categorizedSymbol");
        assert_eq!(strings(&l["categories"]), ["0-3 kPa", "3-30 kPa", "30+ kPa"]);
    }
    for name in ["speed_zones", "pressure_zone_polygons"] {
        let l = layer(&c, name);
        assert_eq!(l["renderer"], "RuleRenderer", "{name}");
        let rules = l["rules"].as_array().unwrap();
        let names: Vec<&str> = rules.iter().map(|r| r[0].as_str().unwrap()).collect();
        assert_eq!(names, scenarios, "{name}: a rule per scenario");
        let active: Vec<&str> = rules.iter().filter(|r| r[1] == true).map(|r| r[0].as_str().unwrap()).collect();
        assert_eq!(active, [shown], "{name}: one scenario shown");
    }

    // The project's CRS is the DEM's, as QGIS reads it.
    assert_eq!(c["project_crs"], "EPSG:31287", "the project has the DEM's CRS");

    // The atlas: an overview, then one page per path.
    assert_eq!(c["atlas"]["enabled"], true);
    assert_eq!(c["atlas"]["features"], paths.len() + 1);
    assert_eq!(c["atlas"]["export"], 0, "{}", c["atlas"]["error"]);
    assert_eq!(c["atlas"]["pdf_pages"], paths.len() + 1, "an overview and one PDF page per path");
    check_pages(&c["atlas"], &paths, &runouts, scenarios);

    // Adjacent polygons share their boundaries: one part per path (and
    // per scenario).
    for (layer, parts) in c["dissolved_parts"].as_object().unwrap() {
        for (key, n) in parts.as_object().unwrap() {
            assert_eq!(n, 1, "{layer} of {key} dissolves into {n} parts");
        }
    }
    assert!(!c["dissolved_parts"]["pressure_envelope_polygons"].as_object().unwrap().is_empty());

    // report.html: well-formed, every path with its plot (but a path with
    // no profile).
    let r = &c["report_html"];
    assert_eq!(r["well_formed"], true, "{r}");
    let figures = strings(&r["figures"]);
    let expected: Vec<String> = paths.iter().map(|p| format!("path {}", p["path_id"])).collect();
    assert_eq!(figures, expected);
    assert_eq!(r["plots"], paths.iter().filter(|p| !p["plot"].is_empty()).count());

    // GDAL's own GeoPackage validator, with its extra checks.
    let v = Command::new(QGIS_PYTHON)
        .args(["-m", "osgeo_utils.samples.validate_gpkg", "--extra"])
        .arg(out.join("runout.gpkg"))
        .output()
        .unwrap();
    assert!(
        v.status.success() && v.stdout.is_empty() && v.stderr.is_empty(),
        "validate_gpkg: {}{}",
        String::from_utf8_lossy(&v.stdout),
        String::from_utf8_lossy(&v.stderr)
    );
    // QGIS 3.22's GDAL (3.6) reads every layer without a word: the version
    // written is one it knows (a GDAL 3.12 build writes 1.2, not its 1.4).
    let said = Command::new(QGIS_PYTHON)
        .args([
            "-c",
            "import sys\nfrom osgeo import gdal\nsaid = []\ngdal.PushErrorHandler(lambda c, n, m: said.append(m))\n\
             ds = gdal.OpenEx(sys.argv[1], gdal.OF_VECTOR)\n\
             n = sum(ds.GetLayer(i).GetFeatureCount() for i in range(ds.GetLayerCount()))\n\
             print(gdal.VersionInfo('RELEASE_NAME'), n, '|'.join(said), sep=';')",
        ])
        .arg(out.join("runout.gpkg"))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&said.stdout).into_owned();
    let words: Vec<&str> = said.trim_end_matches('\n').splitn(3, ';').collect();
    assert!(words.len() == 3 && words[0].starts_with("3.") && words[1].parse::<u64>().unwrap() > 0, "{said}");
    assert_eq!(words[2], "", "GDAL {} warns opening runout.gpkg", words[0]);
}

/// What each atlas page shows, as QGIS measured it (tests/qgis/atlas_pages.py).
fn check_pages(
    atlas: &Value,
    paths: &[std::collections::HashMap<String, String>],
    runouts: &[std::collections::HashMap<String, String>],
    scenarios: &[&str],
) {
    let pages = atlas["pages"].as_array().unwrap();
    let (page_w, page_h) = (atlas["page_size_mm"][0].as_f64().unwrap(), atlas["page_size_mm"][1].as_f64().unwrap());
    assert_eq!((page_w, page_h), (297.0, 210.0), "A4 landscape");
    assert_eq!(pages[0]["kind"], "overview", "the overview comes first");
    let ids: Vec<&str> = pages[1..].iter().map(|p| p["path_id"].as_str().unwrap()).collect();
    let expected: Vec<&str> = paths.iter().map(|p| p["path_id"].as_str()).collect();
    assert_eq!(ids, expected, "a page per path, in input order");
    for p in pages {
        let name = format!("page of {} {}", p["kind"], p["path_id"]);
        let item = |id: &str| &p["items"][id];
        let exported = |id: &str| item(id)["exported"] == true;
        // The scale QGIS states is the one the map's extent and frame give.
        let (scale, true_scale) = (p["scale"].as_f64().unwrap(), p["scale_from_extent"].as_f64().unwrap());
        assert!((scale / true_scale - 1.0).abs() < 0.01, "{name}: scale 1:{scale:.0}, true 1:{true_scale:.0}");
        assert!((2000.0..200_000.0).contains(&scale), "{name}: 1:{scale:.0}");
        // A path's page at a standard scale, the one its page records.
        if p["kind"] == "path" {
            let standard = [2_500.0, 5_000.0, 10_000.0, 25_000.0, 50_000.0];
            assert!(
                standard.iter().any(|s| (scale / s - 1.0).abs() < 1e-3),
                "{name}: 1:{scale:.1} is no standard scale"
            );
            assert!(
                (scale - p["page_scale"].as_f64().unwrap()).abs() < 0.5,
                "{name}: 1:{scale:.1} against {}",
                p["page_scale"]
            );
        }
        assert_eq!(p["crs"], "EPSG:31287", "{name}: the map item in the DEM's CRS");
        let numeric = item("runout-numeric-scale")["text"].as_str().unwrap().replace(',', "");
        let stated: f64 = numeric.trim_start_matches("scale 1:").parse().unwrap();
        assert!((stated / true_scale - 1.0).abs() < 0.01, "{name}: {numeric} against 1:{true_scale:.0}");
        // Every item inside the page; every text and the legend's entries
        // inside their boxes (nothing cut), and the exported text blocks and
        // the legend clear of each other.
        let boxes: Vec<(String, Vec<f64>)> = p["items"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(id, it)| (id.clone(), it["box"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()))
            .collect();
        for (id, b) in &boxes {
            assert!(b[0] >= 0.0 && b[1] >= 0.0 && b[2] <= page_w && b[3] <= page_h, "{name}: {id} at {b:?}");
            let it = &p["items"][id];
            if it["exported"] == true && !it["needed"].is_null() {
                let (w, h) = (it["needed"][0].as_f64().unwrap(), it["needed"][1].as_f64().unwrap());
                let wraps = ["runout-about", "runout-disclaimer", "runout-beta", "runout-failed", "runout-more"]
                    .contains(&id.as_str());
                // A label that wraps needs its height, one that does not its width.
                assert!(h <= b[3] - b[1] + 0.5, "{name}: {id} needs {h:.1} mm of {:.1} mm: cut", b[3] - b[1]);
                assert!(wraps || w <= b[2] - b[0] + 0.5, "{name}: {id} needs {w:.1} mm of {:.1} mm: cut", b[2] - b[0]);
            }
        }
        let blocks = ["runout-legend", "runout-about", "runout-beta", "runout-disclaimer", "runout-numeric-scale"];
        for (i, a) in blocks.iter().enumerate() {
            for b in &blocks[i + 1..] {
                let (Some((_, x)), Some((_, y))) =
                    (boxes.iter().find(|(id, _)| id == a), boxes.iter().find(|(id, _)| id == b))
                else {
                    continue;
                };
                if p["items"][a]["exported"] == true && p["items"][b]["exported"] == true {
                    let overlap = x[0] < y[2] && y[0] < x[2] && x[1] < y[3] && y[1] < x[3];
                    assert!(!overlap, "{name}: {a} {x:?} overlaps {b} {y:?}");
                }
            }
        }
        // The beta point's line says when it was set by hand, with the rule's.
        if p["kind"] == "path" {
            let row = paths.iter().find(|r| r["path_id"] == p["path_id"].as_str().unwrap()).unwrap();
            let beta = item("runout-beta")["text"].as_str().unwrap();
            let by_hand =
                format!("(set by hand; by the rule {:.1}°)", row["beta_rule_deg"].parse::<f64>().unwrap_or(f64::NAN));
            assert_eq!(beta.contains(&by_hand), row["beta_source"] == "given", "{name}: {beta}");
        }
        let about = item("runout-about")["text"].as_str().unwrap();
        // A path's page states its own range's model.
        if p["kind"] == "path" {
            let row = paths.iter().find(|r| r["path_id"] == p["path_id"].as_str().unwrap()).unwrap();
            if !row["range_model"].is_empty() {
                assert!(about.contains(&format!("Run-out model: {}", row["range_model"])), "{name}: {about}");
            }
        }
        for words in ["Run-out model: ", "DEM: ", "m cells", "EPSG:31287", "by runout "] {
            assert!(about.contains(words), "{name}: the page says {words:?}: {about}");
        }
        assert!(
            about.lines().filter(|l| l.contains(" SD: ") || l.contains("p=")).count() >= scenarios.len(),
            "{about}"
        );
        assert!(!about.contains("[%") && !about.contains("Run  by"), "{name}: variables resolved: {about}");
        let table = &p["scenarios"];
        let overview = &p["overview"];
        let frame_right = |t: &Value| t["frame"][2].as_f64().unwrap();
        if p["kind"] == "overview" {
            assert!(
                exported("runout-map") && !exported("runout-plot") && exported("runout-legend"),
                "{name}: a legend on the overview too"
            );
            assert!(overview["exported"] == true && table["exported"] == false, "{name}");
            assert!(overview["right_edge_mm"].as_f64().unwrap() <= frame_right(overview) + 0.01, "{name}: {overview}");
            let rows: Vec<&str> = overview["rows"].as_array().unwrap().iter().map(|r| r[0].as_str().unwrap()).collect();
            assert_eq!(rows, expected, "{name}: every path in the table");
            // And every scenario a row of its own, in runout.csv's order.
            let table = &p["overview_scenarios"];
            assert!(table["exported"] == true, "{name}");
            let cells: Vec<(&str, &str)> = table["rows"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| (r[0].as_str().unwrap(), r[1].as_str().unwrap()))
                .collect();
            let want: Vec<(&str, &str)> =
                runouts.iter().map(|r| (r["path_id"].as_str(), r["scenario"].as_str())).collect();
            assert_eq!(cells, want, "{name}: a row per path and scenario");
            assert!(table["bottom_edge_mm"].as_f64().unwrap() <= table["frame"][3].as_f64().unwrap() + 0.01, "{name}");
            // The legend below the table, clear of it.
            let legend_top = item("runout-legend")["box"][1].as_f64().unwrap();
            assert!(table["frame"][3].as_f64().unwrap() <= legend_top, "{name}: the table runs into the legend");
            for l in p["runout_line_colours"].as_array().unwrap() {
                let c = l[1].as_str().unwrap();
                assert!(!(c[1..3] == c[3..5] && c[3..5] == c[5..7]), "{name}: every path in colour: {l}");
            }
            // Every path's every run-out line labelled, on shared tracks too.
            let labelled = p["labels"].as_array().unwrap().iter().filter(|l| l[0] == "runout_runout_lines").count();
            assert_eq!(labelled as u64, p["runout_lines"].as_u64().unwrap(), "{name}: a label on every run-out line");
            continue;
        }
        assert!(
            p["outside"].as_array().unwrap().is_empty(),
            "{name}: features of its path outside the map: {}",
            p["outside"]
        );
        assert!(overview["exported"] == false, "{name}");
        let title = item("runout-title")["text"].as_str().unwrap();
        let pid = p["path_id"].as_str().unwrap();
        assert!(title.starts_with(pid) || title.contains(&format!("({pid})")), "{name}: {title}");
        assert!(!title.contains(&format!("{pid} ({pid})")), "{name}: the id once where it is the name: {title}");
        // Other paths' run-out lines in grey, the page's in colour.
        for l in p["runout_line_colours"].as_array().unwrap() {
            let c = l[1].as_str().unwrap();
            let grey = c[1..3] == c[3..5] && c[3..5] == c[5..7];
            assert_eq!(grey, l[0] != p["path_id"], "{name}: a run-out line of {} in {c}", l[0]);
        }
        // Labels only of the page's own path, and one on each of its
        // run-out lines.
        for l in p["labels"].as_array().unwrap() {
            assert!(l[1] == p["path_id"] || l[1].is_null(), "{name}: a label of another path: {l}");
        }
        let runout_labels = p["labels"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|l| l[0] == "runout_runout_lines" && l[1] == p["path_id"])
            .count();
        assert_eq!(runout_labels as u64, p["runout_lines"].as_u64().unwrap(), "{name}: a label on every run-out line");
        if p["status"] == "ok" {
            assert!(table["exported"] == true && exported("runout-plot") && !exported("runout-failed"), "{name}");
            let right = table["right_edge_mm"].as_f64().unwrap();
            assert!(
                right <= frame_right(table) + 0.01 && right <= page_w - 5.0,
                "{name}: the table ends at {right} mm"
            );
            assert!(
                table["bottom_edge_mm"].as_f64().unwrap() <= table["frame"][3].as_f64().unwrap() + 0.01,
                "{name}: {table}"
            );
            let rows: Vec<&str> = table["rows"].as_array().unwrap().iter().map(|r| r[0].as_str().unwrap()).collect();
            assert_eq!(rows, scenarios, "{name}: the scenarios in rank order");
        } else {
            // A failed path's page says why, and shows no empty plot.
            assert!(exported("runout-failed") && !exported("runout-plot") && table["exported"] == false, "{name}");
            let said = item("runout-failed")["text"].as_str().unwrap();
            assert_eq!(said, format!("No results for this path: {}", p["status"].as_str().unwrap()), "{name}");
        }
    }
    // The terrain reads: a spread of greys and no periodic striping.
    let t = &atlas["terrain"];
    let (p5, p95) = (t["grey_p5_p95"][0].as_f64().unwrap(), t["grey_p5_p95"][1].as_f64().unwrap());
    assert!(t["grey_std"].as_f64().unwrap() > 15.0 && p95 - p5 > 50.0, "terrain in one flat grey: {t}");
    assert!(t["stripe_peak"].as_f64().unwrap() < 40.0, "terrain striped: {t}");
    // No seam: no pixel row (or column) of the terrain stands off its
    // neighbours' mean by more than 4 grey levels (the samples measure 0.5
    // to 0.7 at 300 dpi).
    assert!(t["row_seam"].as_f64().unwrap() < 4.0, "a seam across the terrain: {t}");
}

#[test]
fn sample_maps_open_in_qgis_with_one_atlas_page_per_path() {
    if !qgis_present() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let kot = tmp.path().join("kot");
    let r = run(&kot, &[s(&root().join("samples/avakot/runout.toml"))]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    // The folder moved as a whole: the project's sources are relative.
    let moved = tmp.path().join("kot-moved");
    std::fs::rename(&kot, &moved).unwrap();
    check_run(&moved, &tmp.path().join("check-kot"), &["+1 SD", "0 SD", "-1 SD", "-2 SD"], "-2 SD", (1052.15, 2206.97));
    // Its beta point set by hand (the sample's beta line).
    let kot_given = tmp.path().join("kot-given");
    let r = run(&kot_given, &[s(&root().join("samples/avakot/runout-beta-line.toml"))]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.path("ABKot")["beta_source"], "given");
    check_run(
        &kot_given,
        &tmp.path().join("check-kot-given"),
        &["+1 SD", "0 SD", "-1 SD", "-2 SD"],
        "-2 SD",
        (1052.15, 2206.97),
    );

    // Three paths sharing a track, extended 600 m into the run-out zone,
    // Gumbel; the zones show p = 0.9. A fourth path runs off the DEM's
    // east edge: a failed path, with its page.
    let text = std::fs::read_to_string(root().join("samples/avagar/paths.geojson")).unwrap();
    let off_the_dem = "{ \"type\": \"Feature\", \"properties\": { \"id\": \"Off\", \"name\": \"Off the DEM\" }, \"geometry\": { \"type\": \"LineString\", \"coordinates\": [ [ 11.352, 47.052 ], [ 11.372, 47.046 ] ] } },\n";
    let at = text.find("{ \"type\": \"Feature\"").unwrap();
    let paths = tmp.path().join("paths.geojson");
    std::fs::write(&paths, format!("{}{off_the_dem}{}", &text[..at], &text[at..])).unwrap();
    let gar = tmp.path().join("gar");
    let job = root().join("samples/avagar/runout-gumbel.toml");
    let r = run(&gar, &[s(&job), "--map-scenario", "0.9", "--extend-runout", "600", "--paths", s(&paths)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("path Off (Off the DEM)"), "{}", r.stderr);
    check_run(&gar, &tmp.path().join("check-gar"), &["p=0.5", "p=0.8", "p=0.9", "p=0.95"], "p=0.9", (1234.01, 2672.22));

    // A fitted range with its bootstrap: the run-out band on the map, and
    // the legend still whole.
    let fit = tmp.path().join("fit.json");
    let resampled: Vec<String> = (0..40)
        .map(|k| format!("{{ \"u\": {}, \"b\": {} }}", 0.10 + 0.002 * k as f64, 0.06 + 0.001 * k as f64))
        .collect();
    let interval = "{ \"low\": 0.1, \"high\": 0.2 }";
    std::fs::write(
        &fit,
        format!(
            r#"{{ "gumbel": {{ "u": 0.14, "b": 0.08, "n": 30, "r": 0.98, "method": "least squares on Weibull plotting positions" }},
  "gumbel_bootstrap": {{ "resamples": 40, "seed": 1, "fitted": 40, "u": {interval}, "b": {interval}, "x_p": [], "resampled": [{}] }},
  "regression": {{ "k1": null, "k2": null, "k3": null, "k4": null, "sd": null, "r": null, "n": 30, "with_zpp": false, "unusable": "every path has the same beta" }},
  "inputs": {{}} }}"#,
            resampled.join(", ")
        ),
    )
    .unwrap();
    let band = tmp.path().join("band");
    let r = run(&band, &[s(&job), "--map-scenario", "0.9", "--fit", s(&fit)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(band.join("runout_band.geojson").exists());
    check_run(
        &band,
        &tmp.path().join("check-band"),
        &["p=0.5", "p=0.8", "p=0.9", "p=0.95"],
        "p=0.9",
        (1234.01, 2672.22),
    );

    // Two ranges by region: Gar23's top lies east of 11.33 degrees, in the
    // fitted range's region; Gar's and Gar2345's in western Norway's. Each
    // page states its own path's model (check_pages).
    let region = |id: &str, range: &str, (w, e): (f64, f64)| {
        format!(
            r#"{{ "type": "Feature", "properties": {{ "id": "{id}", "range": "{range}" }}, "geometry": {{ "type": "Polygon", "coordinates": [[[{w}, 47.0], [{e}, 47.0], [{e}, 47.1], [{w}, 47.1], [{w}, 47.0]]] }} }}"#
        )
    };
    let regions = tmp.path().join("regions.geojson");
    std::fs::write(
        &regions,
        format!(
            "{{ \"type\": \"FeatureCollection\", \"features\": [{}, {}] }}",
            region("west", "western-norway", (11.30, 11.33)),
            region("east", "fit.json", (11.33, 11.36))
        ),
    )
    .unwrap();
    let two = tmp.path().join("two-ranges");
    let r = run(&two, &[s(&job), "--map-scenario", "0.9", "--ranges", s(&regions)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let models: Vec<(String, String)> =
        r.csv("paths.csv").iter().map(|p| (p["path_id"].clone(), p["range_model"].clone())).collect();
    let has = |id: &str, words: &[&str]| models.iter().any(|(i, m)| i == id && words.iter().all(|w| m.contains(w)));
    assert!(
        has("Gar23", &["range fit.json", "fitted to 30 paths"]) && has("Gar", &["range western-norway"]),
        "{models:?}"
    );
    check_run(&two, &tmp.path().join("check-two"), &["p=0.5", "p=0.8", "p=0.9", "p=0.95"], "p=0.9", (1234.01, 2672.22));
}

/// `runout atlas` exports a finished run's atlas to one PDF through QGIS's
/// own command line, as a pipeline would; without QGIS it says what to
/// install.
#[test]
fn the_atlas_of_a_run_exports_to_one_pdf_without_a_window() {
    if !qgis_present() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("gar");
    let r = run(&out, &[s(&root().join("samples/avagar/runout-gumbel.toml")), "--extend-runout", "600"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let before = common::files_in(&out, &[]);
    let pdf = tmp.path().join("atlas.pdf");
    let atlas = |args: &[&str], path: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_runout")).arg("atlas").args(args).env("PATH", path).output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let path = std::env::var("PATH").unwrap();
    let (code, said, err) = atlas(&[s(&out), "--pdf", s(&pdf)], &path);
    assert_eq!(code, Some(0), "{said}{err}");
    let bytes = std::fs::read(&pdf).unwrap();
    assert!(bytes.starts_with(b"%PDF"), "a PDF");
    // An overview and the three paths' pages.
    assert_eq!(runout::io::qgis_process::pdf_pages(&bytes), 4);
    assert!(said.contains("4 pages (an overview, then one page per path)"), "{said}");
    assert!(common::files_in(&out, &[]) == before, "the run folder is left as it was");
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(leftovers.len(), 2, "only the run and the PDF: {leftovers:?}");

    // From a pipeline's virtual environment of another Python (first on
    // the PATH, VIRTUAL_ENV set): QGIS still gets its own Python.
    if let Some(other) = other_python() {
        let venv = tempfile::tempdir().unwrap();
        let made = Command::new(&other).args(["-m", "venv", "--without-pip"]).arg(venv.path()).status().unwrap();
        assert!(made.success(), "{} -m venv", other.display());
        let bin = venv.path().join("bin");
        let venv_path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(&path))).unwrap();
        let from_venv = tmp.path().join("from-venv.pdf");
        let o = Command::new(env!("CARGO_BIN_EXE_runout"))
            .args(["atlas", s(&out), "--pdf", s(&from_venv)])
            .env("PATH", &venv_path)
            .env("VIRTUAL_ENV", venv.path())
            .output()
            .unwrap();
        let said = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert_eq!(o.status.code(), Some(0), "from a venv of {}: {said}", other.display());
        assert_eq!(runout::io::qgis_process::pdf_pages(&std::fs::read(&from_venv).unwrap()), 4);
        std::fs::remove_file(&from_venv).unwrap();
    }

    // Without QGIS: what to install, exit 1, no PDF.
    let missing = tmp.path().join("none.pdf");
    let (code, _, err) = atlas(&[s(&out), "--pdf", s(&missing)], "/nonexistent");
    assert_eq!(code, Some(1));
    assert!(
        err.contains("qgis_process was not found")
            && err.contains("apt install qgis")
            && err.contains("--qgis-process PATH"),
        "{err}"
    );
    assert!(!missing.exists());
    // Into the run folder: refused (the next run would refuse the folder).
    let (code, _, err) = atlas(&[s(&out), "--pdf", s(&out.join("atlas.pdf"))], &path);
    assert_eq!(code, Some(1));
    assert!(err.contains("write the PDF outside the run folder"), "{err}");
    let (code, _, err) = atlas(&[s(tmp.path()), "--pdf", s(&missing)], &path);
    assert_eq!(code, Some(1));
    assert!(err.contains("has no runout.qgs"), "{err}");
}

/// `--project false` writes no project; an unknown --map-scenario is refused
/// with the run's scenarios named.
#[test]
fn project_and_map_scenario_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let job = root().join("samples/avakot/runout.toml");
    let r = run(&tmp.path().join("a"), &[s(&job), "--project", "false"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!tmp.path().join("a/runout.qgs").exists());
    assert!(tmp.path().join("a/report.html").exists());
    let r = run(&tmp.path().join("b"), &[s(&job), "--map-scenario", "p=0.9"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("--map-scenario p=0.9 is not one of this run's scenarios: 0 SD, -1 SD, -2 SD, +1 SD"),
        "{}",
        r.stderr
    );
}

/// A Python 3 on the PATH that is not Debian's (the one QGIS embeds): a
/// pyenv, conda or hand-built one, as a pipeline's would be. None (a skip,
/// said; a failure under CI=true) where there is none.
fn other_python() -> Option<std::path::PathBuf> {
    let debian = std::fs::canonicalize(common::QGIS_PYTHON).ok();
    let path = std::env::var_os("PATH").unwrap_or_default();
    let found = std::env::split_paths(&path).map(|d| d.join("python3")).find(|p| {
        let real = std::fs::canonicalize(p).ok();
        real.is_some() && real != debian && !p.starts_with("/usr/bin") && !p.starts_with("/bin")
            // pyenv's shim is a script that finds the real one: ask it.
            && Command::new(p).args(["-c", "import venv"]).output().is_ok_and(|o| o.status.success())
    });
    if found.is_none() {
        common::skip("no Python 3 but Debian's on the PATH: `runout atlas` from another Python's virtual environment is not tried");
    }
    found
}
