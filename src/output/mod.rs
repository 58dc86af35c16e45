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
/// `name` may hold a subfolder of `dir` that exists.
pub fn write_atomically(dir: &Path, name: &str, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    let target = dir.join(name);
    let folder = target.parent().unwrap_or(dir);
    let tmp = tempfile::Builder::new()
        .prefix(".runout-partial-")
        .tempdir_in(folder)
        .map_err(|e| format!("cannot write in {}: {e}", folder.display()))?;
    let staged = tmp.path().join(target.file_name().expect("an output has a file name"));
    write(&staged).map_err(|e| format!("cannot write {}: {e}", target.display()))?;
    std::fs::rename(&staged, &target).map_err(|e| format!("cannot move {} into place: {e}", target.display()))
}

pub mod layers;
pub mod profile_plot;
pub mod style;
pub mod svg;

use crate::job::Job;
use crate::pipeline::RunReport;
use rayon::prelude::*;
use std::path::PathBuf;
use table::Table;

/// Writes every output of a run into `dir`; returns the files written.
/// One output file and what goes into it.
enum Output<'a> {
    Csv(&'a Table),
    Speeds,
    Profiles,
    GeoJson(&'a Table),
    Qml(String),
    GeoPackage(Vec<&'a Table>),
    /// The long-profile plot of the path at this position.
    ProfilePlot(usize),
}

pub fn write_run(report: &RunReport, job: &Job) -> Result<Vec<PathBuf>, String> {
    let dir = job.out.as_path();
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
    let model = job.model.name();
    let started = std::time::Instant::now();
    let paths = layers::paths(report);
    let (points, lines) = layers::runouts(report, model, job.line_width, job.rho);
    let zones = layers::zones(report, job);
    let beta = layers::beta_points(report);

    if std::env::var_os("RUNOUT_TIMING").is_some() {
        eprintln!("timing: tables built in {:.2} s", started.elapsed().as_secs_f64());
    }
    let mut map_layers = vec![&zones.speed_lines, &zones.pressure_lines];
    if !zones.speed_polygons.rows.is_empty() {
        map_layers.extend([&zones.speed_polygons, &zones.pressure_polygons]);
    }
    let mut gpkg_layers = vec![&paths, &beta, &points, &lines];
    gpkg_layers.extend(map_layers.iter().copied());
    // QGIS styles: beside each GeoJSON layer, and inside the GeoPackage.
    let styles: Vec<(&str, String)> = gpkg_layers
        .iter()
        .filter_map(|t| style::qml(t.name, &layers::class_labels(t.name, job)).map(|q| (t.name, q)))
        .collect();
    let style_table = style::layer_styles(&styles);

    let mut outputs: Vec<(String, Output)> = Vec::new();
    let mut all_gpkg = gpkg_layers.clone();
    all_gpkg.push(&style_table);
    // The GeoPackage first: it takes longest, and starts while the rest are written.
    outputs.push(("runout.gpkg".into(), Output::GeoPackage(all_gpkg)));
    for (name, t) in [("paths.csv", &paths), ("runout.csv", &points)] {
        outputs.push((name.into(), Output::Csv(t)));
    }
    outputs.push(("profiles.csv".into(), Output::Profiles));
    outputs.push(("speeds.csv".into(), Output::Speeds));
    for t in [&beta, &points, &lines].into_iter().chain(map_layers.iter().copied()) {
        outputs.push((format!("{}.geojson", t.name), Output::GeoJson(t)));
    }
    for (name, qml) in styles.iter().filter(|(n, _)| *n != "paths") {
        outputs.push((format!("{name}.qml"), Output::Qml(qml.clone())));
    }
    if job.plots {
        let ids: Vec<&str> = report.results.iter().map(|r| r.id.as_str()).collect();
        let names = profile_plot::file_names(&ids);
        let folder = dir.join("profiles");
        std::fs::create_dir_all(&folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
        for (i, _) in report.results.iter().enumerate().filter(|(_, r)| r.profile.is_some()) {
            outputs.push((format!("profiles/{}", names[i]), Output::ProfilePlot(i)));
        }
    }
    // Files are independent: write them in parallel (GDAL objects are made
    // per file, as they are not shared between threads).
    let results: Vec<Result<PathBuf, String>> = outputs
        .par_iter()
        .map(|(name, out)| {
            let started = std::time::Instant::now();
            let timing = std::env::var_os("RUNOUT_TIMING").is_some();
            write_atomically(dir, name, |p| match out {
                Output::Csv(t) => csv::write(t, p),
                Output::Profiles => {
                    csv::write_rows(layers::PROFILE_FIELDS, p, |emit| layers::profile_rows(report, emit))
                }
                Output::Speeds => {
                    csv::write_rows(layers::SPEED_FIELDS, p, |emit| layers::speed_rows(report, model, job.rho, emit))
                }
                Output::GeoJson(t) => geojson::write(t, &geojson::Wgs84::from(&report.dem.srs())?, p),
                Output::Qml(q) => std::fs::write(p, q).map_err(|e| e.to_string()),
                Output::GeoPackage(ts) => gpkg::write(ts, &report.dem.srs(), p),
                Output::ProfilePlot(i) => {
                    let svg = profile_plot::long_profile(&report.results[*i], model).unwrap_or_default();
                    std::fs::write(p, svg).map_err(|e| e.to_string())
                }
            })?;
            if timing && !name.starts_with("profiles/") {
                eprintln!("timing: {name} written in {:.2} s", started.elapsed().as_secs_f64());
            }
            Ok(dir.join(name))
        })
        .collect();
    results.into_iter().collect()
}
