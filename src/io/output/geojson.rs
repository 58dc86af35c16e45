//! GeoJSON per RFC 7946: WGS84 longitude/latitude, one feature per line.
//! Features are written as text straight from the table: a run writes
//! millions of them, and building a JSON tree for each costs more than the
//! rest of the file.

use super::table::{rounded, Kind, Shape, Table, Value};
use crate::io::crs;
use crate::io::output::error::WriteError;
use gdal::spatial_ref::SpatialRef;
use geo::Coord;
use std::io::Write;
use std::path::Path;

/// Decimals of a degree kept: 1e-7 degrees is about 1 cm.
const DEGREE_DECIMALS: usize = 7;

/// A number as JSON writes it (serde_json's shortest form, `5.0`, `0.25`).
fn push_number(out: &mut Vec<u8>, v: f64) {
    // Writing a finite f64 into a Vec cannot fail.
    let _ = serde_json::to_writer(&mut *out, &v);
}

/// A string as JSON writes it (serde_json's escapes). Most are ids and
/// labels with nothing to escape, and go in as they are.
fn push_string(out: &mut Vec<u8>, s: &str) {
    if s.bytes().all(|b| b >= 0x20 && b != b'"' && b != b'\\') {
        out.push(b'"');
        out.extend_from_slice(s.as_bytes());
        out.push(b'"');
        return;
    }
    // Writing a str into a Vec cannot fail.
    let _ = serde_json::to_writer(&mut *out, s);
}

/// Calls `f` on every vertex of a table's shapes, in the order they are
/// written.
fn for_each_vertex(table: &Table, mut f: impl FnMut(Coord<f64>)) {
    for shape in table.rows.iter().filter_map(|(_, s)| s.as_ref()) {
        match shape {
            Shape::Point(c) => f(*c),
            Shape::Line(cs) => cs.iter().for_each(|&c| f(c)),
            Shape::MultiPolygon(polys) => polys.iter().flatten().flatten().for_each(|&c| f(c)),
        }
    }
}

fn key(c: Coord<f64>) -> (u64, u64) {
    (c.x.to_bits(), c.y.to_bits())
}

/// Vertices projected in pieces of this many, a transform each (GDAL's
/// transforms do not move between threads).
const PROJECTED_PIECE: usize = 1 << 16;

/// The longitude and latitude of every distinct vertex of a chunk's
/// GeoJSON layers, each projected once: a path's centreline vertices and
/// its zones' band corners recur in every scenario's zones and in the
/// envelope, and fewer than half of a chunk's vertices are distinct. A
/// vertex is the same point whichever layer it is in, so the files are
/// as they would be with each vertex projected where it is written.
pub struct LonLat {
    index: rustc_hash::FxHashMap<(u64, u64), u32>,
    lonlat: Vec<(f64, f64)>,
}

impl LonLat {
    /// Projects the vertices of `tables` from the CRS `crs_wkt`, in
    /// parallel pieces.
    pub fn of(tables: &[&Table], crs_wkt: &str) -> Result<LonLat, WriteError> {
        use rayon::prelude::*;
        let mut index = rustc_hash::FxHashMap::default();
        let mut distinct: Vec<Coord<f64>> = Vec::new();
        for t in tables {
            for_each_vertex(t, |c| {
                index.entry(key(c)).or_insert_with(|| {
                    distinct.push(c);
                    (distinct.len() - 1) as u32
                });
            });
        }
        let pieces: Vec<Vec<(f64, f64)>> = distinct
            .par_chunks(PROJECTED_PIECE)
            .map(|piece| {
                let srs = crs::traditional(SpatialRef::from_wkt(crs_wkt).map_err(|e| WriteError::Gdal(e.to_string()))?);
                let transform = crs::transform(&srs, &crs::wgs84()).map_err(|e| WriteError::Gdal(e.to_string()))?;
                let mut xs: Vec<f64> = piece.iter().map(|c| c.x).collect();
                let mut ys: Vec<f64> = piece.iter().map(|c| c.y).collect();
                crs::apply(&transform, &mut xs, &mut ys).map_err(WriteError::Gdal)?;
                Ok(xs.into_iter().zip(ys).collect())
            })
            .collect::<Result<_, WriteError>>()?;
        Ok(LonLat { index, lonlat: pieces.concat() })
    }

    /// The longitude and latitude of `c`, a vertex of the tables given.
    fn get(&self, c: Coord<f64>) -> (f64, f64) {
        self.index.get(&key(c)).map_or((f64::NAN, f64::NAN), |&i| self.lonlat[i as usize])
    }
}

/// `[lon,lat]` of the next vertex.
fn push_position(out: &mut Vec<u8>, lonlat: &mut impl Iterator<Item = (f64, f64)>) {
    let (lon, lat) = lonlat.next().unwrap_or((f64::NAN, f64::NAN));
    out.push(b'[');
    push_degrees(out, lon);
    out.push(b',');
    push_degrees(out, lat);
    out.push(b']');
}

/// A coordinate: `push_decimal` at `DEGREE_DECIMALS`.
fn push_degrees(out: &mut Vec<u8>, v: f64) {
    push_decimal(out, v, DEGREE_DECIMALS);
}

/// `v` rounded to `decimals` (at most 7) and written as `push_number`
/// writes the rounded value (serde_json's shortest form). From 0.1 up to
/// 1e7 that form is the rounded decimal itself, trailing zeros dropped but
/// one: doubles there lie far closer together than 1e-7, so no shorter
/// decimal stands for the same double. Written from the scaled integer, as
/// CSV reals are: a GeoJSON run writes two of these a vertex.
fn push_decimal(out: &mut Vec<u8>, v: f64, decimals: usize) {
    const POW10: [f64; 8] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7];
    let Some(&scale) = POW10.get(decimals) else {
        return push_number(out, rounded(Some(v), decimals).unwrap_or(f64::NAN));
    };
    let x = v * scale;
    if !(x.abs() >= 0.1 * scale && x.abs() < 1e7 * scale) {
        return push_number(out, rounded(Some(v), decimals).unwrap_or(f64::NAN));
    }
    let n = super::table::round_half_away(x);
    if n < 0 {
        out.push(b'-');
    }
    let mut buf = itoa::Buffer::new();
    let digits = buf.format(n.unsigned_abs()).as_bytes();
    let (int, frac) = digits.split_at(digits.len().saturating_sub(decimals));
    out.extend_from_slice(if int.is_empty() { b"0" } else { int });
    out.push(b'.');
    // The decimals, zero-padded in front, their trailing zeros dropped.
    let pad = decimals - frac.len();
    match frac.iter().rposition(|&d| d != b'0') {
        Some(last) => {
            out.extend(std::iter::repeat_n(b'0', pad));
            out.extend_from_slice(&frac[..=last]);
        }
        None => out.push(b'0'),
    }
}

fn push_positions(out: &mut Vec<u8>, n: usize, lonlat: &mut impl Iterator<Item = (f64, f64)>) {
    out.push(b'[');
    for i in 0..n {
        if i > 0 {
            out.push(b',');
        }
        push_position(out, lonlat);
    }
    out.push(b']');
}

/// `[[lon,lat],...],[...]`: lists of positions (a line's pieces, a
/// polygon's rings), comma-separated.
fn push_position_lists(out: &mut Vec<u8>, lists: &[Vec<(f64, f64)>]) {
    for (i, list) in lists.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        push_positions(out, list.len(), &mut list.iter().copied());
    }
}

fn push_geometry(out: &mut Vec<u8>, shape: &Shape, lonlat: &mut impl Iterator<Item = (f64, f64)>) {
    match shape {
        Shape::Point(_) => {
            out.extend_from_slice(b"{\"type\":\"Point\",\"coordinates\":");
            push_position(out, lonlat);
        }
        Shape::Line(cs) => {
            let pts: Vec<(f64, f64)> = lonlat.take(cs.len()).collect();
            let pieces = split_at_antimeridian(&pts);
            if pieces.len() == 1 {
                out.extend_from_slice(b"{\"type\":\"LineString\",\"coordinates\":");
                push_positions(out, pieces[0].len(), &mut pieces[0].iter().copied());
            } else {
                out.extend_from_slice(b"{\"type\":\"MultiLineString\",\"coordinates\":[");
                push_position_lists(out, &pieces);
                out.push(b']');
            }
        }
        Shape::MultiPolygon(polys) => {
            out.extend_from_slice(b"{\"type\":\"MultiPolygon\",\"coordinates\":[");
            let mut first = true;
            for rings in polys {
                let rings: Vec<Vec<(f64, f64)>> = rings.iter().map(|r| lonlat.take(r.len()).collect()).collect();
                for piece in split_polygon_at_antimeridian(rings) {
                    if !first {
                        out.push(b',');
                    }
                    first = false;
                    out.push(b'[');
                    push_position_lists(out, &piece);
                    out.push(b']');
                }
            }
            out.push(b']');
        }
    }
    out.push(b'}');
}

/// A line in longitude and latitude, cut where it crosses the antimeridian
/// (a step of more than 180 degrees of longitude), each cut at +-180 with
/// the latitude between its two vertices: RFC 7946 (3.1.9) asks for the
/// pieces, not a line across the whole map.
fn split_at_antimeridian(pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = vec![Vec::with_capacity(pts.len())];
    for (i, &(lon, lat)) in pts.iter().enumerate() {
        if i > 0 {
            let (lon0, lat0) = pts[i - 1];
            if (lon - lon0).abs() > 180.0 {
                // The edge the step leaves by, and the step unwrapped.
                let edge = if lon0 > 0.0 { 180.0 } else { -180.0 };
                let unwrapped = lon + 2.0 * edge;
                let t = (edge - lon0) / (unwrapped - lon0);
                let lat_cut = lat0 + t * (lat - lat0);
                pieces.last_mut().unwrap().push((edge, lat_cut));
                pieces.push(vec![(-edge, lat_cut)]);
            }
        }
        pieces.last_mut().unwrap().push((lon, lat));
    }
    pieces
}

/// A polygon (its rings in longitude and latitude, outer first) as the
/// polygons it makes on either side of the antimeridian: each ring is
/// unwrapped to a continuous longitude (a step of more than 180 degrees
/// goes the short way round), clipped to each side of the meridian it
/// crosses (Sutherland-Hodgman against that one line), and the far side
/// shifted by 360 degrees. RFC 7946 (3.1.9) asks for the pieces. A polygon
/// that does not cross comes back as it is.
fn split_polygon_at_antimeridian(rings: Vec<Vec<(f64, f64)>>) -> Vec<Vec<Vec<(f64, f64)>>> {
    // No step of more than 180 degrees: it does not cross (the common case,
    // written as it is, with no copy).
    let crosses = rings.iter().any(|r| r.windows(2).any(|w| (w[1].0 - w[0].0).abs() > 180.0));
    let Some(&(lon0, _)) = rings.first().and_then(|r| r.first()).filter(|_| crosses) else { return vec![rings] };
    let unwrapped: Vec<Vec<(f64, f64)>> = rings
        .iter()
        .map(|ring| {
            let mut prev = lon0;
            ring.iter()
                .map(|&(lon, lat)| {
                    let lon = lon + 360.0 * ((prev - lon) / 360.0).round();
                    prev = lon;
                    (lon, lat)
                })
                .collect()
        })
        .collect();
    let all = unwrapped.iter().flatten();
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(lon, _)| (a.min(lon), b.max(lon)));
    if lo >= -180.0 && hi <= 180.0 {
        return vec![rings];
    }
    let edge = if hi > 180.0 { 180.0 } else { -180.0 };
    // The side within -180..180 first, then the far side shifted back.
    let near_is_below = edge > 0.0;
    let mut out = Vec::new();
    for (below, shift) in [(near_is_below, 0.0), (!near_is_below, -2.0 * edge)] {
        let clipped: Vec<Vec<(f64, f64)>> = unwrapped
            .iter()
            .map(|ring| clip_ring(ring, edge, below))
            .map(|ring| ring.into_iter().map(|(lon, lat)| (lon + shift, lat)).collect::<Vec<_>>())
            .collect();
        // An outer ring with no area on this side: no polygon here; a hole
        // with none is left out.
        if clipped[0].len() < 4 {
            continue;
        }
        let mut polygon = vec![clipped[0].clone()];
        polygon.extend(clipped[1..].iter().filter(|r| r.len() >= 4).cloned());
        out.push(polygon);
    }
    out
}

/// The part of a closed ring with longitude <= `edge` (`below`) or >= it,
/// closed again (Sutherland-Hodgman against one vertical line).
fn clip_ring(ring: &[(f64, f64)], edge: f64, below: bool) -> Vec<(f64, f64)> {
    let inside = |p: (f64, f64)| if below { p.0 <= edge } else { p.0 >= edge };
    let cut = |p: (f64, f64), q: (f64, f64)| (edge, p.1 + (edge - p.0) / (q.0 - p.0) * (q.1 - p.1));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(ring.len() + 2);
    for w in ring.windows(2) {
        let (p, q) = (w[0], w[1]);
        match (inside(p), inside(q)) {
            (true, true) => out.push(q),
            (true, false) => out.push(cut(p, q)),
            (false, true) => {
                out.push(cut(p, q));
                out.push(q);
            }
            (false, false) => {}
        }
    }
    if let Some(&first) = out.first() {
        if out.last() != Some(&first) {
            out.push(first);
        }
    }
    out
}

/// A GeoJSON layer being written: its header is out, features follow,
/// one per line, as the run's paths finish.
pub struct GeoJsonFile {
    out: std::io::BufWriter<std::fs::File>,
    /// `"name":` of each of the table's fields, where it is written: those
    /// that apply to the run.
    keys: Vec<Option<Vec<u8>>>,
    written: usize,
}

fn io(e: std::io::Error) -> WriteError {
    e.into()
}

impl GeoJsonFile {
    /// `omit`: properties that do not apply to this run (`p` of a
    /// regression run, `sd` of a Gumbel run), left out: QGIS would type a
    /// property null in every feature as text.
    pub fn create(
        name: &str,
        fields: &[super::table::Field],
        run: Option<super::table::RunColumns>,
        path: &Path,
    ) -> Result<GeoJsonFile, WriteError> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
        write!(out, "{{\"type\":\"FeatureCollection\",\"name\":\"{name}\",\"features\":[").map_err(io)?;
        let keys = fields
            .iter()
            .map(|f| {
                run.is_none_or(|run| f.applies.to(run)).then(|| {
                    let mut k = Vec::new();
                    push_string(&mut k, f.name);
                    k.push(b':');
                    k
                })
            })
            .collect();
        Ok(GeoJsonFile { out, keys, written: 0 })
    }

    /// Appends the rows of `table`, its vertices taken from `lonlat` (made
    /// from the chunk's GeoJSON tables, this one among them).
    pub fn append(&mut self, table: &Table, lonlat: &LonLat) -> Result<(), WriteError> {
        if table.rows.is_empty() {
            return Ok(());
        }
        let mut all = Vec::new();
        for_each_vertex(table, |c| all.push(lonlat.get(c)));
        let mut lonlat = all.into_iter();
        let mut line = Vec::with_capacity(4096);
        for (values, shape) in &table.rows {
            line.clear();
            line.extend_from_slice(if self.written == 0 { b"\n" } else { b",\n" });
            line.extend_from_slice(b"{\"type\":\"Feature\",\"geometry\":");
            match shape {
                Some(shape) => push_geometry(&mut line, shape, &mut lonlat),
                None => line.extend_from_slice(b"null"),
            }
            line.extend_from_slice(b",\"properties\":{");
            let mut first = true;
            for ((v, f), key) in values.iter().zip(&table.fields).zip(&self.keys) {
                let Some(key) = key else { continue };
                if !first {
                    line.push(b',');
                }
                first = false;
                line.extend_from_slice(key);
                match (v, f.kind) {
                    (Value::Text(s), _) => push_string(&mut line, s),
                    (Value::Int(i), _) => line.extend_from_slice(itoa::Buffer::new().format(*i).as_bytes()),
                    (Value::Bool(b), _) => line.extend_from_slice(if *b { b"true" } else { b"false" }),
                    (Value::Real(r), kind) => match (r.filter(|v| v.is_finite()), kind) {
                        (Some(v), Kind::Real(d)) => push_decimal(&mut line, v, d),
                        (Some(v), _) => push_number(&mut line, v),
                        (None, _) => line.extend_from_slice(b"null"),
                    },
                }
            }
            line.extend_from_slice(b"}}");
            self.out.write_all(&line).map_err(io)?;
            self.written += 1;
        }
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), WriteError> {
        writeln!(self.out, "\n]}}").map_err(io)?;
        self.out.flush().map_err(io)
    }
}

#[cfg(test)]
mod antimeridian {
    use super::*;

    #[test]
    fn a_line_across_the_antimeridian_is_cut_there() {
        // From 179.9 E to 179.9 W: the cut lies half-way, at 180.
        let pts = [(179.9, 60.0), (-179.9, 60.1), (-179.8, 60.2)];
        let pieces = split_at_antimeridian(&pts);
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], [(179.9, 60.0), (180.0, 60.05)]);
        let (lon, lat) = pieces[1][0];
        assert_eq!(lon, -180.0);
        assert!((lat - 60.05).abs() < 1e-9);
        assert_eq!(&pieces[1][1..], &[(-179.9, 60.1), (-179.8, 60.2)]);
        // Westward, and a line that does not cross is one piece.
        let west = split_at_antimeridian(&[(-179.5, 10.0), (179.5, 12.0)]);
        assert_eq!(west[0][1].0, -180.0);
        assert!((west[0][1].1 - 11.0).abs() < 1e-9 && west[1][0] == (180.0, west[0][1].1));
        assert_eq!(split_at_antimeridian(&[(10.0, 1.0), (11.0, 2.0)]).len(), 1);
    }

    /// A square of 1 degree straddling 180: two squares of half a degree,
    /// one each side, that meet at +-180; one that does not cross stays.
    #[test]
    fn a_polygon_across_the_antimeridian_is_cut_there() {
        let square = vec![vec![(179.5, 10.0), (-179.5, 10.0), (-179.5, 11.0), (179.5, 11.0), (179.5, 10.0)]];
        let pieces = split_polygon_at_antimeridian(square.clone());
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert_eq!(pieces[0], vec![vec![(180.0, 10.0), (180.0, 11.0), (179.5, 11.0), (179.5, 10.0), (180.0, 10.0)]]);
        assert_eq!(
            pieces[1],
            vec![vec![(-180.0, 10.0), (-179.5, 10.0), (-179.5, 11.0), (-180.0, 11.0), (-180.0, 10.0)]]
        );
        // Each piece's area (shoelace): half the square's.
        let area = |r: &[(f64, f64)]| r.windows(2).map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1).sum::<f64>().abs() / 2.0;
        assert!((area(&pieces[0][0]) - 0.5).abs() < 1e-9 && (area(&pieces[1][0]) - 0.5).abs() < 1e-9);
        let plain = vec![vec![(10.0, 1.0), (11.0, 1.0), (11.0, 2.0), (10.0, 1.0)]];
        assert_eq!(split_polygon_at_antimeridian(plain.clone()), vec![plain.clone()]);
        // A hole on the west side only goes with the west piece.
        let mut holed = square.clone();
        holed.push(vec![(-179.8, 10.2), (-179.6, 10.2), (-179.6, 10.4), (-179.8, 10.2)]);
        let pieces = split_polygon_at_antimeridian(holed);
        assert_eq!((pieces[0].len(), pieces[1].len()), (1, 2), "{pieces:?}");
    }

    #[test]
    fn the_written_geometry_is_a_multi_line_string() {
        let mut out = Vec::new();
        let shape = Shape::Line(vec![Coord { x: 0.0, y: 0.0 }; 2]);
        push_geometry(&mut out, &shape, &mut [(179.0, 0.0), (-179.0, 0.0)].into_iter());
        assert_eq!(
            String::from_utf8(out).unwrap(),
            r#"{"type":"MultiLineString","coordinates":[[[179.0,0.0],[180.0,0.0]],[[-180.0,0.0],[-179.0,0.0]]]}"#
        );
    }
}

#[cfg(test)]
mod degrees {
    use super::*;

    /// Strings are serde_json's, with or without anything to escape.
    #[test]
    fn strings_are_serde_jsons() {
        for s in
            ["p1", "", "a \"quoted\" id", "back\\slash", "tab\there", "line\nbreak", "\u{1f}", "Zürich ⛰", "\u{7f}"]
        {
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            push_string(&mut ours, s);
            serde_json::to_writer(&mut theirs, s).unwrap();
            assert_eq!(ours, theirs, "{s:?}");
        }
    }

    /// Degrees and properties are written as serde_json writes the rounded
    /// value, over the range of longitudes and latitudes and beyond.
    #[test]
    fn degrees_are_serde_jsons_shortest_form() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(0x9e37_79b9_7f4a_7c15u64);
        let mut next = || rng.next_u64();
        let check = |v: f64, d: usize| {
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            push_decimal(&mut ours, v, d);
            push_number(&mut theirs, rounded(Some(v), d).unwrap_or(f64::NAN));
            assert_eq!(String::from_utf8(ours).unwrap(), String::from_utf8(theirs).unwrap(), "{v:e} at {d}");
        };
        for k in 0..1_000_000 {
            let unit = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let v = match k % 4 {
                0 => (unit - 0.5) * 360.0,
                1 => (unit - 0.5) * 2e-6 * 10f64.powi((next() % 8) as i32),
                // Decimals of few digits, and ties at the last decimal.
                2 => ((unit - 0.5) * 3.6e4).round() / 100.0,
                _ => ((unit - 0.5) * 3.6e9).round() / 1e7 + 5e-8,
            };
            check(v, DEGREE_DECIMALS);
            check(v * 10f64.powi((next() % 10) as i32), (next() % 9) as usize);
        }
        for v in [0.0, -0.0, 0.1, -0.1, 0.09999995, 180.0, -180.0, 1e-7, 5e-8, -5e-8, 99999999.0, 9999999.96, f64::NAN]
        {
            for d in 0..9 {
                check(v, d);
            }
        }
    }
}

#[cfg(test)]
mod projected_once {
    use super::*;
    use crate::io::output::table::ShapeKind;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    /// Vertices shared between layers are projected once, and each is the
    /// point a transform of it alone gives.
    #[test]
    fn each_distinct_vertex_once_and_exact() {
        let wkt = SpatialRef::from_epsg(32632).unwrap().to_wkt().unwrap();
        let shared = vec![c(400000.0, 5300000.0), c(400100.0, 5300050.0), c(400250.5, 5300020.25)];
        let mut lines = Table::new("lines", &[], Some(ShapeKind::Line));
        lines.rows.push((vec![], Some(Shape::Line(shared.clone()))));
        lines.rows.push((vec![], Some(Shape::Line(shared[1..].to_vec()))));
        let mut points = Table::new("points", &[], Some(ShapeKind::Point));
        points.rows.push((vec![], Some(Shape::Point(shared[2]))));
        points.rows.push((vec![], Some(Shape::Point(c(401000.0, 5301000.0)))));
        let lonlat = LonLat::of(&[&lines, &points], &wkt).unwrap();
        assert_eq!(lonlat.lonlat.len(), 4);
        let srs = crs::traditional(SpatialRef::from_wkt(&wkt).unwrap());
        let t = crs::transform(&srs, &crs::wgs84()).unwrap();
        for p in shared.iter().chain([&c(401000.0, 5301000.0)]) {
            let (mut x, mut y) = ([p.x], [p.y]);
            crs::apply(&t, &mut x, &mut y).unwrap();
            assert_eq!(lonlat.get(*p), (x[0], y[0]));
        }
        // UTM 32 N: 400 km east, 5300 km north is about 7.67 E, 47.84 N.
        let (lon, lat) = lonlat.get(shared[0]);
        assert!((lon - 7.667).abs() < 0.01 && (lat - 47.84).abs() < 0.01, "{lon} {lat}");
    }
}
