//! Writers for the run's outputs, into the folder of the run being built
//! (see `folder`: the whole run is swapped into `--out` at the end).

pub mod band;
pub mod csv;
pub mod folder;
pub mod geojson;
pub mod gpkg;
pub mod layers;
pub mod png;
pub mod profile_plot;
pub mod project;
pub mod report;
pub mod style;
pub mod svg;
pub mod table;

use crate::analysis::ZoneConfig;
use crate::job::PlotFormat;
use crate::pipeline::RunReport;
use rayon::prelude::*;
use std::path::Path;
use table::Table;

/// What the writers need of a run's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// The run-out model's name, for the `model` column.
    pub model: String,
    /// Length of the run-out lines across the path (m).
    pub line_width: f64,
    /// Flow density of the impact pressure (kg/m^3).
    pub rho: f64,
    pub speed_breaks: Vec<f64>,
    pub pressure_breaks: Vec<f64>,
    /// Zone polygon width for paths without a `width` attribute.
    pub zone_width: Option<f64>,
    pub plots: bool,
    pub plot_formats: Vec<PlotFormat>,
    /// The run's scenarios, in model order.
    pub levels: Vec<crate::runout::Level>,
    /// The scenario the zone layers show by default.
    pub map_scenario: crate::runout::Level,
    /// Write runout.qgs.
    pub project: bool,
}

impl OutputOptions {
    /// A scenario's rank among the run's (`runout::ranks`): 1 for the
    /// shortest run-out, the most extreme last.
    pub fn rank(&self, level: crate::runout::Level) -> usize {
        let ranks = crate::runout::ranks(&self.levels);
        self.levels.iter().position(|l| *l == level).map_or(0, |i| ranks[i])
    }
}

/// One output file and what goes into it.
enum Output<'a> {
    Csv(&'a Table),
    Speeds,
    Profiles,
    GeoJson(&'a Table),
    Qml(String),
    GeoPackage(Vec<&'a Table>),
    Project(String),
    Report,
    /// The long-profile plot of the path at this position.
    ProfilePlot(usize),
}

/// Writes every output of a run into `dir` (the run's staging folder);
/// `out` is where they will be, for messages.
pub fn write_run(
    report: &RunReport,
    opts: &OutputOptions,
    zones: &ZoneConfig,
    settings: &[(String, String)],
    dir: &Path,
    out: &Path,
) -> Result<(), String> {
    let started = std::time::Instant::now();
    let ids: Vec<&str> = report.results.iter().map(|r| r.id.as_str()).collect();
    let plot_names = profile_plot::file_names(&ids);
    let plots: Vec<String> = report
        .results
        .iter()
        .zip(&plot_names)
        .map(|(r, name)| {
            // The plot the `plot` column names: the SVG where it is written.
            let ext = if opts.plot_formats.contains(&PlotFormat::Svg) { "svg" } else { "png" };
            let stem = name.trim_end_matches(".svg");
            if opts.plots && r.profile.is_some() {
                format!("profiles/{stem}.{ext}")
            } else {
                String::new()
            }
        })
        .collect();
    let paths = layers::paths(report, &plots);
    let layers::RunoutTables { csv: runout_csv, points, lines } = layers::runouts(report, opts);
    let zones = layers::zones(report, opts, zones);
    let beta = layers::beta_points(report);

    if std::env::var_os("RUNOUT_TIMING").is_some() {
        eprintln!("timing: tables built in {:.2} s", started.elapsed().as_secs_f64());
    }
    let mut map_layers =
        vec![&zones.speed_envelope, &zones.pressure_envelope, &zones.speed_lines, &zones.pressure_lines];
    if !zones.speed_polygons.rows.is_empty() {
        map_layers.extend([
            &zones.speed_envelope_polygons,
            &zones.pressure_envelope_polygons,
            &zones.speed_polygons,
            &zones.pressure_polygons,
        ]);
    }
    let mut gpkg_layers = vec![&paths, &beta, &points, &lines, &runout_csv];
    gpkg_layers.extend(map_layers.iter().copied());
    // QGIS styles: beside each GeoJSON layer, and inside the GeoPackage.
    let styles: Vec<(&str, String)> =
        gpkg_layers.iter().filter_map(|t| style::qml(t.name, opts).map(|q| (t.name, q))).collect();
    let style_table = style::layer_styles(&styles);

    let mut outputs: Vec<(String, Output)> = Vec::new();
    let mut all_gpkg = gpkg_layers.clone();
    all_gpkg.push(&style_table);
    // The GeoPackage first: it takes longest, and starts while the rest are written.
    outputs.push(("runout.gpkg".into(), Output::GeoPackage(all_gpkg)));
    outputs.push(("paths.csv".into(), Output::Csv(&paths)));
    outputs.push(("runout.csv".into(), Output::Csv(&runout_csv)));
    outputs.push(("profiles.csv".into(), Output::Profiles));
    outputs.push(("speeds.csv".into(), Output::Speeds));
    for t in [&beta, &points, &lines].into_iter().chain(map_layers.iter().copied()) {
        outputs.push((format!("{}.geojson", t.name), Output::GeoJson(t)));
    }
    for (name, qml) in styles.iter().filter(|(n, _)| *n != "paths") {
        outputs.push((format!("{name}.qml"), Output::Qml(qml.clone())));
    }
    if opts.project {
        let names: Vec<&str> = gpkg_layers.iter().map(|t| t.name).collect();
        let crs_wkt = report.dem.srs().to_wkt().map_err(|e| e.to_string())?;
        let title = format!("runout: {} paths, model {}", report.results.len(), opts.model);
        let input = project::ProjectInput {
            dem_source: project::relative_source(&report.dem.path, dir),
            crs_wkt: &crs_wkt,
            layers: &names,
            opts,
            title: &title,
        };
        outputs.push(("runout.qgs".into(), Output::Project(project::project(&input))));
    }
    outputs.push(("report.html".into(), Output::Report));
    if opts.plots {
        let folder = dir.join("profiles");
        std::fs::create_dir_all(&folder)
            .map_err(|e| format!("cannot create {}: {}", out.join("profiles").display(), folder::io_words(&e)))?;
        for (i, plot) in plots.iter().enumerate().filter(|(_, p)| !p.is_empty()) {
            outputs.push((plot.clone(), Output::ProfilePlot(i)));
        }
    }
    // Files are independent: write them in parallel (GDAL objects are made
    // per file, as they are not shared between threads).
    let timing = std::env::var_os("RUNOUT_TIMING").is_some();
    let results: Vec<Result<(), String>> = outputs
        .par_iter()
        .map(|(name, output)| {
            let started = std::time::Instant::now();
            let p = dir.join(name);
            let io = |e: std::io::Error| folder::io_words(&e);
            let written = match output {
                Output::Csv(t) => csv::write(t, &p),
                Output::Profiles => csv::write_rows(&table::fields(&layers::profile_columns()), &p, |emit| {
                    layers::profile_rows(report, emit)
                }),
                Output::Speeds => csv::write_rows(&table::fields(&layers::speed_columns()), &p, |emit| {
                    layers::speed_rows(report, opts, emit)
                }),
                Output::GeoJson(t) => geojson::write(t, &geojson::Wgs84::from(&report.dem.srs())?, &p),
                Output::Qml(q) | Output::Project(q) => std::fs::write(&p, q).map_err(io),
                Output::Report => {
                    let inline = opts.plots && report.results.len() <= report::MAX_INLINE_PLOTS;
                    let svgs: Vec<String> = if inline {
                        report
                            .results
                            .iter()
                            .map(|r| profile_plot::long_profile(r, &opts.model).unwrap_or_default())
                            .collect()
                    } else {
                        Vec::new()
                    };
                    let title = format!("runout: {} paths, model {}", report.results.len(), opts.model);
                    std::fs::write(&p, report::html(&title, settings, &paths, &runout_csv, &svgs, &plots)).map_err(io)
                }
                Output::GeoPackage(ts) => gpkg::write(ts, &report.dem.srs(), &p).map_err(|e| folder::diagnose(dir, &e)),
                Output::ProfilePlot(i) => {
                    let svg = profile_plot::long_profile(&report.results[*i], &opts.model).unwrap_or_default();
                    opts.plot_formats.iter().try_for_each(|f| match f {
                        PlotFormat::Svg => std::fs::write(p.with_extension("svg"), &svg).map_err(io),
                        PlotFormat::Png => std::fs::write(p.with_extension("png"), png::render(&svg)?).map_err(io),
                    })
                }
            };
            written.map_err(|e| format!("cannot write {}: {e}", out.join(name).display()))?;
            if timing && !name.starts_with("profiles/") {
                eprintln!("timing: {name} written in {:.2} s", started.elapsed().as_secs_f64());
            }
            Ok(())
        })
        .collect();
    results.into_iter().collect()
}
