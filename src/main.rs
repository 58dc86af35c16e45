//! The `runout` command line: a thin shell over the library.

use clap::{Parser, Subcommand};
use runout::error::FatalError;
use runout::app::settings::{Job, Settings};
use runout::app::merge::{OutcomeWriter, Shards, OUTCOMES};
use runout::io::output::folder::{Manifest, RunFolder};
use runout::io::output::{RunStart, RunWriter};
use runout::app::engine::Tally;
use runout::app::progress::{ProgressMode, Reporter};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Snow-avalanche run-out mapping from a DEM and path centrelines
/// (McClung 1990): beta points, extreme run-out for chosen probabilities,
/// map-ready run-out lines and points.
#[derive(Parser)]
#[command(name = "runout", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs a job: profiles, beta points and run-out for every path.
    ///
    /// Settings come from JOB (a runout.toml) and from flags, the flags
    /// winning; job-file keys are the flag names with '_' for '-', and input
    /// paths in a job file are relative to its folder. With neither a job nor
    /// --dem/--paths, the bundled sample job runs into out/.
    ///
    /// Exit code: 0 when every requested result was computed; 2 when the
    /// run finished but some paths or scenarios have none (their status in
    /// paths.csv and runout.csv says why); 1 when nothing usable came of it
    /// (bad flags or job, unreadable inputs, no paths, outputs not
    /// written). --out then keeps the previous run whole.
    Run {
        /// Job file (runout.toml).
        job: Option<PathBuf>,
        /// How the run shows its progress: a bar on a terminal (auto), JSON lines on stderr for a program (json: start, progress, warning, note, path_error, error, end), or worded lines only (off).
        #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
        progress: ProgressMode,
        #[command(flatten)]
        settings: Box<Settings>,
    },
    /// Lists the Gumbel range presets and the alpha-beta regression sets,
    /// with their coefficients and sources.
    Ranges {
        /// As JSON: one object per preset or set, with its --model (and --range).
        #[arg(long)]
        json: bool,
    },
    /// Calibrates a mountain range from observed extreme run-outs.
    ///
    /// Fits the Gumbel run-out-ratio distribution (u, b) by least squares
    /// through Weibull plotting positions, with the maximum-likelihood fit
    /// and goodness of fit for comparison, and the alpha-beta regression.
    ///
    /// Writes fit.json (use it with `runout run --fit fit.json`),
    /// fit_paths.csv and fit_gumbel.svg. Paths whose observed run-out lies
    /// above their beta point or off the path are reported and left out; a
    /// fit needs at least 5 paths. Exit code: 0, 2 when some were left out,
    /// 1 on a fatal error (or degenerate data).
    Fit {
        /// As for `run`: auto, bar, json or off.
        #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
        progress: ProgressMode,
        #[command(flatten)]
        settings: Box<runout::app::fit::FitSettings>,
    },
    /// Writes the QGIS plugin (a Processing provider that runs this binary)
    /// as runout_processing.zip into DIR, for QGIS's Plugins > Manage and
    /// Install Plugins > Install from ZIP.
    QgisPlugin {
        /// Folder to write runout_processing.zip into.
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
        /// Pack this runout executable and its data folder into the zip
        /// (bundled build only), as runout_processing-PLATFORM.zip: the
        /// plugin then runs it with nothing else installed.
        #[arg(long)]
        with_binary: bool,
    },
    /// Writes a folder that runs anywhere on this platform with nothing
    /// else installed: the executable and its data (share/proj, share/gdal).
    /// Bundled build only (`cargo build --release --features bundled`).
    Dist {
        /// Folder to write into (made if missing).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Joins the shards of one run (`runout run --shard K/N`, each into its
    /// own --out) into the outputs of the single run, byte for byte.
    ///
    /// Give the output folders of all N shards, in any order. Each holds
    /// runout-shard.json (the shard's settings) and runout-shard.bin (its
    /// paths' results). The DEM, the paths and split points are read again
    /// (from where the shards read them: run merge where the shards ran, or
    /// give them absolute paths or URLs), the science is not. Exit code as
    /// for `run`: 0, 2 when some paths or scenarios have no result, 1 when
    /// the shards are not the whole of one run.
    Merge {
        /// The shards' output folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output directory of the merged run.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Worker threads for the writers; 0 means one per core. [default: 0]
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
        /// As for `run`: auto, bar, json or off.
        #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
        progress: ProgressMode,
    },
}

/// Exit codes, one rule for every command.
const EXIT_COMPLETE: u8 = 0;
const EXIT_FATAL: u8 = 1;
const EXIT_PARTIAL: u8 = 2;

fn main() -> ExitCode {
    // clap's usage errors exit 2, which here means "partly failed": they
    // are fatal errors (1); --help and --version are not errors (0).
    let data_warning = runout::io::gdal_env::init();
    let version: &'static str =
        Box::leak(format!("{} ({})", env!("CARGO_PKG_VERSION"), runout::io::gdal_env::versions()).into_boxed_str());
    let parsed = <Cli as clap::CommandFactory>::command()
        .version(version)
        .try_get_matches()
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { EXIT_FATAL } else { EXIT_COMPLETE });
        }
    };
    let mode = match &cli.command {
        Command::Run { progress, .. } | Command::Fit { progress, .. } | Command::Merge { progress, .. } => *progress,
        Command::Ranges { .. } | Command::QgisPlugin { .. } | Command::Dist { .. } => ProgressMode::Off,
    };
    let reporter = Reporter::new(mode);
    if let Some(w) = data_warning {
        reporter.say("warning", &w);
    }
    runout::io::output::folder::remove_partial_on_signal(reporter.is_json());
    let result = match cli.command {
        Command::Ranges { json } => {
            if json {
                println!("{}", runout::science::ranges::describe_json());
            } else {
                print!("{}", runout::science::ranges::describe());
            }
            Ok(EXIT_COMPLETE)
        }
        Command::Run { job, settings, .. } => run(job, *settings, &reporter),
        Command::Fit { settings, .. } => fit(*settings, &reporter),
        Command::Merge { dirs, out, threads, .. } => merge(dirs, out, threads, &reporter),
        Command::Dist { out } => runout::io::gdal_env::write_dist(&out)
            .map(|exe| {
                println!("wrote {} and its data folder: copy the folder {} anywhere and run it from there", exe.display(), out.display());
                EXIT_COMPLETE
            })
            .map_err(FatalError::Output),
        Command::QgisPlugin { out, with_binary } => runout::app::qgis_plugin::write_zip(&out, with_binary)
            .map(|path| {
                println!(
                    "wrote {}: in QGIS, Plugins > Manage and Install Plugins > Install from ZIP; the algorithms are in the Processing Toolbox under runout",
                    path.display()
                );
                EXIT_COMPLETE
            })
            .map_err(FatalError::Output),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            reporter.fatal(&e.to_string(), EXIT_FATAL);
            ExitCode::from(EXIT_FATAL)
        }
    }
}

/// The sample job shipped in samples/: found beside the working directory
/// or the source tree it was built from.
fn sample_job() -> Result<PathBuf, FatalError> {
    let rel = Path::new("samples/avakot/runout.toml");
    [PathBuf::from("."), PathBuf::from(env!("CARGO_MANIFEST_DIR"))]
        .into_iter()
        .map(|base| base.join(rel))
        .find(|p| p.exists())
        .ok_or_else(|| {
            runout::error::fatal(format!(
                "no job given and the sample job {} is not here: give a JOB file or --dem and --paths",
                rel.display()
            ))
        })
}

/// Settings as JSON for the manifest, unset ones left out.
fn settings_json(s: &impl serde::Serialize) -> serde_json::Value {
    let mut v = serde_json::to_value(s).unwrap_or_default();
    if let Some(m) = v.as_object_mut() {
        m.retain(|_, v| !v.is_null());
    }
    v
}

fn run(job_file: Option<PathBuf>, flags: Settings, reporter: &Reporter) -> Result<u8, FatalError> {
    let job_file = match job_file {
        Some(j) => Some(j),
        None if !flags.has_inputs() => {
            let sample = sample_job()?;
            reporter.say("note", &format!("no job given: running the sample job {}", sample.display()));
            Some(sample)
        }
        None => None,
    };
    let settings = match &job_file {
        Some(path) => flags.over(Settings::from_job_file(path)?),
        None => flags,
    };
    let job = Job::from_settings(settings.clone())?;
    // The lock first, so that a second run into the same folder stops at once.
    let folder = RunFolder::begin(&job.out)?;
    let started = std::time::Instant::now();
    let prepared = runout::app::engine::prepare(&job)?;
    let read = started.elapsed().as_secs_f64();
    reporter.start("run", prepared.features.len(), &scenario_names(&job), &job.out);
    let mut output = Output::create(&job, &prepared, &folder, reporter)?;
    // A shard also keeps its paths' outcomes, for `runout merge`.
    let shard_file =
        |e: String| FatalError::Output(format!("cannot write {}: {e}", folder.out().join(OUTCOMES).display()));
    let mut outcomes = match job.shard {
        Some(_) => Some(OutcomeWriter::create(folder.path()).map_err(shard_file)?),
        None => None,
    };
    let computing = prepared.run(&job, reporter, |chunk, messages| {
        if let Some(o) = &mut outcomes {
            o.append(&chunk).map_err(shard_file)?;
        }
        output.write_chunk(chunk, messages)
    })?;
    if let Some(w) = prepared.dem.artefact_warning() {
        reporter.say("warning", &w);
    }
    if let (Some(o), Some(shard)) = (outcomes, job.shard) {
        o.finish(shard, prepared.layer, settings_json(&settings)).map_err(shard_file)?;
    }
    let mut inputs = job_inputs(&job);
    inputs.extend(job_file.map(|p| p.display().to_string()));
    let done = output.finish(folder, Manifest::new(settings_json(&settings), inputs, 0))?;
    reporter.end(done.code, done.tally_json(), &job.out);
    let total = started.elapsed().as_secs_f64();
    let (profiles, runouts, speeds) = prepared.stages.seconds();
    println!(
        "{}; wrote {} in {total:.2} s (reading {read:.2} s; computing {computing:.2} s, of thread time {profiles:.2} s on profiles, {runouts:.2} s on beta points and run-outs, {speeds:.2} s on speeds and zones; writing {:.2} s beside it)",
        done.counts,
        job.out.display(),
        done.writing,
    );
    Ok(done.code)
}

/// Joins the shards of a run into the outputs of the single run.
fn merge(dirs: Vec<PathBuf>, out: PathBuf, threads: Option<usize>, reporter: &Reporter) -> Result<u8, FatalError> {
    let mut shards = Shards::open(&dirs)?;
    let mut settings: Settings = serde_json::from_value(shards.settings.clone()).map_err(|e| {
        runout::error::fatal(format!(
            "the shards' settings cannot be read ({e}): run the shards and merge with one version"
        ))
    })?;
    settings.out = Some(out);
    settings.threads = threads;
    let job = Job::from_settings(settings.clone())?;
    let folder = RunFolder::begin(&job.out)?;
    let started = std::time::Instant::now();
    let prepared = runout::app::engine::prepare(&job)?;
    if prepared.layer != shards.layer {
        return Err(runout::error::fatal(format!(
            "{} holds {} paths now, not the {} the shards ran on (or other ids): merge before the layer changes, or run the shards again",
            job.paths, prepared.layer.paths, shards.layer.paths
        )));
    }
    reporter.start("merge", prepared.features.len(), &scenario_names(&job), &job.out);
    let mut output = Output::create(&job, &prepared, &folder, reporter)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(job.threads)
        .build()
        .map_err(|e| runout::error::fatal(format!("cannot start {} worker threads: {e}", job.threads)))?;
    pool.install(|| -> Result<(), FatalError> {
        for chunk in prepared.features.chunks(runout::app::engine::CHUNK) {
            let mut outcomes = Vec::with_capacity(chunk.len());
            for f in chunk {
                match shards.next_outcome()? {
                    Some(r) if r.index == f.index && r.id == f.id => outcomes.push(r),
                    found => {
                        return Err(runout::error::fatal(format!(
                            "the shards lack {} (feature {}){}: run every shard of the job again",
                            runout::io::input::paths::label(&f.id, &f.name),
                            f.index,
                            found.map_or(String::new(), |r| format!(", and give {} in its place", r.label()))
                        )))
                    }
                }
            }
            output.write_chunk(outcomes, reporter)?;
            reporter.paths_done(chunk.len());
        }
        reporter.finish_paths();
        Ok(())
    })?;
    if let Some(extra) = shards.next_outcome()? {
        return Err(runout::error::fatal(format!(
            "the shards hold {} beyond the paths of {}: run every shard of the job again",
            extra.label(),
            job.paths
        )));
    }
    let mut inputs = job_inputs(&job);
    inputs.extend(dirs.iter().map(|d| d.display().to_string()));
    let done = output.finish(folder, Manifest::new(settings_json(&settings), inputs, 0))?;
    reporter.end(done.code, done.tally_json(), &job.out);
    println!(
        "{}; merged {} shards into {} in {:.2} s",
        done.counts,
        dirs.len(),
        job.out.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(done.code)
}

/// A run's outputs as its paths come, and the tally of their results.
struct Output<'a> {
    writer: RunWriter<'a>,
    tally: Tally,
    ds: f64,
    model: &'a str,
    writing: f64,
}

/// What a finished run tells its caller.
struct Done {
    code: u8,
    /// "N paths (...), M of K scenarios complete; profile step ..., model ..."
    counts: String,
    writing: f64,
    tally: Tally,
}

impl<'a> Output<'a> {
    fn create(
        job: &'a Job,
        prepared: &'a runout::app::engine::Prepared,
        folder: &RunFolder,
        reporter: &Reporter,
    ) -> Result<Output<'a>, FatalError> {
        for w in &prepared.warnings {
            reporter.warning(w);
        }
        let summary = job.summary(prepared.ds);
        let start = RunStart {
            crs_wkt: prepared.dem.crs_wkt.clone(),
            dem_path: &prepared.dem.path,
            ids: prepared.features.iter().map(|f| f.id.as_str()).collect(),
            tiles: prepared.dem.tiles.clone(),
            polygons: job.outputs.zone_width.is_some()
                || prepared.features.iter().any(|f| f.attributes.as_ref().is_ok_and(|a| a.width.is_some())),
        };
        let writer = RunWriter::create(&job.outputs, &job.science.zones, &summary, start, folder.path(), folder.out())
            .map_err(FatalError::Output)?;
        Ok(Output { writer, tally: Tally::default(), ds: prepared.ds, model: job.science.model.name(), writing: 0.0 })
    }

    /// Says what went wrong with the chunk's paths and writes them.
    fn write_chunk(
        &mut self,
        chunk: Vec<runout::app::engine::PathOutcome>,
        reporter: &Reporter,
    ) -> Result<(), FatalError> {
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
        let written = self.writer.write_chunk(&chunk).map_err(FatalError::Output);
        self.writing += t.elapsed().as_secs_f64();
        written
    }

    /// Closes the files and puts the run in place, its manifest with the
    /// exit code.
    fn finish(self, folder: RunFolder, mut manifest: Manifest) -> Result<Done, FatalError> {
        let t = std::time::Instant::now();
        self.writer.finish().map_err(FatalError::Output)?;
        let writing = self.writing + t.elapsed().as_secs_f64();
        let tally = self.tally;
        let code = if tally.complete() { EXIT_COMPLETE } else { EXIT_PARTIAL };
        manifest.exit_code = code as i32;
        folder.commit(manifest)?;
        let counts = format!(
            "{} paths ({} ok, {} failed), {} of {} scenarios complete; profile step {} m, model {}",
            tally.paths,
            tally.paths - tally.failed_paths,
            tally.failed_paths,
            tally.scenarios - tally.failed_scenarios,
            tally.scenarios,
            self.ds,
            self.model,
        );
        Ok(Done { code, counts, writing, tally })
    }
}

impl Done {
    /// The counts of `--progress json`'s end event.
    fn tally_json(&self) -> serde_json::Value {
        let t = &self.tally;
        serde_json::json!({
            "paths": t.paths, "paths_ok": t.paths - t.failed_paths, "paths_failed": t.failed_paths,
            "scenarios": t.scenarios, "scenarios_complete": t.scenarios - t.failed_scenarios,
        })
    }
}

/// The DEM, paths and split points a job reads, for the manifest.
fn job_inputs(job: &Job) -> Vec<String> {
    let mut inputs = vec![job.dem.clone(), job.paths.clone()];
    inputs.extend(job.split_points.clone());
    inputs
}

/// The run's scenarios by name, for the start event.
fn scenario_names(job: &Job) -> Vec<String> {
    job.outputs.levels.iter().map(|l| l.label()).collect()
}

fn fit(settings: runout::app::fit::FitSettings, reporter: &Reporter) -> Result<u8, FatalError> {
    let folder = RunFolder::begin(&settings.out)?;
    let report = runout::app::fit::fit(&settings, reporter)?;
    for w in &report.warnings {
        reporter.warning(w);
    }
    for l in &report.left_out {
        reporter.say("left out", l);
    }
    runout::app::fit::write(&report, folder.path(), folder.out()).map_err(FatalError::Output)?;
    let code = if report.left_out.is_empty() { EXIT_COMPLETE } else { EXIT_PARTIAL };
    let mut inputs = vec![settings.dem.clone(), settings.paths.clone(), settings.runouts.clone()];
    inputs.extend(settings.split_points.clone());
    folder.commit(Manifest::new(settings_json(&settings), inputs, code as i32))?;
    let f = &report.fit;
    reporter.end(
        code,
        serde_json::json!({"paths": f.gumbel.n + report.left_out.len(), "paths_fitted": f.gumbel.n, "paths_left_out": report.left_out.len()}),
        &settings.out,
    );
    println!(
        "fitted {} paths: Gumbel u = {:.4}, b = {:.4}, r = {:.4} (least squares, Weibull positions); maximum likelihood u = {}, b = {}",
        f.gumbel.n,
        f.gumbel.u,
        f.gumbel.b,
        f.gumbel.r,
        f.gumbel_mle.map_or("-".into(), |g| format!("{:.4}", g.u)),
        f.gumbel_mle.map_or("-".into(), |g| format!("{:.4}", g.b)),
    );
    if let Some(g) = f.goodness_of_fit {
        println!(
            "goodness of fit: Kolmogorov-Smirnov D = {:.4} (p ~ {:.3}), Anderson-Darling A2 = {:.4}",
            g.ks_d, g.ks_p, g.anderson_darling
        );
    }
    let r = &f.regression;
    println!(
        "regression: alpha = {:.4} beta{} {:+.4}, SD = {:.3} deg, R = {:.4}; wrote fit.json, fit_paths.csv, fit_gumbel.svg to {}",
        r.k1,
        if r.with_zpp { format!(" {:+.1} z''", r.k2) } else { String::new() },
        r.k4,
        r.sd,
        r.r,
        settings.out.display()
    );
    Ok(code)
}
