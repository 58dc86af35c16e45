//! The `runout` command line: parses the arguments and calls the library's
//! function for the command. Everything else is in the library (`runout::app`).

use clap::{Parser, Subcommand};
use runout::app::commands::{
    AtlasArgs, DefaultsArgs, DistArgs, FitArgs, LayersArgs, MergeArgs, QgisPluginArgs, RangesArgs, RunArgs,
};
use runout::app::exit;
use runout::app::progress::{ProgressMode, Reporter};
use std::process::ExitCode;

/// mimalloc for the Rust side's allocations: rows made on the workers and
/// freed by the writers (Cargo.toml and docs/performance.md say why).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Snow-avalanche run-out mapping from a DEM and path centrelines
/// (McClung 1990): beta points, extreme run-out for chosen probabilities,
/// map-ready run-out lines and points.
#[derive(Parser)]
#[command(name = "runout", version, about, long_about = None)]
struct Cli {
    /// Cancel the run when standard input closes, as Ctrl+C does (its
    /// partial output removed, exit 1): for a program that starts runout
    /// and cannot send it a signal, as the QGIS plugin on Windows.
    #[arg(long, global = true)]
    cancel_on_stdin_close: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Run(RunArgs),
    Ranges(RangesArgs),
    Layers(LayersArgs),
    Defaults(DefaultsArgs),
    Fit(FitArgs),
    QgisPlugin(QgisPluginArgs),
    Dist(DistArgs),
    Merge(MergeArgs),
    Atlas(AtlasArgs),
}

fn main() -> ExitCode {
    let data_warning = runout::io::gdal_env::init();
    let version: &'static str =
        Box::leak(format!("{} ({})", env!("CARGO_PKG_VERSION"), runout::io::gdal_env::versions()).into_boxed_str());
    let parsed = <Cli as clap::CommandFactory>::command()
        .version(version)
        .try_get_matches()
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::from(exit::COMPLETE);
        }
        Err(e) => {
            // clap's usage errors exit 2, which here means "partly failed":
            // they are fatal errors (1). A program that asked for JSON
            // lines gets them as its error and end events.
            if runout::app::progress::json_asked(std::env::args()) {
                Reporter::new(ProgressMode::Json)
                    .fatal(e.render().to_string().trim().trim_start_matches("error: "), exit::FATAL);
            } else {
                let _ = e.print();
            }
            return ExitCode::from(exit::FATAL);
        }
    };
    let mode = match &cli.command {
        Command::Run(a) => a.progress,
        Command::Fit(a) => a.progress,
        Command::Merge(a) => a.progress,
        _ => ProgressMode::Off,
    };
    let reporter = Reporter::new(mode);
    reporter.route_gdal_messages();
    if let Some(w) = data_warning {
        reporter.say("warning", &w);
    }
    runout::io::output::folder::remove_partial_on_signal(reporter.is_json());
    if cli.cancel_on_stdin_close {
        runout::io::output::folder::cancel_when_stdin_closes(reporter.is_json());
    }
    let result = match cli.command {
        Command::Run(a) => runout::app::run::run(a.job, *a.settings, &reporter),
        Command::Fit(a) => runout::app::fit::command(a.job, *a.settings, &reporter),
        Command::Merge(a) => runout::app::merge::merge(a.dirs, a.out, a.threads, &reporter),
        Command::Ranges(a) => runout::app::commands::ranges(a),
        Command::Layers(a) => runout::app::commands::layers(a),
        Command::Defaults(a) => runout::app::commands::defaults(a),
        Command::Dist(a) => runout::app::commands::dist(a),
        Command::QgisPlugin(a) => runout::app::commands::qgis_plugin(a),
        Command::Atlas(a) => runout::app::commands::atlas(a),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(_) if runout::io::output::folder::interrupted() => runout::io::output::folder::await_the_signal_handler(),
        Err(e) => {
            reporter.fatal(&e.to_string(), exit::FATAL);
            ExitCode::from(exit::FATAL)
        }
    }
}
