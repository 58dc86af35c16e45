//! `runout qgis-plugin`: which of the plugin's zips to write, and its
//! metadata from Cargo.toml (`plugin_metadata`); the zip itself is
//! `io::output::plugin_zip`'s.

use crate::io::output::plugin_zip::{self, Binary};
use std::path::Path;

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
    let path = dir.join(plugin_zip::zip_name(with_binary.then_some(platform.as_str())));
    let exe = if with_binary {
        let exe = gdal_env::exe_path().ok_or("cannot tell where this runout's executable is")?;
        Some(std::fs::read(&exe).map_err(|e| format!("cannot read {}: {}", exe.display(), words(e)))?)
    } else {
        None
    };
    let metadata = package.metadata(&String::from_utf8_lossy(plugin_zip::metadata_template()));
    plugin_zip::write(&path, &metadata, exe.as_deref().map(|exe| Binary { exe, platform: &platform }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::output::plugin_zip::{FILES, FOLDER, LICENSES};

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
