//! Input files that are meant to be small (a fit.json, a job file): read
//! whole, but only from a regular file and only up to a limit, so that a
//! FIFO, a device or a runaway file cannot hang or exhaust a run.

use std::io::Read;
use std::path::Path;

/// The most a fit.json may hold: `runout fit`'s largest bootstrap (100 000
/// resamples) writes about 10 MiB.
pub const FIT_FILE_LIMIT: u64 = 32 << 20;
/// The most a job file may hold.
pub const JOB_FILE_LIMIT: u64 = 1 << 20;

/// The text of the regular file at `path`, of at most `limit` bytes; else
/// what is wrong with it, in words ("no such file", "is a FIFO, not a
/// file", "is larger than the 32 MiB ...").
///
/// ```
/// use runout::io::input::small_file::read_small;
/// let dir = tempfile::tempdir().unwrap();
/// let f = dir.path().join("fit.json");
/// std::fs::write(&f, "{}").unwrap();
/// assert_eq!(read_small(&f, 16).unwrap(), "{}");
/// std::fs::write(&f, "x".repeat(17)).unwrap();
/// assert_eq!(read_small(&f, 16).unwrap_err(), "is larger than the 16 bytes such a file may hold");
/// assert_eq!(read_small(dir.path(), 16).unwrap_err(), "is a folder, not a file");
/// if cfg!(unix) {
///     assert_eq!(read_small(Path::new("/dev/zero"), 16).unwrap_err(), "is a device, not a file");
/// }
/// # use std::path::Path;
/// ```
pub fn read_small(path: &Path, limit: u64) -> Result<String, String> {
    let words = |e: &std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        _ => format!("cannot be read: {}", crate::io::words::io_words(e)),
    };
    let meta = std::fs::metadata(path).map_err(|e| words(&e))?;
    if !meta.is_file() {
        return Err(format!("is {}, not a file", kind(&meta)));
    }
    let too_large = || format!("is larger than the {} such a file may hold", bytes(limit));
    if meta.len() > limit {
        return Err(too_large());
    }
    // Read through a limit: a file may grow while it is read, and some
    // (under /proc) say they are empty.
    let mut text = Vec::new();
    std::fs::File::open(path).and_then(|f| f.take(limit + 1).read_to_end(&mut text)).map_err(|e| words(&e))?;
    if text.len() as u64 > limit {
        return Err(too_large());
    }
    String::from_utf8(text)
        .map_err(|e| format!("is not text (a byte that is not UTF-8 at {})", e.utf8_error().valid_up_to()))
}

/// What a path that is not a regular file is, in words.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "no regular file"
}

/// A size in words: bytes, KiB or MiB.
fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}
