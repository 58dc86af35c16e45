//! PNG copies of the SVG plots, rendered by resvg with the system's fonts.

use crate::io::output::error::WriteError;
use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// The system's fonts, loaded once per run; None where it has none.
fn fonts() -> Option<Arc<usvg::fontdb::Database>> {
    static FONTS: OnceLock<Option<Arc<usvg::fontdb::Database>>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_system_fonts();
            // The plots ask for "sans-serif": the first common sans face
            // the system has, else any face it has.
            let has = |name: &str| db.faces().any(|f| f.families.iter().any(|(n, _)| n == name));
            let family = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "Arial", "Helvetica"]
                .into_iter()
                .find(|n| has(n))
                .map(str::to_string)
                .or_else(|| db.faces().next().and_then(|f| f.families.first()).map(|(n, _)| n.clone()))?;
            db.set_sans_serif_family(family);
            Some(Arc::new(db))
        })
        .clone()
}

/// Pixels per SVG unit: a 900 px wide plot becomes 1800 px, sharp in print.
const SCALE: f32 = 2.0;

/// The SVG `svg` as a PNG, `SCALE` times its size.
pub fn render(svg: &str) -> Result<Vec<u8>, WriteError> {
    pixmap(svg)?.encode_png().map_err(|e| WriteError::Content(format!("cannot encode the PNG: {e}")))
}

fn pixmap(svg: &str) -> Result<tiny_skia::Pixmap, WriteError> {
    let fontdb = fonts().ok_or_else(|| {
        WriteError::Content(
            "no system fonts for the plots' text: install some (Debian: apt-get install fonts-dejavu-core) or give --plot-format svg".into(),
        )
    })?;
    let opts = usvg::Options { fontdb, ..usvg::Options::default() };
    let tree = usvg::Tree::from_str(svg, &opts)
        .map_err(|e| WriteError::Content(format!("cannot read the plot's SVG: {e}")))?;
    let size = tree.size();
    let (w, h) = ((size.width() * SCALE).ceil() as u32, (size.height() * SCALE).ceil() as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or_else(|| WriteError::Content("the plot has no size".into()))?;
    resvg::render(&tree, tiny_skia::Transform::from_scale(SCALE, SCALE), &mut pixmap.as_mut());
    Ok(pixmap)
}

#[cfg(test)]
mod tests {
    /// A white square with a black left half, at twice its size: the
    /// pixels say so. (Needs a system font, as .ci/setup installs.)
    #[test]
    fn renders_what_the_svg_draws() {
        let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><rect width=\"10\" height=\"10\" fill=\"white\"/><rect width=\"5\" height=\"10\" fill=\"black\"/><text x=\"5.5\" y=\"9\" font-family=\"sans-serif\" font-size=\"6\">x</text></svg>";
        let px = super::pixmap(svg).unwrap();
        assert_eq!((px.width(), px.height()), (20, 20));
        let at = |x, y| px.pixel(x, y).unwrap();
        assert_eq!((at(2, 2).red(), at(17, 2).red()), (0, 255));
        // The "x" is drawn: dark pixels on the white half.
        let text = (10..20).flat_map(|x| (10..20).map(move |y| (x, y))).filter(|&(x, y)| at(x, y).red() < 128).count();
        assert!(text > 0, "no text drawn");
        let png = super::render(svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
