//! A run's outputs as its paths come, and the tally of their results:
//! what `runout run` and `runout merge` share.

use crate::app::engine::Prepared;
use crate::app::error::FatalError;
use crate::app::exit;
use crate::app::job::Job;
use crate::app::progress::Reporter;
use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::folder::{Manifest, RunFolder};
use crate::io::output::run_writer::{RunStart, RunWriter};
use crate::outcome::{PathOutcome, Tally};
use crate::science::numbers::count;

/// A run's writers, the tally of its paths' results, and its time writing.
pub struct RunOutput<'a> {
    writer: RunWriter<'a>,
    tally: Tally,
    ds: f64,
    model: &'a str,
    writing: f64,
    /// The DEM's elevation range for the project's colours, read on a
    /// thread of its own beside the paths (GDAL's approximate statistics
    /// decode a sample of the DEM's blocks: 0.03 to 0.04 s that a run
    /// otherwise spends before its first path); the project takes it at
    /// the end.
    elevation: Option<std::thread::JoinHandle<Option<(f64, f64)>>>,
}

/// What a finished run tells its caller.
pub struct Done {
    pub code: u8,
    /// "N paths (...), M of K scenarios complete; profile step ..., model ..."
    pub counts: String,
    /// Seconds the writers took (in part beside the computing).
    pub writing: f64,
    tally: Tally,
}

impl<'a> RunOutput<'a> {
    /// Says the inputs' warnings and opens every output file in `folder`.
    pub fn create(
        job: &'a Job,
        prepared: &'a Prepared,
        folder: &RunFolder,
        reporter: &Reporter,
    ) -> Result<RunOutput<'a>, FatalError> {
        for w in &prepared.inputs.warnings {
            reporter.warning(w);
        }
        let time_utc = crate::io::output::folder::utc_now();
        let mut summary = job.summary(prepared.inputs.ds);
        let origin = if job.inputs.dem_crs.is_some() { "given by --dem-crs" } else { "the DEM's own" };
        summary.splice(
            0..0,
            [
                ("run at (UTC)".to_string(), time_utc.clone()),
                ("runout".to_string(), format!("{} ({})", env!("CARGO_PKG_VERSION"), crate::io::gdal_env::versions())),
                ("CRS".to_string(), format!("{} ({origin})", prepared.inputs.dem.crs_name)),
            ],
        );
        let start = RunStart {
            crs_wkt: prepared.inputs.dem.crs_wkt.clone(),
            dem_path: &prepared.inputs.dem.path,
            ids: prepared.inputs.features.iter().map(|f| f.id.as_str()).collect(),
            // Only the project reads it.
            dem_vrt: match prepared.inputs.dem.tiles.as_ref().filter(|_| job.outputs.project) {
                Some(index) => Some(crate::io::input::mosaic::vrt_bytes(index).map_err(|e| {
                    OutputError::write(
                        folder.out().join("dem.vrt"),
                        WriteError::Gdal(format!("the mosaic's VRT cannot be read ({e})")),
                    )
                })?),
                None => None,
            },
            facts: crate::io::output::project::RunFacts {
                dem: job.inputs.dem.clone(),
                dem_cell_m: prepared.inputs.dem.geometry.cell_x.abs(),
                dem_crs: prepared.inputs.dem.crs_name.clone(),
                // Set at the end, from `elevation` below.
                elevation: None,
                time_utc,
            },
            given: prepared.given.clone(),
            contours: Some(Box::new(DemContours(&prepared.inputs.dem))),
            polygons: job.outputs.zone_width.is_some()
                || prepared.inputs.features.iter().any(|f| f.attributes.as_ref().is_ok_and(|a| a.width.is_some())),
        };
        let writer = RunWriter::create(&job.outputs, &job.science.zones, &summary, start, folder.path(), folder.out())?;
        let elevation = job.outputs.project.then(|| {
            let dem = prepared.inputs.dem.clone();
            std::thread::spawn(move || dem.elevation_range())
        });
        Ok(RunOutput {
            writer,
            tally: Tally::default(),
            ds: prepared.inputs.ds,
            model: job.science.model.name(),
            writing: 0.0,
            elevation,
        })
    }

    /// Says what went wrong with the chunk's paths and writes them.
    pub fn write_chunk(&mut self, chunk: Vec<PathOutcome>, reporter: &Reporter) -> Result<(), FatalError> {
        for r in &chunk {
            self.tally.add(r);
            if r.reversed {
                reporter.note(&r.id, &r.name, "was drawn uphill and has been turned round");
            }
            match &r.analysis {
                Err(e) => reporter.path_error(&r.id, &r.name, None, &e.to_string()),
                Ok(a) => {
                    for s in a.scenarios.iter().filter(|s| !s.complete()) {
                        reporter.path_error(&r.id, &r.name, Some(&s.level.label()), &s.status());
                    }
                }
            }
        }
        let t = std::time::Instant::now();
        let written = self.writer.write_chunk(&chunk);
        self.writing += t.elapsed().as_secs_f64();
        Ok(written?)
    }

    /// Closes the files and puts the run in place, its manifest with the
    /// exit code.
    pub fn finish(mut self, folder: RunFolder, mut manifest: Manifest) -> Result<Done, FatalError> {
        let t = std::time::Instant::now();
        if let Some(range) = self.elevation.take() {
            // A thread that panicked leaves the range unknown, as GDAL's
            // failing to tell it does: the project's default colours.
            self.writer.set_elevation(range.join().ok().flatten());
        }
        self.writer.finish()?;
        let writing = self.writing + t.elapsed().as_secs_f64();
        let tally = self.tally;
        let code = if tally.complete() { exit::COMPLETE } else { exit::PARTIAL };
        manifest.exit_code = code as i32;
        folder.commit(manifest)?;
        let counts = format!(
            "{} ({} ok, {} failed), {} of {} complete; profile step {} m, model {}",
            count(tally.paths, "path"),
            tally.paths - tally.failed_paths,
            tally.failed_paths,
            tally.scenarios - tally.failed_scenarios,
            count(tally.scenarios, "scenario"),
            self.ds,
            self.model,
        );
        Ok(Done { code, counts, writing, tally })
    }
}

impl Done {
    /// The counts of `--progress json`'s end event.
    pub fn tally_json(&self) -> serde_json::Value {
        let t = &self.tally;
        serde_json::json!({
            "paths": t.paths, "paths_ok": t.paths - t.failed_paths, "paths_failed": t.failed_paths,
            "scenarios": t.scenarios, "scenarios_complete": t.scenarios - t.failed_scenarios,
        })
    }
}

/// Settings as JSON for the manifest, unset ones left out.
pub fn settings_json(s: &impl serde::Serialize) -> serde_json::Value {
    let mut v = serde_json::to_value(s).unwrap_or_default();
    if let Some(m) = v.as_object_mut() {
        m.retain(|_, v| !v.is_null());
    }
    v
}

/// The run's scenarios by name, for the start event.
pub fn scenario_names(job: &Job) -> Vec<String> {
    job.outputs.levels.iter().map(|l| l.label()).collect()
}

/// The DEM's contour lines for the map (io::output asks, io::input reads).
struct DemContours<'a>(&'a crate::io::input::dem::DemInfo);

impl crate::io::output::contours::ContourSource for DemContours<'_> {
    fn lines(
        &self,
        window: crate::io::output::pages::Frame,
        interval: f64,
    ) -> Result<Vec<crate::io::output::contours::ContourLine>, String> {
        self.0.contours(window, interval, crate::io::output::contours::MAX_CELLS).map_err(|e| e.to_string())
    }
}
