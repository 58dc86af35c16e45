//! The bundled build (`--features bundled`) needs PROJ's and GDAL's data
//! files at run time (PROJ's database `proj.db` above all). This lists the
//! files that proj-sys and gdal-src installed, for `src/io/gdal_env.rs` to
//! build them into the binary (`runout dist` writes them out beside it)
//! and to find them where cargo built them.
//!
//! For Windows with MinGW-w64 (`x86_64-pc-windows-gnu`, `bash .ci/windows`)
//! it also links what the bundled GDAL and PROJ need there and their build
//! scripts name only for MSVC, and links the C++ runtime statically, so that
//! runout.exe needs no DLL beside it (`windows_gnu_links`).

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
    let target = |key: &str| std::env::var(format!("CARGO_CFG_TARGET_{key}")).unwrap_or_default();
    if std::env::var_os("CARGO_FEATURE_BUNDLED").is_some() && target("OS") == "windows" && target("ENV") == "gnu" {
        windows_gnu_links(&out);
    }
    code.push_str("];\n");
    std::fs::write(out.join("bundled_data.rs"), code).expect("OUT_DIR is writable");
}

/// What a MinGW-w64 link of the bundled build needs beyond what gdal-src and
/// proj-sys say: the Windows libraries GDAL and PROJ call (COM, the shell's
/// known folders, WMI), which gdal-src names only for MSVC; and the C++
/// runtime linked statically. link-cplusplus asks for `stdc++`, which the
/// linker would take as `libstdc++.dll.a` (the DLL) from the compiler's own
/// folder; a folder searched before it that holds only the static
/// `libstdc++.a` makes it the static one. Without that the exe needs
/// libstdc++-6.dll, whose winpthreads is a second copy beside the static one
/// that `+crt-static` links, and it crashes at start.
fn windows_gnu_links(out: &Path) {
    for lib in ["ole32", "shell32", "wbemuuid"] {
        println!("cargo:rustc-link-arg=-l{lib}");
    }
    let target = std::env::var("TARGET").expect("cargo sets TARGET");
    let cxx_var = format!("CXX_{}", target.replace('-', "_"));
    println!("cargo:rerun-if-env-changed={cxx_var}");
    let cxx = std::env::var(&cxx_var).unwrap_or_else(|_| "x86_64-w64-mingw32-g++-posix".into());
    let printed = std::process::Command::new(&cxx)
        .arg("-print-file-name=libstdc++.a")
        .output()
        .unwrap_or_else(|e| panic!("{cxx} (set {cxx_var} to MinGW-w64's g++): {e}"));
    let lib = PathBuf::from(String::from_utf8_lossy(&printed.stdout).trim());
    assert!(lib.is_absolute() && lib.is_file(), "{cxx} has no static libstdc++.a (it printed {lib:?})");
    let dir = out.join("static-cxx");
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    std::fs::copy(&lib, dir.join("libstdc++.a")).unwrap_or_else(|e| panic!("{}: {e}", lib.display()));
    println!("cargo:rustc-link-search=native={}", dir.display());
}
