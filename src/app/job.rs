//! A run's settings checked, their defaults in place and the model built:
//! the plan that every stage reads and none recomputes. The profile step,
//! which needs the DEM's cell size, is fixed once when the inputs are
//! opened (`engine::prepare`).

use crate::app::checks::{bounded, breaks, check_mu0, check_n, non_negative, positive};
use crate::app::defaults;
use crate::app::error::{fatal, FatalError};
use crate::app::inputs::Inputs;
use crate::app::settings::{ModelName, Settings, ZoneBound};
use crate::io::output::options::{OutputKind, OutputOptions, PlotFormat, VectorFormat};
use crate::io::output::table::RunColumns;
use crate::science::analysis::{Bound, Config, RunoutModel, SpeedConfig, ZoneConfig};
use crate::science::ranges;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::regression::Regression;
use crate::science::runout::Level;
use crate::science::zones::{self, Classes};
use clap::ValueEnum;

/// A run's settings checked and with their defaults in place.
#[derive(Debug, Clone)]
pub struct Job {
    /// The inputs, the profile step asked for, the beta point, the output
    /// folder and the threads (shared with `runout fit`).
    pub inputs: Inputs,
    /// Beta point, run-out model, speeds and zones.
    pub science: Config,
    pub extend_runout: f64,
    /// Worker threads; 0: one per core.
    pub threads: usize,
    /// The most of the DEM held at once (MB).
    pub cache_mb: usize,
    /// Only this shard of the paths.
    pub shard: Option<crate::outcome::shard::Shard>,
    pub outputs: OutputOptions,
    /// --ranges and its layer: a range per region.
    pub ranges: Option<(String, Option<String>)>,
    /// The run names its range (--range, --fit, --u and --b, or a
    /// regression): paths in no region take it; else they are errors.
    pub names_range: bool,
    /// The run's own range in words, with a fit file's N and r: the model
    /// of each path that takes it.
    pub range_words: String,
    /// What the plan leaves out that the user did not ask to leave out, in
    /// words: said as warnings when the run starts.
    pub notes: Vec<String>,
}

impl Job {
    pub fn from_settings(s: Settings) -> Result<Job, FatalError> {
        let inputs = Inputs::from_settings(s.inputs.clone(), "run")?;
        let sheet = sheet(&s)?;
        let d_air = d_air(&s)?;
        let model = model(&s)?;
        let rho = bounded("rho", s.rho.unwrap_or(zones::SNOW_DENSITY_KG_M3), 1000.0, "kg/m3")?;
        let speed_breaks = breaks("speed-breaks", s.speed_breaks.unwrap_or_else(|| zones::SPEED_BREAKS_MS.to_vec()))?;
        let pressure_breaks =
            breaks("pressure-breaks", s.pressure_breaks.unwrap_or_else(|| zones::PRESSURE_BREAKS_KPA.to_vec()))?;
        let zone_bound = s.zone_bound.unwrap_or(ZoneBound::NoDrag);
        let mu0 = s.mu0.map(check_mu0).transpose()?;
        let science = Config {
            beta: inputs.beta,
            model,
            speed: SpeedConfig {
                mu0,
                n: s.n.map(check_n).transpose()?,
                d_air,
                centripetal: s.centripetal.unwrap_or(false),
            },
            zones: ZoneConfig {
                speed: Classes::speed(&speed_breaks),
                pressure: Classes::pressure(&pressure_breaks, rho),
                rho,
                bound: match zone_bound {
                    ZoneBound::NoDrag => Bound::Design,
                    ZoneBound::MaxDrag => Bound::Drag,
                },
            },
            rise_tolerance_m: rise_tolerance(s.rise_tolerance)?,
        };
        let extend_runout = s.extend_runout.unwrap_or(defaults::EXTEND_RUNOUT_M);
        if !(0.0..=100_000.0).contains(&extend_runout) {
            return Err(fatal(format!("--extend-runout must lie between 0 and 100 000 m, not {extend_runout}")));
        }
        let has_split_points = inputs.split_points.is_some();
        let names_range = s.range.is_some()
            || s.fit.is_some()
            || s.u.is_some()
            || s.b.is_some()
            || s.model.is_some_and(|m| m != ModelName::Gumbel);
        let threads = crate::app::checks::threads(s.threads)?;
        let range_words = match &s.fit {
            Some(path) => with_fit_note(science.model.describe(), path, &science.model)?,
            None => science.model.describe(),
        };
        let vector_formats = vector_formats(s.vector_format.clone(), &s.outputs, s.project)?;
        let project = s.project.unwrap_or(true) && wanted(&s.outputs, OutputKind::Project);
        let mut notes = Vec::new();
        if project && !vector_formats.contains(&VectorFormat::Gpkg) {
            notes.push("no QGIS project (runout.qgs) is written: it reads runout.gpkg, which --vector-format leaves out; add gpkg to it for the project, or give --project false to say so".to_string());
        }
        Ok(Job {
            notes,
            range_words: range_words.clone(),
            ranges: s.ranges.as_ref().map(|p| (p.to_string_lossy().into_owned(), s.ranges_layer.clone())),
            names_range,
            inputs,
            extend_runout,
            threads,
            cache_mb: crate::app::checks::cache_mb(s.cache_mb)?,
            shard: s.shard.as_deref().map(str::parse).transpose().map_err(fatal)?,
            outputs: OutputOptions {
                model: science.model.name().to_string(),
                model_words: range_words,
                line_width: bounded("line-width", s.line_width.unwrap_or(defaults::LINE_WIDTH_M), 10_000.0, "m")?,
                zone_width: s.zone_width.map(|w| bounded("zone-width", w, 10_000.0, "m")).transpose()?,
                plots: s.plots.unwrap_or(true) && wanted(&s.outputs, OutputKind::Plots),
                plot_formats: plot_formats(s.plot_format)?,
                map_scenario: map_scenario(s.map_scenario.as_deref(), &science.model.levels())?,
                levels: science.model.levels(),
                project: project && vector_formats.contains(&VectorFormat::Gpkg),
                outputs: s.outputs.clone().unwrap_or_else(|| OutputKind::value_variants().to_vec()),
                vector_formats,
                columns: Some(RunColumns {
                    regression: matches!(science.model, RunoutModel::Regression { .. }),
                    split_points: has_split_points,
                    band: has_band(&science.model),
                }),
                one_thread: crate::app::checks::busy_threads(threads) == 1,
                map_scales: map_scales(s.map_scales.clone())?,
                extension: extend_runout > 0.0,
                sheet,
            },
            science,
        })
    }
}

/// --rise-tolerance: 0 m (any rise beyond the beta point is outside the
/// model) up to 1 000 m.
fn rise_tolerance(v: Option<f64>) -> Result<f64, FatalError> {
    let v = non_negative("rise-tolerance", v.unwrap_or(crate::science::runout::RISE_TOLERANCE_M))?;
    if v > 1000.0 {
        return Err(fatal(format!(
            "--rise-tolerance {} m has no sense: a run-out that far up the far side of a valley is outside any range's model; at most 1000 m",
            crate::science::numbers::shown(v)
        )));
    }
    Ok(v)
}

/// The map sheet's texts, trimmed and of a length a page can print.
fn sheet(s: &Settings) -> Result<crate::io::output::options::MapSheet, FatalError> {
    let text = |key: &str, v: &Option<String>, most: usize| -> Result<String, FatalError> {
        let t = v.as_deref().unwrap_or("").trim().to_string();
        if t.chars().count() > most {
            return Err(fatal(format!(
                "--map-{key} (job file: [map] {}) is {} characters: a page prints at most {most}",
                key.replace('-', "_"),
                t.chars().count()
            )));
        }
        if t.chars().any(|c| c.is_control() && c != '\n') {
            return Err(fatal(format!("--map-{key}: control characters cannot be printed: give plain text")));
        }
        Ok(t)
    };
    Ok(crate::io::output::options::MapSheet {
        title: text("title", &s.map_title, 120)?,
        project: text("project", &s.map_project, 120)?,
        client: text("client", &s.map_client, 120)?,
        author: text("author", &s.map_author, 80)?,
        checked_by: text("checked-by", &s.map_checked_by, 80)?,
        disclaimer: text("disclaimer", &s.map_disclaimer, 600)?,
    })
}

/// --map-scales: at least one, each from 1:100 to 1:10 000 000, ascending.
fn map_scales(scales: Option<Vec<u32>>) -> Result<Vec<u32>, FatalError> {
    let mut v = scales.unwrap_or_else(|| crate::io::output::pages::STANDARD_SCALES.to_vec());
    if v.is_empty() {
        return Err(fatal("--map-scales needs at least one scale, e.g. 5000,10000,25000"));
    }
    if let Some(bad) = v.iter().find(|s| !(100..=10_000_000).contains(*s)) {
        return Err(fatal(format!(
            "--map-scales {bad}: a map scale 1:N needs N from 100 to 10 000 000 (e.g. 5000 for 1:5 000)"
        )));
    }
    v.sort_unstable();
    v.dedup();
    Ok(v)
}

/// Is `kind` among the outputs asked for (all, where none are named)?
fn wanted(outputs: &Option<Vec<OutputKind>>, kind: OutputKind) -> bool {
    outputs.as_ref().is_none_or(|o| o.contains(&kind))
}

/// The vector formats, checked: the project reads runout.gpkg.
fn vector_formats(
    formats: Option<Vec<VectorFormat>>,
    outputs: &Option<Vec<OutputKind>>,
    project: Option<bool>,
) -> Result<Vec<VectorFormat>, FatalError> {
    let mut f = formats.unwrap_or_else(|| vec![VectorFormat::Gpkg, VectorFormat::Geojson]);
    f.sort_by_key(|v| *v as u8);
    f.dedup();
    let explicit_project = outputs.as_ref().is_some_and(|o| o.contains(&OutputKind::Project)) || project == Some(true);
    if !f.contains(&VectorFormat::Gpkg) && explicit_project {
        return Err(fatal("the project (runout.qgs) reads runout.gpkg: add gpkg to --vector-format, or leave project out of --outputs"));
    }
    Ok(f)
}

/// A fitted Gumbel range with its bootstrap: run-outs have an interval.
pub fn has_band(model: &RunoutModel) -> bool {
    matches!(model, RunoutModel::Gumbel { resampled, .. } if !resampled.is_empty())
}

fn plot_formats(formats: Option<Vec<PlotFormat>>) -> Result<Vec<PlotFormat>, FatalError> {
    let mut f = formats.unwrap_or_else(|| vec![PlotFormat::Svg]);
    if f.is_empty() {
        return Err(fatal("--plot-format needs at least one of svg, png (or give --plots false)"));
    }
    f.sort_by_key(|p| *p as u8);
    f.dedup();
    Ok(f)
}

impl Job {
    /// The run's settings in effect, for the run report: (name, value).
    pub fn summary(&self, ds: f64) -> Vec<(String, String)> {
        let c = &self.science;
        let o = &self.outputs;
        let list = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ");
        let model = o.model_words.clone();
        let table_i = |v: Option<f64>, what: &str| v.map_or(format!("Table I ({what})"), |v| v.to_string());
        let mut out = vec![
            ("DEM".into(), self.inputs.dem.clone()),
            ("paths".into(), self.inputs.paths.clone()),
            ("split points".into(), self.inputs.split_points.clone().unwrap_or_else(|| "none".into())),
            ("beta lines".into(), self.inputs.beta_lines.clone().unwrap_or_else(|| "none".into())),
            ("profile step".into(), format!("{ds} m")),
            ("beta point".into(), format!("slope first below {} degrees for {} m", c.beta.angle_deg, c.beta.min_run_m)),
            ("run-out model".into(), model),
            ("scenarios".into(), o.levels.iter().map(|l| l.label()).collect::<Vec<_>>().join(", ")),
            ("mu0".into(), table_i(c.speed.mu0, "0.2")),
            ("n".into(), table_i(c.speed.n, "by beta")),
            ("D_air of the maximum-drag bound".into(), format!("{:.3e} 1/m", c.speed.d_air)),
            ("flow density".into(), format!("{} kg/m3", c.zones.rho)),
            ("speed zone breaks".into(), format!("{} m/s", list(&c.zones.speed.breaks))),
            ("pressure zone breaks".into(), format!("{} kPa", list(&c.zones.pressure.breaks))),
            ("zones map".into(), format!("the {} bound", c.zones.bound.name())),
            ("zone layers show".into(), o.map_scenario.label()),
        ];
        if self.extend_runout > 0.0 {
            out.push(("path extension".into(), format!("{} m", self.extend_runout)));
        }
        out
    }
}

/// The scenario named by --map-scenario among the run's, else the most
/// extreme of them.
fn map_scenario(name: Option<&str>, levels: &[Level]) -> Result<Level, FatalError> {
    let most = crate::science::runout::most_extreme(levels).ok_or_else(|| fatal("the model asks for no scenario"))?;
    let Some(name) = name else { return Ok(most) };
    let bare = name.trim().trim_start_matches("p=").trim_end_matches("SD").trim();
    let found = levels.iter().copied().find(|l| match (l, bare.parse::<f64>()) {
        (Level::P(p), Ok(v)) => (p - v).abs() < 1e-12,
        (Level::Sd(j), Ok(v)) => *j as f64 == v,
        _ => false,
    });
    found.ok_or_else(|| {
        let names: Vec<String> = levels.iter().map(|l| l.label()).collect();
        fatal(format!("--map-scenario {name} is not one of this run's scenarios: {}", names.join(", ")))
    })
}

/// The run-out model: a Gumbel range (a preset, a fit file, or u and b) or
/// a regression set.
fn model(s: &Settings) -> Result<RunoutModel, FatalError> {
    Ok(match s.model.unwrap_or(ModelName::Gumbel) {
        ModelName::Gumbel => {
            let probabilities =
                s.p.clone().unwrap_or_else(|| crate::science::runout::gumbel::DEFAULT_PROBABILITIES.to_vec());
            if probabilities.is_empty() {
                return Err(fatal("--p needs at least one probability"));
            }
            if let Some(bad) = probabilities.iter().find(|p| !(**p > 0.0 && **p < 1.0)) {
                return Err(fatal(format!(
                    "--p: probability {} must lie strictly between 0 and 1",
                    crate::app::checks::shown(*bad)
                )));
            }
            if let Some(p) =
                probabilities.iter().enumerate().find(|(i, p)| probabilities[..*i].contains(p)).map(|x| x.1)
            {
                return Err(fatal(format!("--p: probability {p} is given twice: each scenario once")));
            }
            let (name, distribution, resampled) = match (&s.fit, s.u, s.b, &s.range) {
                (Some(path), None, None, None) => fitted_gumbel(path)?,
                (Some(_), _, _, _) => {
                    return Err(fatal("--fit gives the Gumbel range: give no --range, --u or --b with it"))
                }
                (None, _, _, _) => {
                    let (name, distribution) = gumbel_parameters(s.range.as_deref(), s.u, s.b)?;
                    (name, distribution, Vec::new())
                }
            };
            gumbel_model(name, distribution, probabilities, resampled)?
        }
        ModelName::FittedRegression => {
            let path = s.fit.as_deref().ok_or_else(|| {
                fatal(format!("--model {} needs --fit FILE, a fit.json from `runout fit`", ranges::FITTED_REGRESSION))
            })?;
            RunoutModel::Regression { name: ranges::FITTED_REGRESSION.into(), coefficients: fitted_regression(path)? }
        }
        ModelName::Regression(set) => {
            RunoutModel::Regression { name: set.name.to_string(), coefficients: set.coefficients }
        }
    })
}

/// The Gumbel range of a fit file, with its bootstrap's fits (none where
/// it was not bootstrapped).
pub fn fitted_gumbel(path: &std::path::Path) -> Result<(String, Gumbel, Vec<Gumbel>), FatalError> {
    let file = crate::io::fit_file::FitFile::read(path)?;
    let resampled = file.gumbel_bootstrap.as_ref().map_or_else(Vec::new, |b| b.resampled.clone());
    Ok((ranges::FITTED_RANGE.to_string(), file.gumbel_distribution(), resampled))
}

/// A fitted model's words with where the fit comes from: the fit file, its
/// number of paths and its correlation (the Gumbel fit's, or the
/// regression's for a regression run).
pub fn with_fit_note(words: String, path: &std::path::Path, model: &RunoutModel) -> Result<String, FatalError> {
    let file = crate::io::fit_file::FitFile::read(path)?;
    let (n, r) = match model {
        RunoutModel::Gumbel { .. } => (file.gumbel.n, file.gumbel.r),
        RunoutModel::Regression { .. } => (file.regression.n, file.regression.r),
    };
    Ok(format!("{words}; fitted to {} (r = {:.3}) in {}", crate::science::numbers::count(n, "path"), r, path.display()))
}

/// The alpha-beta regression of a fit file, where it is usable.
pub fn fitted_regression(path: &std::path::Path) -> Result<Regression, FatalError> {
    let file = crate::io::fit_file::FitFile::read(path)?;
    let r = file.usable_regression().map_err(|why| {
        crate::io::input::bad_input(crate::io::input::Input::FitFile, &path.display().to_string(), why)
    })?;
    Ok(Regression { k1: r.k1, k2: r.k2, k3: r.k3, k4: r.k4, sd: r.sd })
}

/// A Gumbel model at these probabilities, refused where some x_p would put
/// the run-out at or above the top (x_p <= -1).
pub fn gumbel_model(
    name: String,
    distribution: Gumbel,
    probabilities: Vec<f64>,
    resampled: Vec<Gumbel>,
) -> Result<RunoutModel, FatalError> {
    use crate::science::numbers::shown;
    let range = |g: &Gumbel| format!("u = {}, b = {}", shown(g.u), shown(g.b));
    distribution.plausible().map_err(|why| {
        fatal(format!("the Gumbel range {} ({name}) is refused: {why}; give a range within it (`runout ranges` lists the presets)", range(&distribution)))
    })?;
    for &p in &probabilities {
        let x = distribution.quantile(p);
        if !(x > -1.0) {
            return Err(fatal(format!(
                "the Gumbel range {} gives x_p = {x:.3} at p = {p}: a run-out at or above the top; u must be larger",
                range(&distribution)
            )));
        }
    }
    // The bootstrap's fits make the band: each one a range as plausible.
    for (k, g) in resampled.iter().enumerate() {
        let below = probabilities.iter().find(|&&p| !(g.quantile(p) > -1.0));
        let why = match (g.plausible(), below) {
            (Err(why), _) => why,
            (Ok(()), Some(p)) => {
                format!("it gives x_p = {:.3} at p = {p}, a run-out at or above the top", g.quantile(*p))
            }
            (Ok(()), None) => continue,
        };
        return Err(fatal(format!(
            "the bootstrap's fit {} of {} ({}) in {name} is refused: {why}; run `runout fit` again for its bootstrap",
            k + 1,
            resampled.len(),
            range(g)
        )));
    }
    Ok(RunoutModel::Gumbel { name, distribution, probabilities, resampled })
}

/// D_air of the maximum-drag bound: eq. 10 from the flow when its inputs
/// are given, else --d-air (default 1/3333 per m).
fn d_air(s: &Settings) -> Result<f64, FatalError> {
    match (s.flow_depth, s.density_ratio, s.roughness) {
        (None, None, None) => {
            let d = non_negative("d-air", s.d_air.unwrap_or(crate::science::speed::D_AIR_MAX))?;
            if d > 0.0 && d < f64::MIN_POSITIVE {
                return Err(fatal(format!(
                    "--d-air {d:e} underflows (below {:e}): give 0 for no drag",
                    f64::MIN_POSITIVE
                )));
            }
            Ok(d)
        }
        (Some(h), Some(r), Some(k)) => {
            if s.d_air.is_some() {
                return Err(fatal(
                    "give either --d-air or the flow (--flow-depth, --density-ratio, --roughness), not both",
                ));
            }
            let (h, r, k) = (positive("flow-depth", h)?, positive("density-ratio", r)?, positive("roughness", k)?);
            let l0 = positive("flow-length", s.flow_length.unwrap_or(defaults::FLOW_LENGTH_M))?;
            if l0 <= 4.0 * k {
                return Err(fatal(format!("--flow-length {l0} m must exceed 4 x --roughness ({k} m) for eq. 10")));
            }
            Ok(crate::science::speed::d_air_from_flow(r, h, l0, k))
        }
        _ => Err(fatal("D_air from the flow (eq. 10) needs all of --flow-depth, --density-ratio and --roughness")),
    }
}

fn gumbel_parameters(range: Option<&str>, u: Option<f64>, b: Option<f64>) -> Result<(String, Gumbel), FatalError> {
    match (u, b) {
        (Some(_), Some(_)) if range.is_some() => {
            Err(fatal("--range and --u/--b both choose the Gumbel range: give one of them"))
        }
        (Some(u), Some(b)) => {
            let b = positive("b", b)?;
            if !u.is_finite() {
                return Err(fatal(format!("--u must be a number, not {u}")));
            }
            Ok((ranges::GIVEN_RANGE.into(), Gumbel { u, b }))
        }
        (Some(_), None) | (None, Some(_)) => Err(fatal("--u and --b go together: give both, or a --range preset")),
        (None, None) => {
            let name = range.unwrap_or(crate::science::ranges::DEFAULT_RANGE);
            let preset = ranges::range(name).ok_or_else(|| {
                let known: Vec<&str> = ranges::RANGES.iter().map(|r| r.name).collect();
                fatal(format!(
                    "unknown range '{name}': known ranges are {} (see `runout ranges`), or give --u and --b",
                    known.join(", ")
                ))
            })?;
            Ok((preset.name.into(), preset.gumbel))
        }
    }
}
