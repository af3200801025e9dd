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
    // Self-contained: nothing loaded from elsewhere, no scripts (links within the page only).
    assert!(!html.contains("<script"));
    for attr in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(attr) {
            let value = &html[i + attr.len()..];
            assert!(
                value.starts_with("data:") || (attr == "href=\"" && value.starts_with('#')),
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
    // The renderer's counts link to the rows behind them.
    assert!(
        html.contains(r##"<a href="#not-measured">not measured</a>"##),
        "counts not linked"
    );
    assert!(html.contains(r#"<h2 id="not-measured">"#));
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
    // No label sits on another, in any plot (boxes estimated from each <text>'s position,
    // anchor and font size); the check itself finds a planted overlap.
    for svg in &svgs {
        let boxes = text_boxes(svg);
        assert!(boxes.len() >= 5, "a plot with few labels: {svg:.200}");
        let clash = overlapping(&boxes);
        assert!(clash.is_none(), "labels overlap: {clash:?}");
    }
    let planted = r#"<svg><text x="10" y="10" font-size="10">label one</text><text x="20" y="12" font-size="10">label two</text></svg>"#;
    assert!(overlapping(&text_boxes(planted)).is_some());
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

/// A plot's text labels as boxes (x0, y0, x1, y1, text), rotated ones left out: width from the
/// font size (0.55 em per character), height one em, placed by `text-anchor` and `dy` as
/// plotters writes them.
pub(crate) fn text_boxes(svg: &str) -> Vec<(f64, f64, f64, f64, String)> {
    let mut out = Vec::new();
    for part in svg.split("<text ").skip(1) {
        let Some(end) = part.find('>') else { continue };
        let (attrs, rest) = (&part[..end], &part[end + 1..]);
        let text = rest[..rest.find("</text>").unwrap_or(0)].trim();
        if text.is_empty() || attrs.contains("transform=") {
            continue;
        }
        let attr = |name: &str| {
            let key = format!("{name}=\"");
            attrs
                .find(&key)
                .map(|i| &attrs[i + key.len()..])
                .and_then(|v| v.split('"').next())
                .map(str::to_string)
        };
        let num = |name: &str, or: f64| attr(name).and_then(|v| v.parse().ok()).unwrap_or(or);
        let (x, y, size) = (num("x", 0.0), num("y", 0.0), num("font-size", 10.0));
        let width = 0.55 * size * text.chars().count() as f64;
        let x0 = match attr("text-anchor").as_deref() {
            Some("middle") => x - width / 2.0,
            Some("end") => x - width,
            _ => x,
        };
        let y0 = match attr("dy").as_deref() {
            Some("0.76em") => y,
            Some("-0.5ex") => y - 0.75 * size,
            Some("0.5ex") => y - 0.25 * size,
            _ => y - 0.8 * size,
        };
        out.push((x0, y0, x0 + width, y0 + size, text.to_string()));
    }
    out
}

/// Two boxes that overlap by more than a pixel each way, if any.
pub(crate) fn overlapping(boxes: &[(f64, f64, f64, f64, String)]) -> Option<(String, String)> {
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[..i] {
            let dx = a.2.min(b.2) - a.0.max(b.0);
            let dy = a.3.min(b.3) - a.1.max(b.1);
            if dx > 1.0 && dy > 1.0 {
                return Some((a.4.clone(), b.4.clone()));
            }
        }
    }
    None
}
