//! The QGIS styles shipped in `styles/` are the ones `runout run` writes
//! with the default class breaks, and every style is well-formed QML.
//! `RUNOUT_BLESS=1 cargo test --test integration styles::` rewrites them.

use runout::app::{
    job::Job,
    settings::{InputSettings, Settings},
};
use runout::io::output::{layer::Layer, layers, style};
use std::path::PathBuf;

/// The layers whose styles are shipped in `styles/NAME.qml`.
const LAYERS: [Layer; 12] = [
    Layer::Paths,
    Layer::BetaPoints,
    Layer::RunoutPoints,
    Layer::RunoutLines,
    Layer::SpeedZones,
    Layer::PressureZones,
    Layer::SpeedZonePolygons,
    Layer::PressureZonePolygons,
    Layer::SpeedEnvelope,
    Layer::PressureEnvelope,
    Layer::SpeedEnvelopePolygons,
    Layer::PressureEnvelopePolygons,
];

#[test]
fn shipped_styles_match_the_default_styles() {
    let inputs =
        InputSettings { dem: Some("dem.tif".into()), paths: Some("paths.gpkg".into()), ..InputSettings::default() };
    let settings = Settings { inputs, ..Settings::default() };
    let job = Job::from_settings(settings).unwrap();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("styles");
    for layer in LAYERS {
        let qml = style::qml(layer, &job.outputs, &job.science.zones).unwrap();
        assert!(qml.starts_with("<!DOCTYPE qgis") && qml.trim_end().ends_with("</qgis>"));
        // Balanced elements: every opened tag is closed.
        let opens = qml.matches("<symbol ").count() + qml.matches("<layer ").count();
        let closes = qml.matches("</symbol>").count() + qml.matches("</layer>").count();
        assert_eq!(opens, closes, "{layer:?}");
        // No symbol layer sets a property twice (QGIS would keep one).
        for block in qml.split("<layer class=").skip(1) {
            let block = &block[..block.find("</layer>").unwrap()];
            let keys: Vec<&str> = block.split("<prop k=\"").skip(1).map(|p| &p[..p.find('"').unwrap()]).collect();
            let unique: std::collections::HashSet<&&str> = keys.iter().collect();
            assert_eq!(unique.len(), keys.len(), "{layer:?}: a property twice in {keys:?}");
        }
        let path = dir.join(format!("{}.qml", layer.name()));
        if std::env::var_os("RUNOUT_BLESS").is_some() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &qml).unwrap();
        }
        let shipped = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("{} missing", path.display()));
        assert_eq!(
            shipped, qml,
            "{layer:?}: styles/ is out of date; RUNOUT_BLESS=1 cargo test --test integration styles::"
        );
    }
    let zones = layers::class_labels(Layer::PressureZones, &job.science.zones);
    assert_eq!(zones, ["0-3 kPa", "3-30 kPa", "30+ kPa"]);
    assert_eq!(layers::class_labels(Layer::SpeedZones, &job.science.zones).len(), 6);
}
