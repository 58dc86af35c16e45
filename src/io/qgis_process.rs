//! QGIS's command-line tool, `qgis_process`, found and run to export a
//! layout's atlas to PDF with no QGIS window (`native:atlaslayouttopdf`).
//!
//! QGIS runs headless (`QT_QPA_PLATFORM=offscreen` where the user has not
//! set a platform) with a settings folder of its own in a temporary folder,
//! so that the user's QGIS profile and plugins are neither read nor
//! changed; its network requests are bounded, and so is the whole export.
//! The PDF is written beside its final name and renamed into place when
//! QGIS has finished: a failed export leaves no half PDF.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Why an atlas was not exported, in words that say what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AtlasError {
    /// QGIS's tool is not where it was looked for.
    #[error("{0}")]
    NoQgisProcess(String),
    /// QGIS's tool did not start, failed, or ran out of time.
    #[error("{0}")]
    Export(String),
    /// The PDF, or QGIS's settings for the export, cannot be written.
    #[error("{0}")]
    Write(String),
}

/// The names QGIS's command-line tool goes by, most specific first: on
/// Debian `qgis_process` is a shell wrapper whose options from
/// /etc/default/qgis the tool refuses ("Command --noversioncheck not
/// known!"), and `qgis_process.bin` beside it is the tool itself; OSGeo4W
/// on Windows names it `qgis_process-qgis.bat` (or `-qgis-ltr`).
const NAMES: [&str; 4] = ["qgis_process.bin", "qgis_process", "qgis_process-qgis.bat", "qgis_process-qgis-ltr.bat"];

/// Where QGIS installers put the tool outside the PATH.
fn installed_places() -> Vec<PathBuf> {
    let mut places = Vec::new();
    if cfg!(target_os = "macos") {
        places.push(PathBuf::from("/Applications/QGIS.app/Contents/MacOS/bin/qgis_process"));
        places.push(PathBuf::from("/Applications/QGIS-LTR.app/Contents/MacOS/bin/qgis_process"));
    }
    if cfg!(windows) {
        for root in [r"C:\OSGeo4W\bin", r"C:\OSGeo4W64\bin"] {
            places.push(Path::new(root).join("qgis_process-qgis.bat"));
            places.push(Path::new(root).join("qgis_process-qgis-ltr.bat"));
        }
        if let Ok(entries) = std::fs::read_dir(r"C:\Program Files") {
            let mut qgis: Vec<PathBuf> = entries
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("QGIS")))
                .collect();
            // The newest installation first.
            qgis.sort();
            for dir in qgis.into_iter().rev() {
                places.push(dir.join("bin").join("qgis_process-qgis.bat"));
                places.push(dir.join("bin").join("qgis_process-qgis-ltr.bat"));
            }
        }
    }
    places
}

/// QGIS's command-line tool: the one given, else the first found on the
/// PATH or where QGIS installs it.
pub fn find_qgis_process(given: Option<&Path>) -> Result<PathBuf, AtlasError> {
    if let Some(p) = given {
        return if p.is_file() {
            Ok(p.to_path_buf())
        } else {
            Err(AtlasError::NoQgisProcess(format!("--qgis-process {}: no such file", p.display())))
        };
    }
    let on_path = std::env::var_os("PATH").map(|p| std::env::split_paths(&p).collect::<Vec<_>>()).unwrap_or_default();
    let exe = |dir: &Path, name: &str| {
        let plain = dir.join(name);
        let with_exe = dir.join(format!("{name}.exe"));
        [plain, with_exe].into_iter().find(|p| p.is_file())
    };
    for name in NAMES {
        if let Some(found) = on_path.iter().find_map(|dir| exe(dir, name)) {
            return Ok(found);
        }
    }
    installed_places().into_iter().find(|p| p.is_file()).ok_or_else(|| {
        AtlasError::NoQgisProcess(
            "QGIS's command-line tool qgis_process was not found on the PATH or where QGIS installs it: \
             install QGIS 3.22 or later (Debian and Ubuntu: apt install qgis; Windows: the QGIS or OSGeo4W installer; \
             macOS: QGIS.app), or give the tool's path with --qgis-process PATH"
                .into(),
        )
    })
}

/// The variables by which a caller's Python (a virtual environment, conda,
/// pyenv) would become the one QGIS embeds.
const CALLERS_PYTHON: [&str; 6] =
    ["PYTHONHOME", "PYTHONPATH", "VIRTUAL_ENV", "CONDA_PREFIX", "CONDA_DEFAULT_ENV", "PYTHONUSERBASE"];

/// QGIS's process gets QGIS's own Python, whatever the caller runs in:
/// the Python QGIS embeds finds its home from the first `python3` on the
/// PATH, so a pipeline started from a virtual environment of another
/// Python would give QGIS that Python's library and no `qgis` module. The
/// caller's Python variables are left out and QGIS's own folder goes
/// first on the PATH (on Debian /usr/bin, on macOS the app's bin; the
/// OSGeo4W and QGIS batch files on Windows set up their own).
fn with_qgis_python(cmd: &mut Command, exe: &Path) {
    for v in CALLERS_PYTHON {
        cmd.env_remove(v);
    }
    if cfg!(windows) {
        return;
    }
    let dir = std::fs::canonicalize(exe).ok().and_then(|e| e.parent().map(Path::to_path_buf));
    if let Some(dir) = dir {
        let rest = std::env::var_os("PATH").map(|p| std::env::split_paths(&p).collect::<Vec<_>>()).unwrap_or_default();
        if let Ok(path) = std::env::join_paths(std::iter::once(dir).chain(rest)) {
            cmd.env("PATH", path);
        }
    }
}

/// Seconds each of QGIS's network requests (its own, and GDAL's for
/// `/vsicurl/` layers) may take: a server that accepts and never answers
/// ends the export with QGIS's words rather than hanging it.
const NETWORK_TIMEOUT_S: u64 = 30;

/// QGIS's settings for the export, in the settings folder of its own: its
/// network requests time out (QGIS's default is 60 s a request, retried).
fn write_qgis_settings(folder: &Path) -> std::io::Result<()> {
    let dir = folder.join("QGIS");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(
        dir.join("QGIS3.ini"),
        format!("[qgis]\nnetworkAndProxy\\networkTimeout={}\n", NETWORK_TIMEOUT_S * 1000),
    )
}

/// GDAL's network limits for QGIS's process, where the user set none.
fn with_network_limits(cmd: &mut Command) {
    for (key, value) in [
        ("GDAL_HTTP_TIMEOUT", NETWORK_TIMEOUT_S.to_string()),
        ("GDAL_HTTP_CONNECTTIMEOUT", "10".to_string()),
        ("GDAL_HTTP_MAX_RETRY", "1".to_string()),
    ] {
        if std::env::var_os(key).is_none() {
            cmd.env(key, value);
        }
    }
}

/// Runs `cmd` to its end or for at most `timeout_s` seconds, its output
/// read as it comes; on SIGTERM to runout, the child is ended too and
/// `temporary` removed. None where it ran out of time (and was killed).
fn run_bounded(
    cmd: &mut Command,
    timeout_s: u64,
    temporary: &[PathBuf],
) -> std::io::Result<Option<(std::process::ExitStatus, String)>> {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()?;
    crate::io::output::folder::on_interrupt_also(Some(child.id()), temporary);
    // Read both pipes as QGIS writes them: a full pipe would stop it.
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut text = String::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_string(&mut text);
            }
            text
        })
    };
    let out = drain(child.stdout.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let err = drain(child.stderr.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if started.elapsed().as_secs() >= timeout_s {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    crate::io::output::folder::on_interrupt_forget();
    let _ = out.join();
    let said = err.join().unwrap_or_default();
    Ok(status.map(|s| (s, said)))
}

/// The pages of a PDF as Qt writes it (one `/Type /Page` object each).
pub fn pdf_pages(bytes: &[u8]) -> usize {
    let needle = b"/Type";
    let mut n = 0;
    let mut i = 0;
    while let Some(at) = bytes[i..].windows(needle.len()).position(|w| w == needle) {
        let rest = &bytes[i + at + needle.len()..];
        let rest = &rest[rest.iter().take_while(|b| b.is_ascii_whitespace()).count()..];
        if rest.starts_with(b"/Page") && !rest.starts_with(b"/Pages") {
            n += 1;
        }
        i += at + needle.len();
    }
    n
}

/// Exports the layout `layout` of the QGIS project `project` to the PDF
/// `pdf` with the tool `exe`, written first as `part` (in the PDF's folder)
/// and renamed into place; at most `timeout_s` seconds. Returns the PDF's
/// page count.
pub fn export_atlas(
    exe: &Path,
    project: &Path,
    layout: &str,
    part: &Path,
    pdf: &Path,
    timeout_s: u64,
) -> Result<usize, AtlasError> {
    let settings = tempfile::Builder::new()
        .prefix("runout-qgis-")
        .tempdir()
        .map_err(|e| AtlasError::Write(format!("no temporary folder for QGIS's settings ({e})")))?;
    write_qgis_settings(settings.path()).map_err(|e| {
        AtlasError::Write(format!("cannot write QGIS's settings in {} ({e})", settings.path().display()))
    })?;
    let mut cmd = Command::new(exe);
    cmd.args(["run", "native:atlaslayouttopdf"])
        .arg(format!("--PROJECT_PATH={}", std::fs::canonicalize(project).unwrap_or(project.to_path_buf()).display()))
        .arg(format!("--LAYOUT={layout}"))
        .arg(format!("--OUTPUT={}", part.display()))
        .env("QGIS_CUSTOM_CONFIG_PATH", settings.path());
    if !cfg!(windows) && std::env::var_os("QT_QPA_PLATFORM").is_none() {
        cmd.env("QT_QPA_PLATFORM", "offscreen");
    }
    if cfg!(unix) && std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", settings.path());
    }
    // QGIS's own temporary files in the same folder: removed with it, also
    // where QGIS is stopped before it can remove them.
    let qgis_tmp = settings.path().join("tmp");
    if std::fs::create_dir(&qgis_tmp).is_ok() {
        cmd.env(if cfg!(windows) { "TEMP" } else { "TMPDIR" }, &qgis_tmp);
    }
    with_qgis_python(&mut cmd, exe);
    with_network_limits(&mut cmd);
    let done = run_bounded(&mut cmd, timeout_s, &[settings.path().to_path_buf(), part.to_path_buf()])
        .map_err(|e| AtlasError::Export(format!("{} could not be started ({e})", exe.display())))?;
    let Some((status, said)) = done else {
        let _ = std::fs::remove_file(part);
        return Err(AtlasError::Export(format!(
            "{} had not exported the atlas of {} after {timeout_s} s and was stopped: a layer on a server that does not answer? Check the project's layer sources, or give a longer --timeout",
            exe.display(),
            project.display()
        )));
    };
    let written = std::fs::read(part).unwrap_or_default();
    if !status.success() || written.is_empty() {
        let _ = std::fs::remove_file(part);
        let last: Vec<&str> = said.lines().filter(|l| !l.trim().is_empty()).collect();
        let tail = last[last.len().saturating_sub(3)..].join(" / ");
        return Err(AtlasError::Export(format!(
            "{} did not export the atlas of {} ({}{}{tail})",
            exe.display(),
            project.display(),
            status,
            if tail.is_empty() { "" } else { ": " }
        )));
    }
    std::fs::rename(part, pdf).map_err(|e| {
        let _ = std::fs::remove_file(part);
        AtlasError::Write(format!("cannot write {} ({e})", pdf.display()))
    })?;
    Ok(pdf_pages(&written))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_are_counted_and_the_page_tree_is_not() {
        let pdf = b"1 0 obj << /Type /Pages /Kids [2 0 R 3 0 R] >> 2 0 obj << /Type /Page >> 3 0 obj <</Type/Page/Parent 1 0 R>>";
        assert_eq!(pdf_pages(pdf), 2);
        assert_eq!(pdf_pages(b""), 0);
    }

    #[test]
    fn a_tool_given_that_is_not_there_is_named() {
        let e = find_qgis_process(Some(Path::new("/no/such/qgis_process"))).unwrap_err();
        assert_eq!(e.to_string(), "--qgis-process /no/such/qgis_process: no such file");
    }
}
