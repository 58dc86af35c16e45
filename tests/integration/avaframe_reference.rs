//! Cross-check against the peer tool: AvaFrame's com2AB on real Tyrol paths.
//! The inputs are the bundled samples (`samples/avakot`, `samples/avagar`:
//! AvaFrame's own test DEMs and paths, see samples/README.md); AvaFrame's
//! results for them are vendored in `tests/data/com2ab-reference.csv`. With
//! the Austrian regression, a 10 m step and the split points, beta and alpha
//! agree to 0.15 degrees and the beta point to 15 m along the path.

use crate::common::*;
use std::path::PathBuf;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn beta_and_alpha_agree_with_avaframe_com2ab() {
    let reference = read_csv(&manifest().join("tests/data/com2ab-reference.csv"));
    assert_eq!(reference.len(), 4);
    let tmp = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for dataset in ["avaKot", "avaGar"] {
        let d = manifest().join("samples").join(dataset.to_lowercase());
        let r = run(
            &tmp.path().join(dataset),
            &[
                "--dem",
                s(&d.join("dem.tif")),
                "--paths",
                s(&d.join("paths.geojson")),
                "--split-points",
                s(&d.join("split_points.geojson")),
                "--model",
                "ab-austria",
                "--ds",
                "10",
            ],
        );
        assert!(r.code == 0 || r.code == 2, "{}", r.stderr);
        let paths = r.csv("paths.csv");
        let runouts = r.csv("runout.csv");
        for want in reference.iter().filter(|w| w["dataset"] == dataset) {
            let got =
                paths.iter().find(|p| p["name"] == want["path"]).unwrap_or_else(|| panic!("no path {}", want["path"]));
            let name = &want["path"];
            let d_beta = num(got, "beta_deg") - num(want, "beta_deg");
            assert!(d_beta.abs() <= 0.15, "{name}: beta {} vs AvaFrame {} ", got["beta_deg"], want["beta_deg"]);
            let d_s = num(got, "x_beta_m") - num(want, "beta_s_m");
            assert!(
                d_s.abs() <= 15.0,
                "{name}: beta point at {} m vs AvaFrame {} m",
                got["x_beta_m"],
                want["beta_s_m"]
            );
            let d_zpp = num(got, "zpp_per_m") - num(want, "zpp_per_m");
            assert!(d_zpp.abs() < 2e-5, "{name}: z'' {} vs {}", got["zpp_per_m"], want["zpp_per_m"]);
            let alpha = |sd: &str| {
                runouts
                    .iter()
                    .find(|r| r["path_id"] == got["path_id"] && r["sd"] == sd)
                    .map(|r| num(r, "alpha_deg"))
                    .unwrap_or_else(|| panic!("{name}: no run-out at {sd} SD"))
            };
            for (sd, col) in [("0", "alpha_deg"), ("-1", "alphaM1SD_deg")] {
                let d = alpha(sd) - num(want, col);
                assert!(d.abs() <= 0.15, "{name}: alpha at {sd} SD {} vs AvaFrame {}", alpha(sd), want[col]);
            }
            // AvaFrame places the alpha point at the profile vertex before the
            // crossing (about 10 m quantised); ours is interpolated.
            let x_alpha = runouts
                .iter()
                .find(|r| r["path_id"] == got["path_id"] && r["sd"] == "0")
                .map(|r| num(r, "x_runout_m"))
                .unwrap();
            assert!(
                (x_alpha - num(want, "alpha_s_m")).abs() <= 25.0,
                "{name}: alpha point {x_alpha} vs {}",
                want["alpha_s_m"]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
}
