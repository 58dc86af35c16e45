//! A DEM read through GDAL's own virtual file system for HTTP
//! (`/vsicurl/`), as a cloud-optimised GeoTIFF on a server, gives the same
//! results as the same file read from disk. The server is a small one on
//! 127.0.0.1 made here, answering HEAD and ranged GET requests the way
//! object stores do, and counting the bytes it sends.

use crate::common::{run, s};
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Serves `file` at any path; returns the port and the count of body bytes sent.
fn serve(file: PathBuf) -> (u16, Arc<AtomicUsize>) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let sent = Arc::new(AtomicUsize::new(0));
    let counter = sent.clone();
    std::thread::spawn(move || {
        let data = std::fs::read(&file).unwrap();
        for stream in listener.incoming().flatten() {
            let (data, counter) = (data.clone(), counter.clone());
            std::thread::spawn(move || answer(stream, &data, &counter));
        }
    });
    (port, sent)
}

/// One connection: requests answered in turn (keep-alive), each a HEAD or
/// a GET, whole or of one `Range: bytes=a-b`.
fn answer(stream: TcpStream, data: &[u8], sent: &AtomicUsize) {
    let mut reader = BufReader::new(stream.try_clone().unwrap());
    let mut out = stream;
    loop {
        let mut request = String::new();
        if reader.read_line(&mut request).unwrap_or(0) == 0 {
            return;
        }
        let mut range: Option<(usize, usize)> = None;
        loop {
            let mut line = String::new();
            if reader.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            let lower = line.to_ascii_lowercase();
            if let Some(r) = lower.strip_prefix("range: bytes=") {
                let (a, b) = r.split_once('-').unwrap();
                let a: usize = a.parse().unwrap();
                let b: usize = if b.is_empty() { data.len() - 1 } else { b.parse().unwrap() };
                range = Some((a, b.min(data.len() - 1)));
            }
        }
        let head = request.starts_with("HEAD");
        let (status, body) = match range {
            Some((a, b)) if a < data.len() => ("206 Partial Content", &data[a..=b]),
            _ => ("200 OK", data),
        };
        let mut header = format!(
            "HTTP/1.1 {status}\r\nContent-Length: {}\r\nAccept-Ranges: bytes\r\nContent-Type: image/tiff\r\n",
            body.len()
        );
        if let Some((a, b)) = range {
            header.push_str(&format!("Content-Range: bytes {a}-{b}/{}\r\n", data.len()));
        }
        header.push_str("\r\n");
        if out.write_all(header.as_bytes()).is_err() {
            return;
        }
        if !head {
            if out.write_all(body).is_err() {
                return;
            }
            sent.fetch_add(body.len(), Ordering::Relaxed);
        }
        let _ = out.flush();
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn a_cog_over_http_gives_the_results_of_the_local_file() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avakot");
    let tmp = tempfile::tempdir().unwrap();
    // The sample DEM as a cloud-optimised GeoTIFF (tiled, with overviews).
    let cog = tmp.path().join("dem-cog.tif");
    let src = gdal::Dataset::open(root.join("dem.tif")).unwrap();
    let driver = gdal::DriverManager::get_driver_by_name("COG").unwrap();
    let opts = gdal::raster::RasterCreationOptions::from_iter(["BLOCKSIZE=256", "COMPRESS=DEFLATE"]);
    src.create_copy(&driver, &cog, &opts).unwrap();
    let (port, sent) = serve(cog.clone());

    let args = |dem: &str| {
        vec![
            "--dem".to_string(),
            dem.to_string(),
            "--paths".into(),
            s(&root.join("paths.geojson")).into(),
            "--split-points".into(),
            s(&root.join("split_points.geojson")).into(),
            "--model".into(),
            "ab-austria".into(),
            "--zone-width".into(),
            "80".into(),
        ]
    };
    let local_args = args(s(&cog));
    let local = run(&tmp.path().join("local"), &local_args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(local.code, 0, "{}", local.stderr);
    let url = format!("/vsicurl/http://127.0.0.1:{port}/dem-cog.tif");
    let remote_args = args(&url);
    let remote = run(&tmp.path().join("remote"), &remote_args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(remote.code, 0, "{}", remote.stderr);
    for f in ["paths.csv", "runout.csv", "profiles.csv", "speeds.csv", "pressure_envelope_polygons.geojson"] {
        assert_eq!(read(&remote.out.join(f)), read(&local.out.join(f)), "{f} differs over HTTP");
    }
    assert!(sent.load(Ordering::Relaxed) > 0, "nothing was read over HTTP");
    // The project and the report name the DEM as it was given.
    assert!(read(&remote.out.join("runout.qgs")).contains(&url));
}

/// A server that takes the connection and never answers: the run gives up
/// within GDAL_HTTP_TIMEOUT per try (runout's default: 15 s, so about a
/// minute in all; 2 s here, to be quick), exit 1, naming the address, and
/// nothing is written.
#[test]
fn a_server_that_never_answers_is_an_error_naming_it() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for stream in listener.incoming().flatten() {
            held.push(stream);
        }
    });
    let dir = tempfile::tempdir().unwrap();
    let url = format!("/vsicurl/http://127.0.0.1:{port}/dem.tif");
    let paths = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("samples/avakot/paths.geojson");
    let out = dir.path().join("out");
    let started = std::time::Instant::now();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_runout"))
        .args(["run", "--dem", &url, "--paths", s(&paths), "--out", s(&out), "--progress", "json"])
        .env("GDAL_HTTP_TIMEOUT", "2")
        .env("GDAL_HTTP_MAX_RETRY", "1")
        .output()
        .unwrap();
    let took = started.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(took < 30.0, "gave up after {took:.0} s");
    assert!(
        stderr.contains(&format!("DEM {url}: gave no answer over HTTP, none at all or one that is not HTTP (GDAL: ")),
        "{stderr}"
    );
    // Only JSON lines, GDAL's own words among them as warnings.
    for line in stderr.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap_or_else(|_| panic!("not JSON: {line}"));
        assert!(["warning", "error", "end"].contains(&v["event"].as_str().unwrap()), "{line}");
    }
    assert!(!out.exists());
}
