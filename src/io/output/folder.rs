//! The output folder holds one whole run, never a mixture. A run is built
//! in a fresh sibling folder and swapped into place at the end, so that
//! `--out` holds either the complete previous run or the complete new one.
//! A lock beside it keeps two runs apart; leftovers of a killed run are
//! removed by the next; a folder runout did not write is never replaced.

use crate::io::output::error::WriteError;
use crate::io::words::io_words;
use serde::Serialize;
use std::fs::{self, File};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why the output folder cannot be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FolderError {
    /// Another run holds the output folder.
    #[error("another runout run (process {pid}) is writing to {out}: wait for it to end, or choose another --out")]
    Locked { out: String, pid: String },
    /// SIGINT or SIGTERM.
    #[error("interrupted: the partial output was removed; {out} holds the previous run, if there was one")]
    Interrupted { out: String },
    /// The folder cannot be made, read, replaced or moved into place.
    #[error("{0}")]
    Unusable(String),
}

/// The manifest that marks a folder as runout's own.
pub const MANIFEST: &str = "runout-run.json";

/// The staging folder of the run in progress and its `--out`, for the
/// SIGINT/SIGTERM handler to remove.
static ACTIVE: Mutex<Option<Active>> = Mutex::new(None);

/// The run in progress, for the signal handler.
#[derive(Clone)]
struct Active {
    staging: PathBuf,
    /// `--out` as given, for the message.
    out: String,
    lock: PathBuf,
}

/// What else a signal ends: the processes runout started and waits for
/// (QGIS's, for `runout atlas`), and the temporary files and folders they
/// write in.
static ALSO: Mutex<Also> = Mutex::new(Also { children: Vec::new(), paths: Vec::new() });

struct Also {
    children: Vec<u32>,
    paths: Vec<PathBuf>,
}

/// On SIGINT or SIGTERM, also end the process `child` (Unix: SIGTERM to
/// it; Windows: it and the processes it started) and remove `paths` (files
/// or folders) before this process ends.
pub fn on_interrupt_also(child: Option<u32>, paths: &[PathBuf]) {
    let mut also = ALSO.lock().unwrap_or_else(|e| e.into_inner());
    also.children.extend(child);
    also.paths.extend(paths.iter().cloned());
}

/// Forgets what `on_interrupt_also` was given: the child has ended and its
/// files are dealt with.
pub fn on_interrupt_forget() {
    let mut also = ALSO.lock().unwrap_or_else(|e| e.into_inner());
    also.children.clear();
    also.paths.clear();
}

/// Ends the children and removes the paths `on_interrupt_also` was given.
fn end_the_rest() {
    let also = ALSO.lock().unwrap_or_else(|e| e.into_inner());
    #[cfg(unix)]
    for &pid in &also.children {
        // SAFETY: a signal to a process this one started and still waits for.
        unsafe { libc::kill(pid as libc::pid_t, libc::SIGTERM) };
    }
    // Windows has no SIGTERM; QGIS's qgis_process there is a batch file
    // that starts the program, so the whole tree goes (taskkill is in
    // every Windows' System32).
    #[cfg(windows)]
    for &pid in &also.children {
        let _ = std::process::Command::new("taskkill")
            .args(["/PID", &pid.to_string(), "/T", "/F"])
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status();
    }
    for p in &also.paths {
        let _ = fs::remove_dir_all(p).or_else(|_| fs::remove_file(p));
    }
}

/// Set once SIGINT or SIGTERM has come: the handler is removing the
/// partial folder and will end the process.
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// SIGINT or SIGTERM has come: what fails from now on fails because the
/// partial folder is being removed, and the handler has the last word.
pub fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
}

/// Waits for the signal handler to finish removing the partial folder and
/// end the process: a writer that failed because its folder went away
/// says nothing, and the process does not end before the folder is gone.
pub fn await_the_signal_handler() -> ! {
    loop {
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}

/// Installs the SIGINT/SIGTERM handler (Ctrl+C, Ctrl+Break and the
/// console's close on Windows): the partial folder is removed before the
/// process exits (exit 1). `json`: the words go out as `--progress json`'s
/// error and end events.
pub fn remove_partial_on_signal(json: bool) {
    let _ = ctrlc::set_handler(move || interrupt(json));
}

/// `--cancel-on-stdin-close`: standard input closing (or ending) is a
/// cancel, as SIGTERM is. A program that starts runout on Windows has no
/// signal to send it (QProcess's terminate() posts a window message, which
/// a console program never receives): it closes runout's standard input
/// instead, and the partial folder is removed just the same.
pub fn cancel_when_stdin_closes(json: bool) {
    let watcher = std::thread::Builder::new().name("stdin-cancel".into()).spawn(move || {
        use std::io::Read;
        let mut stdin = std::io::stdin().lock();
        let mut sink = [0u8; 512];
        while matches!(stdin.read(&mut sink), Ok(n) if n > 0) {}
        interrupt(json);
    });
    if watcher.is_err() {
        // Without the watcher a cancel still ends the run (the caller's
        // kill); its leftovers are removed by the next run.
        eprintln!("warning: --cancel-on-stdin-close: no thread could be started to watch standard input");
    }
}

/// A cancel (a signal, or standard input closing): removes the partial
/// folder, says so and ends the process with exit 1. The first cancel
/// does it; one that comes meanwhile waits for it.
fn interrupt(json: bool) {
    if INTERRUPTED.swap(true, std::sync::atomic::Ordering::SeqCst) {
        await_the_signal_handler();
    }
    let say = |message: String| {
        if json {
            eprintln!("{}", serde_json::json!({"event": "error", "message": message}));
            eprintln!("{}", serde_json::json!({"event": "end", "exit_code": 1}));
        } else {
            eprintln!("error: {message}");
        }
    };
    end_the_rest();
    let active = ACTIVE.lock().map(|a| a.clone()).unwrap_or(None);
    if let Some(Active { staging, out, lock }) = active {
        // Writers may still be adding files. Moved aside first, the
        // folder gets no new ones (they are made by its old path), so
        // its removal is not outrun; a leftover of either name is
        // removed by the next run.
        let mut aside = staging.clone().into_os_string();
        aside.push("-removing");
        let doomed = if fs::rename(&staging, &aside).is_ok() { PathBuf::from(aside) } else { staging };
        // Removing gigabytes of partial output takes the file system
        // many seconds (12 s for 5.7 GB here), longer while the writers
        // still write: a process of its own removes it once this one
        // has ended, so that a cancel ends the run at once. Where none
        // can be started, this process removes it before it ends.
        if !removed_by_a_process_of_its_own(&doomed) {
            // Writers still running may hold files open in it; keep at
            // it until it is gone (a leftover is removed by the next run).
            for attempt in 0..50 {
                if fs::remove_dir_all(&doomed).is_ok() || !doomed.exists() {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(20 * attempt.min(10)));
            }
        }
        // Still held by this process, which ends now.
        let _ = fs::remove_file(&lock);
        say(FolderError::Interrupted { out }.to_string());
    } else {
        say("interrupted".into());
    }
    end_now(1);
}

/// Starts `rm -rf` on `doomed`, which goes on after this process ends
/// (Unix); false where it could not be started (elsewhere, always).
fn removed_by_a_process_of_its_own(doomed: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::process::{Command, Stdio};
        if portable_fallbacks_forced() {
            return false;
        }
        let rm = || {
            Command::new("rm")
                .arg("-rf")
                .arg("--")
                .arg(doomed)
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
        };
        let Ok(mut first) = rm() else { return false };
        // Most partial folders are gone in a moment: waited for that long.
        // An rm that failed because a writer still added a file is run
        // again, to finish once this process (and its writers) has ended.
        let started = std::time::Instant::now();
        while started.elapsed() < std::time::Duration::from_secs(1) {
            match first.try_wait() {
                Ok(Some(status)) if status.success() && !doomed.exists() => return true,
                Ok(Some(_)) => return rm().is_ok(),
                Ok(None) => std::thread::sleep(std::time::Duration::from_millis(10)),
                Err(_) => return true,
            }
        }
        true
    }
    #[cfg(not(unix))]
    {
        let _ = doomed;
        false
    }
}

/// Ends the process at once with `code`. Not `exit`: its atexit handlers
/// tear GDAL down while worker threads may still be inside it, which can
/// crash the process (killed by a signal instead of exit 1). Nothing is
/// left to flush: stderr is unbuffered and the partial folder is gone.
/// `_exit` is in the C runtime of Unix systems and of Windows alike.
fn end_now(code: i32) -> ! {
    #[cfg(any(unix, windows))]
    // SAFETY: _exit ends the process at once; no Rust state is touched.
    unsafe {
        libc::_exit(code)
    }
    #[cfg(not(any(unix, windows)))]
    std::process::exit(code)
}

/// Set (to anything but `0`) in the environment, `RUNOUT_PORTABLE_FALLBACKS`
/// makes runout take the paths it takes where the Linux-only calls do not
/// exist (the folder swap by two renames), so that the tests run them on
/// Linux too.
pub fn portable_fallbacks_forced() -> bool {
    static FORCED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FORCED.get_or_init(|| std::env::var_os("RUNOUT_PORTABLE_FALLBACKS").is_some_and(|v| v != "0" && !v.is_empty()))
}

/// Why writing in `dir` failed, in words, where the writer (GDAL) gave
/// only a code: a full disk or a folder that cannot be written.
pub fn diagnose(dir: &Path, what: &WriteError) -> WriteError {
    let text = what.to_string();
    if text.contains("disk is full") || text.contains("No space left") {
        return WriteError::Disk("the disk is full".into());
    }
    match crate::io::words::probe_write(dir) {
        Err(e) => e.into(),
        Ok(()) => what.clone(),
    }
}

/// `out`, or the folder its symbolic link names (relative to the link's
/// folder), followed to the end of a chain of links.
fn resolve_link(out: &Path) -> std::io::Result<PathBuf> {
    let mut at = out.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = fs::read_link(&at)?;
                at = match at.parent() {
                    Some(p) if target.is_relative() => p.join(target),
                    _ => target,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// Is `dir` the root of a file system of its own (a volume mounted there)?
#[cfg(unix)]
fn is_mount_point(dir: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let Ok(dir) = dir.canonicalize() else { return false };
    match (fs::metadata(&dir), dir.parent().map(fs::metadata)) {
        (Ok(a), Some(Ok(b))) => a.dev() != b.dev(),
        // The root of the whole file system.
        (Ok(_), None) => true,
        _ => false,
    }
}

/// Where the system does not say (Windows), a rename fails in words.
#[cfg(not(unix))]
fn is_mount_point(_dir: &Path) -> bool {
    false
}

/// `out` may be replaced by a run of `kind` only if it is empty, or holds a
/// runout manifest (one that parses, of a run of the same kind) and
/// nothing that manifest does not list: a user's file is never deleted.
fn check_replaceable(out: &Path, kind: &str) -> Result<(), FolderError> {
    let fail = FolderError::Unusable;
    if !out.is_dir() {
        return Err(fail(format!("--out {} is a file, not a folder", out.display())));
    }
    let mut present: Vec<String> = list_files(out, Path::new("")).into_iter().map(|f| f.name).collect();
    present.sort();
    if present.is_empty() {
        return Ok(());
    }
    let shown = |names: &[String]| {
        let mut v: Vec<&str> = names.iter().take(5).map(|s| s.as_str()).collect();
        if names.len() > 5 {
            v.push("...");
        }
        v.join(", ")
    };
    let manifest = fs::read_to_string(out.join(MANIFEST))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .filter(|m| m["tool"] == "runout" && m["files"].is_array());
    let Some(manifest) = manifest else {
        return Err(fail(format!(
            "--out {} holds files that runout did not write ({}): it replaces only its own output folders; choose an empty or new folder",
            out.display(),
            shown(&present)
        )));
    };
    // Manifests before "kind" was written: a fit's command is `runout fit`.
    let theirs = manifest["kind"].as_str().unwrap_or(if manifest["command"][1] == "fit" { "fit" } else { "run" });
    if theirs != kind {
        return Err(fail(format!(
            "--out {} holds the output of `runout {theirs}`, and `runout {kind}` replaces only its own: choose another --out",
            out.display()
        )));
    }
    let listed: std::collections::HashSet<&str> =
        manifest["files"].as_array().into_iter().flatten().filter_map(|f| f["name"].as_str()).collect();
    let strangers: Vec<String> =
        present.into_iter().filter(|f| f != MANIFEST && !listed.contains(f.as_str())).collect();
    if !strangers.is_empty() {
        return Err(fail(format!(
            "--out {} holds files its run did not write ({}): runout replaces a folder only when it holds nothing but its own files; move them away, or choose another --out",
            out.display(),
            shown(&strangers)
        )));
    }
    Ok(())
}

/// A run's output folder while it is being built.
pub struct RunFolder {
    out: PathBuf,
    staging: PathBuf,
    /// The lock, its file removed when the run ends (after the staging
    /// folder: fields drop after `drop`).
    _lock: HeldLock,
    committed: bool,
    /// "run" or "fit": recorded in the manifest, checked by the next run.
    kind: &'static str,
}

/// The longest name a file system gives a file or folder (ext4, NTFS,
/// APFS: 255 bytes, or UTF-16 units on Windows).
const NAME_MAX: usize = 255;

/// What the longest of the hidden names beside `--out` adds to its name:
/// `.NAME.runout-new-PID-removing`, PID up to 10 digits.
const HIDDEN_EXTRA: usize = ".".len() + ".runout-new-".len() + 10 + "-removing".len();

/// A name's length as its file system counts it.
fn name_length(name: &str) -> usize {
    if cfg!(windows) {
        name.encode_utf16().count()
    } else {
        name.len()
    }
}

fn hidden(parent: &Path, name: &str, what: &str) -> PathBuf {
    parent.join(format!(".{name}.runout-{what}"))
}

impl RunFolder {
    /// Takes the lock on `out`, tidies what a killed run left, checks that
    /// `out` is runout's to replace (a folder of `kind`: "run" or "fit"),
    /// and makes the staging folder. An `out` that is a symbolic link is
    /// taken at its target: the run is swapped in there, and locked there,
    /// so that a run through another name of it is locked out too.
    pub fn begin(out: &Path, kind: &'static str) -> Result<RunFolder, FolderError> {
        let fail = FolderError::Unusable;
        let given = out;
        let resolved = resolve_link(out).map_err(|e| {
            fail(format!("--out {} is a link that cannot be followed: {}", out.display(), io_words(&e)))
        })?;
        let out = resolved.as_path();
        let name = out
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| *n != "..")
            .ok_or_else(|| fail(format!("--out {} names no folder: give a folder name", given.display())))?
            .to_string();
        if name_length(&name) + HIDDEN_EXTRA > NAME_MAX {
            return Err(fail(format!(
                "--out {}: the folder name is too long for runout's working folders beside it, whose names add {HIDDEN_EXTRA} characters to it, past the {NAME_MAX} a name may have: give a shorter name",
                given.display()
            )));
        }
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent)
            .map_err(|e| fail(format!("cannot create {}: {}", parent.display(), io_words(&e))))?;
        let lock_path = hidden(&parent, &name, "lock");
        let mut lock = take_lock(&lock_path).map_err(|e| match e {
            LockError::Held(pid) => FolderError::Locked { out: given.display().to_string(), pid },
            LockError::Io(e) => fail(format!("cannot write the lock {}: {}", lock_path.display(), io_words(&e))),
        })?;
        let _ = lock.set_len(0);
        let _ = lock.rewind();
        let _ = write!(lock, "{}", std::process::id());
        let _ = lock.flush();
        // From here on, however begin ends, the lock file goes with the lock.
        let lock = HeldLock { _file: lock, path: lock_path.clone() };

        // A run killed between the two renames of a swap left the previous
        // run aside: put it back, then remove every leftover.
        let leftovers: Vec<PathBuf> = fs::read_dir(&parent)
            .map_err(|e| fail(format!("cannot read {}: {}", parent.display(), io_words(&e))))?
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| {
                let n = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
                n.starts_with(&format!(".{name}.runout-new-")) || n.starts_with(&format!(".{name}.runout-old-"))
            })
            .collect();
        if !out.exists() {
            if let Some(old) = leftovers.iter().find(|p| p.to_string_lossy().contains(".runout-old-")) {
                if old.join(MANIFEST).exists() {
                    let _ = fs::rename(old, out);
                }
            }
        }
        for p in &leftovers {
            if p.exists() {
                let _ = fs::remove_dir_all(p);
            }
        }

        if out.exists() {
            if is_mount_point(out) {
                return Err(fail(format!(
                    "--out {} is a mount point, and runout swaps a whole folder into place, which a mount point cannot be: give a folder inside it, e.g. --out {}",
                    given.display(),
                    given.join("run").display()
                )));
            }
            check_replaceable(out, kind)?;
        }
        let staging = hidden(&parent, &name, &format!("new-{}", std::process::id()));
        // Known to the signal handler before it exists: a signal that comes
        // once the folder is there always finds it to remove.
        if let Ok(mut a) = ACTIVE.lock() {
            *a = Some(Active { staging: staging.clone(), out: given.display().to_string(), lock: lock_path.clone() });
        }
        if let Err(e) = fs::create_dir(&staging) {
            if let Ok(mut a) = ACTIVE.lock() {
                *a = None;
            }
            return Err(fail(format!("cannot create {}: {}", staging.display(), io_words(&e))));
        }
        Ok(RunFolder { out: out.to_path_buf(), staging, _lock: lock, committed: false, kind })
    }

    /// Where the run's files are written until `commit`.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Writes the manifest and swaps the finished run into place.
    pub fn commit(mut self, mut manifest: Manifest) -> Result<(), FolderError> {
        let fail = FolderError::Unusable;
        manifest.kind = self.kind;
        manifest.files = list_files(&self.staging, Path::new(""));
        manifest.files.sort_by(|a, b| a.name.cmp(&b.name));
        let json = serde_json::to_string_pretty(&manifest).expect("a manifest serialises") + "\n";
        fs::write(self.staging.join(MANIFEST), json)
            .map_err(|e| fail(format!("cannot write {}: {}", self.out.join(MANIFEST).display(), io_words(&e))))?;
        let swapped = if self.out.exists() { exchange(&self.staging, &self.out) } else { Ok(false) };
        match swapped {
            // The previous run now sits in the staging path.
            Ok(true) => {
                let _ = fs::remove_dir_all(&self.staging);
            }
            _ => {
                let parent = self.staging.parent().unwrap_or(Path::new("."));
                let name = self.out.file_name().unwrap().to_string_lossy().into_owned();
                let old = hidden(parent, &name, &format!("old-{}", std::process::id()));
                let had_one = self.out.exists();
                if had_one {
                    rename_held(&self.out, &old).map_err(|e| {
                        fail(format!("cannot move the previous run {} aside: {}", self.out.display(), held_words(&e)))
                    })?;
                }
                if let Err(e) = rename_held(&self.staging, &self.out) {
                    // The previous run back in place at once, not only by
                    // the next run's begin.
                    if had_one {
                        let _ = fs::rename(&old, &self.out);
                    }
                    return Err(fail(format!("cannot move the run into {}: {}", self.out.display(), held_words(&e))));
                }
                let _ = fs::remove_dir_all(&old);
            }
        }
        self.committed = true;
        if let Ok(mut a) = ACTIVE.lock() {
            *a = None;
        }
        Ok(())
    }
}

impl Drop for RunFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
            if let Ok(mut a) = ACTIVE.lock() {
                *a = None;
            }
        }
    }
}

/// `fs::rename`, tried again for a while where Windows refuses it because
/// a file in the folder is open: a virus scanner or the search indexer
/// lets go within moments; a program the user has the folder open in
/// (QGIS with its layers loaded) does not, and the error says so.
fn rename_held(from: &Path, to: &Path) -> std::io::Result<()> {
    let mut attempt = 0;
    loop {
        match fs::rename(from, to) {
            Err(e) if cfg!(windows) && held_open(&e) && attempt < 20 => {
                attempt += 1;
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            done => return done,
        }
    }
}

/// Windows' "access is denied" (5) and "being used by another process"
/// (32): what renaming a folder gives while a program holds a file in it
/// open.
fn held_open(e: &std::io::Error) -> bool {
    matches!(e.raw_os_error(), Some(5) | Some(32))
}

/// The words for a rename that failed; on Windows, for one refused while a
/// file is held open, what the user can do.
fn held_words(e: &std::io::Error) -> String {
    if cfg!(windows) && held_open(e) {
        format!(
            "{}: a program has a file of it open (QGIS with its layers loaded, a file's preview in Explorer): close the project or the layers there and run again",
            io_words(e)
        )
    } else {
        io_words(e)
    }
}

/// A lock held on the file at `path`.
struct HeldLock {
    _file: File,
    path: PathBuf,
}

impl Drop for HeldLock {
    /// The lock file goes while it is still held: a run that opened it
    /// meanwhile finds, once it holds it, that it is no longer the file at
    /// that path, and takes the new one (`take_lock`).
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

enum LockError {
    /// Another run holds it: its process id, as it wrote it.
    Held(String),
    Io(std::io::Error),
}

/// Takes the lock at `path` (made if missing) and writes this process's
/// id in it; a lock file removed by the run that held it while this one
/// waited is taken anew.
fn take_lock(path: &Path) -> Result<File, LockError> {
    for _ in 0..10 {
        let mut lock = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(LockError::Io)?;
        if lock.try_lock().is_err() {
            let mut pid = String::new();
            let _ = lock.read_to_string(&mut pid);
            let pid = if pid.trim().is_empty() { "unknown".into() } else { pid.trim().to_string() };
            return Err(LockError::Held(pid));
        }
        if same_file(&lock, path) {
            return Ok(lock);
        }
    }
    Err(LockError::Io(std::io::Error::other("the lock file keeps being replaced")))
}

/// Is the open `file` still the file at `path`?
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Windows refuses to remove a file another process holds open, so the
/// file at the path is the one held.
#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

/// Swaps two folders in one step (Linux renameat2 RENAME_EXCHANGE); false
/// where the file system or the system cannot, and the caller then swaps
/// them by two renames (the previous run moved aside, the new one moved
/// in; a run killed between the two is put right by the next `begin`).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<bool> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    if portable_fallbacks_forced() {
        return Ok(false);
    }
    let (ca, cb) = (CString::new(a.as_os_str().as_bytes())?, CString::new(b.as_os_str().as_bytes())?);
    // SAFETY: both are valid NUL-terminated paths; renameat2 reads them only.
    let rc =
        unsafe { libc::renameat2(libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), libc::RENAME_EXCHANGE) };
    Ok(rc == 0)
}

/// macOS, the BSDs and Windows: the two renames.
#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> std::io::Result<bool> {
    Ok(false)
}

#[derive(Debug, Clone, Serialize)]
pub struct FileEntry {
    pub name: String,
    pub bytes: u64,
}

/// Every file under `root`'s folder `rel` with its size, named relative to
/// `root` (unsorted).
pub fn list_files(root: &Path, rel: &Path) -> Vec<FileEntry> {
    let mut out = Vec::new();
    let Ok(dir) = fs::read_dir(root.join(rel)) else { return out };
    for e in dir.flatten() {
        let rel_path = rel.join(e.file_name());
        match e.file_type() {
            Ok(t) if t.is_dir() => out.extend(list_files(root, &rel_path)),
            // Separated by `/` on every system: the manifest and the
            // progress events name files alike on Windows and elsewhere.
            Ok(_) => out.push(FileEntry {
                name: rel_path.iter().map(|c| c.to_string_lossy()).collect::<Vec<_>>().join("/"),
                bytes: e.metadata().map(|m| m.len()).unwrap_or(0),
            }),
            Err(_) => {}
        }
    }
    out
}

/// What `runout-run.json` records of a run. It is the one file of a run
/// that differs between two runs of the same inputs (it holds the time),
/// with the one line of runout.qgs that holds the time for the atlas.
#[derive(Debug, Clone, Serialize)]
pub struct Manifest {
    pub tool: &'static str,
    /// "run" (`runout run`, `runout merge`) or "fit" (`runout fit`).
    pub kind: &'static str,
    pub version: &'static str,
    pub command: Vec<String>,
    pub time_utc: String,
    /// The settings as checked, flags over job file.
    pub settings: serde_json::Value,
    pub inputs: Vec<String>,
    pub exit_code: i32,
    pub files: Vec<FileEntry>,
}

impl Manifest {
    pub fn new(settings: serde_json::Value, inputs: Vec<String>, exit_code: i32) -> Manifest {
        Manifest {
            tool: "runout",
            kind: "run",
            version: env!("CARGO_PKG_VERSION"),
            command: std::env::args().collect(),
            time_utc: utc_now(),
            settings,
            inputs,
            exit_code,
            files: Vec::new(),
        }
    }
}

/// The time now as ISO 8601 UTC.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let (days, rem) = ((secs / 86400) as i64, secs % 86400);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_is_said_in_words() {
        // GDAL's GeoPackage writer says it in its message, behind a code.
        let gpkg = WriteError::Gdal("OGR method 'GDALDatasetCommitTransaction' returned error: '6' (GDAL: sqlite3_exec(COMMIT) failed: database or disk is full)".into());
        assert_eq!(diagnose(Path::new("/nonexistent"), &gpkg), WriteError::Disk("the disk is full".into()));
        let other = WriteError::Gdal("something else".into());
        assert_eq!(diagnose(&std::env::temp_dir(), &other), other);
    }
}
