//! `runout atlas`: a finished run's atlas exported to one PDF by QGIS's own
//! command line (`io::qgis_process`), with no QGIS window: what a
//! map-production pipeline calls after `runout run`.

use crate::app::error::FatalError;
use crate::app::exit;
use crate::io::output::project::{LAYOUT_NAME, PROJECT_FILE};
use crate::io::qgis_process::{export_atlas, find_qgis_process};
use std::path::Path;

fn atlas_error(e: impl Into<String>) -> FatalError {
    FatalError::Atlas(e.into())
}

/// Seconds `runout atlas` lets QGIS take by default: the atlas of a
/// regional run of 200 pages exports in a few minutes.
pub const TIMEOUT_S: u64 = 1800;

/// Exports the atlas of the run in `run` to the PDF `pdf`.
pub fn export(run: &Path, pdf: &Path, qgis_process: Option<&Path>, timeout_s: u64) -> Result<u8, FatalError> {
    if !(10..=86_400).contains(&timeout_s) {
        return Err(atlas_error(format!("--timeout {timeout_s}: give from 10 to 86 400 seconds")));
    }
    let project = run.join(PROJECT_FILE);
    if !project.is_file() {
        return Err(atlas_error(format!(
            "{} has no {PROJECT_FILE}: give the folder of a finished `runout run` (with --project true, the default)",
            run.display()
        )));
    }
    if pdf.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() != Some("pdf") {
        return Err(atlas_error(format!("--pdf {}: give a file name ending in .pdf", pdf.display())));
    }
    // A file of its own in the run folder would make the folder one that
    // the next run refuses to replace (its manifest does not list it).
    let (run_abs, pdf_dir) = (std::fs::canonicalize(run).unwrap_or(run.to_path_buf()), pdf.parent());
    let pdf_dir = pdf_dir.filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let pdf_dir_abs = std::fs::canonicalize(pdf_dir)
        .map_err(|e| atlas_error(format!("--pdf {}: its folder cannot be used ({e})", pdf.display())))?;
    if pdf_dir_abs.starts_with(&run_abs) {
        return Err(atlas_error(format!(
            "--pdf {}: write the PDF outside the run folder {} (the folder holds only the run's own files, and the next run replaces it)",
            pdf.display(),
            run.display()
        )));
    }
    let exe = find_qgis_process(qgis_process)?;
    let stem = pdf.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let part = pdf_dir_abs.join(format!(".{stem}.runout-part-{}.pdf", std::process::id()));
    let pages = export_atlas(&exe, &project, LAYOUT_NAME, &part, pdf, timeout_s)?;
    println!(
        "wrote {}: {} (an overview, then one page per path), by {}",
        pdf.display(),
        crate::science::numbers::count(pages, "page"),
        exe.display()
    );
    Ok(exit::COMPLETE)
}
