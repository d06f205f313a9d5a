//! report.html from rendered figures: self-contained, escaped, figures inlined in order.

use pipeline::report::figures::{FlutterTimePlot, LiftPlot, Series, render};
use pipeline::report::html::{ReportFigure, ReportPage, Table, render_html, write_html};

fn page() -> (ReportPage, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let fvt = render(&FlutterTimePlot {
        title: "Flutter speed during and after the morph".into(),
        series: vec![
            Series::from_xy("CFD slope", [(0.0, 36.0), (0.8, 25.0), (3.8, 22.0)]),
            Series::from_xy(
                "thin-airfoil slope",
                [(0.0, 42.0), (0.8, 31.0), (3.8, 31.0)],
            ),
        ],
        morph_end_s: 0.8,
    })
    .unwrap();
    fvt.write(dir.path(), "flutter_vs_time").unwrap();
    let lift = render(&LiftPlot {
        title: "Lift".into(),
        during_morph: vec![Series::from_xy("CFD", [(1.5, 69.0), (2.0, 76.0)])],
        after_morph: vec![Series::from_xy("CFD", [(0.8, 76.0), (3.8, 80.0)])],
    })
    .unwrap();
    lift.write(dir.path(), "lift").unwrap();
    let page = ReportPage {
        title: "Span extension 1.5 → 2.0 m <smoke>".into(),
        notes: vec!["Conditions: V = 10 m/s & α = 4°.".into()],
        tables: vec![
            Table::key_value(
                "Summary",
                [
                    ("flutter speed at start, CFD (m/s)", "36.0"),
                    ("flutter speed after settling, CFD (m/s)", "22.0"),
                    ("backend", "canned"),
                ],
            ),
            Table {
                caption: None,
                headers: vec!["t (s)".into(), "phase".into(), "V_F (m/s)".into()],
                rows: vec![vec!["0.8".into(), "morph".into()]],
            },
        ],
        figures: vec![
            ReportFigure::from_rendered(
                "Lift",
                "Lift against span (a) and time (b).",
                &lift,
                "lift",
            ),
            ReportFigure::from_rendered(
                "Flutter speed against time",
                "Dashed line: end of the morph.",
                &fvt,
                "flutter_vs_time",
            ),
        ],
    };
    (page, dir)
}

#[test]
fn page_is_self_contained_and_escaped() {
    let (page, dir) = page();
    let html = render_html(&page);
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.trim_end().ends_with("</html>"));
    assert!(html.contains("<meta charset=\"utf-8\">"));
    // Title escaped, unicode kept.
    assert!(html.contains("<h1>Span extension 1.5 → 2.0 m &lt;smoke&gt;</h1>"));
    assert!(html.contains("V = 10 m/s &amp; α = 4°."));
    // No scripts, no external resources other than the figure files.
    assert!(!html.contains("<script"));
    assert_eq!(
        html.matches("http").count(),
        html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(),
        "only the SVG namespace may be a URL"
    );
    assert_eq!(html.matches("<svg").count(), 2);
    assert_eq!(html.matches("</svg>").count(), 2);
    // Figures in the given order, with links to their files.
    let lift = html.find("Figure 1: Lift</h2>").unwrap();
    let fvt = html
        .find("Figure 2: Flutter speed against time</h2>")
        .unwrap();
    assert!(lift < fvt);
    assert!(html.contains("<a href=\"flutter_vs_time.png\">flutter_vs_time.png</a>"));
    // Numbers right-aligned, short rows padded to the header width.
    assert!(html.contains("<td class=\"num\">36.0</td>"));
    assert!(html.contains("<tr><td class=\"num\">0.8</td><td>morph</td><td></td></tr>"));

    let path = dir.path().join("report.html");
    write_html(&path, &page).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), html);
    for f in [
        "lift.svg",
        "lift.png",
        "flutter_vs_time.svg",
        "flutter_vs_time.png",
    ] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    if let Ok(d) = std::env::var("PLOT_PREVIEW_DIR") {
        write_html(&std::path::Path::new(&d).join("report.html"), &page).unwrap();
    }
}
