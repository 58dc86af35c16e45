//! The QGIS plugin (`qgis/runout_processing/`, a Processing provider that
//! runs this binary), packed into the zip QGIS installs (Plugins > Manage
//! and Install Plugins > Install from ZIP): `runout qgis-plugin --out DIR`.
//! The files are built into the binary, so the plugin always matches it.

use std::io::Write;
use std::path::Path;

/// The plugin's folder in the zip: QGIS's name for the plugin.
pub const FOLDER: &str = "runout_processing";

macro_rules! plugin_files {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_bytes!(concat!("../../qgis/runout_processing/", $name)) as &[u8])),*]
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
const LICENSES: [(&str, &[u8]); 2] =
    [("LICENSE", include_bytes!("../../LICENSE-MIT")), ("LICENSE-APACHE", include_bytes!("../../LICENSE-APACHE"))];

/// Which zip to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// The official plugin repository's form: pure Python, its metadata
    /// complete; refused while Cargo.toml's fields are placeholders.
    Repository,
    /// The same zip for Install from ZIP on one's own machines, whatever
    /// the metadata's fields.
    Local,
    /// With this runout and its data inside (bundled build only), for
    /// machines where nothing may be installed: not the repository's form,
    /// which refuses binaries.
    WithBinary,
}

/// Writes `runout_processing.zip` into `dir` (made if missing) and returns
/// its path. The same binary writes the same bytes (fixed times). In the
/// form `WithBinary` (bundled build only) the zip is
/// `runout_processing-PLATFORM.zip` and also holds this executable and its
/// data folder, which the plugin runs when its setting names no other.
pub fn write_zip(dir: &Path, form: Form) -> Result<std::path::PathBuf, String> {
    use crate::io::gdal_env;
    let words = |e: std::io::Error| crate::io::words::io_words(&e);
    let with_binary = form == Form::WithBinary;
    let package = crate::app::plugin_metadata::Package::of_this_build();
    let placeholders = package.placeholders();
    if form == Form::Repository && !placeholders.is_empty() {
        return Err(format!(
            "the official QGIS plugin repository's form needs working addresses, and {}: set them in Cargo.toml's [package] and build again, or give --local for a zip to install from ZIP on your own machines",
            placeholders.join(", ")
        ));
    }
    if with_binary && !gdal_env::BUNDLED {
        return Err("--with-binary packs a binary that runs with nothing else installed, and this runout links the system's GDAL: \
                    build with `cargo build --release --features bundled` and run its `runout qgis-plugin --with-binary`"
            .into());
    }
    crate::io::output::whole::folder_for(dir, "--out")?;
    let platform = gdal_env::platform();
    let name = if with_binary { format!("{FOLDER}-{platform}.zip") } else { format!("{FOLDER}.zip") };
    let path = dir.join(name);
    let exe = if with_binary {
        let exe = gdal_env::exe_path().ok_or("cannot tell where this runout's executable is")?;
        Some(std::fs::read(&exe).map_err(|e| format!("cannot read {}: {}", exe.display(), words(e)))?)
    } else {
        None
    };
    // Written aside and moved into place whole: never through a link
    // named like the zip, never half a zip where the old one was.
    let metadata = package.metadata(&String::from_utf8_lossy(metadata_template()));
    crate::io::output::whole::write_whole(&path, |file| pack(file, &path, &metadata, exe.as_deref(), &platform))
}

/// qgis/runout_processing/metadata.txt: the plugin's own keys.
fn metadata_template() -> &'static [u8] {
    FILES.iter().find(|(n, _)| *n == "metadata.txt").map_or(&[][..], |(_, b)| b)
}

/// The plugin's files, its metadata and licences (and the binary with its
/// data) zipped into `file`.
fn pack(
    file: &mut std::fs::File,
    path: &Path,
    metadata: &str,
    exe: Option<&[u8]>,
    platform: &str,
) -> Result<(), String> {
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
    if let Some(exe) = exe {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every file in qgis/runout_processing/ is packed (none forgotten when
    /// one is added), and metadata.txt names the binary's version.
    #[test]
    fn the_zip_holds_every_file_of_the_plugin() {
        let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("qgis").join(FOLDER);
        let mut on_disk: Vec<String> = std::fs::read_dir(&folder)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.file_type().unwrap().is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.ends_with(".pyc"))
            .collect();
        on_disk.sort();
        let mut packed: Vec<String> = FILES.iter().map(|(n, _)| n.to_string()).collect();
        packed.sort();
        assert_eq!(packed, on_disk);
        let dir = tempfile::tempdir().unwrap();
        let a = std::fs::read(write_zip(dir.path(), Form::Local).unwrap()).unwrap();
        let b = std::fs::read(write_zip(&dir.path().join("again"), Form::Local).unwrap()).unwrap();
        assert!(a == b, "the same bytes each time");
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(a)).unwrap();
        // The files, the licences and the folder.
        assert_eq!(archive.len(), FILES.len() + LICENSES.len() + 1);
        let read = |archive: &mut zip::ZipArchive<std::io::Cursor<Vec<u8>>>, name: &str| {
            let mut text = String::new();
            std::io::Read::read_to_string(&mut archive.by_name(&format!("{FOLDER}/{name}")).unwrap(), &mut text)
                .unwrap();
            text
        };
        assert!(read(&mut archive, "runner.py").contains("--progress json"));
        assert!(read(&mut archive, "LICENSE").starts_with("MIT License"));
        // The metadata's version is Cargo.toml's, written once.
        let metadata = read(&mut archive, "metadata.txt");
        assert_eq!(metadata.matches(&format!("\nversion={}\n", env!("CARGO_PKG_VERSION"))).count(), 1, "{metadata}");
        assert!(metadata.contains("\nicon=icon.svg\n") && metadata.contains("\nexperimental=True\n"), "{metadata}");
        // While Cargo.toml's addresses are placeholders, the repository's
        // form is refused, naming them.
        let package = crate::app::plugin_metadata::Package::of_this_build();
        if !package.placeholders().is_empty() {
            let e = write_zip(dir.path(), Form::Repository).unwrap_err();
            assert!(e.contains("package.repository") && e.contains("--local"), "{e}");
        }
        // Only the bundled build packs itself.
        if !crate::io::gdal_env::BUNDLED {
            let e = write_zip(dir.path(), Form::WithBinary).unwrap_err();
            assert!(e.contains("--features bundled"), "{e}");
        }
    }
}
