//! `--outputs` and `--vector-format`: a run writes the files asked for and
//! no others, and a FlatGeobuf layer holds what its GeoJSON twin holds.

use crate::common;
use crate::common::{run, s};
use gdal::vector::LayerAccess;
use std::path::PathBuf;

fn job() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avakot/runout.toml")
}

fn files(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

fn features(path: &std::path::Path) -> u64 {
    let ds = gdal::Dataset::open(path).unwrap();
    let n = ds.layer(0).unwrap().feature_count();
    n
}

#[test]
fn only_the_outputs_asked_for_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let all = run(&tmp.path().join("all"), &[s(&job())]);
    assert_eq!(all.code, 0, "{}", all.stderr);
    let some =
        run(&tmp.path().join("some"), &[s(&job()), "--outputs", "runout.csv,envelope", "--vector-format", "fgb"]);
    assert_eq!(some.code, 0, "{}", some.stderr);
    let names = files(&some.out);
    let mut expected: Vec<String> = ["runout-run.json", "runout.csv"].iter().map(|s| s.to_string()).collect();
    for layer in [
        "beta_points",
        "runout_points",
        "runout_lines",
        "speed_envelope",
        "pressure_envelope",
        "speed_envelope_polygons",
        "pressure_envelope_polygons",
    ] {
        expected.push(format!("{layer}.fgb"));
        expected.push(format!("{layer}.qml"));
    }
    expected.sort();
    assert_eq!(names, expected);
    // The same rows as the full run's, the same features as its GeoJSON.
    assert_eq!(std::fs::read(some.out.join("runout.csv")).unwrap(), std::fs::read(all.out.join("runout.csv")).unwrap());
    for layer in ["pressure_envelope_polygons", "runout_lines", "beta_points"] {
        let fgb = features(&some.out.join(format!("{layer}.fgb")));
        assert!(fgb > 0, "{layer}");
        assert_eq!(fgb, features(&all.out.join(format!("{layer}.geojson"))), "{layer}");
    }
}

#[test]
fn the_project_needs_the_geopackage() {
    let tmp = tempfile::tempdir().unwrap();
    let r = run(&tmp.path().join("a"), &[s(&job()), "--vector-format", "geojson", "--outputs", "project"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("the project (runout.qgs) reads runout.gpkg: add gpkg to --vector-format"),
        "{}",
        r.stderr
    );
    // Without gpkg and without asking for the project, there is none.
    let r = run(&tmp.path().join("b"), &[s(&job()), "--vector-format", "geojson"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.out.join("runout.qgs").exists() && !r.out.join("runout.gpkg").exists());
    assert!(r.out.join("pressure_envelope.geojson").exists() && r.out.join("report.html").exists());
}

/// runout.qgs and report.html are XML a strict parser takes (no attribute
/// twice, every entity closed), for tools other than QGIS.
#[test]
fn the_project_and_the_report_are_well_formed_xml() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(&dir.path().join("out"), &[s(&job())]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for name in ["runout.qgs", "report.html"] {
        let text = std::fs::read_to_string(r.out.join(name)).unwrap();
        let options = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
        let doc = roxmltree::Document::parse_with_options(&text, options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(doc.root_element().descendants().count() > 100, "{name} holds its content");
    }
}

/// The report's words: counts with their noun in the singular or plural,
/// each failure's scenario named once, the regression's terms with their
/// own signs, and the summary line likewise.
#[test]
fn the_report_speaks_plainly() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(&dir.path().join("kot"), &[s(&job())]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let html = std::fs::read_to_string(r.out.join("report.html")).unwrap();
    assert!(html.contains("<p>1 path, 0 failed; 4 scenarios, 0 failed.</p>"), "{html}");
    assert!(html.contains("alpha = 1.05 beta − 3130 z'' − 2.38 (SD 1.25°)"), "the regression in the settings");
    assert!(!html.contains("+ -") && !html.contains("+ 0 H0"), "no '+ -' nor a zero term");
    assert!(r.stdout.starts_with("1 path (1 ok, 0 failed), 4 of 4 scenarios complete"), "{}", r.stdout);
    assert!(!r.stdout.contains("ABKot (ABKot)") && !r.stderr.contains("ABKot (ABKot)"), "{}", r.stderr);

    let gar = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avagar/runout-gumbel.toml");
    let r = run(&dir.path().join("gar"), &[s(&gar)]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    let html = std::fs::read_to_string(r.out.join("report.html")).unwrap();
    assert!(html.contains("<li>path Gar: p = 0.8: run-out lies 98 m past the end"), "{html}");
    assert!(!html.contains("p=0.8: p = 0.8"), "the scenario named once");
    assert!(r.stderr.contains("error: path Gar: p = 0.8: run-out lies"), "{}", r.stderr);
}

/// The project's terrain colours span the DEM's elevations as GDAL's
/// statistics give them (read beside the paths): a slope falling 0.4 m a
/// metre eastwards to a flat, from 1999.0 m at the first column's cell
/// centres (u = 2.5 m) to 1400.0 m on the flat (u >= 1500 m).
#[test]
fn the_terrain_colours_span_the_dems_elevations() {
    let dir = tempfile::tempdir().unwrap();
    let (dem, paths) = (dir.path().join("dem.tif"), dir.path().join("paths.gpkg"));
    common::write_dem(&dem, &common::DemSpec::default(), |u, _| 2000.0 - 0.4 * u.min(1500.0));
    common::write_lines(&paths, Some(common::EPSG), &[common::line("slope", &[(20.0, 300.0), (2300.0, 300.0)])]);
    let r = run(&dir.path().join("out"), &["--dem", s(&dem), "--paths", s(&paths)]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let qgs = std::fs::read_to_string(r.out.join("runout.qgs")).unwrap();
    assert!(qgs.contains("classificationMin=\"1400.0\" classificationMax=\"1999.0\""), "{qgs}");
    // Without the project, nothing reads the range.
    let r = run(&dir.path().join("no-project"), &["--dem", s(&dem), "--paths", s(&paths), "--project", "false"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.out.join("runout.qgs").exists());
}

/// A job file's `[map]` table is the map sheet on every atlas page: its
/// texts in runout.qgs's subtitle and foot, a flag over its key; a key the
/// table has not, an overlong text or a key given twice is refused before
/// anything is written.
#[test]
fn the_map_table_signs_the_pages() {
    let tmp = tempfile::tempdir().unwrap();
    // The sample's job with its inputs by absolute path, in a folder of the
    // test's (canonical: on Windows with its drive, not a path from the root
    // of whichever drive the job file is on).
    let dir = dunce::canonicalize(job().parent().unwrap()).unwrap();
    let mut text = std::fs::read_to_string(job()).unwrap();
    for file in ["dem.tif", "paths.geojson", "split_points.geojson"] {
        text = text.replace(&format!("\"{file}\""), &format!("{:?}", dir.join(file).display().to_string()));
    }
    let write = |name: &str, extra: &str| {
        let path = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&path, format!("{text}\n{extra}")).unwrap();
        path
    };
    let good = write(
        "map",
        "[map]\ntitle = \"Gartal\"\nproject = \"Hazard study 2027\"\nchecked_by = \"B. Prüfer\"\ndisclaimer = \"Not a zone plan.\"\n",
    );
    let r = run(&tmp.path().join("a"), &[s(&good), "--map-author", "A. Muster"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let qgs = std::fs::read_to_string(r.out.join("runout.qgs")).unwrap();
    let subtitle = "Gartal  ·  Project: Hazard study 2027  ·  Author: A. Muster  ·  Checked by: B. Prüfer  ·  Date: ";
    assert!(qgs.contains(subtitle), "the signing block, in order, without the client left out");
    assert!(qgs.contains("labelText=\"Not a zone plan.\""), "the disclaimer");
    for (name, extra, words) in [
        (
            "key",
            "[map]\nsigned = \"x\"\n",
            "[map] has no key `signed`: its keys are title, project, client, author, checked_by, disclaimer",
        ),
        (
            "long",
            &format!("[map]\nauthor = \"{}\"\n", "a".repeat(81)),
            "--map-author (job file: [map] author) is 81 characters: a page prints at most 80",
        ),
        ("twice", "map_title = \"x\"\n[map]\ntitle = \"y\"\n", "[map] title and map_title both given: give one"),
    ] {
        let path = write(name, extra);
        let bad = run(&tmp.path().join(name), &[s(&path)]);
        assert_eq!(bad.code, 1, "{name}: {}", bad.stderr);
        assert!(bad.stderr.contains(words), "{name}: {}", bad.stderr);
        assert!(!bad.out.exists(), "{name}: nothing written");
    }
}
