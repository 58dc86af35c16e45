//! Reading the inputs through GDAL: the terrain model, the path lines and
//! the split points and beta lines, all brought into the DEM's CRS.

pub mod beta_lines;
pub mod contours;
pub mod dem;
pub mod error;
pub mod mosaic;
pub mod paths;
pub mod range_areas;
pub mod small_file;
pub mod split;
pub mod text_grid;
pub mod tiles;

pub use error::{bad_input, Input, InputError};

/// Checks that a local input exists and holds something, so that the
/// message says so in words rather than GDAL's. GDAL's virtual file systems
/// (`/vsicurl/...`) and connection strings (`PG:dbname=...`) are left to
/// GDAL; a Windows path (`C:\data\dem.tif`) is a path.
pub fn check_file(input: Input, source: &str) -> Result<(), InputError> {
    let connection = source.contains(':') && !is_drive_path(source);
    if source.starts_with("/vsi") || connection && !std::path::Path::new(source).exists() {
        return Ok(());
    }
    match std::fs::metadata(source) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(bad_input(input, source, "no such file")),
        Err(e) => Err(bad_input(input, source, format!("cannot be read: {}", crate::io::words::io_words(&e)))),
        Ok(m) if m.is_file() && m.len() == 0 => Err(bad_input(input, source, "is empty (0 bytes)")),
        Ok(_) => Ok(()),
    }
}

/// A relative input path (a job file's `dem`, a ranges layer's fit.json)
/// as a path in `folder`. On Windows its `/` become `\`, as the system
/// writes a path, so that one file has one spelling in the messages and the
/// outputs however the job file wrote it; elsewhere a plain join.
pub fn in_folder(folder: &std::path::Path, relative: &std::path::Path) -> std::path::PathBuf {
    if cfg!(windows) {
        folder.join(relative.components().collect::<std::path::PathBuf>())
    } else {
        folder.join(relative)
    }
}

/// A path that starts with a drive letter (`C:\`, `d:/`): on Windows a
/// file's path, not a connection string, whose prefixes are longer (`PG:`,
/// `WMS:`).
///
/// ```
/// use runout::io::input::is_drive_path;
/// assert!(is_drive_path(r"C:\Users\ana\dem.tif") && is_drive_path("d:/dem.tif"));
/// assert!(!is_drive_path("PG:dbname=gis") && !is_drive_path("C:") && !is_drive_path("/vsicurl/https://x/dem.tif"));
/// ```
pub fn is_drive_path(source: &str) -> bool {
    let b = source.as_bytes();
    b.len() > 2 && b[0].is_ascii_alphabetic() && b[1] == b':' && matches!(b[2], b'\\' | b'/')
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

/// What went wrong with a network source that GDAL could not open, in
/// words, from GDAL's error and what it said on this thread meanwhile
/// (curl's words come as messages, not with the error); None where it is
/// no network source or nothing points at the network.
///
/// ```
/// use runout::io::input::network_failure;
/// let url = "/vsicurl/http://127.0.0.1:9/dem.tif";
/// assert!(network_failure(url, "Operation timed out after 2000 milliseconds").unwrap().starts_with("did not answer in time"));
/// assert!(network_failure(url, "Couldn't connect to server").unwrap().starts_with("cannot be reached"));
/// assert!(network_failure(url, "HTTP response code on http://127.0.0.1:9/dem.tif: 0").unwrap().starts_with("gave no answer over HTTP"));
/// assert!(network_failure(url, "Received HTTP/0.9 when not allowed").unwrap().starts_with("answered with something other than HTTP"));
/// assert_eq!(network_failure("/data/dem.tif", "timed out"), None);
/// ```
pub fn network_failure(source: &str, gdal_words: &str) -> Option<String> {
    if !on_network(source) {
        return None;
    }
    let words = gdal_words.to_ascii_lowercase();
    // GDAL's last words, which name what failed last.
    let last = gdal_words.rsplit("; ").find(|w| !w.trim().is_empty()).unwrap_or(gdal_words);
    let quoted = last.trim().chars().take(200).collect::<String>();
    let wait = crate::io::gdal_env::NETWORK_DEFAULTS[1].1;
    if ["http/0.9", "weird server reply", "received http", "malformed", "unsupported protocol"]
        .iter()
        .any(|w| words.contains(w))
    {
        return Some(format!(
            "answered with something other than HTTP (GDAL: {quoted}): check the address and the port"
        ));
    }
    if words.contains("timed out") || words.contains("timeout") {
        return Some(format!(
            "did not answer in time (GDAL: {quoted}): check the address and the network (GDAL_HTTP_TIMEOUT sets how long runout waits, {wait} s by default)"
        ));
    }
    if ["couldn't connect", "could not connect", "resolve host", "connection refused"].iter().any(|w| words.contains(w))
    {
        return Some(format!("cannot be reached (GDAL: {quoted}): check the address and the network"));
    }
    // HTTP code 0: curl got no HTTP answer, be it none at all or bytes that
    // are no HTTP (GDAL does not tell the two apart).
    unreachable(source, gdal_words).then(|| {
        format!(
            "gave no answer over HTTP, none at all or one that is not HTTP (GDAL: {quoted}): check the address, the port and the network (GDAL_HTTP_TIMEOUT sets how long runout waits, {wait} s by default)"
        )
    })
}

/// GDAL's messages said on this thread since they were last forgotten,
/// with `reason` (its error's own words), for `network_failure`.
pub fn said_with(reason: &str) -> String {
    let mut all = crate::io::gdal_env::recent_messages();
    all.push(reason.trim().trim_start_matches("(GDAL: ").trim_end_matches(')').to_string());
    all.retain(|m| !m.trim().is_empty());
    all.dedup();
    all.join("; ")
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
