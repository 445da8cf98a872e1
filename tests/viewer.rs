//! A recording as a person sees it: the pinned rerun viewer opens an `.rrd`
//! this build wrote, under Xvfb (Vulkan on Mesa's software driver), and
//! writes a screenshot, which the test then judges by its pixels.
//!
//! The pinned viewer (rerun-sdk 0.36.3) panics in its window loop *after*
//! writing the `--screenshot-to` file and exits 102. The exit status alone
//! therefore says nothing: the test accepts 0, or 102 with a panic in the
//! log, and in both cases passes only if the PNG shows the recording's plots.

use crate::support::*;

/// The viewer the suite tests: the one `make viewerdeps` pins and the SDK
/// version whose files the recordings are (README, "What you get": opening a recording).
const VIEWER_VERSION: &str = "0.36.3";

/// What the judge measured in a screenshot.
#[derive(Debug)]
struct Shot {
    width: u32,
    height: u32,
    /// Share of pixels that belong to a plotted series: saturated colour
    /// (max − min channel ≥ 60 of 255) and not dark (max channel ≥ 90).
    series_share: f64,
    /// Horizontal bands of rows (1 % of the height each, merged when
    /// adjacent) in which series pixels occupy at least a quarter of the
    /// columns: one per time-series panel with data drawn across it.
    panels: usize,
}

/// Decodes an 8-bit RGB or RGBA PNG and measures it.
fn measure(png_bytes: &[u8]) -> Result<Shot, String> {
    let mut dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().map_err(|e| format!("not a PNG: {e}"))?;
    let mut buf = vec![0; reader.output_buffer_size().ok_or("PNG too large")?];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("PNG does not decode: {e}"))?;
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        c => return Err(format!("unexpected colour type {c:?}")),
    };
    let (w, h) = (info.width as usize, info.height as usize);
    let series: Vec<bool> = buf
        .chunks_exact(channels)
        .take(w * h)
        .map(|p| {
            let hi = p[..3].iter().max().copied().unwrap_or(0);
            let lo = p[..3].iter().min().copied().unwrap_or(0);
            hi >= 90 && hi - lo >= 60
        })
        .collect();
    let total = series.iter().filter(|s| **s).count();
    let band = (h / 100).max(1);
    let mut panels = 0;
    let mut in_panel = false;
    for y0 in (0..h).step_by(band) {
        // Columns with a series pixel anywhere in the band's rows.
        let rows = y0..(y0 + band).min(h);
        let columns = (0..w)
            .filter(|&x| rows.clone().any(|y| series[y * w + x]))
            .count();
        let covered = columns * 4 >= w;
        if covered && !in_panel {
            panels += 1;
        }
        in_panel = covered;
    }
    Ok(Shot {
        width: info.width,
        height: info.height,
        series_share: total as f64 / (w * h) as f64,
        panels,
    })
}

/// The verdict on a screenshot of a recording with `quantities` plotted
/// quantities (the viewer gives each its own panel): a window of the asked
/// aspect (1600×1000, any HiDPI scale), plots drawn (≥ 0.5 % of the pixels
/// are series colour) with a trace across at least `quantities` panels.
fn judge(shot: &Shot, quantities: usize) -> Result<(), String> {
    if shot.width < 1600 || shot.width * 10 != shot.height * 16 {
        return Err(format!(
            "a {}×{} screenshot, not the 1600×1000 window asked for (or a multiple)",
            shot.width, shot.height
        ));
    }
    if shot.series_share < 0.005 {
        return Err(format!(
            "{:.3} % of the pixels are series colour: no plot was drawn",
            100.0 * shot.series_share
        ));
    }
    if shot.panels < quantities {
        return Err(format!(
            "series drawn across {} panel(s), fewer than the recording's {quantities} quantities",
            shot.panels
        ));
    }
    Ok(())
}

/// An RGB PNG of `w`×`h` from a pixel function.
fn synthetic(w: u32, h: u32, px: impl Fn(u32, u32) -> [u8; 3]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().unwrap();
        let mut data = Vec::with_capacity((w * h * 3) as usize);
        for y in 0..h {
            for x in 0..w {
                data.extend_from_slice(&px(x, y));
            }
        }
        wr.write_image_data(&data).unwrap();
    }
    out
}

/// The judge refuses what a broken viewer leaves: a dark empty window, a
/// window with one trace, a screenshot of the wrong size; and accepts four
/// panels with a trace across each. (Runs everywhere: no viewer needed.)
#[test]
fn viewer_judge_refuses_empty_and_partial_screens() {
    let dark = |_: u32, _: u32| [14, 16, 18];
    let empty = measure(&synthetic(1600, 1000, dark)).unwrap();
    assert!(
        judge(&empty, 4).unwrap_err().contains("no plot"),
        "{empty:?}"
    );
    // Orange sine traces (the viewer's second series colour) centred on
    // `rows`, from x = 200 to the right edge, on the dark background.
    let traces = |w: u32, h: u32, rows: &[u32]| {
        let on = |x: u32, y: u32| {
            let wave = ((x as f64 / 9.0).sin() * 3.0) as i64;
            x > 200
                && rows
                    .iter()
                    .any(|&r| (y as i64 - r as i64 - wave).abs() <= 1)
        };
        measure(&synthetic(w, h, |x, y| {
            if on(x, y) { [231, 128, 79] } else { dark(x, y) }
        }))
        .unwrap()
    };
    let one = traces(1600, 1000, &[100]);
    assert!(judge(&one, 4).is_err(), "{one:?}");
    let four = traces(1600, 1000, &[100, 350, 600, 850]);
    assert_eq!(four.panels, 4, "{four:?}");
    judge(&four, 4).unwrap();
    let small = traces(800, 600, &[100, 250, 400, 550]);
    assert!(
        judge(&small, 4).unwrap_err().contains("800×600"),
        "{small:?}"
    );
    assert!(measure(b"not a png").is_err());
}

/// Fails, naming what to install, when the pinned viewer or Xvfb is absent.
fn require_viewer() {
    let version = Command::new("rerun")
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned());
    match version {
        Ok(v) if v.contains(&format!(" {VIEWER_VERSION} ")) => {}
        Ok(v) => panic!(
            "the rerun viewer on PATH is not {VIEWER_VERSION} ({}): make viewerdeps pins it",
            v.trim()
        ),
        Err(e) => panic!("no rerun viewer on PATH ({e}): make viewerdeps"),
    }
    let xvfb = Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        xvfb,
        "no xvfb-run on PATH: make viewerdeps (apt-get install xvfb xauth mesa-vulkan-drivers)"
    );
}

/// `quick`'s recording of the 504.5 kg car on the short road, opened by the
/// pinned viewer under Xvfb: the screenshot shows its plots (the judge
/// above), and the viewer ended by writing it (exit 0, or the known panic
/// after the write, exit 102).
#[test]
#[ignore = "needs the rerun viewer (rerun-sdk 0.36.3) and Xvfb: make viewerdeps, then make test-external"]
fn recording_draws_in_the_rerun_viewer() {
    require_viewer();
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rrd = dir
        .path()
        .join("data/experiments/quick/rrd/504.5kg_short_s0.rrd");
    assert!(rrd.is_file(), "{}", rrd.display());
    let shot = dir.path().join("recording.png");
    let home = dir.path().join("home");
    std::fs::create_dir_all(&home).unwrap();
    let o = Command::new("timeout")
        .arg("180")
        .args(["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24"])
        .args(["rerun", "--screenshot-to"])
        .arg(&shot)
        .args(["--window-size", "1600x1000"])
        .arg(&rrd)
        .env("WGPU_BACKEND", "vulkan")
        .env("HOME", &home)
        .output()
        .expect("timeout and xvfb-run on PATH");
    let log = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    match o.status.code() {
        Some(0) => {}
        Some(102) => assert!(
            log.contains("panicked"),
            "exit 102 without the known panic: {log}"
        ),
        c => panic!("the viewer ended with {c:?}: {log}"),
    }
    let bytes = std::fs::read(&shot)
        .unwrap_or_else(|e| panic!("no screenshot {} ({e}): {log}", shot.display()));
    let m = measure(&bytes).unwrap();
    eprintln!(
        "viewer screenshot {}×{}: {:.2} % series pixels, {} panels with a trace (exit {:?})",
        m.width,
        m.height,
        100.0 * m.series_share,
        m.panels,
        o.status.code()
    );
    // sprung_accel, unsprung_accel, suspension_deflection, tire_deflection,
    // controller_state, ks, road: the record stage's seven entities.
    judge(&m, 7).unwrap_or_else(|e| panic!("{e} ({m:?}); viewer log: {log}"));
}
