//! The `runout` command line: a thin shell over the library.

use clap::{Parser, Subcommand};
use runout::input::FatalError;
use runout::job::{Job, Settings};
use std::io::IsTerminal;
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
    /// Exit code: 0 when every path succeeded, 2 when some failed (see
    /// paths.csv and stderr), 1 on a fatal error.
    Run {
        /// Job file (runout.toml).
        job: Option<PathBuf>,
        #[command(flatten)]
        settings: Box<Settings>,
    },
    /// Lists the Gumbel range presets and the alpha-beta regression sets,
    /// with their coefficients and sources.
    Ranges,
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
    /// 1 on a fatal error.
    Fit {
        #[command(flatten)]
        settings: runout::fit::FitSettings,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Ranges => {
            print!("{}", runout::ranges::describe());
            ExitCode::SUCCESS
        }
        Command::Run { job, settings } => match run(job, *settings) {
            Ok(code) => code,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        },
        Command::Fit { settings } => match fit(settings) {
            Ok(code) => code,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(1)
            }
        },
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
            FatalError(format!(
                "no job given and the sample job {} is not here: give a JOB file or --dem and --paths",
                rel.display()
            ))
        })
}

/// A progress bar on a terminal, never in CI logs.
fn show_progress() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("CI").is_none()
}

fn run(job_file: Option<PathBuf>, flags: Settings) -> Result<ExitCode, FatalError> {
    let job_file = match job_file {
        Some(j) => Some(j),
        None if !flags.has_inputs() => {
            let sample = sample_job()?;
            eprintln!("no job given: running the sample job {}", sample.display());
            Some(sample)
        }
        None => None,
    };
    let settings = match &job_file {
        Some(path) => flags.over(Settings::from_job_file(path)?),
        None => flags,
    };
    let job = Job::from_settings(settings)?;
    let started = std::time::Instant::now();
    let report = runout::pipeline::compute(&job, show_progress())?;
    let computed = started.elapsed().as_secs_f64();
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    for r in &report.results {
        if r.reversed {
            eprintln!("note: {} was drawn uphill and has been turned round", r.label());
        }
        for e in &r.errors {
            eprintln!("error: {}: {e}", r.label());
        }
    }
    let written = runout::output::write_run(&report, &job).map_err(FatalError)?;
    let failed = report.failed_paths();
    println!(
        "{} paths ({} ok, {failed} with errors), profile step {} m, model {}; wrote {} files to {} (computed in {computed:.2} s, written in {:.2} s)",
        report.results.len(),
        report.results.len() - failed,
        report.ds,
        job.model.name(),
        written.len(),
        job.out.display(),
        started.elapsed().as_secs_f64() - computed
    );
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(2) })
}

fn fit(settings: runout::fit::FitSettings) -> Result<ExitCode, FatalError> {
    let report = runout::fit::fit(&settings, show_progress())?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    for l in &report.left_out {
        eprintln!("left out: {l}");
    }
    runout::fit::write(&report, &settings.out).map_err(FatalError)?;
    let f = &report.fit;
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
    Ok(if report.left_out.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(2) })
}
