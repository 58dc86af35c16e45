//! The GDAL and PROJ that runout runs on, and the data they need.
//!
//! The system build (the default) links the system's GDAL, which knows
//! where its PROJ database is. The bundled build (`--features bundled`)
//! has GDAL 3.12 and PROJ 9.6 linked in; PROJ still reads its database,
//! `proj.db`, from a file. That file travels with the binary in a fixed
//! layout, found relative to the executable:
//!
//! ```text
//! runout            (runout.exe on Windows)
//! share/proj/       PROJ's database, proj.db, and proj.ini
//! share/gdal/       GDAL's data files (tile matrix sets, schemas)
//! ```
//!
//! `runout dist` writes that folder. An installed runout (a Python wheel's,
//! or any `PREFIX/bin/runout`) finds its data in a folder of its own name
//! under the prefix, where no other program's PROJ database lies:
//!
//! ```text
//! PREFIX/bin/runout            (PREFIX\Scripts\runout.exe on Windows)
//! PREFIX/share/runout/proj/    proj.db, proj.ini
//! PREFIX/share/runout/gdal/
//! ```
//!
//! `runout dist --layout wheel-data` writes that `share/runout/` folder
//! for a wheel. A binary run where cargo built it also finds the
//! database in cargo's build folder. `PROJ_DATA` (or the older `PROJ_LIB`)
//! set by the user wins over both.

use std::path::{Path, PathBuf};

/// Whether this binary has GDAL and PROJ linked in (`--features bundled`).
pub const BUNDLED: bool = cfg!(feature = "bundled");

// The bundled libraries' data files, built into the binary so that `runout
// dist` can always write the data folder, wherever the binary was copied
// to (build.rs lists them; empty in the system build).
include!(concat!(env!("OUT_DIR"), "/bundled_data.rs"));

/// The data folder's place, relative to the folder of the executable: PROJ's
/// files in `share/proj`, GDAL's in `share/gdal`.
pub const PROJ_DATA_REL: &str = "share/proj";
pub const GDAL_DATA_REL: &str = "share/gdal";

/// An installed runout's data folder, relative to its prefix (the folder
/// above the executable's): `share/runout/proj`, `share/runout/gdal`.
pub const PREFIX_DATA_REL: &str = "share/runout";

/// Tells GDAL and PROJ where their data is. Called once, before any other
/// GDAL call. Returns a warning to show where the bundled build's PROJ
/// database cannot be found (CRS look-ups would then fail).
pub fn init() -> Option<String> {
    sqlite_without_memory_statistics();
    set_network_defaults();
    if BUNDLED {
        set_ca_bundle();
        if std::env::var_os("GDAL_DATA").is_none() {
            if let Some(dir) = data_dir(GDAL_DATA_REL, option_env!("RUNOUT_BUILD_GDAL_DATA"), "gdalvrt.xsd") {
                let _ = gdal::config::set_config_option("GDAL_DATA", &dir.to_string_lossy());
            }
        }
        if std::env::var_os("PROJ_DATA").is_none() && std::env::var_os("PROJ_LIB").is_none() {
            match data_dir(PROJ_DATA_REL, option_env!("RUNOUT_BUILD_PROJ_DATA"), "proj.db") {
                Some(dir) => set_proj_search_path(&dir),
                None => {
                    return Some(format!(
                        "PROJ's database is not beside this runout (looked for {} next to {} and {}/proj one folder up): \
                         CRS codes cannot be resolved; run `runout dist --out DIR` and use DIR/runout, \
                         or set PROJ_DATA to a folder holding proj.db",
                        PROJ_DATA_REL,
                        exe_dir().map(|d| d.display().to_string()).unwrap_or_else(|| "the executable".into()),
                        PREFIX_DATA_REL
                    ));
                }
            }
        }
    }
    None
}

/// How long a run waits on a server (`/vsicurl/` and the cloud file
/// systems), where the user has not said (as an environment variable):
/// GDAL's own default waits for ever on a server that accepts and never
/// answers. (name, value, what it is).
pub const NETWORK_DEFAULTS: [(&str, &str, &str); 4] = [
    ("GDAL_HTTP_CONNECTTIMEOUT", "10", "seconds to connect"),
    ("GDAL_HTTP_TIMEOUT", "15", "seconds for a whole request"),
    ("GDAL_HTTP_MAX_RETRY", "2", "retries of a request that failed for now (no answer, HTTP 429, 502, 503, 504)"),
    ("GDAL_HTTP_RETRY_DELAY", "1", "seconds before the first retry"),
];

fn set_network_defaults() {
    for (name, value, _) in NETWORK_DEFAULTS {
        if std::env::var_os(name).is_none() {
            let _ = gdal::config::set_config_option(name, value);
        }
    }
    // No CRS lookup reaches a host (PROJ's grids on its CDN): a run reads
    // over the network only the DEM and layers the user names as remote.
    // PROJ_NETWORK=ON in the environment keeps PROJ's own choice.
    if !std::env::var("PROJ_NETWORK").is_ok_and(|v| v.eq_ignore_ascii_case("on")) {
        // SAFETY: a plain setting of PROJ's context, before any transformation.
        unsafe { gdal_sys::OSRSetPROJEnableNetwork(0) };
    }
}

/// The folder of the running executable: from the system (`/proc` on
/// Linux), else from how it was called (`argv[0]`, as in a root without
/// `/proc`).
pub fn exe_dir() -> Option<PathBuf> {
    let exe = exe_path()?;
    let exe = dunce::canonicalize(&exe).unwrap_or(exe);
    exe.parent().map(Path::to_path_buf)
}

/// The running executable's path, as `exe_dir` finds it.
pub fn exe_path() -> Option<PathBuf> {
    std::env::current_exe().ok().or_else(exe_from_argv0)
}

fn exe_from_argv0() -> Option<PathBuf> {
    let arg0 = PathBuf::from(std::env::args_os().next()?);
    if arg0.components().count() > 1 {
        return Some(if arg0.is_absolute() { arg0 } else { std::env::current_dir().ok()?.join(arg0) });
    }
    std::env::split_paths(&std::env::var_os("PATH")?).map(|d| d.join(&arg0)).find(|p| p.is_file())
}

/// Where a data folder (`rel`, holding `probe`) is: beside the executable
/// (a dist folder), under the prefix's `share/runout/` (an install), or
/// where cargo built it (`built`).
fn data_dir(rel: &str, built: Option<&str>, probe: &str) -> Option<PathBuf> {
    let mut candidates = Vec::new();
    if let Some(dir) = exe_dir() {
        candidates.push(dir.join(native(rel)));
        if let (Some(up), Some(leaf)) = (dir.parent(), Path::new(rel).file_name()) {
            candidates.push(up.join(native(PREFIX_DATA_REL)).join(leaf));
        }
    }
    candidates.extend(built.map(PathBuf::from));
    candidates.into_iter().find(|d| d.join(probe).is_file())
}

fn set_proj_search_path(dir: &Path) {
    let Ok(dir) = std::ffi::CString::new(dir.to_string_lossy().as_bytes()) else { return };
    let list = [dir.as_ptr(), std::ptr::null()];
    // SAFETY: a NULL-terminated list of valid C strings, which PROJ copies.
    unsafe { gdal_sys::OSRSetPROJSearchPaths(list.as_ptr()) };
}

/// The bundled libcurl (with its own OpenSSL) knows no certificate store:
/// GDAL's `CURL_CA_BUNDLE` is set to the system's bundle where there is one
/// and the user has set neither it nor `SSL_CERT_FILE`.
fn set_ca_bundle() {
    if std::env::var_os("CURL_CA_BUNDLE").is_some() || std::env::var_os("SSL_CERT_FILE").is_some() {
        return;
    }
    const BUNDLES: [&str; 5] = [
        "/etc/ssl/certs/ca-certificates.crt", // Debian, Ubuntu, Alpine, Arch
        "/etc/pki/tls/certs/ca-bundle.crt",   // Fedora, RHEL
        "/etc/ssl/ca-bundle.pem",             // openSUSE
        "/etc/ssl/cert.pem",                  // macOS, the BSDs
        "/opt/homebrew/etc/ca-certificates/cert.pem",
    ];
    if let Some(found) = BUNDLES.iter().find(|p| Path::new(p).is_file()) {
        let _ = gdal::config::set_config_option("CURL_CA_BUNDLE", found);
    }
}

/// "GDAL 3.12.1, PROJ 9.6.2, bundled": what `runout --version` adds.
/// GDAL's last few messages on this thread, as its error handler passed
/// them on: an error returned later often names only its last step
/// ("Failed to read GeoJSON data"), while the cause came just before.
const KEPT_MESSAGES: usize = 8;

thread_local! {
    static RECENT: std::cell::RefCell<std::collections::VecDeque<String>> =
        const { std::cell::RefCell::new(std::collections::VecDeque::new()) };
}

/// GDAL's own messages, from any thread, handed to `say` in words
/// ("GDAL: ..." for a warning, "GDAL error: ..." for a failure), never raw
/// on stderr; each is kept for the words of a later error
/// ([`last_failure`]). GDAL's debug lines are left out, and so is
/// everything once an interrupted run is being removed.
pub fn route_messages(say: impl Fn(&str) + Send + Sync + 'static) {
    gdal::config::set_error_handler(move |class, _number, message| {
        use gdal::errors::CplErrType;
        if crate::io::output::folder::interrupted() {
            return;
        }
        note_message(message);
        if matches!(class, CplErrType::Failure | CplErrType::Fatal) {
            note_failure(message);
        }
        match class {
            CplErrType::Warning => say(&format!("GDAL: {}", message.trim())),
            CplErrType::Failure | CplErrType::Fatal => say(&format!("GDAL error: {}", message.trim())),
            CplErrType::None | CplErrType::Debug => {}
        }
    });
}

/// The most GDAL's own cache of a file's blocks may hold (MB; GDAL reads
/// a number below 100 000 as megabytes).
pub fn set_block_cache_mb(mb: usize) -> Result<(), String> {
    gdal::config::set_config_option("GDAL_CACHEMAX", &mb.to_string())
        .map_err(|e| format!("cannot set GDAL's cache: {e}"))
}

/// Keeps a message GDAL gave (called by the error handler the command
/// installs).
pub fn note_message(message: &str) {
    RECENT.with(|r| {
        let mut r = r.borrow_mut();
        if r.len() == KEPT_MESSAGES {
            r.pop_front();
        }
        r.push_back(message.to_string());
    });
}

thread_local! {
    static FAILURES: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// The last failure GDAL reported, on any thread.
static LAST_FAILURE: std::sync::Mutex<String> = std::sync::Mutex::new(String::new());

/// Counts a failure GDAL reported on this thread and keeps its words
/// (called by the error handler the command installs).
pub fn note_failure(message: &str) {
    FAILURES.with(|f| f.set(f.get() + 1));
    if !message.trim().is_empty() {
        *LAST_FAILURE.lock().unwrap_or_else(|e| e.into_inner()) = message.trim().to_string();
    }
}

/// The words of the last failure GDAL reported on any thread, if any.
pub fn last_failure() -> Option<String> {
    Some(LAST_FAILURE.lock().unwrap_or_else(|e| e.into_inner()).clone()).filter(|m| !m.is_empty())
}

/// Runs `work` and tells whether GDAL reported a failure on this thread
/// meanwhile, with its last words: by the command's error handler, or,
/// where none is installed, by GDAL's last error. For work whose failure
/// GDAL reports only through its handler (a GeoTIFF's blocks written when
/// the dataset is closed, onto a full disk).
pub fn failure_during<T>(work: impl FnOnce() -> T) -> (T, Option<String>) {
    forget_messages();
    let before = FAILURES.with(|f| f.get());
    unsafe { gdal_sys::CPLErrorReset() };
    let out = work();
    let failed = FAILURES.with(|f| f.get()) > before
        || unsafe { gdal_sys::CPLGetLastErrorType() } >= gdal_sys::CPLErr::CE_Failure;
    // A known reason among GDAL's recent words (a full disk, said once
    // before the write errors that follow it), else its last words.
    let words = || {
        let last = unsafe { std::ffi::CStr::from_ptr(gdal_sys::CPLGetLastErrorMsg()) }.to_string_lossy().into_owned();
        let recent: Vec<String> = RECENT.with(|r| r.borrow().iter().cloned().collect());
        let all = recent.join("; ") + "; " + &last;
        let plain = crate::io::words::gdal_words(&all);
        if plain != all.trim() {
            plain
        } else if last.trim().is_empty() {
            recent.last().cloned().unwrap_or_default()
        } else {
            last
        }
    };
    (out, failed.then(words))
}

/// The messages GDAL gave on this thread that are kept (the last few).
pub fn recent_messages() -> Vec<String> {
    RECENT.with(|r| r.borrow().iter().cloned().collect())
}

/// The last message GDAL gave on this thread, if any was kept.
pub fn last_message() -> Option<String> {
    RECENT.with(|r| r.borrow().iter().rev().find(|m| !m.trim().is_empty()).cloned())
}

/// Forgets the messages kept so far on this thread.
pub fn forget_messages() {
    RECENT.with(|r| r.borrow_mut().clear());
}

/// Did GDAL say `words` since the messages were last forgotten?
pub fn said(words: &str) -> bool {
    RECENT.with(|r| r.borrow().iter().any(|m| m.contains(words)))
}

pub fn versions() -> String {
    let gdal = gdal::version::version_info("RELEASE_NAME");
    let (mut major, mut minor, mut patch) = (0, 0, 0);
    // SAFETY: three valid out-pointers; GDAL writes the linked PROJ's version.
    unsafe { gdal_sys::OSRGetPROJVersion(&mut major, &mut minor, &mut patch) };
    let build = if BUNDLED { "bundled" } else { "system" };
    format!("GDAL {gdal}, PROJ {major}.{minor}.{patch}, {build} build")
}

/// The platform this binary was built for, as the plugin names it:
/// `linux-x86_64`, `macos-aarch64`, `windows-x86_64`, ...
pub fn platform() -> String {
    format!("{}-{}", std::env::consts::OS, std::env::consts::ARCH)
}

/// The executable's file name on this platform.
pub fn exe_name() -> String {
    format!("runout{}", std::env::consts::EXE_SUFFIX)
}

/// What `runout dist` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DistLayout {
    /// A folder that runs anywhere on this platform: the executable and
    /// its data beside it (`share/proj/`, `share/gdal/`).
    Folder,
    /// The data folder of a Python wheel of the runout command (maturin's
    /// `data`): `data/share/runout/{proj,gdal}/`, which pip installs as
    /// `PREFIX/share/runout/`, where the wheel's executable in
    /// `PREFIX/bin` finds it. No executable: the wheel carries its own.
    WheelData,
}

impl DistLayout {
    /// The top-level names of a folder this layout wrote: a folder holding
    /// only these is replaced whole, any other is the user's.
    fn top_level(self) -> Vec<String> {
        match self {
            DistLayout::Folder => vec![exe_name(), "share".into()],
            DistLayout::WheelData => vec!["data".into()],
        }
    }

    /// Where a data file (`proj/proj.db`) goes, relative to the folder.
    fn data_path(self, name: &str) -> PathBuf {
        match self {
            DistLayout::Folder => Path::new("share").join(native(name)),
            DistLayout::WheelData => Path::new("data").join(native(PREFIX_DATA_REL)).join(native(name)),
        }
    }
}

/// Writes `dir` in `layout`. Returns the executable written (`Folder`) or
/// the data folder (`WheelData`). The system build refuses: its binary
/// needs the system's GDAL, and it has no data of its own.
pub fn write_dist(dir: &Path, layout: DistLayout) -> Result<PathBuf, String> {
    if !BUNDLED {
        return Err("this runout links the system's GDAL, so a copy of it needs GDAL installed wherever it runs: \
             build with `cargo build --release --features bundled` for a folder that runs anywhere"
            .into());
    }
    let words = |e: std::io::Error| crate::io::words::io_words(&e);
    let exe_bytes = match layout {
        DistLayout::Folder => {
            let exe = exe_path().ok_or("cannot tell where this runout's executable is")?;
            // Read first: the folder replaced may be the one this runout runs from.
            Some(std::fs::read(&exe).map_err(|e| format!("cannot read {}: {}", exe.display(), words(e)))?)
        }
        DistLayout::WheelData => None,
    };
    // A folder written before is replaced whole; any other folder with
    // files in it is the user's, and is refused.
    let ours = layout.top_level();
    let is_dist = |d: &Path| {
        std::fs::read_dir(d)
            .is_ok_and(|entries| entries.flatten().all(|e| ours.iter().any(|n| e.file_name() == n.as_str())))
    };
    crate::io::output::whole::folder_whole(dir, "--out", is_dist, |new| {
        if let Some(bytes) = &exe_bytes {
            let target = new.join(exe_name());
            std::fs::write(&target, bytes)
                .and_then(|_| set_executable(&target))
                .map_err(|e| format!("cannot write {}: {}", dir.join(exe_name()).display(), words(e)))?;
        }
        for (name, bytes) in DATA {
            let rel = layout.data_path(name);
            let path = new.join(&rel);
            std::fs::create_dir_all(path.parent().unwrap())
                .and_then(|_| std::fs::write(&path, bytes))
                .map_err(|e| format!("cannot write {}: {}", dir.join(&rel).display(), words(e)))?;
        }
        Ok(())
    })?;
    Ok(match layout {
        DistLayout::Folder => dir.join(exe_name()),
        DistLayout::WheelData => dir.join("data").join(native(PREFIX_DATA_REL)),
    })
}

/// A relative path written with `/` (`share/proj`), with the system's
/// separator: one spelling in messages on Windows too.
fn native(rel: &str) -> PathBuf {
    rel.split('/').collect()
}

/// Marks a copied executable as one (Unix; elsewhere nothing to do).
fn set_executable(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}

/// SQLite's option of the same name (`SQLITE_CONFIG_MEMSTATUS`).
const SQLITE_CONFIG_MEMSTATUS: std::ffi::c_int = 9;

/// Turns off SQLite's count of the memory it holds, which takes a lock
/// around every allocation of a library built for threads: GDAL's
/// GeoPackage driver allocates millions of times writing runout.gpkg, and
/// reads no such count. It must come before SQLite's first use; where
/// SQLite is in use already it refuses, and nothing changes. The system
/// build finds the SQLite GDAL loaded among the process's symbols (Unix);
/// where it cannot, the count stays on. True where the count went off.
///
/// ```
/// use runout::io::gdal_env::sqlite_without_memory_statistics;
/// // A process of its own: nothing has used SQLite yet.
/// if cfg!(unix) {
///     assert!(sqlite_without_memory_statistics());
/// }
/// // Once GDAL has opened a GeoPackage, SQLite is set up and refuses.
/// let drv = gdal::DriverManager::get_driver_by_name("GPKG").unwrap();
/// let _gpkg = drv.create_vector_only("/vsimem/memstatus.gpkg").unwrap();
/// assert!(!sqlite_without_memory_statistics());
/// ```
pub fn sqlite_without_memory_statistics() -> bool {
    #[cfg(feature = "bundled")]
    {
        // SAFETY: a documented configuration call with one int argument.
        unsafe { libsqlite3_sys::sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0 as std::ffi::c_int) == 0 }
    }
    #[cfg(all(not(feature = "bundled"), unix))]
    {
        type Config = unsafe extern "C" fn(std::ffi::c_int, ...) -> std::ffi::c_int;
        // SAFETY: looks up a symbol by name in what the process has loaded.
        let f = unsafe { libc::dlsym(libc::RTLD_DEFAULT, c"sqlite3_config".as_ptr()) };
        if f.is_null() {
            return false;
        }
        // SAFETY: `sqlite3_config` has this signature in every SQLite 3.
        let config: Config = unsafe { std::mem::transmute::<*mut std::ffi::c_void, Config>(f) };
        // SAFETY: as above, one int argument.
        unsafe { config(SQLITE_CONFIG_MEMSTATUS, 0 as std::ffi::c_int) == 0 }
    }
    #[cfg(all(not(feature = "bundled"), not(unix)))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_platform_is_named_as_the_plugin_looks_for_it() {
        let p = platform();
        assert!(p.contains('-') && !p.contains(' '), "{p}");
        #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
        assert_eq!(p, "linux-x86_64");
    }

    #[test]
    fn the_bundled_build_carries_its_data() {
        let names: Vec<&str> = DATA.iter().map(|(n, _)| *n).collect();
        if BUNDLED {
            assert!(names.contains(&"proj/proj.db") && names.contains(&"gdal/gdalvrt.xsd"), "{names:?}");
            let db = DATA.iter().find(|(n, _)| *n == "proj/proj.db").unwrap().1;
            assert_eq!(&db[..16], b"SQLite format 3\0");
        } else {
            assert!(names.is_empty());
        }
    }

    /// The system build's binary needs the system's GDAL: it writes no
    /// folder that claims to run anywhere, and says which build does.
    #[test]
    fn only_the_bundled_build_writes_a_dist_folder() {
        let dir = tempfile::tempdir().unwrap();
        match write_dist(dir.path(), DistLayout::Folder) {
            Ok(exe) => {
                assert!(BUNDLED && exe.is_file());
                assert!(dir.path().join(PROJ_DATA_REL).join("proj.db").is_file());
                assert!(dir.path().join(GDAL_DATA_REL).join("gdalvrt.xsd").is_file());
            }
            Err(e) => assert!(!BUNDLED && e.contains("--features bundled"), "{e}"),
        }
    }

    /// A wheel's data folder installs as PREFIX/share/runout/, which the
    /// installed executable (PREFIX/bin) looks for: the two layouts agree.
    #[test]
    fn the_wheel_data_is_where_an_installed_runout_looks() {
        let dir = tempfile::tempdir().unwrap();
        let written = write_dist(dir.path(), DistLayout::WheelData);
        assert_eq!(written.is_ok(), BUNDLED, "{written:?}");
        match written {
            Ok(data) => {
                assert_eq!(data, dir.path().join("data/share/runout"));
                assert!(data.join("proj/proj.db").is_file() && data.join("gdal/gdalvrt.xsd").is_file());
                assert!(!dir.path().join(exe_name()).exists(), "the wheel carries its own executable");
                let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
                assert_eq!(names, ["data"]);
            }
            Err(e) => assert!(!BUNDLED && e.contains("--features bundled"), "{e}"),
        }
    }

    #[test]
    fn the_network_waits_are_bounded_unless_the_user_says() {
        set_network_defaults();
        for (name, value, _) in NETWORK_DEFAULTS {
            let set = gdal::config::get_config_option(name, "").unwrap();
            match std::env::var(name) {
                Ok(theirs) => assert_eq!(set, "", "{name}: the user's {theirs} is GDAL's to read"),
                Err(_) => assert_eq!(set, value, "{name}"),
            }
        }
        // Opening a GeoTIFF on a server that never answers took 4 tries
        // of GDAL_HTTP_TIMEOUT with these (GDAL 3.6; 63 s in all): about
        // a minute.
        let tries = 2.0 + NETWORK_DEFAULTS[2].1.parse::<f64>().unwrap();
        let total = tries * NETWORK_DEFAULTS[1].1.parse::<f64>().unwrap();
        assert!(total <= 60.0, "a server that never answers stops a run within a minute: {total} s");
    }

    #[test]
    fn versions_name_both_libraries() {
        let v = versions();
        assert!(v.starts_with("GDAL 3.") && v.contains(", PROJ "), "{v}");
        assert!(v.ends_with(if BUNDLED { "bundled build" } else { "system build" }), "{v}");
    }
}
