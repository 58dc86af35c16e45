//! Writers for the run's outputs. Every file is written whole into a
//! temporary folder beside its final place and then renamed, so that a run
//! that fails never leaves a half-written file that looks complete.

pub mod csv;
pub mod geojson;
pub mod gpkg;
pub mod table;

use std::path::Path;

/// Writes `name` in `dir` through `write`, which gets the temporary path to
/// fill; the file appears under its name only once complete.
pub fn write_atomically(dir: &Path, name: &str, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    let tmp = tempfile::Builder::new()
        .prefix(".runout-partial-")
        .tempdir_in(dir)
        .map_err(|e| format!("cannot write in {}: {e}", dir.display()))?;
    let staged = tmp.path().join(name);
    write(&staged).map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))?;
    std::fs::rename(&staged, dir.join(name))
        .map_err(|e| format!("cannot move {} into place: {e}", dir.join(name).display()))
}

pub mod layers;
pub mod style;

use crate::job::Job;
use crate::pipeline::RunReport;
use std::path::PathBuf;

/// Writes every output of a run into `dir`; returns the files written.
pub fn write_run(report: &RunReport, job: &Job) -> Result<Vec<PathBuf>, String> {
    let dir = job.out.as_path();
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
    let srs = report.dem.srs();
    let wgs84 = geojson::Wgs84::from(&srs)?;
    let paths = layers::paths(report);
    let model = job.model.name();
    let (points, lines) = layers::runouts(report, model, job.line_width, job.rho);
    let speeds = layers::speeds(report, model, job.rho);
    let zones = layers::zones(report, job);
    let beta = layers::beta_points(report);
    let profiles = layers::profiles(report);
    let mut written = Vec::new();
    let mut put = |name: &str, f: &dyn Fn(&Path) -> Result<(), String>| -> Result<(), String> {
        write_atomically(dir, name, f)?;
        written.push(dir.join(name));
        Ok(())
    };
    put("paths.csv", &|p| csv::write(&paths, p))?;
    put("runout.csv", &|p| csv::write(&points, p))?;
    put("profiles.csv", &|p| csv::write(&profiles, p))?;
    put("speeds.csv", &|p| csv::write(&speeds, p))?;
    put("beta_points.geojson", &|p| geojson::write(&beta, &wgs84, p))?;
    put("runout_points.geojson", &|p| geojson::write(&points, &wgs84, p))?;
    put("runout_lines.geojson", &|p| geojson::write(&lines, &wgs84, p))?;
    let mut map_layers = vec![&zones.speed_lines, &zones.pressure_lines];
    if !zones.speed_polygons.rows.is_empty() {
        map_layers.extend([&zones.speed_polygons, &zones.pressure_polygons]);
    }
    for t in &map_layers {
        put(&format!("{}.geojson", t.name), &|p| geojson::write(t, &wgs84, p))?;
    }
    let mut gpkg_layers = vec![&paths, &beta, &points, &lines];
    gpkg_layers.extend(map_layers);
    // QGIS styles: beside each GeoJSON layer, and inside the GeoPackage.
    let styles: Vec<(&str, String)> = gpkg_layers
        .iter()
        .filter_map(|t| style::qml(t.name, &layers::class_labels(t.name, job)).map(|q| (t.name, q)))
        .collect();
    for (name, qml) in &styles {
        if *name != "paths" {
            put(&format!("{name}.qml"), &|p| std::fs::write(p, qml).map_err(|e| e.to_string()))?;
        }
    }
    let style_table = style::layer_styles(&styles);
    gpkg_layers.push(&style_table);
    put("runout.gpkg", &|p| gpkg::write(&gpkg_layers, &srs, p))?;
    Ok(written)
}
