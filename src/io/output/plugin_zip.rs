//! The QGIS plugin's zip, as QGIS installs it (Plugins > Manage and
//! Install Plugins > Install from ZIP): the plugin's files
//! (`qgis/runout_processing/`, built into the binary, so the plugin always
//! matches it), its metadata and licences, and optionally an executable
//! with its data. Which zip to write, and its metadata, are the command's
//! (`app::qgis_plugin`).

use std::io::Write;
use std::path::Path;

/// The plugin's folder in the zip: QGIS's name for the plugin.
pub const FOLDER: &str = "runout_processing";

macro_rules! plugin_files {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_bytes!(concat!("../../../qgis/runout_processing/", $name)) as &[u8])),*]
    };
}

/// Every file of the plugin, by name.
pub const FILES: &[(&str, &[u8])] = plugin_files![
    "metadata.txt",
    "__init__.py",
    "base.py",
    "plugin.py",
    "provider.py",
    "binary.py",
    "defaults.py",
    "install.py",
    "install_dialog.py",
    "process.py",
    "runner.py",
    "inputs.py",
    "job.py",
    "models.py",
    "results.py",
    "run_algorithm.py",
    "fit_algorithm.py",
    "icon.svg",
];

/// Where the plugin keeps a packed binary, relative to its folder:
/// `bin/PLATFORM/runout` with `bin/PLATFORM/share/proj/proj.db`.
pub fn binary_folder(platform: &str) -> String {
    format!("bin/{platform}")
}

/// The project's licence texts, packed as the plugin's LICENSE files (the
/// official repository requires one).
pub const LICENSES: [(&str, &[u8]); 2] = [
    ("LICENSE", include_bytes!("../../../LICENSE-MIT")),
    ("LICENSE-APACHE", include_bytes!("../../../LICENSE-APACHE")),
];

/// The zip's name in its folder: `runout_processing.zip`, or with a
/// binary `runout_processing-PLATFORM.zip`.
pub fn zip_name(platform: Option<&str>) -> String {
    match platform {
        Some(platform) => format!("{FOLDER}-{platform}.zip"),
        None => format!("{FOLDER}.zip"),
    }
}

/// An executable to pack with its data, for one platform.
pub struct Binary<'a> {
    pub exe: &'a [u8],
    pub platform: &'a str,
}

/// Writes the zip at `path`, written aside and moved into place whole:
/// never through a link named like the zip, never half a zip where the old
/// one was. The same inputs give the same bytes (fixed times).
pub fn write(path: &Path, metadata: &str, binary: Option<Binary>) -> Result<std::path::PathBuf, String> {
    crate::io::output::whole::write_whole(path, |file| pack(file, path, metadata, binary.as_ref()))
}

/// qgis/runout_processing/metadata.txt: the plugin's own keys.
pub fn metadata_template() -> &'static [u8] {
    FILES.iter().find(|(n, _)| *n == "metadata.txt").map_or(&[][..], |(_, b)| b)
}

/// The plugin's files, its metadata and licences (and the binary with its
/// data) zipped into `file`.
fn pack(file: &mut std::fs::File, path: &Path, metadata: &str, binary: Option<&Binary>) -> Result<(), String> {
    use crate::io::gdal_env;
    let words = |e: std::io::Error| crate::io::words::io_words(&e);
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let failed = |e: zip::result::ZipError| format!("cannot write {}: {e}", path.display());
    let write = |zip: &mut zip::ZipWriter<&mut std::fs::File>, bytes: &[u8]| {
        zip.write_all(bytes).map_err(|e| format!("cannot write {}: {}", path.display(), words(e)))
    };
    zip.add_directory(format!("{FOLDER}/"), options.unix_permissions(0o755)).map_err(failed)?;
    for (name, bytes) in FILES {
        zip.start_file(format!("{FOLDER}/{name}"), options).map_err(failed)?;
        write(&mut zip, if *name == "metadata.txt" { metadata.as_bytes() } else { bytes })?;
    }
    for (name, bytes) in LICENSES {
        zip.start_file(format!("{FOLDER}/{name}"), options).map_err(failed)?;
        write(&mut zip, bytes)?;
    }
    if let Some(Binary { exe, platform }) = binary {
        // Level 6: level 9 takes several times as long on a 40 MB binary
        // for a zip a few per cent smaller.
        let big = options.compression_level(Some(6));
        let bin = format!("{FOLDER}/{}", binary_folder(platform));
        zip.start_file(format!("{bin}/{}", gdal_env::exe_name()), big.unix_permissions(0o755)).map_err(failed)?;
        write(&mut zip, exe)?;
        for (name, bytes) in gdal_env::DATA {
            zip.start_file(format!("{bin}/share/{name}"), big).map_err(failed)?;
            write(&mut zip, bytes)?;
        }
    }
    zip.finish().map_err(failed)?;
    Ok(())
}
