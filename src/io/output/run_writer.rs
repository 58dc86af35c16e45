//! Writes a run's outputs into the folder of the run being built (see
//! `folder`: the whole run is swapped into `--out` at the end), a chunk of
//! paths at a time, each file beside the others.

use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::layer::Layer;
use crate::io::output::options::{OutputOptions, PlotFormat};
use crate::io::output::table::{self, Table};
use crate::io::output::{csv, folder, geojson, gpkg, layers, pages, png, profile_plot, project, report, style};
use crate::outcome::PathOutcome;
use crate::science::analysis::ZoneConfig;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The tables of one chunk of paths, each row's values computed once.
struct ChunkTables {
    paths: Table,
    extensions: Table,
    runouts: layers::RunoutTables,
    beta: Table,
    zones: layers::Zones,
}

impl ChunkTables {
    fn of(results: &[PathOutcome], plots: &[String], opts: &OutputOptions, zone_cfg: &ZoneConfig) -> ChunkTables {
        ChunkTables {
            paths: layers::paths(results, plots),
            extensions: layers::extensions(results),
            runouts: layers::runouts(results, opts, zone_cfg),
            beta: layers::beta_points(results),
            zones: layers::zones(results, opts, zone_cfg),
        }
    }

    /// The map's zone layers asked for: envelopes and per-scenario zones,
    /// as lines, and as polygons where the run has widths.
    fn map_layers(&self, w: Wanted) -> Vec<&Table> {
        let z = &self.zones;
        let mut v = Vec::new();
        if w.envelope {
            v.extend([&z.speed_envelope, &z.pressure_envelope]);
        }
        if w.zones {
            v.extend([&z.speed_lines, &z.pressure_lines]);
        }
        if w.polygons && w.envelope {
            v.extend([&z.speed_envelope_polygons, &z.pressure_envelope_polygons]);
        }
        if w.polygons && w.zones {
            v.extend([&z.speed_polygons, &z.pressure_polygons]);
        }
        v
    }

    /// The layers of runout.gpkg. The layer with the most rows comes
    /// first: GDAL builds the R-tree of a GeoPackage's first layer on a
    /// thread of its own while the rows go in, and the others' when the
    /// file closes.
    fn gpkg_layers(&self, w: Wanted) -> Vec<&Table> {
        let mut v = vec![&self.paths, &self.beta, &self.runouts.points, &self.runouts.lines, &self.runouts.csv];
        if w.band {
            v.push(&self.runouts.band);
        }
        if w.extension {
            v.push(&self.extensions);
        }
        v.extend(self.map_layers(w));
        let z = &self.zones;
        let largest = if w.polygons && w.zones {
            Some(&z.speed_polygons)
        } else if w.zones {
            Some(&z.speed_lines)
        } else {
            None
        };
        if let Some(pos) = largest.and_then(|l| v.iter().position(|t| std::ptr::eq(*t, l))) {
            let first = v.remove(pos);
            v.insert(0, first);
        }
        v
    }

    /// The layers written one file each (GeoJSON, FlatGeobuf).
    fn file_layers(&self, w: Wanted) -> Vec<&Table> {
        let mut v = vec![&self.beta, &self.runouts.points, &self.runouts.lines];
        if w.band {
            v.push(&self.runouts.band);
        }
        if w.extension {
            v.push(&self.extensions);
        }
        v.extend(self.map_layers(w));
        v
    }
}

/// Which map layers a run writes.
#[derive(Debug, Clone, Copy)]
struct Wanted {
    /// Some path has a width, or --zone-width is given: zone polygons.
    polygons: bool,
    zones: bool,
    envelope: bool,
    /// The run-outs have intervals: the `runout_band` layer.
    band: bool,
    /// The paths are continued past their drawn ends: `path_extensions`.
    extension: bool,
}

/// runout.gpkg written on a thread of its own, so that its inserts (one
/// SQLite connection, serial) go on while the other files and the next
/// chunk's science are done. Chunks wait in a queue of one: memory stays
/// bounded. A run kept to one thread writes it in line instead.
enum GpkgWriter {
    Own {
        queue: Option<std::sync::mpsc::SyncSender<std::sync::Arc<ChunkTables>>>,
        thread: Option<std::thread::JoinHandle<Result<(gpkg::GeoPackage, GpkgTime), WriteError>>>,
    },
    Inline {
        written: Result<(gpkg::GeoPackage, GpkgTime), WriteError>,
        wanted: Wanted,
        dir: PathBuf,
    },
}

/// The GeoPackage thread's time on its inserts: wall, and CPU (where the
/// system tells a thread's CPU time; 0 elsewhere). On 2 cores the wall
/// time includes waiting for a core while the workers compute.
struct GpkgTime {
    wall: f64,
    cpu: f64,
}

impl GpkgWriter {
    fn start(mut file: gpkg::GeoPackage, wanted: Wanted, dir: PathBuf, one_thread: bool) -> GpkgWriter {
        if one_thread {
            return GpkgWriter::Inline { written: Ok((file, GpkgTime { wall: 0.0, cpu: 0.0 })), wanted, dir };
        }
        let (queue, chunks) = std::sync::mpsc::sync_channel::<std::sync::Arc<ChunkTables>>(1);
        let thread = std::thread::Builder::new().name("runout-gpkg".into()).spawn(move || {
            let mut time = GpkgTime { wall: 0.0, cpu: 0.0 };
            for chunk in chunks {
                append_timed(&mut file, &chunk, wanted, &dir, &mut time)?;
            }
            Ok((file, time))
        });
        // Without a thread of its own (none to be had), the file is not
        // written: the run says so when it joins it.
        GpkgWriter::Own { queue: Some(queue), thread: thread.ok() }
    }

    /// Queues a chunk, or writes it in line; false when the writer has
    /// stopped on an error.
    fn send(&mut self, chunk: std::sync::Arc<ChunkTables>) -> bool {
        match self {
            GpkgWriter::Own { queue, .. } => queue.as_ref().is_some_and(|q| q.send(chunk).is_ok()),
            GpkgWriter::Inline { written, wanted, dir } => {
                if let Ok((file, time)) = written {
                    if let Err(e) = append_timed(file, &chunk, *wanted, dir, time) {
                        *written = Err(e);
                    }
                }
                written.is_ok()
            }
        }
    }

    /// The file once every chunk is in, and the seconds its inserts took;
    /// or the error that stopped it.
    fn join(mut self) -> Result<(gpkg::GeoPackage, GpkgTime), WriteError> {
        self.wait()
    }

    fn wait(&mut self) -> Result<(gpkg::GeoPackage, GpkgTime), WriteError> {
        match self {
            GpkgWriter::Own { queue, thread } => {
                drop(queue.take());
                match thread.take() {
                    Some(t) => t.join().unwrap_or_else(|_| {
                        Err(WriteError::Gdal("the GeoPackage writer stopped (internal error)".into()))
                    }),
                    None => Err(WriteError::Gdal("the GeoPackage writer has already stopped".into())),
                }
            }
            GpkgWriter::Inline { written, .. } => {
                std::mem::replace(written, Err(WriteError::Gdal("the GeoPackage writer has already stopped".into())))
            }
        }
    }
}

/// Appends a chunk's layers to runout.gpkg, adding the time it took.
fn append_timed(
    file: &mut gpkg::GeoPackage,
    chunk: &ChunkTables,
    wanted: Wanted,
    dir: &Path,
    time: &mut GpkgTime,
) -> Result<(), WriteError> {
    let started = std::time::Instant::now();
    let cpu_started = crate::io::clock::thread_cpu_seconds();
    file.append(&chunk.gpkg_layers(wanted)).map_err(|e| folder::diagnose(dir, &e))?;
    time.wall += started.elapsed().as_secs_f64();
    time.cpu += crate::io::clock::thread_cpu_seconds().zip(cpu_started).map_or(0.0, |(b, a)| b - a);
    Ok(())
}

impl Drop for GpkgWriter {
    /// A run that fails elsewhere still waits for the writer to let go of
    /// its files before the run's folder is removed.
    fn drop(&mut self) {
        if matches!(self, GpkgWriter::Own { thread: Some(_), .. }) {
            let _ = self.wait();
        }
    }
}

/// The run's title in the report and the project.
fn run_title(paths: usize, opts: &OutputOptions) -> String {
    format!("runout: {}, model {}", crate::science::numbers::count(paths, "path"), opts.model)
}

/// What the writers know of a run before its paths are computed.
pub struct RunStart<'a> {
    /// The DEM's CRS as WKT: the layers' CRS.
    pub crs_wkt: String,
    /// The DEM as given, for the project.
    pub dem_path: &'a str,
    /// Every path's id, in input order (for the plots' file names).
    pub ids: Vec<&'a str>,
    /// The mosaic's VRT, where the DEM is given as a folder or glob of
    /// tiles: the project's DEM, as dem.vrt.
    pub dem_vrt: Option<Vec<u8>>,
    /// Some path has a width, or --zone-width is given: zone polygons.
    pub polygons: bool,
    /// What the project's pages say of the run.
    pub facts: project::RunFacts,
    /// What the expert gave (split points, beta lines, range regions):
    /// layers of runout.gpkg and the project.
    pub given: layers::GivenInputs,
    /// The DEM's contour lines, for the project's map (none without one).
    pub contours: Option<Box<dyn super::contours::ContourSource + Send + 'a>>,
}

/// Writes a run's outputs into `dir` (its staging folder) as its paths
/// finish, a chunk at a time: no file's contents are held whole.
pub struct RunWriter<'a> {
    opts: &'a OutputOptions,
    zone_cfg: &'a ZoneConfig,
    dir: PathBuf,
    out: PathBuf,
    crs_wkt: String,
    dem_path: String,
    dem_vrt: Option<Vec<u8>>,
    facts: project::RunFacts,
    wanted: Wanted,
    /// Each path's plot file stem, `profiles/NAME`.
    plot_stems: Vec<String>,
    /// Input position of the next path.
    next: usize,
    gpkg: Option<GpkgWriter>,
    geojson: Vec<(String, geojson::GeoJsonFile)>,
    /// FlatGeobuf files, one per layer, with its layer.
    fgb: Vec<(String, Option<Layer>, gpkg::GeoPackage)>,
    paths_csv: Option<csv::CsvFile>,
    runout_csv: Option<csv::CsvFile>,
    profiles_csv: Option<csv::CsvFile>,
    speeds_csv: Option<csv::CsvFile>,
    report: Option<report::ReportFile>,
    /// The GeoPackage's map layers, for its styles and the project.
    gpkg_map_layers: Vec<Layer>,
    /// The layers of what the expert gave, written as the file closes.
    given: Vec<Table>,
    /// The contour lines' source, where the project is written.
    contours: Option<Box<dyn super::contours::ContourSource + Send + 'a>>,
    /// The atlas's pages, gathered chunk by chunk.
    pages: pages::Pages,
    timing: Mutex<Vec<(String, f64)>>,
}

impl<'a> RunWriter<'a> {
    /// Opens every output file of the run in `dir`; `out` is where they
    /// will be, for messages.
    pub fn create(
        opts: &'a OutputOptions,
        zone_cfg: &'a ZoneConfig,
        settings: &[(String, String)],
        start: RunStart<'a>,
        dir: &Path,
        out: &Path,
    ) -> Result<RunWriter<'a>, OutputError> {
        let failed = |name: &str| {
            let o = out.join(name);
            move |e: WriteError| OutputError::write(o, e)
        };
        use crate::io::output::options::{OutputKind as K, VectorFormat as F};
        let given = start.given.tables();
        let contours = start.contours.filter(|_| opts.project && opts.writes(F::Gpkg));
        let empty = ChunkTables::of(&[], &[], opts, zone_cfg);
        let srs =
            crate::io::crs::traditional(gdal::spatial_ref::SpatialRef::from_wkt(&start.crs_wkt).map_err(|e| {
                OutputError::write(out, WriteError::Gdal(format!("the DEM's CRS cannot be written ({e})")))
            })?);
        let wanted = Wanted {
            polygons: start.polygons,
            zones: opts.wants(K::Zones),
            envelope: opts.wants(K::Envelope),
            band: opts.runout_band(),
            extension: opts.extension,
        };
        let gpkg_layers = empty.gpkg_layers(wanted);
        let gpkg = if opts.writes(F::Gpkg) {
            let g = gpkg::GeoPackage::create(&dir.join("runout.gpkg"), &srs, &gpkg_layers)
                .map_err(|e| folder::diagnose(dir, &e))
                .map_err(failed("runout.gpkg"))?;
            Some(GpkgWriter::start(g, wanted, dir.to_path_buf(), opts.one_thread))
        } else {
            None
        };
        let mut geojson = Vec::new();
        let mut fgb = Vec::new();
        for t in empty.file_layers(wanted) {
            if opts.writes(F::Geojson) {
                let name = format!("{}.geojson", t.name);
                let f = geojson::GeoJsonFile::create(t.name, &t.fields, opts.columns, &dir.join(&name))
                    .map_err(failed(&name))?;
                geojson.push((name, f));
            }
            if opts.writes(F::Fgb) {
                let name = format!("{}.fgb", t.name);
                let f = gpkg::GeoPackage::create_with("FlatGeobuf", &dir.join(&name), &srs, &[t])
                    .map_err(|e| folder::diagnose(dir, &e))
                    .map_err(failed(&name))?;
                fgb.push((name, t.layer, f));
            }
        }
        let csv_file = |kind: K, name: &str, fields: &[table::Field]| -> Result<Option<csv::CsvFile>, OutputError> {
            if !opts.wants(kind) {
                return Ok(None);
            }
            csv::CsvFile::create(fields, &dir.join(name)).map(Some).map_err(failed(name))
        };
        let paths_csv = csv_file(K::PathsCsv, "paths.csv", &empty.paths.fields)?;
        let runout_csv = csv_file(K::RunoutCsv, "runout.csv", &empty.runouts.csv.fields)?;
        let profiles_csv = csv_file(K::ProfilesCsv, "profiles.csv", &layers::profile_fields())?;
        let speeds_csv = csv_file(K::SpeedsCsv, "speeds.csv", &layers::speed_fields())?;
        let title = run_title(start.ids.len(), opts);
        let inline = opts.plots && start.ids.len() <= report::MAX_INLINE_PLOTS;
        let report = if opts.wants(K::Report) {
            let r = report::ReportFile::create(&dir.join("report.html"), &title, settings, inline, opts.levels.len())
                .map_err(failed("report.html"))?;
            Some(r)
        } else {
            None
        };
        if opts.plots {
            std::fs::create_dir_all(dir.join("profiles"))
                .map_err(|e| OutputError::Create { path: out.join("profiles"), problem: e.into() })?;
        }
        let plot_stems = profile_plot::file_names(&start.ids)
            .into_iter()
            .map(|n| format!("profiles/{}", n.trim_end_matches(".svg")))
            .collect();
        Ok(RunWriter {
            opts,
            zone_cfg,
            dir: dir.to_path_buf(),
            out: out.to_path_buf(),
            crs_wkt: start.crs_wkt.clone(),
            dem_path: start.dem_path.to_string(),
            dem_vrt: start.dem_vrt,
            wanted,
            plot_stems,
            next: 0,
            gpkg,
            geojson,
            fgb,
            paths_csv,
            runout_csv,
            profiles_csv,
            speeds_csv,
            report,
            gpkg_map_layers: gpkg_layers
                .iter()
                .filter_map(|t| t.layer)
                .chain(opts.project.then_some(Layer::Pages).filter(|_| opts.writes(F::Gpkg)))
                .chain(given.iter().filter_map(|t| t.layer).filter(|_| opts.writes(F::Gpkg)))
                .chain(contours.is_some().then_some(Layer::Contours))
                .collect(),
            given,
            contours,
            pages: pages::Pages::default(),
            facts: start.facts,
            timing: Mutex::new(Vec::new()),
        })
    }

    /// Writes the outputs of the next paths, in input order; each file is
    /// appended to in parallel with the others.
    pub fn write_chunk(&mut self, results: &[PathOutcome]) -> Result<(), OutputError> {
        let opts = self.opts;
        // The plot the `plot` column names: the SVG where it is written.
        let ext = if opts.plot_formats.contains(&PlotFormat::Svg) { "svg" } else { "png" };
        let stems = &self.plot_stems[self.next..self.next + results.len()];
        let plots: Vec<String> = results
            .iter()
            .zip(stems)
            .map(|(r, stem)| if opts.plots && r.profile.is_some() { format!("{stem}.{ext}") } else { String::new() })
            .collect();
        self.next += results.len();
        let started = std::time::Instant::now();
        let tables = std::sync::Arc::new(ChunkTables::of(results, &plots, opts, self.zone_cfg));
        if self.gpkg.is_some() && opts.project {
            self.pages.add(&tables.paths, &tables.file_layers(self.wanted));
        }
        let built = started.elapsed().as_secs_f64();
        if let Some(g) = &mut self.gpkg {
            if !g.send(tables.clone()) {
                // The writer stopped on an error: it says which.
                let e = self
                    .gpkg
                    .take()
                    .map(GpkgWriter::join)
                    .and_then(Result::err)
                    .unwrap_or_else(|| WriteError::Gdal("the GeoPackage writer stopped".into()));
                return Err(OutputError::write(self.out.join("runout.gpkg"), e));
            }
        }
        let svgs: Vec<String> = if opts.plots {
            results.par_iter().map(|r| profile_plot::long_profile(r, opts).unwrap_or_default()).collect()
        } else {
            Vec::new()
        };
        {
            let mut t = self.timing.lock().unwrap();
            t.push(("(tables built)".into(), built));
            t.push(("(plots drawn)".into(), started.elapsed().as_secs_f64() - built));
        }
        let (dir, out, wanted) = (&self.dir, &self.out, self.wanted);
        let errors: Mutex<Vec<OutputError>> = Mutex::new(Vec::new());
        let timing = &self.timing;
        let run = |name: &str, f: &mut dyn FnMut() -> Result<(), WriteError>| {
            let started = std::time::Instant::now();
            if let Err(e) = f() {
                errors.lock().unwrap().push(OutputError::write(out.join(name), e));
            }
            timing.lock().unwrap().push((name.to_string(), started.elapsed().as_secs_f64()));
        };
        let zone_cfg = self.zone_cfg;
        let RunWriter { geojson, fgb, paths_csv, runout_csv, profiles_csv, speeds_csv, report, crs_wkt, .. } = self;
        let tables: &ChunkTables = &tables;
        let file_layers = tables.file_layers(wanted);
        let geojson_tables: Vec<&Table> = file_layers.iter().take(geojson.len()).copied().collect();
        let projected = std::time::Instant::now();
        let lonlat = geojson::LonLat::of(&geojson_tables, crs_wkt)
            .map_err(|e| OutputError::write(out.join(geojson.first().map_or("", |(n, _)| n.as_str())), e))?;
        timing.lock().unwrap().push(("(GeoJSON vertices projected)".into(), projected.elapsed().as_secs_f64()));
        let lonlat = &lonlat;
        rayon::scope(|s| {
            let (svgs, plots, run) = (&svgs, &plots, &run);
            if let Some(f) = speeds_csv {
                s.spawn(move |_| {
                    run("speeds.csv", &mut || {
                        f.append_formatted(results, |part, rows| layers::speed_rows(part, opts, zone_cfg, rows))
                    })
                });
            }
            if let Some(f) = profiles_csv {
                s.spawn(move |_| run("profiles.csv", &mut || f.append_formatted(results, layers::profile_rows)));
            }
            s.spawn(move |_| {
                if let Some(f) = paths_csv {
                    run("paths.csv", &mut || f.table(&tables.paths));
                }
                if let Some(f) = runout_csv {
                    run("runout.csv", &mut || f.table(&tables.runouts.csv));
                }
                if let Some(r) = report {
                    run("report.html", &mut || r.append(&tables.paths, &tables.runouts.csv, svgs, plots));
                }
            });
            let layers = &file_layers;
            for ((name, file), table) in geojson.iter_mut().zip(layers) {
                s.spawn(move |_| run(name, &mut || file.append(table, lonlat)));
            }
            for (name, layer, file) in fgb.iter_mut() {
                let table = layers.iter().find(|t| t.layer == *layer).copied();
                s.spawn(move |_| run(name, &mut || table.map_or(Ok(()), |t| file.append(&[t]))));
            }
            if opts.plots {
                s.spawn(move |_| {
                    plots.par_iter().zip(svgs).filter(|(p, _)| !p.is_empty()).for_each(|(plot, svg)| {
                        let p = dir.join(plot);
                        run(plot, &mut || {
                            opts.plot_formats.iter().try_for_each(|f| match f {
                                PlotFormat::Svg => Ok(std::fs::write(p.with_extension("svg"), svg)?),
                                PlotFormat::Png => Ok(std::fs::write(p.with_extension("png"), png::render(svg)?)?),
                            })
                        })
                    });
                });
            }
        });
        match errors.into_inner().unwrap().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// The DEM's elevation range for the project's colours (`RunFacts`),
    /// where it was read beside the paths.
    pub fn set_elevation(&mut self, range: Option<(f64, f64)>) {
        self.facts.elevation = range;
    }

    /// Closes every file and writes what needs the whole run: the styles,
    /// the QGIS project and the report's summary.
    pub fn finish(self) -> Result<(), OutputError> {
        let RunWriter {
            opts,
            zone_cfg,
            dir,
            out,
            crs_wkt,
            dem_path,
            dem_vrt,
            facts,
            gpkg_map_layers,
            given,
            contours,
            pages,
            gpkg,
            geojson,
            fgb,
            timing,
            paths_csv,
            runout_csv,
            profiles_csv,
            speeds_csv,
            report,
            next,
            ..
        } = self;
        let failed = |name: &str| {
            let o = out.join(name);
            move |e: WriteError| OutputError::write(o, e)
        };
        // QGIS styles: inside the GeoPackage, and beside each GeoJSON layer.
        let styles: Vec<(Layer, String)> =
            gpkg_map_layers.iter().filter_map(|&l| style::qml(l, opts, zone_cfg).map(|q| (l, q))).collect();
        let style_table = style::layer_styles(&styles);
        let has_gpkg = gpkg.is_some();
        if let Some(g) = gpkg {
            let (mut gpkg, inserting) = g.join().map_err(failed("runout.gpkg"))?;
            timing.lock().unwrap().push(("runout.gpkg (inserts, wall time)".into(), inserting.wall));
            timing.lock().unwrap().push(("runout.gpkg (inserts, that thread's CPU time)".into(), inserting.cpu));
            let closing = std::time::Instant::now();
            let srs = gdal::spatial_ref::SpatialRef::from_wkt(&crs_wkt).map(crate::io::crs::traditional);
            let srs = srs.map_err(|e| WriteError::Gdal(e.to_string())).map_err(failed("runout.gpkg"))?;
            let contour_lines = match &contours {
                Some(source) => Some(
                    super::contours::table(&pages.frames(&opts.map_scales), source.as_ref())
                        .map_err(|e| OutputError::write(out.join("runout.gpkg"), WriteError::Content(e)))?,
                ),
                None => None,
            };
            let pages = opts.project.then(|| pages.table(&opts.map_scales));
            for t in pages.iter().chain(&given).chain(&contour_lines) {
                gpkg.add_layer(t, Some(&srs)).map_err(|e| folder::diagnose(&dir, &e)).map_err(failed("runout.gpkg"))?;
            }
            gpkg.add_table(&style_table).map_err(|e| folder::diagnose(&dir, &e)).map_err(failed("runout.gpkg"))?;
            gpkg.finish().map_err(|e| folder::diagnose(&dir, &e)).map_err(failed("runout.gpkg"))?;
            timing
                .lock()
                .unwrap()
                .push(("runout.gpkg (closed, its spatial indexes built)".into(), closing.elapsed().as_secs_f64()));
        }
        let sidecars = !geojson.is_empty() || !fgb.is_empty();
        for (name, f) in geojson {
            f.finish().map_err(failed(&name))?;
        }
        for (name, _, f) in fgb {
            f.finish().map_err(|e| folder::diagnose(&dir, &e)).map_err(failed(&name))?;
        }
        // Beside each layer file, QGIS finds NAME.qml and loads it with it.
        for (layer, qml) in styles.iter().filter(|(l, _)| *l != Layer::Paths && sidecars) {
            let file = format!("{}.qml", layer.name());
            std::fs::write(dir.join(&file), qml).map_err(WriteError::from).map_err(failed(&file))?;
        }
        let close = |f: Option<csv::CsvFile>, name: &str| f.map_or(Ok(()), |f| f.finish().map_err(failed(name)));
        close(paths_csv, "paths.csv")?;
        close(runout_csv, "runout.csv")?;
        close(profiles_csv, "profiles.csv")?;
        close(speeds_csv, "speeds.csv")?;
        if let Some(r) = report {
            r.finish().map_err(failed("report.html"))?;
        }
        if opts.project && has_gpkg {
            let title = run_title(next, opts);
            // A mosaic of tiles goes with the project as dem.vrt.
            let dem_source = match &dem_vrt {
                Some(bytes) => {
                    std::fs::write(dir.join("dem.vrt"), project::relative_vrt(bytes, &dir))
                        .map_err(WriteError::from)
                        .map_err(failed("dem.vrt"))?;
                    "./dem.vrt".to_string()
                }
                None => project::relative_source(&dem_path, &dir),
            };
            let input = project::ProjectInput {
                dem_source,
                crs_wkt: &crs_wkt,
                layers: &gpkg_map_layers,
                opts,
                zones: zone_cfg,
                title: &title,
                facts: &facts,
            };
            std::fs::write(dir.join(project::PROJECT_FILE), project::project(&input))
                .map_err(WriteError::from)
                .map_err(failed(project::PROJECT_FILE))?;
        }
        if std::env::var_os("RUNOUT_TIMING").is_some() {
            let mut total: Vec<(String, f64)> = Vec::new();
            for (name, t) in timing.into_inner().unwrap() {
                let name = if name.starts_with("profiles/") { "profiles/*".to_string() } else { name };
                match total.iter_mut().find(|(n, _)| *n == name) {
                    Some(e) => e.1 += t,
                    None => total.push((name, t)),
                }
            }
            for (name, t) in total {
                eprintln!("timing: {name}: {t:.2} s writing");
            }
        }
        Ok(())
    }
}
