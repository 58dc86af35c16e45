//! The fit: each path's observed run-out found on its profile below its
//! beta point, then the Gumbel range (least squares, maximum likelihood,
//! bootstrap, goodness of fit) and the alpha-beta regression of them.

use super::matching::{match_points, LeftOut};
use super::settings::{FitSettings, MAX_BOOTSTRAP, MIN_BOOTSTRAP};
use crate::app::engine::GivenBeta;
use crate::app::engine::{for_each_path, open_inputs, Opened};
use crate::app::error::{fatal, FatalError};
use crate::app::inputs::Inputs;
use crate::app::terrain::on_terrain;
use crate::io::fit_file::{FitFile, GumbelSummary, RegressionSummary};
use crate::io::input::paths::{read_points, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::Input;
use crate::io::output::fit_outputs::Observed;
use crate::io::output::gumbel_plot;
use crate::outcome::PathError;
use crate::science::beta::{BetaChoice, BetaParams};
use crate::science::calibration;
use crate::science::parabola::Parabola;
use crate::science::profile::project_onto;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::{Level, Runout};
use geo::Coord;
use std::collections::BTreeMap;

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
