//! The run's tables and map layers, built from the path outcomes. Each
//! column is bound to the function that fills it, once for CSV, GeoJSON and
//! GeoPackage alike.

use super::csv::Rows;
use super::table::{
    col, col_in, fields, values, values_into, Applies, Column, Field, Kind, Shape, ShapeKind, Table, Value,
};
use crate::io::output::layer::{Layer, Quantity};
use crate::io::output::options::OutputOptions;
use crate::outcome::PathOutcome;
use crate::science::analysis::{Analysis, Bound, Placed, Scenario, Speeds, ZoneConfig};
use crate::science::profile::Profile;
use crate::science::runout::Level;
use crate::science::zones::{pressure_kpa, Classes, Stretch};

use super::drawn::Drawn;
use geo::Coord;

const TEXT: Kind = Kind::Text;
/// A path's id or name, as the user gave it.
const USER: Kind = Kind::UserText;
const INT: Kind = Kind::Int;
const BOOL: Kind = Kind::Bool;
const fn real(decimals: usize) -> Kind {
    Kind::Real(decimals)
}

fn analysed(r: &PathOutcome) -> Option<(&Profile, &Analysis)> {
    r.profile.as_ref().zip(r.analysis.as_ref().ok())
}

/// One path, with the file name of its long-profile plot.
pub struct PathRow<'a> {
    pub path: &'a PathOutcome,
    /// `profiles/NAME.svg`, or empty where no plot was written.
    pub plot: String,
}

impl std::ops::Deref for PathRow<'_> {
    type Target = PathOutcome;
    fn deref(&self) -> &PathOutcome {
        self.path
    }
}

/// paths.csv, and with the centrelines the `paths` map layer.
pub fn path_columns<'a>() -> Vec<Column<PathRow<'a>>> {
    vec![
        col("path_id", USER, |r| r.id.clone().into()),
        col("name", USER, |r| r.name.clone().into()),
        col("status", TEXT, |r| r.status().into()),
        col("runouts_ok", INT, |r| r.scenario_counts().map(|c| c.0).into()),
        col("runouts_failed", INT, |r| r.scenario_counts().map(|c| c.1).into()),
        col("reversed", BOOL, |r| r.reversed.into()),
        col("length_m", real(2), |r| r.line.as_deref().map(crate::science::profile::length).into()),
        // The drawn line's fall, as length_m is the drawn line's length.
        col("drop_m", real(2), |r| r.profile.as_ref().and_then(|p| Some(p.z_top() - p.z_at(p.x_drawn_end)?)).into()),
        col("extension_m", real(2), |r| {
            r.profile.as_ref().map(|p| p.x_end() - p.x_drawn_end).filter(|e| *e > 0.0).into()
        }),
        col("z_top_m", real(2), |r| r.profile.as_ref().map(|p| p.z_top()).into()),
        col("x_beta_m", real(2), |r| r.analysis.as_ref().ok().map(|a| a.beta.x).into()),
        col("s_beta_m", real(2), |r| r.analysis.as_ref().ok().map(|a| a.beta.s).into()),
        col("z_beta_m", real(2), |r| r.analysis.as_ref().ok().map(|a| a.beta.z).into()),
        col("beta_deg", real(4), |r| r.analysis.as_ref().ok().map(|a| a.beta.beta_deg).into()),
        col("beta_source", TEXT, |r| r.analysis.as_ref().ok().map_or("", |a| a.beta_source.name()).into()),
        col("x_beta_rule_m", real(2), |r| r.analysis.as_ref().ok().and_then(|a| a.beta_rule).map(|b| b.x).into()),
        col("beta_rule_deg", real(4), |r| {
            r.analysis.as_ref().ok().and_then(|a| a.beta_rule).map(|b| b.beta_deg).into()
        }),
        col("beta_x", real(3), |r| analysed(r).map(|(p, a)| p.map[a.beta.index].x).into()),
        col("beta_y", real(3), |r| analysed(r).map(|(p, a)| p.map[a.beta.index].y).into()),
        col("zpp_per_m", real(8), |r| r.analysis.as_ref().ok().map(|a| a.zpp).into()),
        col("h0_m", real(2), |r| r.analysis.as_ref().ok().map(|a| a.h0).into()),
        col_in("x_split_m", real(2), Applies::WithSplitPoints, |r| r.split_x.into()),
        col("range", TEXT, |r| r.range.as_deref().unwrap_or("").into()),
        col("range_model", TEXT, |r| r.range_model.as_deref().unwrap_or("").into()),
        col("plot", TEXT, |r| r.plot.clone().into()),
    ]
}

/// `plots`: each path's plot file name (relative to the run folder), empty
/// where none is written.
pub fn paths(results: &[PathOutcome], plots: &[String]) -> Table {
    let columns = path_columns();
    let mut t = Table::layer_of(Layer::Paths, &columns, Some(ShapeKind::Line));
    for (r, plot) in results.iter().zip(plots) {
        t.push(values(&columns, &PathRow { path: r, plot: plot.clone() }), r.line.clone().map(Shape::Line));
    }
    t
}

/// One scenario of one path, for runout.csv and the run-out layers.
#[derive(Clone, Copy)]
pub struct ScenarioRow<'a> {
    pub path: &'a PathOutcome,
    pub profile: &'a Profile,
    pub scenario: &'a Scenario,
    pub opts: &'a OutputOptions,
    pub zones: &'a ZoneConfig,
}

impl<'a> ScenarioRow<'a> {
    fn placed(&self) -> Option<&'a Placed> {
        self.scenario.placed()
    }

    fn speeds(&self) -> Option<&'a Speeds> {
        self.scenario.speeds()
    }

    /// Map position of the run-out point.
    pub fn at(&self) -> Option<Coord<f64>> {
        self.placed().and_then(|p| self.profile.map_at(p.runout.x_m))
    }

    /// S0 of the speed model: from the release point to the run-out point.
    fn s0_speed(&self) -> Option<f64> {
        Some(self.placed()?.runout.s0_m - self.speeds()?.s_release)
    }

    /// The scenario's rank among the run's, 1 for the shortest run-out.
    pub fn rank(&self) -> usize {
        self.opts.rank(self.scenario.level)
    }

    /// The path's beta point's elevation (the row's path is analysed).
    fn beta_z(&self) -> f64 {
        self.path.analysis.as_ref().map_or(f64::NAN, |a| a.beta.z)
    }

    fn design_max(&self) -> Option<(usize, f64)> {
        self.speeds().map(|s| s.max(Bound::Design))
    }
}

fn level_p(level: Level) -> Value {
    match level {
        Level::P(p) => p.into(),
        _ => Value::Real(None),
    }
}

fn level_sd(level: Level) -> Value {
    match level {
        Level::Sd(j) => Value::Int(j as i64),
        _ => Value::Real(None),
    }
}

pub fn runout_columns<'a>() -> Vec<Column<ScenarioRow<'a>>> {
    vec![
        col("path_id", USER, |r| r.path.id.clone().into()),
        col("model", TEXT, |r| r.opts.model.clone().into()),
        col("range", TEXT, |r| r.path.range.as_deref().unwrap_or("").into()),
        col("range_model", TEXT, |r| r.path.range_model.as_deref().unwrap_or("").into()),
        col("scenario", TEXT, |r| r.scenario.level.label().into()),
        col("scenario_rank", INT, |r| r.rank().into()),
        col_in("p", real(4), Applies::GumbelRuns, |r| level_p(r.scenario.level)),
        col_in("sd", INT, Applies::RegressionRuns, |r| level_sd(r.scenario.level)),
        col("status", TEXT, |r| r.scenario.status().into()),
        col("standing", TEXT, |r| r.scenario.standing().word().into()),
        col("x_p", real(5), |r| r.placed().map(|p| p.runout.ratio).into()),
        col("dx_m", real(2), |r| r.placed().map(|p| p.runout.dx_m).into()),
        col("x_runout_m", real(2), |r| r.placed().map(|p| p.runout.x_m).into()),
        col_in("x_runout_low_m", real(2), Applies::WithBand, |r| {
            r.placed().and_then(|p| p.runout.band).map(|b| b.x_low_m).into()
        }),
        col_in("x_runout_high_m", real(2), Applies::WithBand, |r| {
            r.placed().and_then(|p| p.runout.band).map(|b| b.x_high_m).into()
        }),
        col("s0_m", real(2), |r| r.placed().map(|p| p.runout.s0_m).into()),
        col("extended_m", real(2), |r| {
            r.placed().map(|p| (p.runout.x_m - r.profile.x_drawn_end).max(0.0)).filter(|e| *e > 0.0).into()
        }),
        col("alpha_deg", real(4), |r| r.placed().map(|p| p.runout.alpha_deg).into()),
        col("delta_deg", real(4), |r| r.placed().and_then(|p| p.runout.delta_deg).into()),
        col("z_runout_m", real(2), |r| r.placed().map(|p| p.runout.z_m).into()),
        col("rise_m", real(2), |r| r.placed().map(|p| p.runout.z_m - r.beta_z()).into()),
        col("runout_x", real(3), |r| r.at().map(|c| c.x).into()),
        col("runout_y", real(3), |r| r.at().map(|c| c.y).into()),
        col("speed_status", TEXT, |r| {
            match r.placed().map(|p| &p.speeds) {
                None => String::new(),
                Some(Ok(_)) => "ok".into(),
                Some(Err(e)) => e.to_string(),
            }
            .into()
        }),
        col("s_release_m", real(2), |r| r.speeds().map(|s| s.s_release).into()),
        col("mu_bar", real(5), |r| r.speeds().map(|s| s.design.run.friction.mu_bar).into()),
        col("mu_bar_drag", real(5), |r| r.speeds().map(|s| s.drag.run.friction.mu_bar).into()),
        col("mu0", real(4), |r| r.speeds().map(|s| s.mu0).into()),
        col("n", real(4), |r| r.speeds().map(|s| s.n).into()),
        col("d0_per_m", real(7), |r| r.speeds().map(|s| s.design.run.d0).into()),
        col("d0_drag_per_m", real(7), |r| r.speeds().map(|s| s.drag.run.d0).into()),
        col("stop_gap_m", real(2), |r| r.speeds().map(|s| s.design.stop_gap).into()),
        col("stop_gap_drag_m", real(2), |r| r.speeds().map(|s| s.drag.stop_gap).into()),
        col("umax_ms", real(2), |r| r.design_max().map(|(_, u2)| u2.sqrt()).into()),
        col("umax_drag_ms", real(2), |r| r.speeds().map(|s| s.max(Bound::Drag).1.sqrt()).into()),
        col("s_umax_m", real(2), |r| r.design_max().map(|(i, _)| r.profile.s[i]).into()),
        col("umax_x", real(3), |r| r.design_max().map(|(i, _)| r.profile.map[i].x).into()),
        col("umax_y", real(3), |r| r.design_max().map(|(i, _)| r.profile.map[i].y).into()),
        col("umax_over_sqrt_s0", real(4), |r| {
            r.design_max().zip(r.s0_speed()).map(|((_, u2), s0)| u2.sqrt() / s0.sqrt()).into()
        }),
        col("pmax_kpa", real(2), |r| r.design_max().map(|(_, u2)| pressure_kpa(r.zones.rho, u2)).into()),
    ]
}

/// Every scenario of every analysed path, in input and model order.
pub fn scenario_rows<'a>(
    results: &'a [PathOutcome],
    opts: &'a OutputOptions,
    zones: &'a ZoneConfig,
) -> impl Iterator<Item = ScenarioRow<'a>> {
    results.iter().filter_map(move |r| analysed(r).map(|(p, a)| (r, p, a))).flat_map(move |(r, p, a)| {
        a.scenarios.iter().map(move |scenario| ScenarioRow { path: r, profile: p, scenario, opts, zones })
    })
}

/// The run-out tables of a run, each row's values computed once.
pub struct RunoutTables {
    /// runout.csv: one row per requested scenario, placed or not.
    pub csv: Table,
    /// The placed run-outs as points.
    pub points: Table,
    /// ... and as lines across the path, `line_width` long, perpendicular
    /// to the path there.
    pub lines: Table,
    /// The path between the run-out at the ends of x_p's interval, where
    /// the run has one (cut at the path's ends).
    pub band: Table,
}

pub fn runouts(results: &[PathOutcome], opts: &OutputOptions, zones: &ZoneConfig) -> RunoutTables {
    let columns = runout_columns();
    let mut t = RunoutTables {
        csv: Table::layer_of(Layer::Runout, &columns, None),
        points: Table::layer_of(Layer::RunoutPoints, &columns, Some(ShapeKind::Point)),
        lines: Table::layer_of(Layer::RunoutLines, &columns, Some(ShapeKind::Line)),
        band: Table::layer_of(Layer::RunoutBand, &columns, Some(ShapeKind::Line)),
    };
    // The centreline as drawn, made once a path.
    let mut drawn: Option<(&PathOutcome, Drawn)> = None;
    for row in scenario_rows(results, opts, zones) {
        let values = values(&columns, &row);
        if let Some(band) = row.placed().and_then(|p| p.runout.band) {
            if drawn.as_ref().is_none_or(|(path, _)| !std::ptr::eq(*path, row.path)) {
                drawn = Some((row.path, Drawn::new(&centreline(row.path, row.profile))));
            }
            let line = &drawn.as_ref().expect("made above").1;
            let clamp = |x: f64| x.clamp(0.0, line.length());
            if let Some(part) = line.sub_line(clamp(band.x_low_m), clamp(band.x_high_m)).filter(|p| p.len() >= 2) {
                t.band.push(values.clone(), Some(Shape::Line(part)));
            }
        }
        if let (Some(placed), Some(at)) = (row.placed(), row.at()) {
            if let Some(d) = row.profile.direction_at(placed.runout.x_m) {
                let n = Coord { x: -d.y, y: d.x };
                let h = opts.line_width / 2.0;
                t.lines.push(values.clone(), Some(Shape::Line(vec![at - n * h, at + n * h])));
            }
            t.points.push(values.clone(), Some(Shape::Point(at)));
        }
        t.csv.push(values, None);
    }
    t
}

/// Each path continued past its drawn end (`--extend-runout`): the
/// straight line from the drawn end to the profile's last station, as far
/// as the DEM had elevations, with its length.
pub fn extensions(results: &[PathOutcome]) -> Table {
    let columns: Vec<Column<&PathOutcome>> = vec![
        col("path_id", USER, |r: &&PathOutcome| r.id.clone().into()),
        col("name", USER, |r: &&PathOutcome| r.name.clone().into()),
        col("extension_m", real(2), |r: &&PathOutcome| r.profile.as_ref().map(|p| p.x_end() - p.x_drawn_end).into()),
    ];
    let mut t = Table::layer_of(Layer::PathExtensions, &columns, Some(ShapeKind::Line));
    for r in results {
        let Some(p) = r.profile.as_ref().filter(|p| p.x_end() > p.x_drawn_end + 1e-6) else { continue };
        let Some(start) = p.map_at(p.x_drawn_end) else { continue };
        let beyond = p.x.iter().zip(&p.map).filter(|(x, _)| **x > p.x_drawn_end + 1e-9).map(|(_, c)| *c);
        let line: Vec<Coord<f64>> = std::iter::once(start).chain(beyond).collect();
        if line.len() >= 2 {
            t.push(values(&columns, &r), Some(Shape::Line(line)));
        }
    }
    t
}

/// What the expert gave, in the DEM's CRS, for the map: each path's split
/// points (by path id), the beta lines as drawn (by their id) and the range
/// regions (id, range, the polygons' rings).
#[derive(Debug, Clone, Default)]
pub struct GivenInputs {
    pub split_points: Vec<(String, Coord<f64>)>,
    pub beta_lines: Vec<(String, Vec<Coord<f64>>)>,
    pub regions: Vec<GivenRegion>,
}

/// A polygon of --ranges: its id, the range it names and its rings
/// (polygons of exterior and interior rings).
#[derive(Debug, Clone)]
pub struct GivenRegion {
    pub id: String,
    pub range: String,
    pub rings: Vec<Vec<Vec<Coord<f64>>>>,
}

impl GivenInputs {
    /// The layers of what was given: none for an input not given.
    pub fn tables(&self) -> Vec<Table> {
        let mut out = Vec::new();
        if !self.split_points.is_empty() {
            let columns: Vec<Column<&(String, Coord<f64>)>> =
                vec![col("path_id", USER, |r: &&(String, Coord<f64>)| r.0.clone().into())];
            let mut t = Table::layer_of(Layer::SplitPoints, &columns, Some(ShapeKind::Point));
            for p in &self.split_points {
                t.push(values(&columns, &p), Some(Shape::Point(p.1)));
            }
            out.push(t);
        }
        if !self.beta_lines.is_empty() {
            type Drawn = (String, Vec<Coord<f64>>);
            let columns: Vec<Column<&Drawn>> = vec![col("line_id", USER, |r: &&Drawn| r.0.clone().into())];
            let mut t = Table::layer_of(Layer::BetaLines, &columns, Some(ShapeKind::Line));
            for l in self.beta_lines.iter().filter(|l| l.1.len() >= 2) {
                t.push(values(&columns, &l), Some(Shape::Line(l.1.clone())));
            }
            out.push(t);
        }
        if !self.regions.is_empty() {
            let columns: Vec<Column<&GivenRegion>> = vec![
                col("region_id", USER, |r: &&GivenRegion| r.id.clone().into()),
                col("range", USER, |r: &&GivenRegion| r.range.clone().into()),
            ];
            let mut t = Table::layer_of(Layer::RangeRegions, &columns, Some(ShapeKind::MultiPolygon));
            for r in &self.regions {
                t.push(values(&columns, &r), Some(Shape::MultiPolygon(r.rings.clone())));
            }
            out.push(t);
        }
        out
    }
}

/// The beta point of each analysed path.
pub struct BetaRow<'a> {
    pub path: &'a PathOutcome,
    pub analysis: &'a Analysis,
}

pub fn beta_points(results: &[PathOutcome]) -> Table {
    let columns: Vec<Column<BetaRow>> = vec![
        col("path_id", USER, |r| r.path.id.clone().into()),
        col("name", USER, |r| r.path.name.clone().into()),
        col("x_beta_m", real(2), |r| r.analysis.beta.x.into()),
        col("s_beta_m", real(2), |r| r.analysis.beta.s.into()),
        col("z_beta_m", real(2), |r| r.analysis.beta.z.into()),
        col("beta_deg", real(4), |r| r.analysis.beta.beta_deg.into()),
        col("beta_source", TEXT, |r| r.analysis.beta_source.name().into()),
        col("zpp_per_m", real(8), |r| r.analysis.zpp.into()),
        col("h0_m", real(2), |r| r.analysis.h0.into()),
    ];
    let mut t = Table::layer_of(Layer::BetaPoints, &columns, Some(ShapeKind::Point));
    for r in results {
        if let Some((p, a)) = analysed(r) {
            let row = BetaRow { path: r, analysis: a };
            t.push(values(&columns, &row), Some(Shape::Point(p.map[a.beta.index])));
        }
    }
    t
}

/// One profile point of one path, for profiles.csv.
pub struct ProfileRow<'a> {
    pub path: &'a PathOutcome,
    pub profile: &'a Profile,
    pub i: usize,
}

/// profiles.csv's columns of a path, the same on each of its rows.
fn profile_head<'a>() -> Vec<Column<&'a PathOutcome>> {
    vec![col("path_id", USER, |r: &&PathOutcome| r.id.clone().into())]
}

/// profiles.csv's columns of one profile point.
fn profile_point<'a>() -> Vec<Column<ProfileRow<'a>>> {
    vec![
        col("i", INT, |r| r.i.into()),
        col("x_m", real(2), |r| r.profile.x[r.i].into()),
        col("s_m", real(2), |r| r.profile.s[r.i].into()),
        col("z_m", real(3), |r| r.profile.z[r.i].into()),
        col("map_x", real(3), |r| r.profile.map[r.i].x.into()),
        col("map_y", real(3), |r| r.profile.map[r.i].y.into()),
        col("slope_deg", real(3), |r| (r.i > 0).then(|| r.profile.slope_deg(r.i)).into()),
    ]
}

pub fn profile_fields() -> Vec<Field> {
    [fields(&profile_head()), fields(&profile_point())].concat()
}

/// profiles.csv rows, to `rows`: one per path and profile point.
pub fn profile_rows(results: &[PathOutcome], rows: &mut dyn Rows) {
    let (head, point) = (profile_head(), profile_point());
    let (mut head_values, mut point_values) = (Vec::new(), Vec::new());
    for r in results {
        if let Some(p) = &r.profile {
            values_into(&head, &r, &mut head_values);
            rows.head(&head_values);
            for i in 0..p.len() {
                values_into(&point, &ProfileRow { path: r, profile: p, i }, &mut point_values);
                rows.row(&point_values);
            }
        }
    }
}

/// One point of one scenario's speed profile, for speeds.csv.
pub struct SpeedRow<'a> {
    pub scenario: ScenarioRow<'a>,
    pub speeds: &'a Speeds,
    /// Profile index; None for the run-out point itself.
    pub i: Option<usize>,
    pub x: f64,
    pub s: f64,
    pub z: f64,
    pub u2: f64,
    pub u2_drag: f64,
}

/// speeds.csv's columns of a scenario, the same on each of its rows.
fn speed_head<'a>() -> Vec<Column<ScenarioRow<'a>>> {
    vec![
        col("path_id", USER, |r: &ScenarioRow| r.path.id.clone().into()),
        col("model", TEXT, |r: &ScenarioRow| r.opts.model.clone().into()),
        col("scenario", TEXT, |r: &ScenarioRow| r.scenario.level.label().into()),
        col_in("p", real(4), Applies::GumbelRuns, |r: &ScenarioRow| level_p(r.scenario.level)),
        col_in("sd", INT, Applies::RegressionRuns, |r: &ScenarioRow| level_sd(r.scenario.level)),
        col("standing", TEXT, |r: &ScenarioRow| r.scenario.standing().word().into()),
    ]
}

/// speeds.csv's columns of one profile point.
fn speed_point<'a>() -> Vec<Column<SpeedRow<'a>>> {
    vec![
        col("i", INT, |r| r.i.into()),
        col("x_m", real(2), |r| r.x.into()),
        col("s_m", real(2), |r| r.s.into()),
        col("z_m", real(2), |r| r.z.into()),
        col("mu", real(5), |r| r.speeds.mu_at(r.s).into()),
        col("u_ms", real(3), |r| r.u2.sqrt().into()),
        col("u_drag_ms", real(3), |r| r.u2_drag.sqrt().into()),
        col("p_kpa", real(3), |r| pressure_kpa(r.scenario.zones.rho, r.u2).into()),
        col("p_drag_kpa", real(3), |r| pressure_kpa(r.scenario.zones.rho, r.u2_drag).into()),
    ]
}

pub fn speed_fields() -> Vec<Field> {
    [fields(&speed_head()), fields(&speed_point())].concat()
}

/// speeds.csv: for each scenario with speeds, the speeds at every profile
/// point from the top down to the run-out point, and the run-out point
/// itself (u = 0). Rows go to `rows` as they are made: this is the
/// largest table.
pub fn speed_rows(results: &[PathOutcome], opts: &OutputOptions, zones: &ZoneConfig, rows: &mut dyn Rows) {
    let (head, point) = (speed_head(), speed_point());
    let (mut head_values, mut point_values) = (Vec::new(), Vec::new());
    for row in scenario_rows(results, opts, zones) {
        let (Some(placed), Some(sp)) = (row.placed(), row.speeds()) else { continue };
        values_into(&head, &row, &mut head_values);
        rows.head(&head_values);
        let prof = row.profile;
        for i in (0..prof.len()).take_while(|&i| prof.s[i] < placed.runout.s0_m) {
            let r = SpeedRow {
                scenario: row,
                speeds: sp,
                i: Some(i),
                x: prof.x[i],
                s: prof.s[i],
                z: prof.z[i],
                u2: sp.u2_at(Bound::Design, i),
                u2_drag: sp.u2_at(Bound::Drag, i),
            };
            values_into(&point, &r, &mut point_values);
            rows.row(&point_values);
        }
        let ro = &placed.runout;
        let end =
            SpeedRow { scenario: row, speeds: sp, i: None, x: ro.x_m, s: ro.s0_m, z: ro.z_m, u2: 0.0, u2_drag: 0.0 };
        values_into(&point, &end, &mut point_values);
        rows.row(&point_values);
    }
}

/// Speed and pressure zones (docs/science.md section 5), per scenario and as the
/// envelope of the scenarios, as lines, and as polygons of the path's width
/// where it has one (`width` attribute, else `--zone-width`).
pub struct Zones {
    pub speed_lines: Table,
    pub pressure_lines: Table,
    pub speed_polygons: Table,
    pub pressure_polygons: Table,
    pub speed_envelope: Table,
    pub pressure_envelope: Table,
    pub speed_envelope_polygons: Table,
    pub pressure_envelope_polygons: Table,
}

/// Zone names of the Swiss convention, for pressure zones of three classes.
const SWISS_ZONES: [&str; 3] = ["yellow", "blue", "red"];

/// One stretch of one scenario's zones, or of the envelope, where
/// `scenario` is the scenario governing the stretch.
pub struct ZoneRow<'a> {
    pub scenario: ScenarioRow<'a>,
    pub stretch: &'a Stretch,
    pub classes: &'a Classes,
    pub bound: &'static str,
}

fn zone_head<'a>(envelope: bool) -> Vec<Column<ZoneRow<'a>>> {
    let mut c = vec![
        col("path_id", USER, |r: &ZoneRow| r.scenario.path.id.clone().into()),
        col("model", TEXT, |r: &ZoneRow| r.scenario.opts.model.clone().into()),
    ];
    if envelope {
        c.extend([
            col("scenario", TEXT, |_: &ZoneRow| "envelope".into()),
            col("governing", TEXT, |r: &ZoneRow| r.scenario.scenario.level.label().into()),
            col("governing_rank", INT, |r: &ZoneRow| r.scenario.rank().into()),
        ]);
    } else {
        c.extend([
            col("scenario", TEXT, |r: &ZoneRow| r.scenario.scenario.level.label().into()),
            col("scenario_rank", INT, |r: &ZoneRow| r.scenario.rank().into()),
            col_in("p", real(4), Applies::GumbelRuns, |r: &ZoneRow| level_p(r.scenario.scenario.level)),
            col_in("sd", INT, Applies::RegressionRuns, |r: &ZoneRow| level_sd(r.scenario.scenario.level)),
        ]);
    }
    c.extend([
        col("standing", TEXT, |r: &ZoneRow| r.scenario.scenario.standing().word().into()),
        col("bound", TEXT, |r: &ZoneRow| r.bound.into()),
        col("class_index", INT, |r: &ZoneRow| r.stretch.class.into()),
    ]);
    c
}

fn zone_tail<'a>() -> Vec<Column<ZoneRow<'a>>> {
    vec![
        col("s_from_m", real(2), |r| r.stretch.s_from.into()),
        col("s_to_m", real(2), |r| r.stretch.s_to.into()),
        col("u_max_ms", real(2), |r| r.stretch.u2_max.sqrt().into()),
        col("p_max_kpa", real(2), |r| pressure_kpa(r.scenario.zones.rho, r.stretch.u2_max).into()),
    ]
}

pub fn speed_zone_columns<'a>(envelope: bool) -> Vec<Column<ZoneRow<'a>>> {
    let mut c = zone_head(envelope);
    c.extend([
        col("class", TEXT, |r: &ZoneRow| r.classes.label(r.stretch.class, "m/s").into()),
        col("u_from", real(2), |r: &ZoneRow| r.classes.bounds(r.stretch.class).0.into()),
        col("u_to", real(2), |r: &ZoneRow| r.classes.bounds(r.stretch.class).1.into()),
    ]);
    c.extend(zone_tail());
    c
}

pub fn pressure_zone_columns<'a>(envelope: bool) -> Vec<Column<ZoneRow<'a>>> {
    let mut c = zone_head(envelope);
    c.extend([
        col("class", TEXT, |r: &ZoneRow| r.classes.label(r.stretch.class, "kPa").into()),
        col("zone", TEXT, |r: &ZoneRow| swiss_name(r.classes, r.stretch.class).into()),
        col("p_from_kpa", real(2), |r: &ZoneRow| r.classes.bounds(r.stretch.class).0.into()),
        col("p_to_kpa", real(2), |r: &ZoneRow| r.classes.bounds(r.stretch.class).1.into()),
    ]);
    c.extend(zone_tail());
    c
}

fn swiss_name(classes: &Classes, k: usize) -> String {
    if classes.count() == SWISS_ZONES.len() {
        SWISS_ZONES[k].to_string()
    } else {
        format!("zone {k}")
    }
}

/// A path's centreline as drawn, continued to the end of its profile's
/// extension (`--extend-runout`), straight on as the extension runs.
fn centreline(path: &PathOutcome, profile: &Profile) -> Vec<Coord<f64>> {
    let mut line = path.line.clone().unwrap_or_default();
    if profile.x_end() > profile.x_drawn_end + 1e-6 {
        line.extend(profile.map.last());
    }
    line
}

/// One kind of zone layer: its lines, its polygons and their columns.
struct ZoneLayer<'a> {
    lines: Table,
    polygons: Table,
    columns: Vec<Column<ZoneRow<'a>>>,
    classes: &'a Classes,
}

impl<'a> ZoneLayer<'a> {
    fn new(lines: Layer, polygons: Layer, columns: Vec<Column<ZoneRow<'a>>>, classes: &'a Classes) -> Self {
        ZoneLayer {
            lines: Table::layer_of(lines, &columns, Some(ShapeKind::Line)),
            polygons: Table::layer_of(polygons, &columns, Some(ShapeKind::MultiPolygon)),
            columns,
            classes,
        }
    }

    /// Adds a stretch of the path in `row`, along `line` (its centreline as drawn),
    /// with a polygon where the path has a width.
    fn push(&mut self, row: ScenarioRow<'a>, st: &'a Stretch, line: &Drawn, width: Option<f64>, bound: &'static str) {
        let (x0, x1) = (row.profile.x_at_s(st.s_from), row.profile.x_at_s(st.s_to));
        let Some((x0, x1)) = x0.zip(x1) else { return };
        let Some(part) = line.sub_line(x0, x1) else { return };
        let vals = values(&self.columns, &ZoneRow { scenario: row, stretch: st, classes: self.classes, bound });
        if let Some(ring) = width.and_then(|w| super::band::band(line, x0, x1, w)) {
            self.polygons.push(vals.clone(), Some(Shape::MultiPolygon(vec![vec![ring]])));
        }
        self.lines.push(vals, Some(Shape::Line(part)));
    }
}

pub fn zones(results: &[PathOutcome], opts: &OutputOptions, zone_cfg: &ZoneConfig) -> Zones {
    let bound = zone_cfg.bound.name();
    let mut speed =
        ZoneLayer::new(Layer::SpeedZones, Layer::SpeedZonePolygons, speed_zone_columns(false), &zone_cfg.speed);
    let mut pressure = ZoneLayer::new(
        Layer::PressureZones,
        Layer::PressureZonePolygons,
        pressure_zone_columns(false),
        &zone_cfg.pressure,
    );
    let mut speed_env =
        ZoneLayer::new(Layer::SpeedEnvelope, Layer::SpeedEnvelopePolygons, speed_zone_columns(true), &zone_cfg.speed);
    let mut pressure_env = ZoneLayer::new(
        Layer::PressureEnvelope,
        Layer::PressureEnvelopePolygons,
        pressure_zone_columns(true),
        &zone_cfg.pressure,
    );
    for r in results {
        let Some((profile, a)) = analysed(r) else { continue };
        let line = Drawn::new(&centreline(r, profile));
        let width = r.attributes.width.or(opts.zone_width);
        let row = |scenario| ScenarioRow { path: r, profile, scenario, opts, zones: zone_cfg };
        for scenario in &a.scenarios {
            let Some(sp) = scenario.speeds() else { continue };
            for st in &sp.speed_zones {
                speed.push(row(scenario), st, &line, width, bound);
            }
            for st in &sp.pressure_zones {
                pressure.push(row(scenario), st, &line, width, bound);
            }
        }
        for e in &a.envelope.speed {
            speed_env.push(row(&a.scenarios[e.governing]), &e.stretch, &line, width, bound);
        }
        for e in &a.envelope.pressure {
            pressure_env.push(row(&a.scenarios[e.governing]), &e.stretch, &line, width, bound);
        }
    }
    Zones {
        speed_lines: speed.lines,
        pressure_lines: pressure.lines,
        speed_polygons: speed.polygons,
        pressure_polygons: pressure.polygons,
        speed_envelope: speed_env.lines,
        pressure_envelope: pressure_env.lines,
        speed_envelope_polygons: speed_env.polygons,
        pressure_envelope_polygons: pressure_env.polygons,
    }
}

/// The class names of a zone layer, in class order; empty for other layers.
pub fn class_labels(layer: Layer, zones: &ZoneConfig) -> Vec<String> {
    let (classes, unit) = match layer.quantity() {
        Some(Quantity::Speed) => (&zones.speed, "m/s"),
        Some(Quantity::Pressure) => (&zones.pressure, "kPa"),
        None => return Vec::new(),
    };
    // Classes of speed or pressure, named by their bounds: not hazard
    // zones, which also need a return period (docs/guide.md, "Pressure
    // classes and hazard zones").
    (0..classes.count()).map(|k| classes.label(k, unit)).collect()
}

/// Every column's alias: its name in words with its unit, for QGIS's
/// attribute table and forms (runout.qgs and runout.gpkg's field
/// alternative names); docs/guide.md says the same of each column.
pub const ALIASES: [(&str, &str); 96] = [
    ("path_id", "path id"),
    ("name", "path name"),
    ("status", "status (ok, or why not)"),
    ("standing", "what stands (ok, outside-model, no-speeds, no-runout)"),
    ("runouts_ok", "scenarios with every result"),
    ("runouts_failed", "scenarios without every result"),
    ("reversed", "drawn uphill, turned round"),
    ("length_m", "horizontal length as drawn (m)"),
    ("drop_m", "fall of the line as drawn (m)"),
    ("extension_m", "extension past the drawn end (m)"),
    ("z_top_m", "elevation of the top (m)"),
    ("x_beta_m", "beta point: horizontal distance from the top (m)"),
    ("s_beta_m", "beta point: slope distance from the top (m)"),
    ("z_beta_m", "beta point: elevation (m)"),
    ("beta_deg", "beta angle (degrees)"),
    ("beta_source", "beta point set by (rule, given)"),
    ("x_beta_rule_m", "the rule's beta point: distance from the top (m)"),
    ("beta_rule_deg", "the rule's beta angle (degrees)"),
    ("beta_x", "beta point: map x (DEM CRS)"),
    ("beta_y", "beta point: map y (DEM CRS)"),
    ("zpp_per_m", "parabola's second derivative z'' (1/m)"),
    ("h0_m", "parabola's height range H0 (m)"),
    ("x_split_m", "split point: distance from the top (m)"),
    ("range", "run-out range (name)"),
    ("range_model", "the path's run-out model, in words"),
    ("plot", "long-profile plot (file)"),
    ("model", "run-out model"),
    ("scenario", "scenario"),
    ("scenario_rank", "scenario's rank (1: shortest run-out)"),
    ("p", "non-exceedance probability p"),
    ("sd", "standard deviations off the regression (SD)"),
    ("x_p", "run-out ratio x_p"),
    ("dx_m", "run-out past the beta point (m)"),
    ("x_runout_m", "run-out: horizontal distance from the top (m)"),
    ("x_runout_low_m", "run-out at x_p's 2.5 % bound (m from the top)"),
    ("x_runout_high_m", "run-out at x_p's 97.5 % bound (m from the top)"),
    ("s0_m", "run-out: slope distance from the top S0 (m)"),
    ("extended_m", "run-out past the drawn end, on the extension (m)"),
    ("alpha_deg", "alpha angle (degrees)"),
    ("delta_deg", "delta angle, beta point to run-out (degrees)"),
    ("z_runout_m", "run-out: elevation (m)"),
    ("rise_m", "run-out above the beta point (m)"),
    ("runout_x", "run-out point: map x (DEM CRS)"),
    ("runout_y", "run-out point: map y (DEM CRS)"),
    ("speed_status", "speed model status"),
    ("s_release_m", "release point: slope distance from the top (m)"),
    ("mu_bar", "mean friction mu_bar, no drag"),
    ("mu_bar_drag", "mean friction mu_bar, maximum drag"),
    ("mu0", "friction at the top mu0"),
    ("n", "friction exponent n (eq. 16)"),
    ("d0_per_m", "drag D0, no-drag bound (1/m)"),
    ("d0_drag_per_m", "drag D0, maximum-drag bound (1/m)"),
    ("stop_gap_m", "stop less S0, no drag (m)"),
    ("stop_gap_drag_m", "stop less S0, maximum drag (m)"),
    ("umax_ms", "highest design speed (m/s)"),
    ("umax_drag_ms", "highest speed with maximum drag (m/s)"),
    ("s_umax_m", "highest design speed at slope distance (m)"),
    ("umax_x", "highest design speed at map x (DEM CRS)"),
    ("umax_y", "highest design speed at map y (DEM CRS)"),
    ("umax_over_sqrt_s0", "u_max over the square root of S0"),
    ("pmax_kpa", "highest impact pressure (kPa)"),
    ("governing", "scenario that governs the stretch"),
    ("governing_rank", "governing scenario's rank"),
    ("bound", "speed bound mapped"),
    ("class_index", "class number (0: lowest)"),
    ("class", "class"),
    ("zone", "Swiss colour of the pressure class"),
    ("u_from", "class from speed (m/s)"),
    ("u_to", "class to speed (m/s)"),
    ("p_from_kpa", "class from pressure (kPa)"),
    ("p_to_kpa", "class to pressure (kPa)"),
    ("s_from_m", "stretch from slope distance (m)"),
    ("s_to_m", "stretch to slope distance (m)"),
    ("u_max_ms", "stretch's highest speed (m/s)"),
    ("p_max_kpa", "stretch's highest pressure (kPa)"),
    ("i", "profile point"),
    ("x_m", "horizontal distance from the top (m)"),
    ("s_m", "slope distance from the top (m)"),
    ("z_m", "elevation (m)"),
    ("map_x", "map x (DEM CRS)"),
    ("map_y", "map y (DEM CRS)"),
    ("slope_deg", "slope of the step above (degrees)"),
    ("mu", "friction mu (eq. 16)"),
    ("u_ms", "design speed, no drag (m/s)"),
    ("u_drag_ms", "speed, maximum drag (m/s)"),
    ("p_kpa", "impact pressure, no drag (kPa)"),
    ("p_drag_kpa", "impact pressure, maximum drag (kPa)"),
    ("line_id", "beta line id"),
    ("region_id", "range region id"),
    ("elev_m", "contour elevation (m)"),
    ("interval_m", "contour interval (m)"),
    ("index", "index contour"),
    ("map_window", "contour the map window shows (the overview's)"),
    ("page", "atlas page"),
    ("kind", "page kind (overview, path)"),
    ("scale", "page scale 1:N"),
];

/// A column's alias (`ALIASES`), where it has one.
///
/// ```
/// use runout::io::output::layers::alias;
/// assert_eq!(alias("p"), Some("non-exceedance probability p"));
/// assert_eq!(alias("p_from_kpa"), Some("class from pressure (kPa)"));
/// assert_eq!(alias("nonsense"), None);
/// ```
pub fn alias(column: &str) -> Option<&'static str> {
    ALIASES.iter().find(|(c, _)| *c == column).map(|(_, a)| *a)
}

#[cfg(test)]
mod alias_tests {
    use super::*;

    /// Every column of every table has its alias, once.
    #[test]
    fn every_column_has_one_alias() {
        let mut names: Vec<&str> = fields(&path_columns()).iter().map(|f| f.name).collect();
        names.extend(fields(&runout_columns()).iter().map(|f| f.name));
        names.extend(profile_fields().iter().map(|f| f.name));
        names.extend(speed_fields().iter().map(|f| f.name));
        for envelope in [false, true] {
            names.extend(fields(&speed_zone_columns(envelope)).iter().map(|f| f.name));
            names.extend(fields(&pressure_zone_columns(envelope)).iter().map(|f| f.name));
        }
        for n in &names {
            assert!(alias(n).is_some(), "{n} has no alias");
        }
        let mut columns: Vec<&str> = ALIASES.iter().map(|(c, _)| *c).collect();
        columns.sort();
        let before = columns.len();
        columns.dedup();
        assert_eq!(before, columns.len(), "a column twice in ALIASES");
    }
}
