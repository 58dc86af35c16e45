//! The run's tables and map layers, built from the path results. Columns are
//! defined here once for CSV, GeoJSON and GeoPackage alike.

use super::table::{boolean, int, real, text, Field, Shape, ShapeKind, Table, Value};
use crate::pipeline::{PathResult, RunReport};
use crate::runout::{Level, Runout};
use geo::Coord;

const PATH_FIELDS: &[Field] = &[
    text("path_id"),
    text("name"),
    text("status"),
    boolean("reversed"),
    real("length_m", 2),
    real("drop_m", 2),
    real("z_top_m", 2),
    real("x_beta_m", 2),
    real("s_beta_m", 2),
    real("z_beta_m", 2),
    real("beta_deg", 4),
    real("beta_x", 3),
    real("beta_y", 3),
    real("zpp_per_m", 8),
    real("h0_m", 2),
    real("x_split_m", 2),
];

const RUNOUT_FIELDS: &[Field] = &[
    text("path_id"),
    text("model"),
    real("p", 4),
    int("sd"),
    real("x_p", 5),
    real("dx_m", 2),
    real("x_runout_m", 2),
    real("s0_m", 2),
    real("alpha_deg", 4),
    real("delta_deg", 4),
    real("z_runout_m", 2),
    real("runout_x", 3),
    real("runout_y", 3),
];

const PROFILE_FIELDS: &[Field] = &[
    text("path_id"),
    int("i"),
    real("x_m", 2),
    real("s_m", 2),
    real("z_m", 3),
    real("map_x", 3),
    real("map_y", 3),
    real("slope_deg", 3),
];

const BETA_FIELDS: &[Field] = &[
    text("path_id"),
    text("name"),
    real("x_beta_m", 2),
    real("s_beta_m", 2),
    real("z_beta_m", 2),
    real("beta_deg", 4),
    real("zpp_per_m", 8),
    real("h0_m", 2),
];

/// paths.csv, and with the centrelines the `paths` map layer.
pub fn paths(report: &RunReport) -> Table {
    let mut t = Table::new("paths", PATH_FIELDS, Some(ShapeKind::Line));
    for r in &report.results {
        let p = r.profile.as_ref();
        let a = r.analysis.as_ref();
        let beta_map = a.zip(p).map(|(a, p)| p.map[a.beta.index]);
        let values = vec![
            r.id.clone().into(),
            r.name.clone().into(),
            r.status().into(),
            r.reversed.into(),
            r.line.as_deref().map(crate::profile::length).into(),
            p.map(|p| p.z_top() - p.z.last().unwrap()).into(),
            p.map(|p| p.z_top()).into(),
            a.map(|a| a.beta.x).into(),
            a.map(|a| a.beta.s).into(),
            a.map(|a| a.beta.z).into(),
            a.map(|a| a.beta.beta_deg).into(),
            beta_map.map(|c| c.x).into(),
            beta_map.map(|c| c.y).into(),
            a.map(|a| a.zpp).into(),
            a.map(|a| a.h0).into(),
            r.split_x.into(),
        ];
        t.push(values, r.line.clone().map(Shape::Line));
    }
    t
}

fn level_values(level: Level) -> (Value, Value) {
    match level {
        Level::P(p) => (p.into(), Value::Real(None)),
        Level::Sd(j) => (Value::Real(None), Value::Int(j as i64)),
    }
}

/// Each run-out of each path with its map position: runout.csv and the
/// point and line layers share it.
struct Placed<'a> {
    result: &'a PathResult,
    runout: &'a Runout,
    at: Coord<f64>,
    across: Option<Coord<f64>>,
}

fn placed(report: &RunReport) -> Vec<Placed<'_>> {
    let mut out = Vec::new();
    for r in &report.results {
        if let (Some(p), Some(a)) = (&r.profile, &r.analysis) {
            for ro in &a.runouts {
                let at = p.map_at(ro.x_m).expect("run-out lies on the profile");
                let across = p.direction_at(ro.x_m).map(|d| Coord { x: -d.y, y: d.x });
                out.push(Placed { result: r, runout: ro, at, across });
            }
        }
    }
    out
}

fn runout_values(model: &str, p: &Placed) -> Vec<Value> {
    let ro = p.runout;
    let (pv, sd) = level_values(ro.level);
    vec![
        p.result.id.clone().into(),
        model.into(),
        pv,
        sd,
        ro.ratio.into(),
        ro.dx_m.into(),
        ro.x_m.into(),
        ro.s0_m.into(),
        ro.alpha_deg.into(),
        ro.delta_deg.into(),
        ro.z_m.into(),
        p.at.x.into(),
        p.at.y.into(),
    ]
}

/// runout.csv rows, as points (`runout_points`) and as lines across the path
/// (`runout_lines`, `line_width` long, perpendicular to the path there).
pub fn runouts(report: &RunReport, model: &str, line_width: f64) -> (Table, Table) {
    let mut points = Table::new("runout_points", RUNOUT_FIELDS, Some(ShapeKind::Point));
    let mut lines = Table::new("runout_lines", RUNOUT_FIELDS, Some(ShapeKind::Line));
    for p in placed(report) {
        let values = runout_values(model, &p);
        if let Some(n) = p.across {
            let h = line_width / 2.0;
            lines.push(values.clone(), Some(Shape::Line(vec![p.at - n * h, p.at + n * h])));
        }
        points.push(values, Some(Shape::Point(p.at)));
    }
    (points, lines)
}

pub fn beta_points(report: &RunReport) -> Table {
    let mut t = Table::new("beta_points", BETA_FIELDS, Some(ShapeKind::Point));
    for r in &report.results {
        if let (Some(p), Some(a)) = (&r.profile, &r.analysis) {
            let b = &a.beta;
            let values = vec![
                r.id.clone().into(),
                r.name.clone().into(),
                b.x.into(),
                b.s.into(),
                b.z.into(),
                b.beta_deg.into(),
                a.zpp.into(),
                a.h0.into(),
            ];
            t.push(values, Some(Shape::Point(p.map[b.index])));
        }
    }
    t
}

pub fn profiles(report: &RunReport) -> Table {
    let mut t = Table::new("profiles", PROFILE_FIELDS, None);
    for r in &report.results {
        if let Some(p) = &r.profile {
            for i in 0..p.len() {
                let slope = (i > 0).then(|| p.slope_deg(i));
                let values = vec![
                    r.id.clone().into(),
                    i.into(),
                    p.x[i].into(),
                    p.s[i].into(),
                    p.z[i].into(),
                    p.map[i].x.into(),
                    p.map[i].y.into(),
                    slope.into(),
                ];
                t.push(values, None);
            }
        }
    }
    t
}
