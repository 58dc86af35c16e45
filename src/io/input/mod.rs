//! Reading the inputs through GDAL: the terrain model, the path lines and
//! the split points and beta lines, all brought into the DEM's CRS.

pub mod beta_lines;
pub mod contours;
pub mod dem;
pub mod error;
pub mod fit_file;
pub mod mosaic;
pub mod paths;
pub mod range_areas;
pub mod small_file;
pub mod split;
pub mod text_grid;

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

/// GDAL's reason for a failure, in words: its message, or where it gave
/// none with the error, the last it said on this thread (curl's, say), or
/// the last failure it reported on any.
pub fn gdal_failure_words(e: &gdal::errors::GdalError) -> String {
    let msg = match e {
        gdal::errors::GdalError::CplError { msg, .. } => msg.clone(),
        other => other.to_string(),
    };
    let said = if msg.trim().is_empty() {
        crate::io::gdal_env::last_message().or_else(crate::io::gdal_env::last_failure).unwrap_or_default()
    } else {
        msg
    };
    crate::io::words::gdal_words(&said)
}

/// GDAL's network file systems.
const NETWORK_FILE_SYSTEMS: [&str; 8] =
    ["/vsicurl", "/vsis3", "/vsigs", "/vsiaz", "/vsiadls", "/vsioss", "/vsiswift", "/vsiwebhdfs"];

/// A source GDAL reads over the network: on one of its network file
/// systems (also inside another, `/vsizip//vsicurl/...`), or a URL, which
/// GDAL reads through `/vsicurl/`.
///
/// ```
/// use runout::io::input::on_network;
/// assert!(on_network("/vsicurl/https://example.org/dem.tif"));
/// assert!(on_network("/vsizip//vsis3/bucket/dems.zip/dem.tif"));
/// assert!(on_network("https://example.org/dem.tif"));
/// assert!(!on_network("/data/dem.tif") && !on_network("/vsimem/dem.tif") && !on_network("C:\\dems\\dem.tif"));
/// ```
pub fn on_network(source: &str) -> bool {
    NETWORK_FILE_SYSTEMS.iter().any(|n| source.contains(n))
        || ["http://", "https://", "ftp://"].iter().any(|p| source.starts_with(p))
}

/// A network source (`/vsicurl/`, `/vsis3/`, ...) whose server could not
/// be reached or did not answer, by GDAL's words.
pub fn unreachable(source: &str, gdal_words: &str) -> bool {
    let words = gdal_words.to_ascii_lowercase();
    // HTTP code 0: no answer at all (curl gave up: a time-out, a refused
    // connection, a host that does not resolve).
    let no_answer = words.contains("http response code") && words.trim_end_matches(')').trim_end().ends_with(": 0");
    on_network(source)
        && (no_answer
            || ["timed out", "couldn't connect", "could not connect", "resolve host", "connection refused"]
                .iter()
                .any(|w| words.contains(w)))
}
