//! The Python wheel of the runout command (`bash .ci/wheel`, pyproject.toml),
//! as a user gets it: `pip install` of the wheel file into a fresh virtual
//! environment puts `runout` on that environment's PATH with its GDAL and
//! PROJ data; it runs the sample job and gives this build's CSVs byte for
//! byte; its platform tag (manylinux_2_28) is what the binary needs (no
//! glibc symbol newer than 2.28); and it runs in a Debian 11 root (glibc
//! 2.31) that holds nothing else. And the QGIS plugin's first use: with no
//! runout anywhere, it installs the wheel from a folder of wheels into
//! QGIS's own Python, with the user's consent, and runs on it.
//!
//! The wheel is looked for in `RUNOUT_WHEELS`, else `target/wheels/` of this
//! checkout; the Debian 11 root is `RUNOUT_BULLSEYE_ROOT` (`.ci/test` makes
//! it with debootstrap). Without them the tests say so and pass, and under
//! `CI=true` fail.

use crate::common::{as_root, qgis_present, qgis_report, s, skip, QGIS_PYTHON};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_runout");

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The runout wheel `bash .ci/wheel` left, or None (a skip, said).
fn wheel() -> Option<PathBuf> {
    let folder = std::env::var_os("RUNOUT_WHEELS").map(PathBuf::from).unwrap_or_else(|| repo().join("target/wheels"));
    // The Linux one: the Windows wheel (.ci/windows) may lie beside it.
    let name = format!("runout-{}-", env!("CARGO_PKG_VERSION"));
    let found = std::fs::read_dir(&folder).ok().and_then(|entries| {
        entries.flatten().map(|e| e.path()).find(|p| {
            p.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .is_some_and(|n| n.starts_with(&name) && n.contains("-manylinux_") && n.ends_with(".whl"))
        })
    });
    if found.is_none() {
        skip(&format!("no {name}*.whl in {}: run `bash .ci/wheel` (or set RUNOUT_WHEELS)", folder.display()));
    }
    found
}

/// A fresh virtual environment in `dir` with the wheel installed from its
/// file alone (no index, no network), made by Debian's Python.
fn venv_with(wheel: &Path, dir: &Path) -> PathBuf {
    let venv = dir.join("venv");
    let o = Command::new("/usr/bin/python3").args(["-m", "venv"]).arg(&venv).output().unwrap();
    assert!(o.status.success(), "python3 -m venv (python3-venv): {}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(venv.join("bin/pip"))
        .args(["install", "--no-index", "--disable-pip-version-check", "--no-cache-dir"])
        .arg(wheel)
        .env("PIP_CONFIG_FILE", "/dev/null")
        .output()
        .unwrap();
    assert!(o.status.success(), "pip install {}: {}", wheel.display(), String::from_utf8_lossy(&o.stderr));
    venv
}

/// Every CSV of two runs, byte for byte; how many.
fn same_csvs(a: &Path, b: &Path) -> usize {
    let mut names: Vec<String> = std::fs::read_dir(b)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    names.sort();
    assert!(names.len() >= 4, "{names:?}");
    for n in &names {
        assert!(std::fs::read(a.join(n)).unwrap() == std::fs::read(b.join(n)).unwrap(), "{n} differs");
    }
    names.len()
}

/// The sample job run by `exe` into `out` (exit 0, nothing said about
/// missing data); its stderr.
fn sample_run(exe: &Path, out: &Path) -> String {
    let job = repo().join("samples/avakot/runout.toml");
    let o = Command::new(exe).args(["run", s(&job), "--out", s(out), "--progress", "off"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(0), "{}: {stderr}", exe.display());
    stderr
}

/// The glibc symbol versions an ELF file needs, as `objdump -T` lists them.
fn glibc_versions(exe: &Path) -> Vec<(u32, u32)> {
    let o = Command::new("objdump").arg("-T").arg(exe).output().expect("objdump (binutils) runs");
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let mut found: Vec<(u32, u32)> = text
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| {
            let mut parts = v.split('.').map(|p| p.parse::<u32>().ok());
            Some((parts.next()??, parts.next().flatten().unwrap_or(0)))
        })
        .collect();
    found.sort();
    found.dedup();
    found
}

#[test]
fn the_wheel_installs_runout_on_a_virtual_environments_path() {
    let Some(wheel) = wheel() else { return };
    let name = wheel.file_name().unwrap().to_string_lossy().into_owned();
    // The tag says what the binary needs: glibc 2.28 or later, x86_64.
    assert!(name.ends_with("-py3-none-manylinux_2_28_x86_64.whl"), "{name}");
    let tmp = tempfile::tempdir().unwrap();
    let venv = venv_with(&wheel, tmp.path());
    let exe = venv.join("bin/runout");
    assert!(exe.is_file(), "the wheel puts runout in the environment's bin/");
    assert!(venv.join("share/runout/proj/proj.db").is_file() && venv.join("share/runout/gdal/gdalvrt.xsd").is_file());

    // On the environment's PATH, as `source venv/bin/activate` sets it.
    let path = format!("{}:/usr/bin:/bin", venv.join("bin").display());
    let o =
        Command::new("sh").args(["-c", "command -v runout && runout --version"]).env("PATH", &path).output().unwrap();
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{said} {}", String::from_utf8_lossy(&o.stderr));
    assert!(said.starts_with(&format!("{}\n", exe.display())), "{said}");
    assert!(
        said.contains(&format!("runout {} (GDAL 3.12.", env!("CARGO_PKG_VERSION"))) && said.contains("PROJ 9.6."),
        "{said}"
    );

    let newest = *glibc_versions(&exe).last().expect("the binary names glibc symbols");
    assert!(newest <= (2, 28), "the wheel's runout needs GLIBC_{}.{}, past its tag manylinux_2_28", newest.0, newest.1);

    // The sample job: no word of a missing database or data file, and this
    // build's CSVs byte for byte.
    let stderr = sample_run(&exe, &tmp.path().join("wheel-out"));
    assert!(!stderr.contains("proj.db") && !stderr.contains("Warning") && !stderr.contains("ERROR"), "{stderr}");
    sample_run(Path::new(BIN), &tmp.path().join("build-out"));
    assert!(same_csvs(&tmp.path().join("wheel-out"), &tmp.path().join("build-out")) >= 4);
}

#[test]
fn the_wheels_runout_runs_on_debian_11() {
    let Some(wheel) = wheel() else { return };
    if !as_root("the Debian 11 root test (chroot)") {
        return;
    }
    let Some(root) = std::env::var_os("RUNOUT_BULLSEYE_ROOT").map(PathBuf::from) else {
        skip("RUNOUT_BULLSEYE_ROOT names no Debian 11 root (`.ci/test` makes one with debootstrap)");
        return;
    };
    let libc = std::fs::read_dir(root.join("lib/x86_64-linux-gnu"))
        .unwrap()
        .flatten()
        .any(|e| e.file_name() == "libc-2.31.so");
    assert!(libc, "{} is a Debian 11 root (glibc 2.31)", root.display());
    let tmp = tempfile::tempdir().unwrap();
    let venv = venv_with(&wheel, tmp.path());
    // The installed files in a folder of the root's own, as a prefix.
    let inside = tempfile::tempdir_in(root.join("opt")).unwrap();
    let prefix = inside.path();
    let at = |p: &Path| format!("/{}", p.strip_prefix(&root).unwrap().display());
    std::fs::create_dir_all(prefix.join("bin")).unwrap();
    std::fs::copy(venv.join("bin/runout"), prefix.join("bin/runout")).unwrap();
    copy_tree(&venv.join("share/runout"), &prefix.join("share/runout"));
    copy_tree(&repo().join("samples/avakot"), &prefix.join("avakot"));
    let chroot = ["/usr/sbin/chroot", "/usr/bin/chroot"].into_iter().find(|p| Path::new(p).is_file()).unwrap();
    let exe = at(&prefix.join("bin/runout"));
    let o = Command::new(chroot).arg(&root).arg(&exe).arg("--version").env_clear().output().unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains("GDAL 3.12."), "{o:?}");
    let args = ["run", &at(&prefix.join("avakot/runout.toml")), "--out", &at(&prefix.join("out")), "--progress", "off"];
    let o = Command::new(chroot).arg(&root).arg(&exe).args(args).env_clear().output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("proj.db") && !stderr.contains("Warning") && !stderr.contains("ERROR"), "{stderr}");
    sample_run(Path::new(BIN), &tmp.path().join("build-out"));
    assert!(same_csvs(&prefix.join("out"), &tmp.path().join("build-out")) >= 4);
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// tests/qgis/check_install.py in Debian's QGIS 3.22: a fresh profile, a
/// user folder of QGIS's Python of the test's own (PYTHONUSERBASE), a PATH
/// without runout, no network (pip may use only the folder of wheels).
#[test]
fn the_plugin_installs_runout_from_a_folder_of_wheels_in_qgis() {
    if !qgis_present() {
        return;
    }
    let Some(wheel) = wheel() else { return };
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    let wheels = dir.path().join("wheels");
    std::fs::create_dir_all(&work).unwrap();
    std::fs::create_dir_all(&wheels).unwrap();
    std::fs::copy(&wheel, wheels.join(wheel.file_name().unwrap())).unwrap();
    let zip = Command::new(BIN).args(["qgis-plugin", "--local", "--out"]).arg(dir.path()).output().unwrap();
    assert!(zip.status.success(), "{}", String::from_utf8_lossy(&zip.stderr));
    let user = work.join("user");
    let o = Command::new(QGIS_PYTHON)
        .arg(repo().join("tests/qgis/check_install.py"))
        .arg(dir.path().join("runout_processing.zip"))
        .arg(&wheels)
        .arg(repo())
        .arg(&work)
        .env("QT_QPA_PLATFORM", "offscreen")
        .env("XDG_RUNTIME_DIR", &work)
        .env("PYTHONUSERBASE", &user)
        .env("HOME", &work)
        .env("PATH", "/usr/bin:/bin")
        .env("PIP_CONFIG_FILE", "/dev/null")
        // Any index pip tried would fail at once: the folder must be enough.
        .env("PIP_INDEX_URL", "http://127.0.0.1:9/simple")
        .output()
        .unwrap();
    let c = qgis_report(&work, &o);
    assert_eq!(c["plugin_started"], true);
    let scripts = PathBuf::from(c["user_scripts"].as_str().unwrap());
    assert_eq!(scripts, user.join("bin"), "pip --user writes programs under PYTHONUSERBASE");

    // Before: nothing found, and the run says how to install.
    assert!(c["located"].is_null(), "{}", c["located"]);
    let missing = c["missing"].as_str().unwrap();
    assert!(
        missing.contains("runout was not found") && missing.contains("Plugins > runout > Install runout..."),
        "{missing}"
    );

    // Before runout is there, the parameters hold no defaults of the
    // plugin's own; after its install, the installed runout's.
    let (before, after) = (&c["before"], &c["after"]);
    assert!(before["BETA_ANGLE"]["default"].is_null(), "{}", before["BETA_ANGLE"]);
    assert!(before["BETA_ANGLE"]["label"].as_str().unwrap().contains("empty: runout's default"), "{before}");
    assert_eq!(after["BETA_ANGLE"]["default"].as_f64(), Some(10.0), "{}", after["BETA_ANGLE"]);
    assert!(
        after["DS"]["label"].as_str().unwrap().contains("default 10, or the DEM cell size where larger"),
        "{after}"
    );

    // A runout of the user's own where pip would write: not replaced.
    let own = &c["own"];
    assert!(own["offered"].is_null() && own["kept"] == true, "{own}");
    let said = own["dialogs"][0]["text"].as_str().unwrap();
    assert!(
        said.contains(&format!("{} exists and is not from the runout package", scripts.join("runout").display())),
        "{said}"
    );

    // The consent dialog names the command, the source and the place.
    let install = &c["install"];
    let ask = &install["dialogs"][0];
    assert_eq!(ask["buttons"], serde_json::json!(["Cancel", "From a folder of wheels...", "Install"]), "{ask}");
    let words = ask["informative"].as_str().unwrap();
    let command: Vec<String> =
        c["command"].as_array().unwrap().iter().map(|a| a.as_str().unwrap().to_string()).collect();
    assert!(words.contains(&command.join(" ")), "{words}");
    assert!(
        command[1..5] == ["-m", "pip", "install", "--user"] && command.contains(&"--no-index".to_string()),
        "{command:?}"
    );
    assert!(words.contains(&format!("from the folder of wheels {} (no network)", wheels.display())), "{words}");
    assert!(words.contains(&format!("into {}", scripts.display())), "{words}");

    // Installed, checked and named.
    let exe = scripts.join("runout");
    assert_eq!(install["offered"].as_str(), Some(s(&exe)), "{install}");
    assert!(user.join("share/runout/proj/proj.db").is_file(), "the data where the installed runout looks");
    let done = install["dialogs"][1]["text"].as_str().unwrap();
    assert!(done.starts_with(&format!("Installed runout {} (GDAL 3.12.", env!("CARGO_PKG_VERSION"))), "{done}");
    assert!(done.contains(&format!("at {}", exe.display())), "{done}");
    let found = &c["found"];
    assert_eq!(found["path"].as_str(), Some(s(&exe)));
    assert_eq!(
        found["described"].as_str().unwrap(),
        format!("the runout package in QGIS's Python ({})", exe.display())
    );

    // The sample runs on it.
    let run = &c["run"];
    assert!(run[1].is_null(), "{}", run[1]);
    assert_eq!(run[0]["PATHS"], 3, "{run}");

    // Offered again: already there, nothing installed twice.
    let again = &c["again"];
    assert_eq!(again["offered"].as_str(), Some(s(&exe)));
    let said = again["dialogs"][0]["text"].as_str().unwrap();
    assert!(said.starts_with(&format!("The runout package is already in QGIS's Python ({})", exe.display())), "{said}");
    assert!(said.ends_with("-m pip install --user --upgrade runout`"), "{said}");
}
