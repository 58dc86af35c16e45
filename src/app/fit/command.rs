//! `runout fit` as a command: the settings gathered, the fit run and
//! written into a whole output folder, and said in words.

use super::calibrate::{fit, FitReport};
use super::settings::FitSettings;
use crate::app::error::FatalError;
use crate::app::inputs::Inputs;
use crate::io::fit_file::FIT_JSON;
use crate::io::output::error::OutputError;
use crate::io::output::fit_outputs::{self, FIT_GUMBEL, FIT_PATHS};
use crate::science::numbers::shown;

/// Writes fit.json, fit_paths.csv and fit_gumbel.svg into `dir` (the
/// staging folder of the run); `out` is where they will be, for messages.
fn write(report: &FitReport, dir: &std::path::Path, out: &std::path::Path) -> Result<(), OutputError> {
    report.fit.write(&dir.join(FIT_JSON)).map_err(|e| OutputError::write(out.join(FIT_JSON), e))?;
    fit_outputs::write(&report.observed, &report.least_squares, &report.band, dir, out)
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
    println!("{regression}; wrote {FIT_JSON}, {FIT_PATHS}, {FIT_GUMBEL} to {}", inputs.out.display());
    Ok(code)
}
