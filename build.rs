//! The bundled build (`--features bundled`) needs PROJ's and GDAL's data
//! files at run time (PROJ's database `proj.db` above all). This lists the
//! files that proj-sys and gdal-src installed, for `src/io/gdal_env.rs` to
//! build them into the binary (`runout dist` writes them out beside it)
//! and to find them where cargo built them.

use std::fmt::Write;
use std::path::{Path, PathBuf};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let mut code = String::from(
        "/// The bundled libraries' data files: (path under share/, bytes).\npub const DATA: &[(&str, &[u8])] = &[\n",
    );
    if std::env::var_os("CARGO_FEATURE_BUNDLED").is_some() {
        for (lib, var) in [("proj", "DEP_PROJ_ROOT"), ("gdal", "DEP_GDAL_SRC_ROOT")] {
            let root = std::env::var(var).unwrap_or_else(|_| panic!("{var} is set by the {lib} build"));
            let dir = Path::new(&root).join("share").join(lib);
            println!("cargo:rustc-env=RUNOUT_BUILD_{}_DATA={}", lib.to_uppercase(), dir.display());
            let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.expect("a readable folder").path())
                .filter(|p| p.is_file())
                .collect();
            files.sort();
            for f in files {
                let name = f.file_name().unwrap().to_string_lossy().into_owned();
                writeln!(code, "    ({:?}, include_bytes!({:?})),", format!("{lib}/{name}"), f.display().to_string())
                    .unwrap();
            }
        }
    }
    code.push_str("];\n");
    std::fs::write(out.join("bundled_data.rs"), code).expect("OUT_DIR is writable");
}
