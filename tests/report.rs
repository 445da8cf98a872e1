//! `report.html`: its contents, and the page as Chromium renders it.

use crate::support::*;

/// `susplab report` on `quick`: the page exists where it says; every
/// inline SVG nests and carries its axis labels with units as text; every
/// table header of tables.md is a header of the page, the published
/// columns marked; every link points at a file beside it; nothing is
/// loaded from elsewhere.
#[test]
fn report_html_has_every_table_figure_and_file() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "report", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout).trim().to_string();
    let exp_dir = dir.path().join("data/experiments/quick");
    let page = exp_dir.join("report.html");
    assert_eq!(
        Path::new(&printed).canonicalize().unwrap(),
        page.canonicalize().unwrap()
    );
    let html = std::fs::read_to_string(&page).unwrap();

    // Figures: the design-space ones and the recorded run's.
    let svgs: Vec<&str> = html
        .match_indices("<svg")
        .map(|(i, _)| {
            let end = html[i..].find("</svg>").expect("closed svg") + i + "</svg>".len();
            &html[i..end]
        })
        .collect();
    assert!(svgs.len() >= 4, "{} inline SVGs", svgs.len());
    let units = [
        "(m/s²)",
        "(m)",
        "(s)",
        "(–)",
        "(N·s/m)",
        "(N/m)",
        "(%)",
        "(m³)",
        "(cycles/m)",
        "(kN/m)",
        "(kN·s/m)",
    ];
    for (k, s) in svgs.iter().enumerate() {
        let text = svg_text(s).unwrap_or_else(|e| panic!("SVG {k}: {e}"));
        let labelled = units.iter().map(|u| text.matches(u).count()).sum::<usize>();
        assert!(
            labelled >= 2,
            "SVG {k} lacks x and y labels with units: {}",
            &text[..text.len().min(300)]
        );
    }
    assert!(html.contains("Time (s)") && html.contains("Acceleration (m/s²)"));

    // Tables: every header cell of tables.md.
    let md = std::fs::read_to_string(exp_dir.join("tables.md")).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    let mut headers = 0;
    for w in lines.windows(2) {
        if w[0].starts_with('|') && w[1].starts_with("|---") {
            for cell in w[0].trim_matches('|').split('|').map(str::trim) {
                let esc = cell.replace('&', "&amp;").replace('<', "&lt;");
                assert!(
                    html.contains(&format!("<th>{esc}</th>"))
                        || html.contains(&format!("<th class=\"published\">{esc}</th>")),
                    "header {cell:?} missing"
                );
                headers += 1;
            }
        }
    }
    assert!(headers > 30, "{headers} headers");
    assert!(html.contains("<th class=\"published\">published ks</th>"));

    // Links: every one resolves beside the page; nothing from elsewhere.
    let mut links = 0;
    for (i, _) in html.match_indices("href=\"") {
        let target = &html[i + 6..i + 6 + html[i + 6..].find('"').unwrap()];
        if target.starts_with('#') {
            continue;
        }
        assert!(!target.contains("://"), "external link {target}");
        assert!(exp_dir.join(target).exists(), "broken link {target}");
        links += 1;
    }
    assert!(links > 15, "{links} links");
    for needle in [
        "rrd/504.5kg_short_s0.rrd",
        "tables_4.parquet",
        "manifest.json",
    ] {
        assert!(html.contains(&format!("href=\"{needle}\"")), "{needle}");
    }
    assert!(!html.contains(" src=") && !html.contains("<link"));
    assert!(
        html.contains("\nname: quick\n") && html.contains("\nsweep:\n"),
        "resolved YAML missing"
    );
}

/// Whether headless Chromium can be driven: Debian's chromium and
/// chromium-driver and selenium for python3; the test that needs them is
/// ignored in the default run (with this reason) and run by
/// `make test-external`, where a missing piece fails it.
fn require_browser(test: &str) {
    let mut missing = vec![];
    for bin in ["/usr/bin/chromium", "/usr/bin/chromedriver"] {
        if !Path::new(bin).exists() {
            missing.push(bin.to_string());
        }
    }
    let selenium = Command::new("python3")
        .args(["-c", "import selenium"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !selenium {
        missing.push("python3's selenium".into());
    }
    if !missing.is_empty() {
        panic!(
            "{test}: needs a browser but {} missing; make browserdeps (apt-get install chromium chromium-driver; pip install selenium)",
            missing.join(", ")
        );
    }
}

/// `report.html` of `quick` in headless Chromium: no console error, no
/// broken image, every inline SVG rendered; a screenshot in the scratch
/// folder (tests/browser/check_report.py).
#[test]
#[ignore = "needs headless Chromium: make browserdeps, then make test-external"]
fn report_html_renders_in_chromium() {
    require_browser("report_html_renders_in_chromium");
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "report", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = dir.path().join("data/experiments/quick/report.html");
    let shot = dir.path().join("look/report.png");
    let o = Command::new("python3")
        .arg(repo().join("tests/browser/check_report.py"))
        .arg(&page)
        .arg(&shot)
        .output()
        .expect("python3 on PATH");
    let out = String::from_utf8_lossy(&o.stdout);
    eprintln!("{out}");
    assert!(o.status.success(), "{out}\n{}", stderr(&o));
    assert!(
        out.contains("load time: ") && out.lines().last() == Some("ok"),
        "{out}"
    );
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 10_000);
}
