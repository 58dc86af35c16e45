//! One rule for every file and folder runout writes outside a run folder
//! (the plugin's zip, a dist folder): written aside, then moved into place
//! in one step, so that a reader finds the old one or the new, never part
//! of one; a symbolic link in the way is replaced, never written through;
//! and a folder of the user's is never emptied.

use std::path::{Path, PathBuf};

fn words(e: &std::io::Error) -> String {
    crate::io::words::io_words(e)
}

/// The folder `dir` (given as `flag`) to write into: made where missing,
/// refused where it is a file.
pub fn folder_for(dir: &Path, flag: &str) -> Result<(), String> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(format!("{flag} {} is a file, not a folder: give the folder to write into", dir.display())),
        Err(_) => std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {}", dir.display(), words(&e))),
    }
}

/// Writes the file `path` whole: `write` fills a temporary file beside it,
/// which then takes its place. A link at `path` is replaced by the file;
/// the file it pointed to is left as it was. A folder at `path` is refused.
///
/// ```
/// use runout::io::output::whole::write_whole;
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let theirs = dir.path().join("theirs.txt");
/// std::fs::write(&theirs, "keep me").unwrap();
/// let zip = dir.path().join("plugin.zip");
/// # #[cfg(unix)]
/// std::os::unix::fs::symlink(&theirs, &zip).unwrap();
/// write_whole(&zip, |f| f.write_all(b"new").map_err(|e| e.to_string())).unwrap();
/// assert_eq!(std::fs::read_to_string(&zip).unwrap(), "new");
/// assert_eq!(std::fs::read_to_string(&theirs).unwrap(), "keep me");
/// assert!(!std::fs::symlink_metadata(&zip).unwrap().file_type().is_symlink());
/// ```
pub fn write_whole(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> Result<(), String>,
) -> Result<PathBuf, String> {
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(format!("{} is a folder: remove it, or write elsewhere", path.display()));
    }
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let mut aside = tempfile::Builder::new()
        .prefix(&format!(".{name}.runout-new-"))
        .tempfile_in(dir)
        .map_err(|e| format!("cannot write {}: {}", path.display(), words(&e)))?;
    write(aside.as_file_mut())?;
    aside.as_file().sync_all().map_err(|e| format!("cannot write {}: {}", path.display(), words(&e)))?;
    aside.persist(path).map_err(|e| format!("cannot write {}: {}", path.display(), words(&e.error)))?;
    Ok(path.to_path_buf())
}

/// Writes the folder `dir` whole: `fill` writes into a new folder beside
/// it, which then takes its place. Where `dir` is there already it must be
/// empty or one that `is_ours` recognises (a dist folder written before);
/// anything else is the user's and is refused, untouched.
pub fn folder_whole(
    dir: &Path,
    flag: &str,
    is_ours: impl Fn(&Path) -> bool,
    fill: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let existing = std::fs::metadata(dir).ok();
    if let Some(m) = &existing {
        if !m.is_dir() {
            return Err(format!("{flag} {} is a file, not a folder: give a new folder's name", dir.display()));
        }
        let empty = std::fs::read_dir(dir).map(|mut d| d.next().is_none()).unwrap_or(false);
        if !empty && !is_ours(dir) {
            return Err(format!(
                "{flag} {} holds files that runout did not write there: give a new folder's name, or empty it",
                dir.display()
            ));
        }
    }
    // A link to a folder: the folder it names is replaced, the link kept.
    let target =
        if existing.is_some() { dunce::canonicalize(dir).unwrap_or(dir.to_path_buf()) } else { dir.to_path_buf() };
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {}", parent.display(), words(&e)))?;
    let name = target.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let new = tempfile::Builder::new()
        .prefix(&format!(".{name}.runout-new-"))
        .tempdir_in(parent)
        .map_err(|e| format!("cannot write into {}: {}", parent.display(), words(&e)))?;
    fill(new.path())?;
    let new = new.keep();
    let moved = |e: std::io::Error| {
        let _ = std::fs::remove_dir_all(&new);
        format!("cannot move the new folder to {}: {}", target.display(), words(&e))
    };
    if existing.is_some() {
        // A name nothing holds (renaming onto a folder is not portable).
        let old = parent.join(format!(".{name}.runout-old-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(&target, &old).map_err(moved)?;
        if let Err(e) = std::fs::rename(&new, &target) {
            let _ = std::fs::rename(&old, &target);
            return Err(moved(e));
        }
        let _ = std::fs::remove_dir_all(&old);
    } else {
        std::fs::rename(&new, &target).map_err(moved)?;
    }
    Ok(())
}
