//! Long-profile plots, one SVG per path: the terrain with its beta point,
//! split point and the alpha line and run-out point of every level above,
//! and the design (and maximum-drag) speed along the path below.

use super::svg::{document, Axis, Chart};
use crate::pipeline::PathResult;
use crate::runout::Level;

/// Colours of the run-out levels, in model order.
const LEVEL_COLOURS: [&str; 8] =
    ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666"];

const W: f64 = 900.0;
const H: f64 = 640.0;

fn level_label(l: Level) -> String {
    match l {
        Level::P(p) => format!("p = {p}"),
        Level::Sd(j) => format!("{j:+} SD"),
        Level::Observed => "observed".into(),
    }
}

/// The plot of one path, or None where it has no profile.
pub fn long_profile(r: &PathResult, model: &str) -> Option<String> {
    let p = r.profile.as_ref()?;
    let x_axis = Axis::nice(0.0, p.x_end(), 10.0);
    let (zmin, zmax) = p.z.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| (a.min(z), b.max(z)));
    let mut terrain = Chart::new(W, H, [75.0, 25.0, 50.0, 290.0], x_axis, Axis::nice(zmin, zmax, 6.0));
    terrain.grid("", "elevation z (m)");
    terrain.polyline(p.x.iter().cloned().zip(p.z.iter().cloned()), "stroke=\"#6b4f2a\" stroke-width=\"1.6\"");
    let u_max = r
        .analysis
        .as_ref()
        .map(|a| a.speeds.iter().flatten().map(|s| s.design_max().1.sqrt()).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let mut speed = Chart::new(W, H, [75.0, 25.0, 390.0, 45.0], x_axis, Axis::nice(0.0, u_max.max(1.0), 5.0));
    speed.grid("horizontal distance from the top x (m)", "speed u (m/s)");
    if let Some(sx) = r.split_x {
        let (t, b) = (terrain.top, terrain.height - terrain.bottom);
        let x = terrain.px(sx);
        terrain.raw(&format!(
            "<line x1=\"{x:.1}\" y1=\"{t:.1}\" x2=\"{x:.1}\" y2=\"{b:.1}\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>"
        ));
        terrain.text(x + 4.0, t + 14.0, "start", "fill=\"#555\"", "split point");
    }
    let mut legend = 0;
    if let Some(a) = &r.analysis {
        for (k, (ro, sp)) in a.runouts.iter().zip(&a.speeds).enumerate() {
            let colour = LEVEL_COLOURS[k % LEVEL_COLOURS.len()];
            terrain.polyline(
                [(0.0, p.z_top()), (ro.x_m, ro.z_m)],
                &format!("stroke=\"{colour}\" stroke-dasharray=\"6 4\" stroke-width=\"1\""),
            );
            terrain.circle(ro.x_m, ro.z_m, 3.5, colour);
            if let Ok(sp) = sp {
                let line = |u2: &[f64]| -> Vec<(f64, f64)> {
                    (0..p.len())
                        .take_while(|&i| p.s[i] < ro.s0_m)
                        .map(|i| (p.x[i], u2.get(i).copied().unwrap_or(0.0).sqrt()))
                        .chain(std::iter::once((ro.x_m, 0.0)))
                        .collect()
                };
                speed.polyline(line(&sp.design.u2), &format!("stroke=\"{colour}\" stroke-width=\"1.4\""));
                speed.polyline(line(&sp.drag.u2), &format!("stroke=\"{colour}\" stroke-dasharray=\"2 3\""));
            }
            let (lx, ly) = (speed.width - speed.right - 120.0, speed.top + 16.0 + 16.0 * legend as f64);
            speed.raw(&format!(
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"2\"/>",
                lx,
                ly - 4.0,
                lx + 18.0,
                ly - 4.0
            ));
            speed.text(lx + 24.0, ly, "start", "", &level_label(ro.level));
            legend += 1;
        }
        let b = &a.beta;
        terrain.circle(b.x, b.z, 4.5, "#0057c8");
        terrain.text(
            terrain.px(b.x) + 7.0,
            terrain.py(b.z) - 7.0,
            "start",
            "fill=\"#0057c8\"",
            &format!("beta = {:.1} deg", b.beta_deg),
        );
    }
    if legend > 0 {
        speed.text(
            speed.left + 8.0,
            speed.top + 16.0,
            "start",
            "fill=\"#555\"",
            "solid: no drag (design), dotted: maximum drag",
        );
    }
    let title = format!("{}: long profile, model {model}", crate::input::paths::label(&r.id, &r.name));
    Some(document(W, H, &title, &[terrain, speed]))
}

/// A file name for a path's plot: the id with anything but letters, digits,
/// '-', '_' and '.' replaced, and the path's position added where two ids
/// would give the same name.
pub fn file_names(ids: &[&str]) -> Vec<String> {
    let clean: Vec<String> = ids
        .iter()
        .map(|id| {
            let c: String =
                id.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
            // No hidden files, no empty names.
            if c.is_empty() || c.starts_with('.') {
                format!("_{c}")
            } else {
                c
            }
        })
        .collect();
    clean
        .iter()
        .enumerate()
        .map(
            |(i, c)| {
                if clean.iter().filter(|o| *o == c).count() > 1 {
                    format!("{c}_{i}.svg")
                } else {
                    format!("{c}.svg")
                }
            },
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_are_safe_and_distinct() {
        assert_eq!(
            file_names(&["a/b", "a:b", "ok", "", ".."]),
            vec!["a_b_0.svg", "a_b_1.svg", "ok.svg", "_.svg", "_...svg"]
        );
    }
}
