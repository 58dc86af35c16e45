//! `runout fit`: calibrate a mountain range from observed extreme run-outs
//! (MODEL.md section 2, and section 3 for the regression).

pub mod plot;
pub mod stats;

use crate::beta::{find_beta, BetaParams};
use crate::input::dem::DemInfo;
use crate::input::paths::{read_paths, read_points, LayerReport, VectorFeature};
use crate::input::{fatal, split, FatalError};
use crate::parabola::Parabola;
use crate::pipeline::{for_each_path, on_terrain};
use crate::profile::project_onto;
use crate::runout::gumbel::Gumbel;
use crate::runout::{Level, Runout};
use clap::Args;
use geo::Coord;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Settings of `runout fit`.
#[derive(Debug, Clone, Args)]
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
    /// Observed extreme run-out positions (the farthest reach seen): a point layer.
    #[arg(long, value_name = "LAYER")]
    pub runouts: String,
    /// Attribute holding the path id, in both layers; where both have it, points match paths by it.
    #[arg(long, value_name = "FIELD", default_value = "id")]
    pub id_field: String,
    /// Farthest an observed run-out may lie from its path (m); points are snapped to the nearest path within it when the layers share no id.
    #[arg(long, value_name = "M", default_value_t = 100.0)]
    pub match_max_dist: f64,
    /// Split points: above a path's split point no beta point is taken.
    #[arg(long, value_name = "LAYER")]
    pub split_points: Option<String>,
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

/// The fitted range, as written to fit.json and read back by `runout run --fit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitFile {
    pub gumbel: GumbelSummary,
    pub gumbel_mle: Option<Gumbel>,
    pub goodness_of_fit: Option<stats::GoodnessOfFit>,
    pub regression: RegressionSummary,
    pub inputs: BTreeMap<String, String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GumbelSummary {
    pub u: f64,
    pub b: f64,
    pub n: usize,
    pub r: f64,
    pub method: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegressionSummary {
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub sd: f64,
    pub r: f64,
    pub n: usize,
    pub with_zpp: bool,
}

impl FitFile {
    pub fn read(path: &std::path::Path) -> Result<FitFile, FatalError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| fatal(format!("cannot read fit file {}: {e}", path.display())))?;
        serde_json::from_str(&text)
            .map_err(|e| fatal(format!("{} is not a fit.json written by `runout fit`: {e}", path.display())))
    }
}

pub struct FitReport {
    pub fit: FitFile,
    pub observed: Vec<Observed>,
    /// Paths and points left out, with the reason.
    pub left_out: Vec<String>,
    pub warnings: Vec<String>,
    pub least_squares: stats::LeastSquaresFit,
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

pub fn fit(settings: &FitSettings, progress: bool) -> Result<FitReport, FatalError> {
    if settings.beta_angle <= 0.0 || settings.beta_angle >= 90.0 {
        return Err(fatal(format!("--beta-angle must lie between 0 and 90 degrees, not {}", settings.beta_angle)));
    }
    if !(settings.match_max_dist > 0.0) {
        return Err(fatal("--match-max-dist must be a positive number of metres"));
    }
    let dem = DemInfo::open(&settings.dem, settings.dem_crs.as_deref())?;
    let srs = dem.srs();
    let mut report = LayerReport { warnings: dem.warnings.clone() };
    let paths = read_paths(&settings.paths, &settings.id_field, &srs, &mut report)?;
    let points = read_points(&settings.runouts, &settings.id_field, &srs, &mut report)?;
    let ds = match settings.ds {
        Some(ds) if ds > 0.0 => ds,
        Some(ds) => return Err(fatal(format!("--ds must be a positive number, not {ds}"))),
        None => 10f64.max(dem.geometry.cell_size()),
    };
    let (matched, mut left_out) = match_points(&paths, &points, settings.match_max_dist);
    let splits =
        split::read_and_assign(settings.split_points.as_deref(), &paths, settings.split_max_dist, &srs, &mut report)?;
    let beta = BetaParams { angle_deg: settings.beta_angle, min_run_m: settings.beta_min_run };
    let label = |f: &VectorFeature| crate::input::paths::label(&f.id, &f.name);
    let work = |f: &VectorFeature,
                reader: Result<&crate::input::dem::DemReader, &FatalError>|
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
    let results = for_each_path(&paths, &dem, settings.threads, progress, work)?;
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
    let ls = stats::least_squares(&ratios).expect("five ratios fit a line");
    let mle = stats::maximum_likelihood(&ratios);
    let gof = Some(stats::goodness_of_fit(&ratios, &Gumbel { u: ls.u, b: ls.b }));
    let betas: Vec<f64> = observed.iter().map(|o| o.beta_deg).collect();
    let alphas: Vec<f64> = observed.iter().map(|o| o.runout.alpha_deg).collect();
    let regression = if settings.with_zpp {
        let zpps: Vec<f64> = observed.iter().map(|o| o.zpp).collect();
        let (c, sd, r) = stats::multiple(&[betas, zpps], &alphas).ok_or_else(|| {
            fatal("the regression on beta and z'' is degenerate: the paths' beta and z'' are collinear")
        })?;
        RegressionSummary { k1: c[0], k2: c[1], k3: 0.0, k4: c[2], sd, r, n: alphas.len(), with_zpp: true }
    } else {
        let l = stats::linear(&betas, &alphas)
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
    reader: &crate::input::dem::DemReader,
    ds: f64,
    beta: &BetaParams,
    max_dist: f64,
) -> Result<Observed, String> {
    let t = on_terrain(f, reader, ds).map_err(|e| e.message)?;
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

/// Writes fit.json, fit_paths.csv and fit_gumbel.svg into `dir`.
pub fn write(report: &FitReport, dir: &std::path::Path) -> Result<Vec<PathBuf>, String> {
    use crate::output::table::{int, real, text, Table};
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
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
                stats::weibull_position(k, n).into(),
                o.zpp.into(),
            ],
            None,
        );
    }
    let json = serde_json::to_string_pretty(&report.fit).map_err(|e| e.to_string())? + "\n";
    let svg = plot::gumbel_paper(&report.least_squares);
    let mut written = Vec::new();
    crate::output::write_atomically(dir, "fit.json", |p| std::fs::write(p, &json).map_err(|e| e.to_string()))?;
    written.push(dir.join("fit.json"));
    crate::output::write_atomically(dir, "fit_paths.csv", |p| crate::output::csv::write(&table, p))?;
    written.push(dir.join("fit_paths.csv"));
    crate::output::write_atomically(dir, "fit_gumbel.svg", |p| std::fs::write(p, &svg).map_err(|e| e.to_string()))?;
    written.push(dir.join("fit_gumbel.svg"));
    Ok(written)
}
