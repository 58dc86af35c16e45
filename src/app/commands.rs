//! Each command's arguments (with its `--help`), and the small commands
//! that need no engine: `ranges`, `layers`, `dist` and `qgis-plugin`.

use crate::app::error::FatalError;
use crate::app::exit;
use crate::app::progress::ProgressMode;
use clap::Args;
use std::path::PathBuf;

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
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Job file (runout.toml).
    pub job: Option<PathBuf>,
    /// How the run shows its progress: a bar on a terminal (auto), JSON lines on stderr for a program (json: start, progress, warning, note, path_error, error, end), or worded lines only (off).
    #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
    pub progress: ProgressMode,
    #[command(flatten)]
    pub settings: Box<crate::app::settings::Settings>,
}

/// Calibrates a mountain range from observed extreme run-outs.
///
/// Fits the Gumbel run-out-ratio distribution (u, b) by least squares
/// through Weibull plotting positions, with the maximum-likelihood fit
/// and goodness of fit for comparison, and the alpha-beta regression.
///
/// Writes fit.json (use it with `runout run --fit fit.json`),
/// fit_paths.csv and fit_gumbel.svg. Paths whose observed run-out lies
/// above their beta point or off the path are reported and left out; a
/// fit needs at least 5 paths. The inputs, profile and beta settings are
/// those of `runout run`, from flags or a run's job file. Exit code: 0; 2
/// when some were left out, or the alpha-beta regression is unusable
/// (fit.json keeps the Gumbel range and says why); 1 on a fatal error or a
/// degenerate range.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// A run's job file (runout.toml): its inputs, profile step, beta
    /// point and output folder, under the flags.
    pub job: Option<PathBuf>,
    /// As for `run`: auto, bar, json or off.
    #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
    pub progress: ProgressMode,
    #[command(flatten)]
    pub settings: Box<crate::app::fit::FitSettings>,
}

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
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' output folders.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output directory of the merged run.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Worker threads for the writers; 0 means one per core; 1 writes runout.gpkg on the one worker too, not on a thread of its own. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// As for `run`: auto, bar, json or off.
    #[arg(long, value_enum, default_value_t = ProgressMode::Auto, value_name = "HOW")]
    pub progress: ProgressMode,
}

/// Exports a finished run's atlas (runout.qgs's print layout: an
/// overview, then one page per path) to one PDF, through QGIS's own
/// command-line tool `qgis_process`, with no QGIS window: for map
/// production without a person. Needs QGIS 3.22 or later installed.
#[derive(Debug, Args)]
pub struct AtlasArgs {
    /// The run's output folder (the --out of `runout run`).
    #[arg(value_name = "DIR")]
    pub run: PathBuf,
    /// The PDF to write (outside the run folder; replaced if it exists).
    #[arg(long, value_name = "FILE")]
    pub pdf: PathBuf,
    /// QGIS's qgis_process, where it is not found on the PATH or where
    /// QGIS installs it.
    #[arg(long, value_name = "PATH")]
    pub qgis_process: Option<PathBuf>,
    /// Seconds QGIS may take over the whole export before it is stopped
    /// (a layer on a server that never answers); each of QGIS's network
    /// requests gets 30 s. From 10 to 86 400.
    #[arg(long, value_name = "SECONDS", default_value_t = crate::app::atlas::TIMEOUT_S)]
    pub timeout: u64,
}

/// `runout atlas`.
pub fn atlas(args: AtlasArgs) -> Result<u8, FatalError> {
    crate::app::atlas::export(&args.run, &args.pdf, args.qgis_process.as_deref(), args.timeout)
}

/// Lists the Gumbel range presets and the alpha-beta regression sets,
/// with their coefficients and sources.
#[derive(Debug, Args)]
pub struct RangesArgs {
    /// As JSON: one object per preset or set, with its --model (and --range).
    #[arg(long)]
    pub json: bool,
}

/// Lists the defaults of `runout run` and `runout fit`: each flag's value
/// where it is not given, as the help and the job file write it.
#[derive(Debug, Args)]
pub struct DefaultsArgs {
    /// As JSON: one object per default (key, flag, command, value, text, unit, rule).
    #[arg(long)]
    pub json: bool,
}

/// `runout defaults`.
pub fn defaults(args: DefaultsArgs) -> Result<u8, FatalError> {
    if args.json {
        println!("{}", crate::app::defaults::json());
    } else {
        print!("{}", crate::app::defaults::text());
    }
    Ok(exit::COMPLETE)
}

/// Lists the map layers a run can write: name, title, geometry, group and
/// style, as the GeoPackage, the project and the QGIS plugin name them.
#[derive(Debug, Args)]
pub struct LayersArgs {
    /// As JSON: one object per layer.
    #[arg(long)]
    pub json: bool,
}

/// Writes the QGIS plugin (a Processing provider that runs this binary)
/// as runout_processing.zip into DIR, for QGIS's Plugins > Manage and
/// Install Plugins > Install from ZIP.
#[derive(Debug, Args)]
pub struct QgisPluginArgs {
    /// Folder to write runout_processing.zip into.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Pack this runout executable and its data folder into the zip
    /// (bundled build only), as runout_processing-PLATFORM.zip: the
    /// plugin then runs it with nothing else installed.
    #[arg(long, conflicts_with = "local")]
    pub with_binary: bool,
    /// A zip to install from ZIP on one's own machines, also while
    /// Cargo.toml's addresses (homepage, repository, the author's email)
    /// are not yet the project's: not the official repository's form.
    #[arg(long)]
    pub local: bool,
}

/// Writes a folder that runs anywhere on this platform with nothing
/// else installed: the executable and its data (share/proj, share/gdal).
/// Bundled build only (`cargo build --release --features bundled`).
#[derive(Debug, Args)]
pub struct DistArgs {
    /// Folder to write into (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// `folder`: the executable with its data beside it, to copy anywhere;
    /// `wheel-data`: only the data, as a Python wheel's `data/` folder
    /// (`data/share/runout/`), for `bash .ci/wheel`.
    #[arg(long, value_enum, default_value_t = Layout::Folder)]
    pub layout: Layout,
}

/// `runout dist --layout`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Layout {
    Folder,
    WheelData,
}

/// `runout ranges`.
pub fn ranges(args: RangesArgs) -> Result<u8, FatalError> {
    if args.json {
        println!("{}", crate::app::ranges_listing::json());
    } else {
        print!("{}", crate::app::ranges_listing::text());
    }
    Ok(exit::COMPLETE)
}

/// `runout dist`.
pub fn dist(args: DistArgs) -> Result<u8, FatalError> {
    use crate::io::gdal_env::DistLayout;
    let layout = match args.layout {
        Layout::Folder => DistLayout::Folder,
        Layout::WheelData => DistLayout::WheelData,
    };
    let wrote = crate::io::gdal_env::write_dist(&args.out, layout).map_err(FatalError::Package)?;
    match layout {
        DistLayout::Folder => println!(
            "wrote {} and its data folder: copy the folder {} anywhere and run it from there",
            wrote.display(),
            args.out.display()
        ),
        DistLayout::WheelData => println!(
            "wrote {}: a wheel's data, installed as PREFIX/share/runout beside the wheel's PREFIX/bin/runout",
            wrote.display()
        ),
    }
    Ok(exit::COMPLETE)
}

/// `runout qgis-plugin`.
pub fn qgis_plugin(args: QgisPluginArgs) -> Result<u8, FatalError> {
    use crate::app::qgis_plugin::Form;
    let form = match (args.with_binary, args.local) {
        (true, _) => Form::WithBinary,
        (false, true) => Form::Local,
        (false, false) => Form::Repository,
    };
    let path = crate::app::qgis_plugin::write_zip(&args.out, form).map_err(FatalError::Package)?;
    let which = match form {
        Form::Repository => "the official plugin repository's form (pure Python; runout installed apart)",
        Form::Local => "pure Python, to install from ZIP (not the repository's form: its metadata's addresses are Cargo.toml's as they are)",
        Form::WithBinary => "with this runout inside, to install from ZIP where nothing else may be installed (not the repository's form, which refuses binaries)",
    };
    println!(
        "wrote {} ({which}): in QGIS, Plugins > Manage and Install Plugins > Install from ZIP; the algorithms are in the Processing Toolbox under runout",
        path.display()
    );
    Ok(exit::COMPLETE)
}

/// `runout layers`.
pub fn layers(args: LayersArgs) -> Result<u8, FatalError> {
    if args.json {
        println!("{}", crate::io::output::layer::describe_json());
    } else {
        print!("{}", crate::io::output::layer::describe());
    }
    Ok(exit::COMPLETE)
}
