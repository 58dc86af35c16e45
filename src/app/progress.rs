//! What a run tells its caller while it works (`--progress`): a bar and
//! worded lines for a person at a terminal, one JSON object per line for a
//! program (the QGIS plugin, a pipeline), or only the words.
//!
//! JSON lines go to stderr, each an object with an `event`:
//! - `start`: `command`, `paths`, `scenarios` (their names), `out`;
//! - `progress`: `done`, `total`, `paths_per_second` (at most 5 a second,
//!   and always when the last path is done);
//! - `warning`: `message`;
//! - `note`: `path_id`, `name`, `message` (a path turned round);
//! - `path_error`: `path_id`, `name`, `scenario` (null for the path's own
//!   error), `message`;
//! - `error`: `message` (a fatal error: nothing was written);
//! - `end`: `exit_code`, and when the run wrote its folder `paths`,
//!   `paths_ok`, `paths_failed`, `scenarios`, `scenarios_complete`, `out`,
//!   `files` (relative to `out`), `seconds`.

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Value};
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// `--progress`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ProgressMode {
    /// A bar on a terminal (not in CI), none otherwise.
    #[default]
    Auto,
    /// Always the bar.
    Bar,
    /// JSON lines on stderr, no bar and no worded lines.
    Json,
    /// Worded lines only.
    Off,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shown {
    Bar,
    Json,
    Words,
}

/// Whether these arguments ask for `--progress json`: read before they
/// parse, so that even a usage error reaches a program as JSON lines.
pub fn json_asked(args: impl IntoIterator<Item = String>) -> bool {
    let args: Vec<String> = args.into_iter().collect();
    args.iter().any(|a| a == "--progress=json") || args.windows(2).any(|w| w[0] == "--progress" && w[1] == "json")
}

/// Where a run's progress and messages go.
pub struct Reporter {
    shown: Shown,
    bar: ProgressBar,
    total: AtomicU64,
    done: AtomicU64,
    started: Instant,
    /// When the paths began (`start`): the rate counts from here, not from
    /// the reading of the inputs.
    began: Mutex<Instant>,
    /// When the last `progress` line was written.
    last: Mutex<Option<Instant>>,
}

/// Seconds between two `progress` lines, at least.
const JSON_EVERY: Duration = Duration::from_millis(200);

impl Reporter {
    pub fn new(mode: ProgressMode) -> Reporter {
        let shown = match mode {
            ProgressMode::Auto if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() => Shown::Bar,
            ProgressMode::Auto | ProgressMode::Off => Shown::Words,
            ProgressMode::Bar => Shown::Bar,
            ProgressMode::Json => Shown::Json,
        };
        let bar = if shown == Shown::Bar { ProgressBar::new(0) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} paths  {rate}  {elapsed} (eta {eta})")
                .expect("a valid template")
                .with_key("rate", |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0} paths/s", state.per_sec());
                }),
        );
        Reporter {
            shown,
            bar,
            total: AtomicU64::new(0),
            done: AtomicU64::new(0),
            started: Instant::now(),
            began: Mutex::new(Instant::now()),
            last: Mutex::new(None),
        }
    }

    /// GDAL's own messages, from any thread, said as this reporter says
    /// its warnings ("warning: GDAL: ...", or a JSON `warning` event), never
    /// raw on stderr; GDAL's debug lines are left out, and so is everything
    /// once an interrupted run is being removed.
    pub fn route_gdal_messages(&self) {
        let (json, bar) = (self.shown == Shown::Json, self.bar.clone());
        crate::io::gdal_env::route_messages(move |message| {
            if json {
                let line = format!("{}\n", json!({"event": "warning", "message": message}));
                let _ = std::io::stderr().lock().write_all(line.as_bytes());
            } else {
                bar.suspend(|| eprintln!("warning: {message}"));
            }
        });
    }

    /// Says JSON lines.
    pub fn is_json(&self) -> bool {
        self.shown == Shown::Json
    }

    fn json(&self, v: Value) {
        // One write per line, so that lines from threads never interleave.
        let line = format!("{v}\n");
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    }

    fn words(&self, line: &str) {
        self.bar.suspend(|| eprintln!("{line}"));
    }

    /// The work begins: `paths` to do.
    pub fn start(&self, command: &str, paths: usize, scenarios: &[String], out: &std::path::Path) {
        self.total.store(paths as u64, Ordering::Relaxed);
        self.bar.set_length(paths as u64);
        self.bar.reset_elapsed();
        *self.began.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
        if self.is_json() {
            self.json(json!({
                "event": "start", "command": command, "paths": paths, "scenarios": scenarios,
                "out": out.display().to_string(),
            }));
        }
    }

    /// One more path done.
    pub fn path_done(&self) {
        self.paths_done(1);
    }

    /// `n` more paths done.
    pub fn paths_done(&self, n: usize) {
        let done = self.done.fetch_add(n as u64, Ordering::Relaxed) + n as u64;
        self.bar.inc(n as u64);
        if !self.is_json() {
            return;
        }
        let total = self.total.load(Ordering::Relaxed);
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        let due = last.is_none_or(|t| t.elapsed() >= JSON_EVERY);
        if done == total || due {
            *last = Some(Instant::now());
            let secs = self.began.lock().unwrap_or_else(|e| e.into_inner()).elapsed().as_secs_f64();
            let rate = if secs > 0.0 { done as f64 / secs } else { 0.0 };
            self.json(json!({
                "event": "progress", "done": done, "total": total,
                "paths_per_second": (rate * 10.0).round() / 10.0,
            }));
        }
    }

    pub fn warning(&self, message: &str) {
        match self.shown {
            Shown::Json => self.json(json!({"event": "warning", "message": message})),
            _ => self.words(&format!("warning: {message}")),
        }
    }

    /// Something worth knowing about a path that is no error.
    pub fn note(&self, id: &str, name: &str, message: &str) {
        match self.shown {
            Shown::Json => self.json(json!({"event": "note", "path_id": id, "name": name, "message": message})),
            _ => self.words(&format!("note: {} {message}", crate::outcome::label(id, name))),
        }
    }

    /// A path's error (`scenario` None), or one scenario's.
    pub fn path_error(&self, id: &str, name: &str, scenario: Option<&str>, message: &str) {
        match self.shown {
            Shown::Json => self.json(json!({
                "event": "path_error", "path_id": id, "name": name, "scenario": scenario, "message": message,
            })),
            _ => self.words(&format!("error: {}: {message}", crate::outcome::label(id, name))),
        }
    }

    /// What `runout fit` left out: a path (a `path_error` event with its id
    /// in JSON) or an observed point (a `warning`); "left out: ..." in words.
    pub fn left_out(&self, path: Option<(&str, &str)>, message: &str) {
        match (&self.shown, path) {
            (Shown::Json, Some((id, name))) => self.json(json!({
                "event": "path_error", "path_id": id, "name": name, "scenario": null, "message": message,
            })),
            (Shown::Json, None) => self.json(json!({"event": "warning", "message": message})),
            _ => self.words(&format!("left out: {message}")),
        }
    }

    /// A line of the command's own: a `warning` or a `note`.
    pub fn say(&self, event: &str, message: &str) {
        match self.shown {
            Shown::Json => self.json(json!({"event": event, "message": message})),
            _ => self.words(&format!("{event}: {message}")),
        }
    }

    /// The paths are done: the bar goes.
    pub fn finish_paths(&self) {
        self.bar.finish_and_clear();
    }

    /// A fatal error: the run wrote nothing.
    pub fn fatal(&self, message: &str, exit_code: u8) {
        self.bar.finish_and_clear();
        match self.shown {
            Shown::Json => {
                self.json(json!({"event": "error", "message": message}));
                self.json(json!({"event": "end", "exit_code": exit_code}));
            }
            _ => eprintln!("error: {message}"),
        }
    }

    /// The run is in its folder: what it holds. `counts` are the end
    /// event's fields besides `exit_code`, `out`, `files` and `seconds`.
    pub fn end(&self, exit_code: u8, counts: Value, out: &std::path::Path) {
        if !self.is_json() {
            return;
        }
        let mut files: Vec<String> =
            crate::io::output::folder::list_files(out, std::path::Path::new("")).into_iter().map(|f| f.name).collect();
        files.sort();
        let mut v = json!({"event": "end", "exit_code": exit_code});
        if let (Some(m), Some(c)) = (v.as_object_mut(), counts.as_object()) {
            m.extend(c.clone());
            m.insert("out".into(), json!(out.display().to_string()));
            m.insert("files".into(), json!(files));
            m.insert("seconds".into(), json!((self.started.elapsed().as_secs_f64() * 100.0).round() / 100.0));
        }
        self.json(v);
    }
}
