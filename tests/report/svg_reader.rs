//! Reads the plots of a `phd report` page back: a strict XML parse of the
//! whole page, every `<svg class="plot">` with its view box, shapes, classed
//! lines, tick marks (pixel position and labelled value) and texts; and the
//! pixel-to-data map of an axis fitted to its tick labels alone.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::BTreeMap;

/// What the test reads out of one `<svg class="plot">`.
#[derive(Debug, Default)]
pub struct Plot {
    pub name: String,
    pub view_box: [f64; 4],
    /// (class, points, stroke width) of every polyline and polygon.
    pub shapes: Vec<(String, Vec<[f64; 2]>, f64)>,
    /// (class, x1, y1, x2, y2) of every classed line outside the ticks.
    pub lines: Vec<(String, [f64; 4])>,
    /// Tick marks: axis, pixel position, labelled value.
    pub ticks: Vec<(String, f64, f64)>,
    /// Texts of markers (`k/n` on the success curve).
    pub texts: Vec<String>,
}

fn attrs(e: &BytesStart) -> BTreeMap<String, String> {
    e.attributes()
        .map(|a| {
            let a = a.expect("attribute");
            (
                String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                a.unescape_value().expect("attribute value").into_owned(),
            )
        })
        .collect()
}

fn points(text: &str) -> Vec<[f64; 2]> {
    text.split_whitespace()
        .map(|xy| {
            let (x, y) = xy.split_once(',').expect("x,y");
            [x.parse().expect("x"), y.parse().expect("y")]
        })
        .collect()
}

fn num(a: &BTreeMap<String, String>, key: &str) -> f64 {
    a.get(key).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// Parses the whole page with a strict XML reader (matching end tags, no
/// unclosed element) and collects the plots.
pub fn parse_plots(html: &str) -> Vec<Plot> {
    let mut reader = Reader::from_str(html);
    let mut stack: Vec<String> = Vec::new();
    let mut plots = Vec::new();
    let mut plot: Option<Plot> = None;
    // An open tick group: axis, pixel position, label text.
    let mut tick: Option<(String, f64, String)> = None;
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (e, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::Text(t) => {
                let text = t.decode().expect("utf-8");
                if let (Some(t), Some("text")) = (tick.as_mut(), stack.last().map(String::as_str)) {
                    t.2.push_str(&text);
                } else if let (Some(p), Some("text")) =
                    (plot.as_mut(), stack.last().map(String::as_str))
                {
                    p.texts.push(text.into_owned());
                }
                (None, false)
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                assert_eq!(stack.pop().as_deref(), Some(name.as_str()));
                if name == "g" {
                    if let (Some((axis, px, text)), Some(p)) = (tick.take(), plot.as_mut()) {
                        p.ticks
                            .push((axis, px, text.trim().parse().expect("tick value")));
                    }
                }
                if name == "svg" {
                    plots.extend(plot.take());
                }
                (None, false)
            }
            Event::Eof => break,
            _ => (None, false),
        };
        let Some(e) = e else { continue };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let a = attrs(&e);
        let class = a.get("class").cloned().unwrap_or_default();
        match name.as_str() {
            "svg" if class == "plot" => {
                let vb: Vec<f64> = a["viewBox"]
                    .split_whitespace()
                    .map(|v| v.parse().expect("viewBox"))
                    .collect();
                plot = Some(Plot {
                    name: a["data-plot"].clone(),
                    view_box: [vb[0], vb[1], vb[2], vb[3]],
                    ..Plot::default()
                });
            }
            "g" if class == "tick" => {
                tick = Some((a["data-axis"].clone(), f64::NAN, String::new()))
            }
            "line" => {
                if let Some(t) = tick.as_mut() {
                    t.1 = if t.0 == "x" {
                        num(&a, "x1")
                    } else {
                        num(&a, "y1")
                    };
                } else if let (Some(p), false) = (plot.as_mut(), class.is_empty()) {
                    let c = ["x1", "y1", "x2", "y2"].map(|k| num(&a, k));
                    p.lines.push((class, c));
                }
            }
            "polyline" | "polygon" => {
                let p = plot.as_mut().expect("shapes only inside plots");
                let width = a
                    .get("stroke-width")
                    .and_then(|w| w.parse().ok())
                    .unwrap_or(1.0);
                p.shapes.push((class, points(&a["points"]), width));
            }
            _ => {}
        }
        if !empty {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    plots
}

/// The affine map from pixels to data of one axis, fitted to its tick
/// labels: (data per pixel, data at pixel 0). Ticks must lie on one line.
pub fn axis_map(plot: &Plot, axis: &str) -> (f64, f64) {
    let t: Vec<(f64, f64)> = plot
        .ticks
        .iter()
        .filter(|t| t.0 == axis)
        .map(|t| (t.1, t.2))
        .collect();
    assert!(t.len() >= 2, "{}: {axis} needs two ticks", plot.name);
    let (a, b) = (t[0], t[t.len() - 1]);
    let per_px = (b.1 - a.1) / (b.0 - a.0);
    let at0 = a.1 - per_px * a.0;
    for &(px, v) in &t {
        assert!(
            (at0 + per_px * px - v).abs() < 1e-3 * (b.1 - a.1).abs(),
            "{}: tick {v} off its axis",
            plot.name
        );
    }
    (per_px, at0)
}

pub fn to_data(plot: &Plot, p: [f64; 2]) -> [f64; 2] {
    let (kx, x0) = axis_map(plot, "x");
    let (ky, y0) = axis_map(plot, "y");
    [x0 + kx * p[0], y0 + ky * p[1]]
}

pub fn length_in_data(plot: &Plot, pts: &[[f64; 2]]) -> f64 {
    let d: Vec<[f64; 2]> = pts.iter().map(|&p| to_data(plot, p)).collect();
    d.windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

pub fn assert_inside_view_boxes(plots: &[Plot]) {
    for p in plots {
        let [x, y, w, h] = p.view_box;
        for (class, pts, _) in &p.shapes {
            for q in pts {
                assert!(
                    q[0] >= x && q[0] <= x + w && q[1] >= y && q[1] <= y + h,
                    "{}: a {class} point {q:?} outside the view box",
                    p.name
                );
            }
        }
    }
}

pub fn shapes<'a>(p: &'a Plot, class: &str) -> Vec<&'a (String, Vec<[f64; 2]>, f64)> {
    p.shapes.iter().filter(|s| s.0 == class).collect()
}
