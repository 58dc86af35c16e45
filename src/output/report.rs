//! report.html: one self-contained page on the run, readable without a
//! network or a script: the settings, every path with its scenarios (beta,
//! alpha, run-out, u_max, p_max, status), the long-profile plots inline,
//! and what failed and why. The figures are read from the same tables as
//! paths.csv and runout.csv, so the page and the files agree.
//!
//! The page is well-formed XML (polyglot HTML5), so any XML parser reads it.

use super::table::{format_real, Table, Value};
use std::fmt::Write;

/// Beyond this many paths the plots are linked, not inlined: the page
/// stays small enough for a browser.
pub const MAX_INLINE_PLOTS: usize = 200;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn real(t: &Table, row: usize, name: &str, decimals: usize) -> String {
    match t.get(row, name) {
        Some(Value::Real(r)) => format_real(*r, decimals),
        Some(_) => t.text(row, name),
        None => String::new(),
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;color:#222;max-width:1100px}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}\
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right;font-size:90%}\
td.t,th.t{text-align:left}tr.bad td{background:#fde8e8}\
h2{margin-top:1.6em;border-bottom:1px solid #ccc}figure{margin:1em 0}\
figure svg{max-width:100%;height:auto}";

/// The page. `settings` are (name, value) pairs; `plots[i]` is the SVG of
/// path i (empty where there is none) and `plot_files[i]` its file.
pub fn html(
    title: &str,
    settings: &[(String, String)],
    paths: &Table,
    runouts: &Table,
    plots: &[String],
    plot_files: &[String],
) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        esc(title),
        esc(title)
    );
    let n = paths.rows.len();
    let failed_paths: Vec<usize> = (0..n).filter(|&i| paths.text(i, "status") != "ok").collect();
    let failed_scenarios: Vec<usize> = (0..runouts.rows.len()).filter(|&j| runouts.text(j, "status") != "ok").collect();
    let _ = writeln!(
        s,
        "<p>{n} paths, {} failed; {} scenarios, {} failed.</p>",
        failed_paths.len(),
        runouts.rows.len(),
        failed_scenarios.len()
    );

    s.push_str("<h2>Settings</h2>\n<table>\n");
    for (k, v) in settings {
        let _ = writeln!(s, "<tr><th class=\"t\">{}</th><td class=\"t\">{}</td></tr>", esc(k), esc(v));
    }
    s.push_str("</table>\n");

    // Every path, one row per scenario.
    s.push_str("<h2>Paths</h2>\n<table>\n<tr><th class=\"t\">path</th><th class=\"t\">name</th><th>beta (°)</th><th class=\"t\">scenario</th><th>alpha (°)</th><th>run-out x (m)</th><th>past beta (m)</th><th>u max (m/s)</th><th>p max (kPa)</th><th class=\"t\">status</th></tr>\n");
    let mut by_path: std::collections::HashMap<String, Vec<usize>> = std::collections::HashMap::new();
    for j in 0..runouts.rows.len() {
        by_path.entry(runouts.text(j, "path_id")).or_default().push(j);
    }
    let mut shown: std::collections::HashSet<String> = std::collections::HashSet::new();
    for i in 0..n {
        let id = paths.text(i, "path_id");
        // Duplicate ids (each its own error) show their scenarios once.
        let rows: Vec<usize> =
            if shown.insert(id.clone()) { by_path.get(&id).cloned().unwrap_or_default() } else { Vec::new() };
        let span = rows.len().max(1);
        let head = format!(
            "<td class=\"t\" rowspan=\"{span}\"><a href=\"#path-{i}\">{}</a></td><td class=\"t\" rowspan=\"{span}\">{}</td><td rowspan=\"{span}\">{}</td>",
            esc(&id),
            esc(&paths.text(i, "name")),
            real(paths, i, "beta_deg", 1)
        );
        if rows.is_empty() {
            let _ = writeln!(
                s,
                "<tr class=\"bad\">{head}<td colspan=\"6\"></td><td class=\"t\">{}</td></tr>",
                esc(&paths.text(i, "status"))
            );
        }
        for (k, &j) in rows.iter().enumerate() {
            let status = runouts.text(j, "status");
            let class = if status == "ok" { "" } else { " class=\"bad\"" };
            let _ = writeln!(
                s,
                "<tr{class}>{}<td class=\"t\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"t\">{}</td></tr>",
                if k == 0 { head.as_str() } else { "" },
                esc(&runouts.text(j, "scenario")),
                real(runouts, j, "alpha_deg", 2),
                real(runouts, j, "x_runout_m", 0),
                real(runouts, j, "dx_m", 0),
                real(runouts, j, "umax_ms", 1),
                real(runouts, j, "pmax_kpa", 0),
                esc(&status)
            );
        }
    }
    s.push_str("</table>\n");

    s.push_str("<h2>Failures</h2>\n");
    if failed_paths.is_empty() && failed_scenarios.is_empty() {
        s.push_str("<p>None: every path and scenario has its results.</p>\n");
    } else {
        s.push_str("<ul>\n");
        for &i in &failed_paths {
            let _ = writeln!(s, "<li>path {}: {}</li>", esc(&paths.text(i, "path_id")), esc(&paths.text(i, "status")));
        }
        for &j in &failed_scenarios {
            let _ = writeln!(
                s,
                "<li>path {}, {}: {}</li>",
                esc(&runouts.text(j, "path_id")),
                esc(&runouts.text(j, "scenario")),
                esc(&runouts.text(j, "status"))
            );
        }
        s.push_str("</ul>\n");
    }

    s.push_str("<h2>Long profiles</h2>\n");
    if n > MAX_INLINE_PLOTS {
        let _ = writeln!(s, "<p>{n} paths: the plots are linked (more than {MAX_INLINE_PLOTS} would make the page too large to open).</p>");
    }
    for i in 0..n {
        let _ = writeln!(s, "<figure id=\"path-{i}\">");
        match (plots.get(i), plot_files.get(i)) {
            (Some(svg), _) if n <= MAX_INLINE_PLOTS && !svg.is_empty() => {
                s.push_str(svg.trim_end());
                s.push('\n');
            }
            (_, Some(file)) if !file.is_empty() => {
                let _ = writeln!(s, "<a href=\"{}\">{}</a>", esc(file), esc(file));
            }
            _ => s.push_str("<p>no profile</p>\n"),
        }
        let _ = writeln!(s, "<figcaption>path {}</figcaption>\n</figure>", esc(&paths.text(i, "path_id")));
    }
    s.push_str("</body>\n</html>\n");
    s
}
