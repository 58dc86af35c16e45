//! The run's tables and map layers, built from the path results. Columns are
//! defined here once for CSV, GeoJSON and GeoPackage alike.

use super::csv::Emit;
use super::table::{boolean, int, real, text, Field, Shape, ShapeKind, Table, Value};
use crate::analysis::RunoutSpeed;
use crate::job::{Job, ZoneBound};
use crate::pipeline::{PathResult, RunReport};
use crate::profile::Profile;
use crate::runout::{Level, Runout};
use crate::zones::{stretches, Classes};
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
    real("mu_bar", 5),
    real("mu_bar_drag", 5),
    real("mu0", 4),
    real("n", 4),
    real("d0_per_m", 7),
    real("d0_drag_per_m", 7),
    real("umax_ms", 2),
    real("umax_drag_ms", 2),
    real("s_umax_m", 2),
    real("umax_x", 3),
    real("umax_y", 3),
    real("umax_over_sqrt_s0", 4),
    real("pmax_kpa", 2),
];

pub const SPEED_FIELDS: &[Field] = &[
    text("path_id"),
    text("model"),
    real("p", 4),
    int("sd"),
    int("i"),
    real("x_m", 2),
    real("s_m", 2),
    real("z_m", 2),
    real("mu", 5),
    real("u_ms", 3),
    real("u_drag_ms", 3),
    real("p_kpa", 3),
    real("p_drag_kpa", 3),
];

const SPEED_ZONE_FIELDS: &[Field] = &[
    text("path_id"),
    text("model"),
    real("p", 4),
    int("sd"),
    text("bound"),
    int("class_index"),
    text("class"),
    real("u_from", 2),
    real("u_to", 2),
    real("s_from_m", 2),
    real("s_to_m", 2),
    real("u_max_ms", 2),
    real("p_max_kpa", 2),
];

const PRESSURE_ZONE_FIELDS: &[Field] = &[
    text("path_id"),
    text("model"),
    real("p", 4),
    int("sd"),
    text("bound"),
    int("class_index"),
    text("class"),
    text("zone"),
    real("p_from_kpa", 2),
    real("p_to_kpa", 2),
    real("s_from_m", 2),
    real("s_to_m", 2),
    real("u_max_ms", 2),
    real("p_max_kpa", 2),
];

pub const PROFILE_FIELDS: &[Field] = &[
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
        Level::Observed => (Value::Real(None), Value::Real(None)),
    }
}

/// Each run-out of each path with its map position: runout.csv and the
/// point and line layers share it.
struct Placed<'a> {
    result: &'a PathResult,
    profile: &'a Profile,
    runout: &'a Runout,
    speed: Option<&'a RunoutSpeed>,
    at: Coord<f64>,
    across: Option<Coord<f64>>,
}

fn placed(report: &RunReport) -> Vec<Placed<'_>> {
    let mut out = Vec::new();
    for r in &report.results {
        if let (Some(p), Some(a)) = (&r.profile, &r.analysis) {
            for (ro, sp) in a.runouts.iter().zip(&a.speeds) {
                let at = p.map_at(ro.x_m).expect("run-out lies on the profile");
                let across = p.direction_at(ro.x_m).map(|d| Coord { x: -d.y, y: d.x });
                out.push(Placed { result: r, profile: p, runout: ro, speed: sp.as_ref().ok(), at, across });
            }
        }
    }
    out
}

fn runout_values(model: &str, p: &Placed, rho: f64) -> Vec<Value> {
    let ro = p.runout;
    let (pv, sd) = level_values(ro.level);
    let sp = p.speed;
    let umax = sp.map(|s| s.design_max());
    let umax_at = umax.map(|(i, _)| p.profile.map[i]);
    let mut values = vec![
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
    ];
    values.extend([
        sp.map(|s| s.design.friction.mu_bar).into(),
        sp.map(|s| s.drag.friction.mu_bar).into(),
        sp.map(|s| s.mu0).into(),
        sp.map(|s| s.n).into(),
        sp.map(|s| s.design.d0).into(),
        sp.map(|s| s.drag.d0).into(),
        umax.map(|(_, u2)| u2.sqrt()).into(),
        sp.map(|s| s.drag_max_u2().sqrt()).into(),
        umax.map(|(i, _)| p.profile.s[i]).into(),
        umax_at.map(|c| c.x).into(),
        umax_at.map(|c| c.y).into(),
        umax.map(|(_, u2)| u2.sqrt() / ro.s0_m.sqrt()).into(),
        umax.map(|(_, u2)| kpa(rho, u2)).into(),
    ]);
    values
}

/// Impact pressure P = rho u^2 in kPa (MODEL.md section 4).
fn kpa(rho: f64, u2: f64) -> f64 {
    rho * u2 / 1000.0
}

/// runout.csv rows, as points (`runout_points`) and as lines across the path
/// (`runout_lines`, `line_width` long, perpendicular to the path there).
pub fn runouts(report: &RunReport, model: &str, line_width: f64, rho: f64) -> (Table, Table) {
    let mut points = Table::new("runout_points", RUNOUT_FIELDS, Some(ShapeKind::Point));
    let mut lines = Table::new("runout_lines", RUNOUT_FIELDS, Some(ShapeKind::Line));
    for p in placed(report) {
        let values = runout_values(model, &p, rho);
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

/// profiles.csv rows, straight to `emit`: one per path and profile point.
pub fn profile_rows(report: &RunReport, emit: &mut Emit) -> Result<(), String> {
    for r in &report.results {
        if let Some(p) = &r.profile {
            for i in 0..p.len() {
                let slope = (i > 0).then(|| p.slope_deg(i));
                emit(&[
                    r.id.clone().into(),
                    i.into(),
                    p.x[i].into(),
                    p.s[i].into(),
                    p.z[i].into(),
                    p.map[i].x.into(),
                    p.map[i].y.into(),
                    slope.into(),
                ])?;
            }
        }
    }
    Ok(())
}

/// speeds.csv: for each run-out, the speeds at every profile point from the
/// top down to the run-out point, and the run-out point itself (u = 0).
/// Rows go straight to `emit`: this is the largest table of a run.
pub fn speed_rows(report: &RunReport, model: &str, rho: f64, emit: &mut Emit) -> Result<(), String> {
    for p in placed(report) {
        let Some(sp) = p.speed else { continue };
        let (pv, sd) = level_values(p.runout.level);
        let prof = p.profile;
        let u2_at = |u2: &[f64], i: usize| u2.get(i).copied().unwrap_or(0.0);
        let mut row = |i: Value, x: f64, s: f64, z: f64, u2: f64, u2_drag: f64| {
            emit(&[
                p.result.id.clone().into(),
                model.into(),
                pv.clone(),
                sd.clone(),
                i,
                x.into(),
                s.into(),
                z.into(),
                sp.design.friction.at(s).into(),
                u2.sqrt().into(),
                u2_drag.sqrt().into(),
                kpa(rho, u2).into(),
                kpa(rho, u2_drag).into(),
            ])
        };
        for i in (0..prof.len()).take_while(|&i| prof.s[i] < p.runout.s0_m) {
            row(i.into(), prof.x[i], prof.s[i], prof.z[i], u2_at(&sp.design.u2, i), u2_at(&sp.drag.u2, i))?;
        }
        row(Value::Real(None), p.runout.x_m, p.runout.s0_m, p.runout.z_m, 0.0, 0.0)?;
    }
    Ok(())
}

/// Speed and pressure zones (MODEL.md section 5): the stretches of each path
/// and run-out in one class, as lines, and as polygons of the path's width
/// where it has one (`width` attribute, else `--zone-width`).
pub struct Zones {
    pub speed_lines: Table,
    pub pressure_lines: Table,
    pub speed_polygons: Table,
    pub pressure_polygons: Table,
}

/// Zone names of the Swiss convention, for pressure zones of three classes.
const SWISS_ZONES: [&str; 3] = ["yellow", "blue", "red"];

pub fn zones(report: &RunReport, job: &Job) -> Zones {
    let model = job.model.name();
    let speed_classes = Classes::speed(&job.speed_breaks);
    let pressure_classes = Classes::pressure(&job.pressure_breaks, job.rho);
    let mut z = Zones {
        speed_lines: Table::new("speed_zones", SPEED_ZONE_FIELDS, Some(ShapeKind::Line)),
        pressure_lines: Table::new("pressure_zones", PRESSURE_ZONE_FIELDS, Some(ShapeKind::Line)),
        speed_polygons: Table::new("speed_zone_polygons", SPEED_ZONE_FIELDS, Some(ShapeKind::MultiPolygon)),
        pressure_polygons: Table::new("pressure_zone_polygons", PRESSURE_ZONE_FIELDS, Some(ShapeKind::MultiPolygon)),
    };
    let bound = match job.zone_bound {
        ZoneBound::NoDrag => "no-drag",
        ZoneBound::MaxDrag => "max-drag",
    };
    for p in placed(report) {
        let Some(sp) = p.speed else { continue };
        let run = match job.zone_bound {
            ZoneBound::NoDrag => &sp.design,
            ZoneBound::MaxDrag => &sp.drag,
        };
        let track = &p.result.analysis.as_ref().expect("a placed run-out has its analysis").track;
        let width = p.result.attributes.width.filter(|w| *w > 0.0).or(job.zone_width);
        let (pv, sd) = level_values(p.runout.level);
        let head = |values: &mut Vec<Value>| {
            values.extend([p.result.id.clone().into(), model.into(), pv.clone(), sd.clone(), bound.into()]);
        };
        for (classes, pressure) in [(&speed_classes, false), (&pressure_classes, true)] {
            for st in stretches(run, track, classes) {
                let (x0, x1) = (p.profile.x_at_s(st.s_from), p.profile.x_at_s(st.s_to));
                // The centreline's own vertices, not every profile station.
                let path_line = p.result.line.as_deref().unwrap_or_default();
                let Some(line) = x0.zip(x1).and_then(|(a, b)| crate::profile::sub_line(path_line, a, b)) else {
                    continue;
                };
                let (lo, hi) = classes.bounds(st.class);
                let mut values = Vec::new();
                head(&mut values);
                values.push(st.class.into());
                if pressure {
                    values.push(classes.label(st.class, "kPa").into());
                    let name = if classes.count() == 3 {
                        SWISS_ZONES[st.class].to_string()
                    } else {
                        format!("zone {}", st.class)
                    };
                    values.push(name.into());
                } else {
                    values.push(classes.label(st.class, "m/s").into());
                }
                values.extend([
                    lo.into(),
                    hi.into(),
                    st.s_from.into(),
                    st.s_to.into(),
                    st.u2_max.sqrt().into(),
                    kpa(job.rho, st.u2_max).into(),
                ]);
                let (lines, polys) = if pressure {
                    (&mut z.pressure_lines, &mut z.pressure_polygons)
                } else {
                    (&mut z.speed_lines, &mut z.speed_polygons)
                };
                if let Some(w) = width {
                    polys.push(values.clone(), Some(Shape::MultiPolygon(band(&line, w))));
                }
                lines.push(values, Some(Shape::Line(line)));
            }
        }
    }
    z
}

/// The class names of a zone layer, in class order; empty for other layers.
pub fn class_labels(layer: &str, job: &Job) -> Vec<String> {
    let (classes, unit) = match layer {
        "speed_zones" | "speed_zone_polygons" => (Classes::speed(&job.speed_breaks), "m/s"),
        "pressure_zones" | "pressure_zone_polygons" => (Classes::pressure(&job.pressure_breaks, job.rho), "kPa"),
        _ => return Vec::new(),
    };
    let swiss = unit == "kPa" && classes.count() == SWISS_ZONES.len();
    (0..classes.count())
        .map(|k| {
            let label = classes.label(k, unit);
            if swiss {
                format!("{} ({label})", SWISS_ZONES[k])
            } else {
                label
            }
        })
        .collect()
}

/// A stretch buffered to `width` across, with flat ends; rings wound as
/// RFC 7946 asks (outer rings anticlockwise).
fn band(line: &[Coord<f64>], width: f64) -> Vec<Vec<Vec<Coord<f64>>>> {
    use geo::algorithm::buffer::{Buffer, BufferStyle, LineCap, LineJoin};
    use geo::orient::{Direction, Orient};
    let ls = geo::LineString::from(line.to_vec());
    let style = BufferStyle::new(width / 2.0).line_cap(LineCap::Butt).line_join(LineJoin::Miter(2.0));
    ls.buffer_with_style(style)
        .orient(Direction::Default)
        .0
        .into_iter()
        .map(|poly| {
            let (ext, holes) = poly.into_inner();
            std::iter::once(ext).chain(holes).map(|r| r.0).collect()
        })
        .collect()
}
