//! `runout fit`: calibrate a mountain range from observed extreme run-outs
//! (MODEL.md section 2, and section 3 for the regression).




use crate::io::output::gumbel_plot;
use crate::science::calibration;
use crate::io::output::error::OutputError;
use crate::io::input::fit_file::{FitFile, GumbelSummary, RegressionSummary};
use crate::science::beta::{find_beta, BetaParams};
use crate::app::error::{fatal, FatalError};
use crate::io::input::{bad_input, Input};
use crate::io::input::dem::DemInfo;
use crate::io::input::paths::{read_paths, read_points, LayerReport, LayerSpec, VectorFeature};
use crate::io::input::split;
use crate::science::parabola::Parabola;
use crate::app::engine::{for_each_path, on_terrain};
use crate::science::profile::project_onto;
use crate::science::runout::gumbel::Gumbel;
use crate::science::runout::{Level, Runout};
use clap::Args;
use geo::Coord;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Settings of `runout fit`.
#[derive(Debug, Clone, Args, Serialize)]
pub struct FitSettings {
    /// DEM: any raster GDAL opens, in a projected CRS in metres.
    #[arg(long, value_name = "RASTER")]
    pub dem: String,
    /// CRS of a DEM that carries none, e.g. EPSG:31287.
    #[arg(long, value_name = "CRS")]
    pub dem_crs: Option<String>,
    /// Path centrelines: any line layer GDAL opens.
    #[arg(long, value_name = "LAYER")]
    pub paths: String,
    /// The layer of --paths to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub paths_layer: Option<String>,
    /// Observed extreme run-out positions (the farthest reach seen): a point layer.
    #[arg(long, value_name = "LAYER")]
    pub runouts: String,
    /// The layer of --runouts to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub runouts_layer: Option<String>,
    /// Attribute holding the path id, in both layers; where both have it, points match paths by it.
    #[arg(long, value_name = "FIELD", default_value = "id")]
    pub id_field: String,
    /// Farthest an observed run-out may lie from its path (m); points are snapped to the nearest path within it when the layers share no id.
    #[arg(long, value_name = "M", default_value_t = 100.0)]
    pub match_max_dist: f64,
    /// Split points: above a path's split point no beta point is taken.
    #[arg(long, value_name = "LAYER")]
    pub split_points: Option<String>,
    /// The layer of --split-points to read, where the source holds several. [default: the first]
    #[arg(long, value_name = "NAME")]
    pub split_points_layer: Option<String>,
    /// Farthest a split point may lie from its path (m).
    #[arg(long, value_name = "M", default_value_t = 100.0)]
    pub split_max_dist: f64,
    /// Horizontal profile step (m). [default: 10, or the DEM cell size where larger]
    #[arg(long, value_name = "M")]
    pub ds: Option<f64>,
    /// Beta-point threshold slope (degrees).
    #[arg(long, value_name = "DEG", default_value_t = 10.0)]
    pub beta_angle: f64,
    /// Shortest unbroken run below the threshold for the beta point (m).
    #[arg(long, value_name = "M", default_value_t = 30.0)]
    pub beta_min_run: f64,
    /// Also fit z'' in the regression: alpha = k1 beta + k2 z'' + k4.
    #[arg(long)]
    pub with_zpp: bool,
    /// Output directory for fit.json, fit_paths.csv and fit_gumbel.svg.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Worker threads; 0 means one per core.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
}

/// One path's observed extreme run-out.
#[derive(Debug, Clone)]
pub struct Observed {
    pub id: String,
    pub name: String,
    pub beta_deg: f64,
    pub x_beta_m: f64,
    pub zpp: f64,
    pub runout: Runout,
}

pub struct FitReport {
    pub fit: FitFile,
    pub observed: Vec<Observed>,
    /// Paths and points left out, with the reason.
    pub left_out: Vec<String>,
    pub warnings: Vec<String>,
    pub least_squares: calibration::LeastSquaresFit,
}

/// Matches observed points to paths: by id where both layers carry the id
/// attribute, else each point to the nearest path within `max_dist`.
/// Returns each path's point, and the reasons for what was not matched.
fn match_points(
    paths: &[VectorFeature],
    points: &[VectorFeature],
    max_dist: f64,
) -> (Vec<Option<Coord<f64>>>, Vec<String>) {
    let mut per_path: Vec<Vec<(String, Coord<f64>)>> = vec![Vec::new(); paths.len()];
    let mut notes = Vec::new();
    let by_id = paths.iter().any(|p| p.id_from_field) && points.iter().any(|p| p.id_from_field);
    let segments = split::SegmentIndex::new(paths);
    let index: BTreeMap<&str, usize> = paths.iter().enumerate().map(|(i, p)| (p.id.as_str(), i)).collect();
    for pt in points {
        let at = match &pt.coords {
            Ok(c) => c[0],
            Err(e) => {
                notes.push(format!("observed run-out {}: {e}; left out", pt.id));
                continue;
            }
        };
        let target = if by_id {
            match index.get(pt.id.as_str()) {
                Some(&i) => Some(i),
                None => {
                    notes.push(format!("observed run-out {}: no path has id {}; left out", pt.id, pt.id));
                    None
                }
            }
        } else {
            match segments.nearest(at) {
                Some((i, d)) if d <= max_dist => Some(i),
                Some((_, d)) => {
                    notes.push(format!(
                        "observed run-out {} lies {d:.0} m from the nearest path, farther than --match-max-dist {max_dist} m; left out",
                        pt.id
                    ));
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
                notes.push(format!(
                    "path {} has {} observed run-outs ({}): keep one, the farthest reach seen; path left out",
                    paths[i].id,
                    pts.len(),
                    ids.join(", ")
                ));
            }
        }
    }
    (out, notes)
}

pub fn fit(settings: &FitSettings, reporter: &crate::app::progress::Reporter) -> Result<FitReport, FatalError> {
    if settings.beta_angle <= 0.0 || settings.beta_angle >= 90.0 {
        return Err(fatal(format!("--beta-angle must lie between 0 and 90 degrees, not {}", settings.beta_angle)));
    }
    if !(settings.match_max_dist > 0.0) {
        return Err(fatal("--match-max-dist must be a positive number of metres"));
    }
    let dem = DemInfo::open(&settings.dem, settings.dem_crs.as_deref())?;
    let srs = dem.srs();
    let mut report = LayerReport { warnings: dem.warnings.clone() };
    let spec = |input, source, layer, flag| LayerSpec {
        input,
        source,
        layer,
        id_field: &settings.id_field,
        id_field_required: false,
        layer_flag: flag,
    };
    let paths = read_paths(
        &spec(Input::Paths, &settings.paths, settings.paths_layer.as_deref(), "--paths-layer"),
        &srs,
        &mut report,
    )?;
    if paths.is_empty() {
        return Err(bad_input(Input::Paths, &settings.paths, "holds no features: there is no path to fit").into());
    }
    let points = read_points(
        &spec(Input::Runouts, &settings.runouts, settings.runouts_layer.as_deref(), "--runouts-layer"),
        &srs,
        &mut report,
    )?;
    if let Some(ds) = settings.ds.filter(|ds| !(*ds > 0.0 && ds.is_finite())) {
        return Err(fatal(format!("--ds must be a positive number, not {ds}")));
    }
    let ds = crate::app::engine::profile_step(settings.ds, dem.geometry.cell_size(), &mut report.warnings)?;
    let (matched, mut left_out) = match_points(&paths, &points, settings.match_max_dist);
    let splits = split::read_and_assign(
        settings.split_points.as_deref(),
        settings.split_points_layer.as_deref(),
        &paths,
        settings.split_max_dist,
        &srs,
        &mut report,
    )?;
    let beta = BetaParams { angle_deg: settings.beta_angle, min_run_m: settings.beta_min_run };
    let label = |f: &VectorFeature| crate::outcome::label(&f.id, &f.name);
    let work = |f: &VectorFeature,
                reader: Result<&crate::io::input::dem::DemReader, &crate::io::input::InputError>|
     -> Option<Result<Observed, String>> {
        let at = matched[f.index]?;
        let reader = match reader {
            Ok(r) => r,
            Err(e) => return Some(Err(format!("{}: {e}", label(f)))),
        };
        Some(
            observe(f, at, &splits[f.index], reader, ds, &beta, settings.match_max_dist)
                .map_err(|e| format!("{}: {e}; left out", label(f))),
        )
    };
    reporter.start("fit", paths.len(), &[], &settings.out);
    let results = for_each_path(&paths, &dem, settings.threads, reporter, work)?;
    let mut observed = Vec::new();
    for r in results.into_iter().flatten() {
        match r {
            Ok(o) => observed.push(o),
            Err(e) => left_out.push(e),
        }
    }
    if observed.len() < 5 {
        return Err(fatal(format!(
            "a fit needs at least 5 paths with an observed run-out below their beta point; {} qualify{}",
            observed.len(),
            if left_out.is_empty() { String::new() } else { format!(" ({})", left_out.join("; ")) }
        )));
    }
    let ratios: Vec<f64> = observed.iter().map(|o| o.runout.ratio).collect();
    let mut distinct = ratios.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
    if distinct.len() < 3 {
        return Err(fatal(format!(
            "the {} observed run-out ratios take only {} distinct value{}: a Gumbel range needs at least 3 (check that the points are the paths' own extreme run-outs)",
            ratios.len(),
            distinct.len(),
            if distinct.len() == 1 { "" } else { "s" }
        )));
    }
    let ls = calibration::least_squares(&ratios).expect("five ratios fit a line");
    if !(ls.u.is_finite() && ls.b.is_finite() && ls.b > 0.0) {
        return Err(fatal(format!("the Gumbel fit gives no usable range (u = {}, b = {})", ls.u, ls.b)));
    }
    let finite = |g: &Gumbel| g.u.is_finite() && g.b.is_finite() && g.b > 0.0;
    let mle = calibration::maximum_likelihood(&ratios).filter(finite);
    let gof = Some(calibration::goodness_of_fit(&ratios, &Gumbel { u: ls.u, b: ls.b }))
        .filter(|g| g.ks_d.is_finite() && g.ks_p.is_finite() && g.anderson_darling.is_finite());
    let betas: Vec<f64> = observed.iter().map(|o| o.beta_deg).collect();
    let alphas: Vec<f64> = observed.iter().map(|o| o.runout.alpha_deg).collect();
    let regression = if settings.with_zpp {
        let zpps: Vec<f64> = observed.iter().map(|o| o.zpp).collect();
        let (c, sd, r) = calibration::multiple(&[betas, zpps], &alphas).ok_or_else(|| {
            fatal("the regression on beta and z'' is degenerate: the paths' beta and z'' are collinear")
        })?;
        RegressionSummary { k1: c[0], k2: c[1], k3: 0.0, k4: c[2], sd, r, n: alphas.len(), with_zpp: true }
    } else {
        let l = calibration::linear(&betas, &alphas)
            .ok_or_else(|| fatal("the regression is degenerate: every path has the same beta"))?;
        RegressionSummary {
            k1: l.slope,
            k2: 0.0,
            k3: 0.0,
            k4: l.intercept,
            sd: l.sd,
            r: l.r,
            n: alphas.len(),
            with_zpp: false,
        }
    };
    if !(regression.r.is_finite() && regression.r >= 0.3 && regression.k1 > 0.0) {
        return Err(fatal(format!(
            "the alpha-beta regression does not hold on these paths: alpha = {:.3} beta {:+.2}, R = {:.3} (a fit needs R of at least 0.3 and alpha growing with beta); check the observed run-outs",
            regression.k1, regression.k4, regression.r
        )));
    }
    if ![regression.k1, regression.k2, regression.k4, regression.sd].iter().all(|v| v.is_finite()) {
        return Err(fatal("the alpha-beta regression gives non-finite coefficients"));
    }
    let mut inputs = BTreeMap::new();
    inputs.insert("dem".into(), settings.dem.clone());
    inputs.insert("paths".into(), settings.paths.clone());
    inputs.insert("runouts".into(), settings.runouts.clone());
    inputs.insert("ds".into(), ds.to_string());
    inputs.insert("beta_angle".into(), settings.beta_angle.to_string());
    inputs.insert("beta_min_run".into(), settings.beta_min_run.to_string());
    let fit = FitFile {
        gumbel: GumbelSummary {
            u: ls.u,
            b: ls.b,
            n: ls.n,
            r: ls.r,
            method: "least squares through Weibull plotting positions p = i / (N + 1) (McClung 1990)".into(),
        },
        gumbel_mle: mle,
        goodness_of_fit: gof,
        regression,
        inputs,
    };
    Ok(FitReport { fit, observed, left_out, warnings: report.warnings, least_squares: ls })
}

/// Profile, beta point and the observed run-out of one path.
fn observe(
    f: &VectorFeature,
    at: Coord<f64>,
    splits: &[Coord<f64>],
    reader: &crate::io::input::dem::DemReader,
    ds: f64,
    beta: &BetaParams,
    max_dist: f64,
) -> Result<Observed, String> {
    let t = on_terrain(f, reader, ds, 0.0).map_err(|e| e.error.to_string())?;
    let split_x = splits.iter().map(|p| project_onto(&t.line, *p).0).max_by(f64::total_cmp);
    let b = find_beta(&t.profile, beta, split_x).map_err(|e| e.to_string())?;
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
    Ok(Observed { id: f.id.clone(), name: f.name.clone(), beta_deg: b.beta_deg, x_beta_m: b.x, zpp, runout })
}

/// Writes fit.json, fit_paths.csv and fit_gumbel.svg into `dir` (the
/// staging folder of the run); `out` is where they will be, for messages.
pub fn write(report: &FitReport, dir: &std::path::Path, out: &std::path::Path) -> Result<(), OutputError> {
    use crate::io::output::table::{int, real, text, Table};
    let fields = [
        text("path_id"),
        text("name"),
        real("beta_deg", 4),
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
    let svg = gumbel_plot::gumbel_paper(&report.least_squares);
    let failed = |name: &str, e: String| OutputError::write(out.join(name), e);
    let json = serde_json::to_string_pretty(&report.fit).map_err(|e| failed("fit.json", e.to_string()))? + "\n";
    let words = |e: std::io::Error| crate::io::words::io_words(&e);
    std::fs::write(dir.join("fit.json"), &json).map_err(|e| failed("fit.json", words(e)))?;
    crate::io::output::csv::write(&table, &dir.join("fit_paths.csv")).map_err(|e| failed("fit_paths.csv", e))?;
    std::fs::write(dir.join("fit_gumbel.svg"), &svg).map_err(|e| failed("fit_gumbel.svg", words(e)))?;
    Ok(())
}

/// `runout fit`: fits, writes fit.json, fit_paths.csv and fit_gumbel.svg,
/// and says the fit in words. Returns the exit code.
pub fn command(settings: FitSettings, reporter: &crate::app::progress::Reporter) -> Result<u8, FatalError> {
    use crate::app::exit;
    use crate::io::output::folder::{Manifest, RunFolder};
    let folder = RunFolder::begin(&settings.out)?;
    let report = fit(&settings, reporter)?;
    for w in &report.warnings {
        reporter.warning(w);
    }
    for l in &report.left_out {
        reporter.say("left out", l);
    }
    write(&report, folder.path(), folder.out())?;
    let code = if report.left_out.is_empty() { exit::COMPLETE } else { exit::PARTIAL };
    let mut inputs = vec![settings.dem.clone(), settings.paths.clone(), settings.runouts.clone()];
    inputs.extend(settings.split_points.clone());
    folder.commit(Manifest::new(crate::app::run_output::settings_json(&settings), inputs, code as i32))?;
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
