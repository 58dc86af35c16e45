//! Reading the inputs through GDAL: the terrain model, the path lines and
//! the split points and beta lines, all brought into the DEM's CRS.

pub mod beta_lines;
pub mod dem;
pub mod error;
pub mod fit_file;
pub mod mosaic;
pub mod paths;
pub mod range_areas;
pub mod split;

pub use error::{bad_input, Input, InputError};

/// Checks that a local input exists and holds something, so that the
/// message says so in words rather than GDAL's. GDAL's virtual file systems
/// (`/vsicurl/...`) and connection strings are left to GDAL.
pub fn check_file(input: Input, source: &str) -> Result<(), InputError> {
    if source.starts_with("/vsi") || source.contains(':') && !std::path::Path::new(source).exists() {
        return Ok(());
    }
    match std::fs::metadata(source) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(bad_input(input, source, "no such file")),
        Err(e) => Err(bad_input(input, source, format!("cannot be read: {}", crate::io::words::io_words(&e)))),
        Ok(m) if m.is_file() && m.len() == 0 => Err(bad_input(input, source, "is empty (0 bytes)")),
        Ok(_) => Ok(()),
    }
}

/// GDAL's own words on a failed open, where it has any.
pub fn gdal_reason(e: &gdal::errors::GdalError) -> String {
    let text = e.to_string();
    let msg = text.split("Error msg: ").nth(1).unwrap_or("").trim().trim_matches('\'').trim();
    if msg.is_empty() {
        String::new()
    } else {
        format!(" (GDAL: {msg})")
    }
}

/// A network source (`/vsicurl/`, `/vsis3/`, ...) whose server could not
/// be reached or did not answer, by GDAL's words.
pub fn unreachable(source: &str, gdal_words: &str) -> bool {
    let network = ["/vsicurl", "/vsis3", "/vsigs", "/vsiaz", "/vsiadls", "/vsioss", "/vsiswift", "/vsiwebhdfs"];
    let words = gdal_words.to_ascii_lowercase();
    // HTTP code 0: no answer at all (curl gave up: a time-out, a refused
    // connection, a host that does not resolve).
    let no_answer = words.contains("http response code") && words.trim_end_matches(')').trim_end().ends_with(": 0");
    network.iter().any(|n| source.starts_with(n))
        && (no_answer
            || ["timed out", "couldn't connect", "could not connect", "resolve host", "connection refused"]
                .iter()
                .any(|w| words.contains(w)))
}
