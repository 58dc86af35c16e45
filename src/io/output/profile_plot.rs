//! Long-profile plots, one SVG per path: the terrain with its beta point,
//! split point and the alpha line and run-out point of every level above,
//! and the design (and maximum-drag) speed along the path below.

use super::options::OutputOptions;
use super::palette::scenario_hex;
use super::svg::{document, Axis, Chart};
use crate::outcome::PathOutcome;
use crate::science::analysis::BetaSource;
use crate::science::analysis::Bound;

const W: f64 = 900.0;
const H: f64 = 640.0;

/// The plot of one path, or None where it has no profile.
pub fn long_profile(r: &PathOutcome, opts: &OutputOptions) -> Option<String> {
    let model = &opts.model;
    let p = r.profile.as_ref()?;
    let x_axis = Axis::nice(0.0, p.x_end(), 10.0);
    let (zmin, zmax) = p.z.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| (a.min(z), b.max(z)));
    let mut terrain = Chart::new(W, H, [75.0, 25.0, 50.0, 290.0], x_axis, Axis::nice(zmin, zmax, 6.0));
    terrain.grid("", "elevation z (m)");
    terrain.polyline(p.x.iter().cloned().zip(p.z.iter().cloned()), "stroke=\"#6b4f2a\" stroke-width=\"1.6\"");
    let analysis = r.analysis.as_ref().ok();
    let u_max = analysis
        .map(|a| {
            a.scenarios.iter().filter_map(|s| s.speeds()).map(|s| s.max(Bound::Design).1.sqrt()).fold(0.0, f64::max)
        })
        .unwrap_or(0.0);
    let mut speed = Chart::new(W, H, [75.0, 25.0, 390.0, 45.0], x_axis, Axis::nice(0.0, u_max.max(1.0), 5.0));
    speed.grid("horizontal distance from the top x (m)", "speed u (m/s)");
    // Labels go on once every line is drawn, where they cover none: (spots
    // in pixels, style, text).
    type Spots = Vec<(f64, f64, &'static str)>;
    let mut labels: Vec<(Spots, String, String)> = Vec::new();
    if let Some(sx) = r.split_x {
        let (t, b) = (terrain.top, terrain.height - terrain.bottom);
        let x = terrain.px(sx);
        terrain.line((x, t), (x, b), "stroke=\"#888\" stroke-dasharray=\"4 3\"");
        let mut spots = vec![(x + 4.0, t + 14.0, "start"), (x - 4.0, t + 14.0, "end")];
        spots.extend(super::svg::Chart::around(x, t + 30.0));
        labels.push((spots, "fill=\"#555\"".into(), "split point".into()));
    }
    let mut legend: Vec<(usize, String, String)> = Vec::new();
    if let Some(a) = analysis {
        // The release point of the speed model, where the mass starts.
        if let Some(sp) = a.scenarios.iter().find_map(|s| s.speeds()).filter(|sp| sp.release > 0) {
            let (x, z) = (p.x[sp.release], p.z[sp.release]);
            terrain.circle(x, z, 3.5, "#333333");
            let spots = super::svg::Chart::around(terrain.px(x), terrain.py(z));
            labels.push((spots, "fill=\"#333\"".into(), "release point".into()));
        }
        for (scenario, placed) in a.placed() {
            let ro = &placed.runout;
            let colour = scenario_hex(opts.rank(scenario.level), opts.levels.len());
            terrain.polyline(
                [(0.0, p.z_top()), (ro.x_m, ro.z_m)],
                &format!("stroke=\"{colour}\" stroke-dasharray=\"6 4\" stroke-width=\"1\""),
            );
            terrain.circle(ro.x_m, ro.z_m, 3.5, &colour);
            if let Ok(sp) = &placed.speeds {
                let line = |bound: Bound| -> Vec<(f64, f64)> {
                    (0..p.len())
                        .take_while(|&i| p.s[i] < ro.s0_m)
                        .map(|i| (p.x[i], sp.u2_at(bound, i).sqrt()))
                        .chain(std::iter::once((ro.x_m, 0.0)))
                        .collect()
                };
                speed.polyline(line(Bound::Design), &format!("stroke=\"{colour}\" stroke-width=\"1.4\""));
                speed.polyline(line(Bound::Drag), &format!("stroke=\"{colour}\" stroke-dasharray=\"2 3\""));
            }
            let rank = opts.rank(scenario.level);
            legend.push((rank, format!("stroke=\"{colour}\" stroke-width=\"2\""), scenario.level.label()));
        }
        let b = &a.beta;
        terrain.circle(b.x, b.z, 4.5, "#0057c8");
        let spots = super::svg::Chart::around(terrain.px(b.x), terrain.py(b.z));
        let text = match a.beta_source {
            BetaSource::Rule => format!("beta = {:.1}°", b.beta_deg),
            BetaSource::Given => format!("beta given = {:.1}°", b.beta_deg),
        };
        labels.insert(0, (spots, "fill=\"#0057c8\"".into(), text));
        // A given beta point: the rule's beside it, hollow, for comparison.
        if let Some(rule) = a.beta_rule.filter(|_| a.beta_source == BetaSource::Given) {
            terrain.ring(rule.x, rule.z, 5.5, "#0057c8");
            let spots = super::svg::Chart::around(terrain.px(rule.x), terrain.py(rule.z));
            labels.insert(1, (spots, "fill=\"#0057c8\"".into(), format!("beta by the rule = {:.1}°", rule.beta_deg)));
        }
        if a.placed().next().is_none() {
            speed.label(
                &[(speed.px(0.5 * (speed.x.lo + speed.x.hi)), speed.top + 40.0, "middle")],
                "fill=\"#a00\"",
                "no run-out placed: see runout.csv",
            );
        }
    }
    for (spots, style, text) in labels {
        terrain.label(&spots, &style, &text);
    }
    // The scenarios in the legend by rank, the shortest run-out first.
    legend.sort_by_key(|(rank, _, _)| *rank);
    let mut legend: Vec<(String, String)> = legend.into_iter().map(|(_, style, text)| (style, text)).collect();
    if !legend.is_empty() {
        // The bounds' line styles are legend entries, like the scenarios.
        legend.push(("stroke=\"#555\" stroke-width=\"1.4\"".into(), "no drag (design)".into()));
        legend.push(("stroke=\"#555\" stroke-dasharray=\"2 3\"".into(), "maximum drag".into()));
        draw_legend(&mut speed, &legend);
    }
    let title = format!("{}: long profile, model {model}", crate::outcome::label(&r.id, &r.name));
    Some(document(W, H, &title, &[terrain, speed]))
}

/// A legend of line samples and their names, in a corner of the chart
/// where it covers no line (top right first), else wherever in the chart it
/// covers none.
fn draw_legend(chart: &mut super::svg::Chart, entries: &[(String, String)]) {
    let width = 32.0 + entries.iter().map(|(_, t)| 7.0 * t.chars().count() as f64).fold(0.0, f64::max);
    let height = 8.0 + 16.0 * entries.len() as f64;
    let (right, left) = (chart.width - chart.right - width - 6.0, chart.left + 6.0);
    let (top, bottom) = (chart.top + 6.0, chart.height - chart.bottom - height - 6.0);
    let corners = [(right, top), (left, top), (right, bottom), (left, bottom)];
    // Else anywhere in the chart clear of its lines, right to left and top
    // to bottom (under the speed curves' plateau, as a rule).
    let scan = (0..=((right - left) / 10.0) as usize).flat_map(|i| {
        (0..=((bottom - top).max(0.0) / 8.0) as usize).map(move |j| (right - 10.0 * i as f64, top + 8.0 * j as f64))
    });
    let (x0, top) = corners
        .into_iter()
        .chain(scan)
        .find(|&(x, y)| chart.is_free((x, y, x + width, y + height)))
        .unwrap_or(corners[0]);
    chart.raw(&format!(
        "<rect x=\"{x0:.1}\" y=\"{top:.1}\" width=\"{width:.1}\" height=\"{height:.1}\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#bbb\"/>"
    ));
    chart.reserve((x0, top, x0 + width, top + height));
    for (k, (style, text)) in entries.iter().enumerate() {
        let y = top + 16.0 + 16.0 * k as f64;
        chart.raw(&format!(
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" {style}/>",
            x0 + 6.0,
            y - 4.0,
            x0 + 24.0,
            y - 4.0
        ));
        chart.text(x0 + 30.0, y, "start", "", text);
    }
}

/// Longest stem of a plot's file name (bytes), well under the 255 of most
/// file systems.
const MAX_STEM: usize = 80;

/// A file name for each path's plot: the id with anything but letters,
/// digits, '-', '_' and '.' replaced, capped in length, and a hash of the
/// id added where the name was changed or would collide with another's, so
/// that every path gets its own file whatever its id.
pub fn file_names(ids: &[&str]) -> Vec<String> {
    let clean: Vec<String> = ids
        .iter()
        .map(|id| {
            let mut c: String =
                id.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
            // No hidden files, no empty names, no name Windows keeps for
            // a device (CON, aux.x, ...).
            if c.is_empty() || c.starts_with('.') || windows_device(&c) {
                c.insert(0, '_');
            }
            c.truncate(MAX_STEM);
            // Windows drops a name's trailing dots.
            if c.ends_with('.') {
                c.push('_');
            }
            c
        })
        .collect();
    // How many distinct ids share each cleaned name, letter case aside:
    // the file systems of Windows and macOS do not tell `A` from `a`.
    let mut counts: std::collections::HashMap<String, std::collections::HashSet<&str>> = Default::default();
    for (id, c) in ids.iter().zip(&clean) {
        counts.entry(c.to_ascii_lowercase()).or_default().insert(id);
    }
    let mut names: Vec<String> = ids
        .iter()
        .zip(&clean)
        .map(|(id, c)| {
            if counts[&c.to_ascii_lowercase()].len() > 1 || c != id {
                format!("{c}_{:016x}.svg", crate::outcome::stable_hash(id))
            } else {
                format!("{c}.svg")
            }
        })
        .collect();
    // Equal ids (reported as duplicates) still get files of their own.
    let mut seen = std::collections::HashSet::new();
    for (i, n) in names.iter_mut().enumerate() {
        if !seen.insert(n.to_ascii_lowercase()) {
            *n = format!("{}_{i}.svg", n.trim_end_matches(".svg"));
        }
    }
    names
}

/// Whether Windows reserves `stem` for a device: CON, PRN, AUX, NUL, COM0
/// to COM9 and LPT0 to LPT9, in any case, alone or before a dot.
fn windows_device(stem: &str) -> bool {
    let base = stem.split('.').next().unwrap_or("").to_ascii_uppercase();
    matches!(base.as_str(), "CON" | "PRN" | "AUX" | "NUL")
        || (base.len() == 4
            && (base.starts_with("COM") || base.starts_with("LPT"))
            && base.as_bytes()[3].is_ascii_digit())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path released below a flat crest has its release point marked.
    #[test]
    fn the_release_point_is_marked() {
        use crate::science::analysis::{analyse, Config, PathOverrides, RunoutModel};
        let t = |d: f64| d.to_radians().tan();
        let (b, a) = (2.0 * t(35.0) - t(10.0), (t(35.0) - t(10.0)) / 1000.0);
        let z = move |x: f64| 3000.0 - b * (x - 20.0).max(0.0) + a * (x - 20.0).max(0.0).powi(2);
        let profile = crate::science::profile::Profile::along_x(z, 2200.0, 10.0);
        let model = RunoutModel::Gumbel {
            name: "western-norway".into(),
            distribution: crate::science::runout::gumbel::Gumbel { u: 0.14, b: 0.08 },
            probabilities: vec![0.5],
            resampled: vec![],
        };
        let analysis = analyse(&profile, None, &Config::with_model(model), PathOverrides::default()).unwrap();
        assert_eq!(analysis.scenarios[0].speeds().unwrap().release, 2);
        let r = PathOutcome {
            index: 0,
            id: "crest".into(),
            name: String::new(),
            attributes: Default::default(),
            reversed: false,
            line: None,
            profile: Some(profile),
            split_x: None,
            range: None,
            range_model: None,
            analysis: Ok(analysis),
        };
        let opts = OutputOptions::for_levels(vec![crate::science::runout::Level::P(0.5)]);
        let svg = long_profile(&r, &opts).unwrap();
        assert!(svg.contains(">release point<"), "{svg}");
    }

    #[test]
    fn file_names_are_safe_and_distinct() {
        let long = "x".repeat(300);
        let ids = ["a/b", "a:b", "ok", "", "..", long.as_str(), "ok"];
        let names = file_names(&ids);
        assert_eq!(names[2], "ok.svg");
        assert_eq!(names[6], "ok_6.svg");
        assert!(names[0].starts_with("a_b_") && names[1].starts_with("a_b_") && names[0] != names[1]);
        assert!(names[3].starts_with("__") && names[4].starts_with("_.._"));
        assert!(names[5].len() <= MAX_STEM + 21, "{}", names[5]);
        let unique: std::collections::HashSet<_> = names.iter().collect();
        assert_eq!(unique.len(), names.len());
        // Names Windows and macOS take: no device names, no trailing dot,
        // none that differ only by letter case.
        let ids = ["CON", "aux.x", "com1", "COM10", "trail.", "Gar", "gar", "Kot"];
        let names = file_names(&ids);
        assert!(names[0].starts_with("_CON_") && names[1].starts_with("_aux.x_") && names[2].starts_with("_com1_"));
        assert_eq!(names[3], "COM10.svg");
        assert!(names[4].starts_with("trail._") && !names[4].contains(".."), "{}", names[4]);
        assert!(names[5].starts_with("Gar_") && names[6].starts_with("gar_"));
        assert_ne!(names[5].to_lowercase(), names[6].to_lowercase());
        assert_eq!(names[7], "Kot.svg");
        // FNV-1a of "a" (the published test vector).
        assert_eq!(crate::outcome::stable_hash("a"), 0xaf63dc4c8601ec8c);
    }
}
