//! `runout fit`: calibrate a mountain range from observed extreme run-outs
//! (docs/science.md section 2, and section 3 for the regression).

use crate::app::engine::GivenBeta;
use crate::app::engine::{for_each_path, open_inputs, Opened};
use crate::app::error::{fatal, FatalError};
use crate::app::inputs::Inputs;
use crate::app::settings::InputSettings;
use crate::app::terrain::on_terrain;
use crate::io::input::fit_file::{FitFile, GumbelSummary, RegressionSummary};
use crate::io::input::paths::{read_points, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::{split, Input};
use crate::io::output::error::{OutputError, WriteError};
use crate::io::output::gumbel_plot;
use crate::outcome::PathError;
use crate::science::beta::{BetaChoice, BetaParams, BetaSource};
use crate::science::calibration;
use crate::science::numbers::shown;
use crate::science::parabola::Parabola;
use crate::science::profile::project_onto;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::{Level, Runout};
use clap::Args;
use geo::Coord;
use serde::Serialize;
use std::collections::BTreeMap;

/// Settings of `runout fit`: the inputs, profile and beta settings of
/// `runout run` (from flags, or a run's job file), and the observations.
#[derive(Debug, Clone, Args, Serialize)]
pub struct FitSettings {
    #[command(flatten)]
    #[serde(flatten)]
    pub inputs: InputSettings,
    /// Observed extreme run-out positions (the farthest reach seen): a point layer. Where it and the paths both carry --id-field, points match paths by it.
    #[arg(long, value_name = "LAYER")]
    pub runouts: String,
    /// The layer of --runouts to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub runouts_layer: Option<String>,
    /// Farthest an observed run-out may lie from its path (m); points are snapped to the nearest path within it when the layers share no id.
    #[arg(long, value_name = "M", default_value_t = crate::app::defaults::FIT_MATCH_MAX_DIST_M, allow_negative_numbers = true)]
    pub match_max_dist: f64,
    /// Also fit z'' in the regression: alpha = k1 beta + k2 z'' + k4.
    #[arg(long)]
    pub with_zpp: bool,
    /// Worker threads; 0 means one per core. [default: 0]
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Bootstrap resamples for the 95 % intervals of u, b and x_p (paths drawn with replacement, each resample refitted); 0 for none, else 100 to 100000.
    #[arg(long, value_name = "N", default_value_t = crate::app::defaults::FIT_BOOTSTRAP)]
    pub bootstrap: usize,
    /// Seed of the bootstrap's resampling: the same seed gives the same intervals.
    #[arg(long, value_name = "N", default_value_t = crate::app::defaults::FIT_SEED)]
    pub seed: u64,
}

/// Most bootstrap resamples `runout fit` takes (each refits every path).
pub const MAX_BOOTSTRAP: usize = 100_000;
/// Fewest (other than none): a 95 % percentile interval from fewer
/// resamples rests on a handful of them at each end (from 1, it has no
/// width at all).
pub const MIN_BOOTSTRAP: usize = 100;

/// One path's observed extreme run-out.
#[derive(Debug, Clone)]
pub struct Observed {
    pub id: String,
    pub name: String,
    pub beta_deg: f64,
    pub x_beta_m: f64,
    /// The rule's beta point, or one given by hand.
    pub beta_source: BetaSource,
    pub zpp: f64,
    pub runout: Runout,
}

/// A path or an observed point the fit left out, and why, in words.
#[derive(Debug, Clone)]
pub struct LeftOut {
    /// The path's id and name, where it is a path (not a point) left out.
    pub path: Option<(String, String)>,
    pub message: String,
}

impl LeftOut {
    fn point(message: String) -> LeftOut {
        LeftOut { path: None, message }
    }

    fn path(f: &VectorFeature, message: String) -> LeftOut {
        LeftOut { path: Some((f.id.clone(), f.name.clone())), message }
    }
}

pub struct FitReport {
    pub fit: FitFile,
    pub observed: Vec<Observed>,
    /// Paths and points left out, with the reason.
    pub left_out: Vec<LeftOut>,
    pub warnings: Vec<String>,
    pub least_squares: calibration::LeastSquaresFit,
    /// x_p's intervals at the plot's probabilities (the same resamples as
    /// fit.json's), for the band on Gumbel paper; empty without a bootstrap.
    pub band: Vec<(f64, calibration::Interval)>,
}

/// Matches observed points to paths: by id where both layers carry the id
/// attribute, else each point to the nearest path within `max_dist`.
/// Returns each path's point, and the reasons for what was not matched.
fn match_points(
    paths: &[VectorFeature],
    points: &[VectorFeature],
    max_dist: f64,
) -> (Vec<Option<Coord<f64>>>, Vec<LeftOut>) {
    let mut per_path: Vec<Vec<(String, Coord<f64>)>> = vec![Vec::new(); paths.len()];
    let mut notes = Vec::new();
    let by_id = paths.iter().any(|p| p.id_from_field) && points.iter().any(|p| p.id_from_field);
    let segments = split::SegmentIndex::new(paths);
    let index: BTreeMap<&str, usize> = paths.iter().enumerate().map(|(i, p)| (p.id.as_str(), i)).collect();
    for pt in points {
        let at = match &pt.coords {
            Ok(c) => c[0],
            Err(e) => {
                notes.push(LeftOut::point(format!("observed run-out {}: {e}; left out", pt.id)));
                continue;
            }
        };
        let target = if by_id {
            match index.get(pt.id.as_str()) {
                Some(&i) => Some(i),
                None => {
                    notes.push(LeftOut::point(format!(
                        "observed run-out {}: no path has id {}; left out",
                        pt.id, pt.id
                    )));
                    None
                }
            }
        } else {
            match segments.nearest(at) {
                Some((i, d)) if d <= max_dist => Some(i),
                Some((_, d)) => {
                    notes.push(LeftOut::point(format!(
                        "observed run-out {} lies {d:.0} m from the nearest path, farther than --match-max-dist {max_dist} m; left out",
                        pt.id
                    )));
                    None
                }
                None => None,
            }
        };
        if let Some(i) = target {
            per_path[i].push((pt.id.clone(), at));
        }
    }
    let mut out = vec![None; paths.len()];
    for (i, pts) in per_path.into_iter().enumerate() {
        match pts.len() {
            0 => {}
            1 => out[i] = Some(pts[0].1),
            _ => {
                let ids: Vec<&str> = pts.iter().map(|p| p.0.as_str()).collect();
                notes.push(LeftOut::path(
                    &paths[i],
                    format!(
                        "path {} has {} observed run-outs ({}): keep one, the farthest reach seen; path left out",
                        paths[i].id,
                        pts.len(),
                        ids.join(", ")
                    ),
                ));
            }
        }
    }
    (out, notes)
}

pub fn fit(
    inputs: &Inputs,
    settings: &FitSettings,
    reporter: &crate::app::progress::Reporter,
) -> Result<FitReport, FatalError> {
    if settings.bootstrap > MAX_BOOTSTRAP {
        return Err(FatalError::Fit(format!(
            "--bootstrap {} is more than the {MAX_BOOTSTRAP} resamples runout fit takes: 1000 give intervals to about 0.01",
            settings.bootstrap
        )));
    }
    if (1..MIN_BOOTSTRAP).contains(&settings.bootstrap) {
        return Err(FatalError::Fit(format!(
            "--bootstrap {} gives no 95 % interval worth the name: its ends rest on a resample or two; give at least {MIN_BOOTSTRAP} (1000 give intervals to about 0.01), or 0 for none",
            settings.bootstrap
        )));
    }
    if !(settings.match_max_dist > 0.0 && settings.match_max_dist.is_finite()) {
        return Err(fatal(format!(
            "--match-max-dist must be a positive number of metres, not {}",
            settings.match_max_dist
        )));
    }
    let threads = crate::app::checks::threads(settings.threads)?;
    let Opened { dem, ds, features: paths, splits, beta_lines, duplicate_of, mut warnings, .. } =
        open_inputs(inputs, crate::app::checks::cache_mb(None)?, "fit")?;
    let mut report = LayerReport { warnings: Vec::new() };
    let points = read_points(
        &LayerSpec {
            input: Input::Runouts,
            source: &settings.runouts,
            layer: settings.runouts_layer.as_deref(),
            id_field: &inputs.id_field,
            id_field_required: false,
            layer_flag: "--runouts-layer",
        },
        &dem.srs(),
        &mut report,
    )?;
    warnings.extend(report.warnings);
    let (matched, mut left_out) = match_points(&paths, &points, settings.match_max_dist);
    let beta = inputs.beta;
    let label = |f: &VectorFeature| crate::outcome::label(&f.id, &f.name);
    let work = |f: &VectorFeature,
                reader: Result<&crate::io::input::dem::DemReader, &crate::io::input::InputError>|
     -> Option<Result<Observed, LeftOut>> {
        let at = matched[f.index]?;
        if let Some(&first) = duplicate_of.get(&f.index) {
            let e = PathError::DuplicateId { id: f.id.clone(), first };
            return Some(Err(LeftOut::path(f, format!("{}: {e}; left out", label(f)))));
        }
        let reader = match reader {
            Ok(r) => r,
            Err(e) => return Some(Err(LeftOut::path(f, format!("{}: {e}", label(f))))),
        };
        Some(
            crate::app::engine::split_points(&splits[f.index])
                .and_then(|splits| {
                    let attribute = f.attributes.as_ref().ok().and_then(|a| a.beta_x);
                    Ok((splits, GivenBeta::of(&beta_lines[f.index], attribute)?))
                })
                .map_err(|e| e.to_string())
                .and_then(|given| observe(f, at, given, reader, ds, &beta, settings.match_max_dist))
                .map_err(|e| LeftOut::path(f, format!("{}: {e}; left out", label(f)))),
        )
    };
    reporter.start("fit", paths.len(), &[], &inputs.out);
    let results = for_each_path(&paths, &dem, threads, reporter, work)?;
    let mut observed = Vec::new();
    for r in results.into_iter().flatten() {
        match r {
            Ok(o) => observed.push(o),
            Err(e) => left_out.push(e),
        }
    }
    if observed.len() < 5 {
        return Err(FatalError::Fit(format!(
            "a fit needs at least 5 paths with an observed run-out below their beta point; {} qualify{}",
            observed.len(),
            if left_out.is_empty() {
                String::new()
            } else {
                format!(" ({})", left_out.iter().map(|l| l.message.as_str()).collect::<Vec<_>>().join("; "))
            }
        )));
    }
    let ratios: Vec<f64> = observed.iter().map(|o| o.runout.ratio).collect();
    let mut distinct = ratios.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
    if distinct.len() < 3 {
        return Err(FatalError::Fit(format!(
            "the {} observed run-out ratios take only {} distinct value{}: a Gumbel range needs at least 3 (check that the points are the paths' own extreme run-outs)",
            ratios.len(),
            distinct.len(),
            if distinct.len() == 1 { "" } else { "s" }
        )));
    }
    let ls = calibration::least_squares(&ratios).expect("five ratios fit a line");
    if !(ls.u.is_finite() && ls.b.is_finite() && ls.b > 0.0) {
        return Err(FatalError::Fit(format!("the Gumbel fit gives no usable range (u = {}, b = {})", ls.u, ls.b)));
    }
    let bootstrap = calibration::bootstrap(
        &ratios,
        &crate::science::runout::gumbel::DEFAULT_PROBABILITIES,
        settings.bootstrap,
        settings.seed,
    );
    // The plot's band from the same resamples, at its own probabilities.
    let band = bootstrap.as_ref().map_or_else(Vec::new, |b| {
        gumbel_plot::BAND_PROBABILITIES
            .iter()
            .filter_map(|&p| Some((p, calibration::x_p_interval(&b.resampled, p)?)))
            .collect()
    });
    let finite = |g: &Gumbel| g.u.is_finite() && g.b.is_finite() && g.b > 0.0;
    let mle = calibration::maximum_likelihood(&ratios).filter(finite);
    let gof = Some(calibration::goodness_of_fit(&ratios, &Gumbel { u: ls.u, b: ls.b }))
        .filter(|g| g.ks_d.is_finite() && g.ks_p.is_finite() && g.anderson_darling.is_finite());
    let regression = regression(&observed, settings.with_zpp);
    let mut inputs_used = BTreeMap::new();
    inputs_used.insert("dem".into(), inputs.dem.clone());
    inputs_used.insert("paths".into(), inputs.paths.clone());
    inputs_used.insert("runouts".into(), settings.runouts.clone());
    inputs_used.insert("ds".into(), ds.to_string());
    inputs_used.insert("beta_angle".into(), beta.angle_deg.to_string());
    inputs_used.insert("beta_min_run".into(), beta.min_run_m.to_string());
    let fit = FitFile {
        gumbel: GumbelSummary {
            u: ls.u,
            b: ls.b,
            n: ls.n,
            r: ls.r,
            method: "least squares through Weibull plotting positions p = i / (N + 1) (McClung 1990)".into(),
        },
        gumbel_mle: mle,
        gumbel_bootstrap: bootstrap,
        goodness_of_fit: gof,
        regression,
        inputs: inputs_used,
    };
    Ok(FitReport { fit, observed, left_out, warnings, least_squares: ls, band })
}

/// The alpha-beta regression of the observed paths (docs/science.md
/// section 3): alpha = k1 beta + k4, or with `with_zpp` alpha = k1 beta +
/// k2 z'' + k4, by least squares. Where it is degenerate it says why in
/// `unusable`, with what statistics there are; it never voids the Gumbel
/// range fitted beside it (section 2).
fn regression(observed: &[Observed], with_zpp: bool) -> RegressionSummary {
    let betas: Vec<f64> = observed.iter().map(|o| o.beta_deg).collect();
    let alphas: Vec<f64> = observed.iter().map(|o| o.runout.alpha_deg).collect();
    let n = alphas.len();
    let none = |why: &str| RegressionSummary {
        k1: f64::NAN,
        k2: if with_zpp { f64::NAN } else { 0.0 },
        k3: 0.0,
        k4: f64::NAN,
        sd: f64::NAN,
        r: f64::NAN,
        n,
        with_zpp,
        unusable: Some(why.into()),
    };
    let mut fitted = if with_zpp {
        let zpps: Vec<f64> = observed.iter().map(|o| o.zpp).collect();
        match calibration::multiple(&[betas, zpps], &alphas) {
            Some((c, sd, r)) => {
                RegressionSummary { k1: c[0], k2: c[1], k3: 0.0, k4: c[2], sd, r, n, with_zpp, unusable: None }
            }
            None => return none("the paths' beta and z'' are collinear: no regression on both can be fitted"),
        }
    } else {
        match calibration::linear(&betas, &alphas) {
            Some(l) => RegressionSummary {
                k1: l.slope,
                k2: 0.0,
                k3: 0.0,
                k4: l.intercept,
                sd: l.sd,
                r: l.r,
                n,
                with_zpp,
                unusable: None,
            },
            None => return none("every path has the same beta: no line through alpha and beta can be fitted"),
        }
    };
    fitted.unusable = if ![fitted.k1, fitted.k2, fitted.k4, fitted.sd, fitted.r].iter().all(|v| v.is_finite()) {
        Some("its coefficients are not finite numbers".into())
    } else if fitted.k1 <= 0.0 {
        Some(format!("alpha falls as beta grows (k1 = {:.3}): check the observed run-outs", fitted.k1))
    } else if fitted.r < 0.3 {
        Some(format!(
            "R = {:.3}, below the 0.3 a regression needs: the paths' beta angles are too alike to tell alpha from them",
            fitted.r
        ))
    } else {
        None
    };
    fitted
}

/// Profile, beta point and the observed run-out of one path.
fn observe(
    f: &VectorFeature,
    at: Coord<f64>,
    (splits, given): (&[Coord<f64>], GivenBeta),
    reader: &crate::io::input::dem::DemReader,
    ds: f64,
    beta: &BetaParams,
    max_dist: f64,
) -> Result<Observed, String> {
    let t = on_terrain(f, reader, ds, 0.0).map_err(|e| e.error.to_string())?;
    let split_x = splits.iter().map(|p| project_onto(&t.line, *p).0).max_by(f64::total_cmp);
    let choice = BetaChoice::find(&t.profile, beta, split_x, given.x_on(&t.line)).map_err(|e| e.to_string())?;
    let b = choice.point;
    let (x, dist) = project_onto(&t.line, at);
    if dist > max_dist {
        return Err(format!("its observed run-out lies {dist:.0} m off the path"));
    }
    if x >= t.profile.x_end() - 1e-6 && dist > 1.0 {
        return Err("its observed run-out lies beyond the end of the path: extend the path".into());
    }
    if x <= b.x {
        return Err(format!("its observed run-out at {x:.0} m lies above the beta point at {:.0} m", b.x));
    }
    let runout = Runout::at(&t.profile, &b, Level::Observed, x).ok_or("the observed run-out lies off the profile")?;
    let zpp = Parabola::fit(&t.profile.x, &t.profile.z).map(|p| p.zpp()).unwrap_or(f64::NAN);
    Ok(Observed {
        id: f.id.clone(),
        name: f.name.clone(),
        beta_deg: b.beta_deg,
        x_beta_m: b.x,
        beta_source: choice.source,
        zpp,
        runout,
    })
}

/// Writes fit.json, fit_paths.csv and fit_gumbel.svg into `dir` (the
/// staging folder of the run); `out` is where they will be, for messages.
pub fn write(report: &FitReport, dir: &std::path::Path, out: &std::path::Path) -> Result<(), OutputError> {
    use crate::io::output::table::{int, real, text, user_text, Table};
    let fields = [
        user_text("path_id"),
        user_text("name"),
        real("beta_deg", 4),
        text("beta_source"),
        real("alpha_deg", 4),
        real("delta_deg", 4),
        real("x_beta_m", 2),
        real("x_runout_m", 2),
        real("dx_m", 2),
        real("ratio", 5),
        int("rank"),
        real("plotting_position", 5),
        real("zpp_per_m", 8),
    ];
    // Ranks by ratio, ties in input order: the plotting positions of the fit.
    let mut order: Vec<usize> = (0..report.observed.len()).collect();
    order.sort_by(|&a, &b| report.observed[a].runout.ratio.total_cmp(&report.observed[b].runout.ratio));
    let mut rank = vec![0; order.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r + 1;
    }
    let n = report.observed.len();
    let mut table = Table::new("fit_paths", &fields, None);
    for (o, &k) in report.observed.iter().zip(&rank) {
        let r = &o.runout;
        table.push(
            vec![
                o.id.clone().into(),
                o.name.clone().into(),
                o.beta_deg.into(),
                o.beta_source.name().into(),
                r.alpha_deg.into(),
                r.delta_deg.into(),
                o.x_beta_m.into(),
                r.x_m.into(),
                r.dx_m.into(),
                r.ratio.into(),
                k.into(),
                calibration::weibull_position(k, n).into(),
                o.zpp.into(),
            ],
            None,
        );
    }
    let svg = gumbel_plot::gumbel_paper(&report.least_squares, &report.band);
    let failed = |name: &str, e: WriteError| OutputError::write(out.join(name), e);
    let json = serde_json::to_string_pretty(&report.fit)
        .map_err(|e| failed("fit.json", WriteError::Content(e.to_string())))?
        + "\n";
    std::fs::write(dir.join("fit.json"), &json).map_err(|e| failed("fit.json", e.into()))?;
    crate::io::output::csv::write(&table, &dir.join("fit_paths.csv")).map_err(|e| failed("fit_paths.csv", e))?;
    std::fs::write(dir.join("fit_gumbel.svg"), &svg).map_err(|e| failed("fit_gumbel.svg", e.into()))?;
    Ok(())
}

/// `runout fit`: fits, writes fit.json, fit_paths.csv and fit_gumbel.svg,
/// and says the fit in words. Returns the exit code.
pub fn command(
    job_file: Option<std::path::PathBuf>,
    mut settings: FitSettings,
    reporter: &crate::app::progress::Reporter,
) -> Result<u8, FatalError> {
    use crate::app::exit;
    use crate::io::output::folder::{Manifest, RunFolder};
    if let Some(job) = &job_file {
        let from_job = crate::app::settings::Settings::from_job_file(job)?;
        settings.inputs = settings.inputs.clone().over(from_job.inputs);
    }
    let inputs = Inputs::from_settings(settings.inputs.clone(), "fit")?;
    let folder = RunFolder::begin(&inputs.out, "fit")?;
    let report = fit(&inputs, &settings, reporter)?;
    for w in &report.warnings {
        reporter.warning(w);
    }
    for l in &report.left_out {
        reporter.left_out(l.path.as_ref().map(|(id, name)| (id.as_str(), name.as_str())), &l.message);
    }
    write(&report, folder.path(), folder.out())?;
    let unusable = report.fit.regression.unusable.clone();
    if let Some(why) = &unusable {
        reporter.warning(&format!(
            "the alpha-beta regression of these paths is unusable: {why}; fit.json holds the Gumbel range (use it with `runout run --fit`) and the regression marked unusable"
        ));
    }
    let code = if report.left_out.is_empty() && unusable.is_none() { exit::COMPLETE } else { exit::PARTIAL };
    let mut files = inputs.files();
    files.insert(2, settings.runouts.clone());
    files.extend(job_file.map(|p| p.display().to_string()));
    folder.commit(Manifest::new(crate::app::run_output::settings_json(&settings), files, code as i32))?;
    let f = &report.fit;
    reporter.end(
        code,
        serde_json::json!({"paths": f.gumbel.n + report.left_out.len(), "paths_fitted": f.gumbel.n, "paths_left_out": report.left_out.len()}),
        &inputs.out,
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
    if let Some(bs) = &f.gumbel_bootstrap {
        let xs: Vec<String> =
            bs.x_p.iter().map(|(p, i)| format!("x_{} {:.3} to {:.3}", shown(*p), i.low, i.high)).collect();
        println!(
            "95 % intervals (percentile bootstrap, {} resamples, seed {}): u {:.4} to {:.4}, b {:.4} to {:.4}; {}",
            bs.resamples,
            bs.seed,
            bs.u.low,
            bs.u.high,
            bs.b.low,
            bs.b.high,
            xs.join(", ")
        );
    }
    if let Some(g) = f.goodness_of_fit {
        println!(
            "goodness of fit: Kolmogorov-Smirnov D = {:.4} (p ~ {:.3}), Anderson-Darling A2 = {:.4}",
            g.ks_d, g.ks_p, g.anderson_darling
        );
    }
    let r = &f.regression;
    let regression = match &r.unusable {
        Some(why) => format!("regression unusable: {why}"),
        None => format!(
            "regression: alpha = {:.4} beta{} {:+.4}, SD = {:.3} deg, R = {:.4}",
            r.k1,
            if r.with_zpp { format!(" {:+.1} z''", r.k2) } else { String::new() },
            r.k4,
            r.sd,
            r.r,
        ),
    };
    println!("{regression}; wrote fit.json, fit_paths.csv, fit_gumbel.svg to {}", inputs.out.display());
    Ok(code)
}
