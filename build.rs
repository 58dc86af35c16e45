//! The bundled build (`--features bundled`) needs PROJ's database at run
//! time. This records where proj-sys built it, so that a binary run where
//! it was built finds it; a copied binary finds the `share/proj` folder
//! that `runout dist` writes beside it (src/gdal_env.rs).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var_os("CARGO_FEATURE_BUNDLED").is_some() {
        let root = std::env::var("DEP_PROJ_ROOT").expect("proj-sys (bundled_proj) sets DEP_PROJ_ROOT");
        let data = std::path::Path::new(&root).join("share").join("proj");
        println!("cargo:rustc-env=RUNOUT_BUILD_PROJ_DATA={}", data.display());
    }
}
