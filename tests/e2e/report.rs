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
