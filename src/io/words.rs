//! I/O errors in words, for messages.

use std::io::ErrorKind;

/// The environment variables that name the temporary folder (std's
/// `temp_dir`, which GDAL's and runout's temporary files use), for the
/// messages that tell the user to check it.
pub const TEMP_FOLDER_VARIABLES: &str = if cfg!(windows) { "TMP or TEMP" } else { "TMPDIR" };

/// An I/O error in words: "the disk is full" rather than an OS code.
pub fn io_words(e: &std::io::Error) -> String {
    match e.kind() {
        ErrorKind::StorageFull => "the disk is full".into(),
        ErrorKind::PermissionDenied => "permission denied".into(),
        ErrorKind::ReadOnlyFilesystem => "the file system is read-only".into(),
        ErrorKind::InvalidFilename => "the file name is too long or not allowed".into(),
        ErrorKind::NotFound => "no such file or folder".into(),
        ErrorKind::QuotaExceeded => "the disk quota is used up".into(),
        _ => e.to_string(),
    }
}

/// Why writing in `dir` fails, in words, found by writing a little there
/// (a full disk, no permission); None where a write succeeds. For a
/// writer whose own words do not say (libtiff may print "No space left"
/// past GDAL, straight to stderr).
pub fn why_writing_fails(dir: &std::path::Path) -> Option<String> {
    probe_write(dir).err().map(|e| io_words(&e))
}

/// Writes 64 KiB into a probe file in `dir`, synced, and removes it: the
/// error, where writing there fails.
pub fn probe_write(dir: &std::path::Path) -> std::io::Result<()> {
    use std::io::Write;
    let probe = dir.join(format!(".runout-probe-{}", std::process::id()));
    let written = std::fs::File::create(&probe).and_then(|mut f| f.write_all(&[0u8; 65536]).and_then(|_| f.sync_all()));
    let _ = std::fs::remove_file(&probe);
    written
}

/// The bytes free to an unprivileged writer in the file system of `dir`
/// (Unix: statvfs); None where it cannot tell (elsewhere, or on error).
pub fn free_bytes(dir: &std::path::Path) -> Option<u64> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
        let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
        // SAFETY: a valid C string and a zeroed struct for the call to fill.
        if unsafe { libc::statvfs(c.as_ptr(), &mut st) } != 0 {
            return None;
        }
        Some(st.f_bavail as u64 * st.f_frsize as u64)
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        None
    }
}

/// What `gdal_words` says where GDAL said nothing.
pub const NO_REASON: &str = "no reason given";

/// GDAL's words on a failure, made plain: an OS error it quotes in words
/// ("the disk is full"), its message otherwise, trimmed.
///
/// ```
/// use runout::io::words::gdal_words;
/// assert_eq!(gdal_words("dem.tif: No space left on device"), "the disk is full");
/// assert_eq!(gdal_words("  Missing data for block 9\n"), "Missing data for block 9");
/// assert_eq!(gdal_words(""), "no reason given");
/// ```
pub fn gdal_words(message: &str) -> String {
    let m = message.trim();
    let lower = m.to_ascii_lowercase();
    if lower.contains("no space left") || lower.contains("disk full") {
        "the disk is full".into()
    } else if lower.contains("disk quota exceeded") {
        "the disk quota is used up".into()
    } else if lower.contains("permission denied") {
        "permission denied".into()
    } else if m.is_empty() {
        NO_REASON.into()
    } else {
        m.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn io_errors_in_words() {
        let full = std::io::Error::from(ErrorKind::StorageFull);
        assert_eq!(io_words(&full), "the disk is full");
        let long = std::io::Error::from(ErrorKind::InvalidFilename);
        assert_eq!(io_words(&long), "the file name is too long or not allowed");
    }
}
