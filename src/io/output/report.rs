//! report.html: one self-contained page on the run, readable without a
//! network or a script: the settings, every path with its scenarios (beta,
//! alpha, run-out, u_max, p_max, status), the long-profile plots inline,
//! and what failed and why. The figures are read from the same tables as
//! paths.csv and runout.csv, so the page and the files agree.
//!
//! The page is well-formed XML (polyglot HTML5), so any XML parser reads it.

use super::palette::scenario_hex;
use super::svg::escape as esc;
use super::table::{format_real, Table, Value};
use crate::io::output::error::WriteError;
use crate::science::numbers::count;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Beyond this many paths the plots are linked, not inlined: the page
/// stays small enough for a browser.
pub const MAX_INLINE_PLOTS: usize = 200;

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

/// report.html being written as the run's paths finish. The paths' rows,
/// the failures and the figures go to three part files beside it, joined
/// under the head and the run's summary at the end: nothing grows in
/// memory with the number of paths.
pub struct ReportFile {
    path: PathBuf,
    title: String,
    settings: Vec<(String, String)>,
    inline: bool,
    /// The run's number of scenarios: their colours.
    scenario_count: usize,
    rows: Part,
    failures: Part,
    figures: Part,
    tally: Tally,
}

/// One part file of the page.
struct Part {
    path: PathBuf,
    out: BufWriter<File>,
}

fn io(e: std::io::Error) -> WriteError {
    e.into()
}

impl Part {
    fn create(path: PathBuf) -> Result<Part, WriteError> {
        Ok(Part { out: BufWriter::new(File::create(&path).map_err(io)?), path })
    }

    fn push(&mut self, s: &str) -> Result<(), WriteError> {
        self.out.write_all(s.as_bytes()).map_err(io)
    }

    /// Appends the part to `to`, and removes it.
    fn copy_into(self, to: &mut impl std::io::Write) -> Result<(), WriteError> {
        let Part { path, out } = self;
        drop(out.into_inner().map_err(|e| io(e.into_error()))?);
        std::io::copy(&mut File::open(&path).map_err(io)?, to).map_err(io)?;
        std::fs::remove_file(&path).map_err(io)
    }
}

/// What a reviewer must know of a run-out before reading its numbers: it
/// lies outside the model (up a valley's far side), or on the straight
/// extension past the drawn end.
fn marks(runouts: &Table, j: usize) -> String {
    let mut m = Vec::new();
    if runouts.text(j, "standing") == crate::science::analysis::Standing::OutsideModel.word() {
        m.push(format!("outside the model: {} m above the beta point", real(runouts, j, "rise_m", 0)));
    }
    if !real(runouts, j, "extended_m", 0).is_empty() {
        m.push(format!("on the extension: {} m past the drawn end", real(runouts, j, "extended_m", 0)));
    }
    m.join("; ")
}

/// The paths and scenarios counted as the page is written.
#[derive(Default)]
struct Tally {
    paths: usize,
    failed_paths: usize,
    scenarios: usize,
    failed_scenarios: usize,
}

impl ReportFile {
    /// `settings` are (name, value) pairs; `inline`: the plots go into the
    /// page (a run of at most `MAX_INLINE_PLOTS` paths), else they are linked.
    pub fn create(
        path: &Path,
        title: &str,
        settings: &[(String, String)],
        inline: bool,
        scenario_count: usize,
    ) -> Result<ReportFile, WriteError> {
        let part = |k: &str| Part::create(path.with_extension(format!("html.{k}.part")));
        Ok(ReportFile {
            path: path.to_path_buf(),
            title: title.to_string(),
            settings: settings.to_vec(),
            inline,
            scenario_count,
            rows: part("rows")?,
            failures: part("failures")?,
            figures: part("figures")?,
            tally: Tally::default(),
        })
    }

    /// Adds a chunk of paths: their rows in `paths` (the paths table) and
    /// `runouts` (runout.csv), their plots (`svgs`, empty where none or not
    /// inline) and plot files.
    pub fn append(
        &mut self,
        paths: &Table,
        runouts: &Table,
        svgs: &[String],
        plot_files: &[String],
    ) -> Result<(), WriteError> {
        let mut s = String::new();
        let mut by_path: HashMap<String, Vec<usize>> = HashMap::new();
        for j in 0..runouts.rows.len() {
            by_path.entry(runouts.text(j, "path_id")).or_default().push(j);
        }
        let mut failures = String::new();
        for i in 0..paths.rows.len() {
            let id = paths.text(i, "path_id");
            let anchor = self.tally.paths;
            self.tally.paths += 1;
            // Duplicate ids (each its own error) show their scenarios once.
            let rows = by_path.remove(&id).unwrap_or_default();
            let span = rows.len().max(1);
            let head = format!(
                "<td class=\"t\" rowspan=\"{span}\"><a href=\"#path-{anchor}\">{}</a></td><td class=\"t\" rowspan=\"{span}\">{}</td><td rowspan=\"{span}\">{}</td><td class=\"t\" rowspan=\"{span}\">{}</td>",
                esc(&id),
                esc(&paths.text(i, "name")),
                real(paths, i, "beta_deg", 1),
                // The path's own model (its region's range may not be the run's).
                esc(&paths.text(i, "range_model"))
            );
            let status = paths.text(i, "status");
            if status != "ok" {
                self.tally.failed_paths += 1;
                let _ = writeln!(failures, "<li>path {}: {}</li>", esc(&id), esc(&status));
            }
            if rows.is_empty() {
                let _ = writeln!(
                    s,
                    "<tr class=\"bad\">{head}<td colspan=\"8\"></td><td class=\"t\">{}</td></tr>",
                    esc(&status)
                );
            }
            for (k, &j) in rows.iter().enumerate() {
                let status = runouts.text(j, "status");
                self.tally.scenarios += 1;
                let class = if status == "ok" {
                    ""
                } else {
                    self.tally.failed_scenarios += 1;
                    // The status names its scenario.
                    let _ = writeln!(failures, "<li>path {}: {}</li>", esc(&id), esc(&status));
                    " class=\"bad\""
                };
                let _ = writeln!(
                    s,
                    "<tr{class}>{}<td class=\"t\"><span style=\"color:{}\">■</span> {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"t\">{}</td><td class=\"t\">{}</td></tr>",
                    if k == 0 { head.as_str() } else { "" },
                    scenario_hex(runouts.text(j, "scenario_rank").parse().unwrap_or(0), self.scenario_count),
                    esc(&runouts.text(j, "scenario")),
                    real(runouts, j, "alpha_deg", 2),
                    real(runouts, j, "delta_deg", 2),
                    real(runouts, j, "x_runout_m", 0),
                    real(runouts, j, "dx_m", 0),
                    real(runouts, j, "umax_ms", 1),
                    real(runouts, j, "pmax_kpa", 0),
                    esc(&marks(runouts, j)),
                    esc(&status)
                );
            }
            let mut fig = format!("<figure id=\"path-{anchor}\">\n");
            match (svgs.get(i), plot_files.get(i)) {
                (Some(svg), _) if self.inline && !svg.is_empty() => {
                    fig.push_str(svg.trim_end());
                    fig.push('\n');
                }
                (_, Some(file)) if !file.is_empty() => {
                    let _ = writeln!(fig, "<a href=\"{}\">{}</a>", esc(file), esc(file));
                }
                _ => fig.push_str("<p>no profile</p>\n"),
            }
            let _ = writeln!(fig, "<figcaption>path {}</figcaption>\n</figure>", esc(&id));
            self.figures.push(&fig)?;
        }
        self.rows.push(&s)?;
        self.failures.push(&failures)
    }

    /// Joins the page: head, summary, settings, paths, failures, figures.
    pub fn finish(self) -> Result<(), WriteError> {
        let ReportFile { path, title, settings, inline, rows, failures, figures, tally, .. } = self;
        let mut out = BufWriter::new(File::create(&path).map_err(io)?);
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            esc(&title),
            esc(&title)
        );
        let _ = writeln!(
            s,
            "<p>{}, {} failed; {}, {} failed.</p>",
            count(tally.paths, "path"),
            tally.failed_paths,
            count(tally.scenarios, "scenario"),
            tally.failed_scenarios
        );
        s.push_str("<h2>Settings</h2>\n<table>\n");
        for (k, v) in &settings {
            let _ = writeln!(s, "<tr><th class=\"t\">{}</th><td class=\"t\">{}</td></tr>", esc(k), esc(v));
        }
        s.push_str("</table>\n");
        s.push_str("<h2>Paths</h2>\n<table>\n<tr><th class=\"t\">path</th><th class=\"t\">name</th><th>beta (°)</th><th class=\"t\">range and its model</th><th class=\"t\">scenario</th><th>alpha (°)</th><th>delta (°)</th><th>run-out x (m)</th><th>past beta (m)</th><th>u max (m/s)</th><th>p max (kPa)</th><th class=\"t\">marks</th><th class=\"t\">status</th></tr>\n");
        out.write_all(s.as_bytes()).map_err(io)?;
        rows.copy_into(&mut out)?;
        out.write_all(b"</table>\n<h2>Failures</h2>\n").map_err(io)?;
        if tally.failed_paths + tally.failed_scenarios == 0 {
            out.write_all(b"<p>None: every path and scenario has its results.</p>\n").map_err(io)?;
            failures.copy_into(&mut std::io::sink())?;
        } else {
            out.write_all(b"<ul>\n").map_err(io)?;
            failures.copy_into(&mut out)?;
            out.write_all(b"</ul>\n").map_err(io)?;
        }
        out.write_all(b"<h2>Long profiles</h2>\n").map_err(io)?;
        if !inline {
            let note = format!(
                "<p>{}: the plots are linked (more than {MAX_INLINE_PLOTS} would make the page too large to open).</p>\n",
                count(tally.paths, "path")
            );
            out.write_all(note.as_bytes()).map_err(io)?;
        }
        figures.copy_into(&mut out)?;
        out.write_all(b"</body>\n</html>\n").map_err(io)?;
        out.flush().map_err(io)
    }
}
