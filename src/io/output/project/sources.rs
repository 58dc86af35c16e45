//! The project's sources, relative to the run folder where they can be, so
//! that the folder can be moved with its DEM.

use crate::io::output::style::xml;
use std::path::{Component, Path};

/// A VRT's text with each absolute `SourceFilename` made relative to the
/// folder `base` it will be in (as `relative_source` does), so that the run
/// folder and the tiles can be moved together.
pub fn relative_vrt(vrt: &[u8], base: &Path) -> Vec<u8> {
    let text = String::from_utf8_lossy(vrt);
    let (open, close) = ("<SourceFilename relativeToVRT=\"0\">", "</SourceFilename>");
    let mut out = String::with_capacity(text.len());
    let mut rest: &str = &text;
    while let Some(i) = rest.find(open) {
        let after = &rest[i + open.len()..];
        let Some(j) = after.find(close) else { break };
        let rel = relative_source(&unescape(&after[..j]), base);
        let relative = !Path::new(&rel).is_absolute() && !rel.starts_with("/vsi");
        out.push_str(&rest[..i]);
        out.push_str(if relative { "<SourceFilename relativeToVRT=\"1\">" } else { open });
        out.push_str(&xml(if relative { rel.trim_start_matches("./") } else { &rel }));
        rest = &after[j..];
    }
    out.push_str(rest);
    out.into_bytes()
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// `target` as seen from the folder `base`: relative where both are on the
/// same file system tree, else `target` unchanged (a /vsi path, say) or
/// absolute (on another drive, on Windows). Separated by `/` on every
/// system, as QGIS writes its own relative paths: a project made on
/// Windows opens elsewhere, and the two are the same bytes.
pub fn relative_source(target: &str, base: &Path) -> String {
    if target.starts_with("/vsi") {
        return target.to_string();
    }
    let (Ok(t), Ok(b)) = (dunce::canonicalize(target), dunce::canonicalize(base)) else {
        return target.to_string();
    };
    let (tc, bc): (Vec<Component>, Vec<Component>) = (t.components().collect(), b.components().collect());
    let common = tc.iter().zip(&bc).take_while(|(a, b)| a == b).count();
    if common == 0 {
        // Nothing in common: another drive (Unix paths share their root).
        return t.to_string_lossy().into_owned();
    }
    let up = (common..bc.len()).map(|_| "..".to_string());
    let down = tc[common..].iter().map(|c| c.as_os_str().to_string_lossy().into_owned());
    std::iter::once(".".to_string()).chain(up).chain(down).collect::<Vec<_>>().join("/")
}
