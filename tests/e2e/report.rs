//! `report.html`: one self-contained page per run.

use crate::support::{host, only_run_dir, scene_dir};

#[test]
fn every_run_writes_a_self_contained_report() {
    let scenes = scene_dir(
        &["shapes.svg"],
        &[
            ("a&b<c.svg", br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10"/></svg>"#),
            ("broken.svg", b"<svg"),
        ],
    );
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let dir = only_run_dir(out.path());
    let path = dir.join("report.html");
    assert!(
        stdout.contains(&format!("report: {}", path.display())),
        "{stdout}"
    );
    let html = std::fs::read_to_string(&path).unwrap();
    // Self-contained: nothing loaded from elsewhere, no scripts.
    assert!(!html.contains("<script"));
    for attr in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(attr) {
            let value = &html[i + attr.len()..];
            assert!(
                value.starts_with("data:"),
                "external {attr}{}",
                &value[..40.min(value.len())]
            );
        }
    }
    // File names are escaped; every scene has its row.
    assert!(html.contains("a&amp;b&lt;c.svg"), "escaped name");
    assert!(!html.contains("a&b<c.svg"));
    assert!(html.contains("<td>shapes.svg</td>"));
    // The broken scene is listed as not measured, with its status.
    assert!(html.contains("Not measured"));
    assert!(html.contains("<td>broken.svg</td>"));
    // The images are embedded PNGs.
    let start = html
        .find("data:image/png;base64,")
        .expect("an embedded image")
        + 22;
    let end = start + html[start..].find('"').unwrap();
    use base64::Engine as _;
    let png = base64::engine::general_purpose::STANDARD
        .decode(&html[start..end])
        .unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");

    // `host report` writes the same page again from the folder.
    std::fs::remove_file(&path).unwrap();
    host(&["report", dir.to_str().unwrap()], None).ok();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), html);
}

/// Every inline `<svg>...</svg>` of a page.
fn inline_svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<svg") {
        let end = rest[i..].find("</svg>").expect("closed") + i + "</svg>".len();
        out.push(&rest[i..end]);
        rest = &rest[end..];
    }
    out
}

#[test]
fn the_report_plots_parse_and_show_each_renderer_and_tessellator() {
    let scenes = scene_dir(&["shapes.svg", "strokes.svg"], &[]);
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            "resvg",
            "--plugin",
            "vello-cpu",
            "--plugin",
            "lyon",
            "--suite",
            "render",
            "--suite",
            "scaling",
            "--scaling-max",
            "1000",
            "--tess-samples",
            "3",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "3",
            "--dry",
            "1",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    // With two renderers the summary comes first: the fastest right frame per scene.
    assert!(stdout.contains("fastest right frame"), "{stdout}");
    let dir = only_run_dir(out.path());
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let svgs = inline_svgs(&html);
    assert!(svgs.len() >= 2, "render times and scaling: {}", svgs.len());
    let options = usvg::Options::default();
    for svg in &svgs {
        usvg::Tree::from_str(svg, &options).unwrap_or_else(|e| panic!("not SVG ({e}): {svg:.200}"));
    }
    let times = svgs
        .iter()
        .find(|s| s.contains("wet frame median per scene"))
        .expect("the render-times plot");
    for name in ["resvg", "vello-cpu", "shapes.svg", "strokes.svg"] {
        assert!(
            times.contains(name),
            "{name} missing from the render-times plot"
        );
    }
    let scaling = svgs
        .iter()
        .find(|s| s.contains("tessellation time against primitive count"))
        .expect("the scaling plot");
    assert!(
        scaling.contains("lyon: tessellation time"),
        "one panel per tessellator"
    );
    assert!(
        scaling.contains("µs/primitive"),
        "fitted slopes in the legend"
    );
    assert!(
        scaling.contains("thesis triangle"),
        "the thesis' lines beside its layout"
    );
    assert!(html.contains("<h2>Summary</h2>"), "the summary section");
    let frames = svgs
        .iter()
        .find(|s| s.contains("wet frames per job"))
        .expect("the frame-time plot");
    assert!(frames.contains("resvg / shapes.svg") && frames.contains("vello-cpu / strokes.svg"));
    // Every embedded image decodes.
    let mut images = 0;
    for part in html.split("data:image/png;base64,").skip(1) {
        let b64 = &part[..part.find('"').unwrap()];
        use base64::Engine as _;
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.read_info().expect("a PNG that decodes");
        images += 1;
    }
    assert!(images >= 4, "{images} images");
}
