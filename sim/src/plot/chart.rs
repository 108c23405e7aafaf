//! A small SVG chart: a plot area with labelled axes (units in the labels,
//! "nice" tick values 1–2–5 × 10ᵏ), and layers drawn in data coordinates:
//! lines, filled polygons, bands (a line of a given width in data units, for
//! a path with its buffer), horizontal threshold segments, vertical event
//! ticks and labelled markers. Used by `phd report`; no dependencies.
//!
//! Every drawn coordinate lies inside the view box: the axis ranges are the
//! bounds of everything drawn (bands with their half width), padded. With
//! `equal_aspect` one data millimetre is the same length on both axes, which
//! is what makes a band's width and a path's length readable off the plot.

pub use super::axes::{nice_ticks, tick_label};
use std::fmt::Write;

/// How a line, polygon or marker looks.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    pub colour: String,
    pub width_px: f64,
    /// An SVG `stroke-dasharray`, e.g. `"6 3"`.
    pub dash: Option<String>,
    /// A class on the element, so readers (and tests) can find it.
    pub class: Option<String>,
    /// The legend entry, if any.
    pub legend: Option<String>,
    /// Stroke opacity, 0 … 1: many overlapping lines stay readable.
    pub opacity: f64,
    /// Marker labels below their points (default above), so that two
    /// series at the same value keep their labels apart.
    pub label_below: bool,
}

impl Style {
    pub fn new(colour: impl Into<String>) -> Style {
        Style {
            colour: colour.into(),
            width_px: 1.0,
            dash: None,
            class: None,
            legend: None,
            opacity: 1.0,
            label_below: false,
        }
    }

    pub fn label_below(mut self, below: bool) -> Style {
        self.label_below = below;
        self
    }

    pub fn opacity(mut self, opacity: f64) -> Style {
        self.opacity = opacity;
        self
    }

    pub fn width(mut self, px: f64) -> Style {
        self.width_px = px;
        self
    }

    pub fn dashed(mut self, pattern: &str) -> Style {
        self.dash = Some(pattern.to_string());
        self
    }

    pub fn class(mut self, class: &str) -> Style {
        self.class = Some(class.to_string());
        self
    }

    pub fn legend(mut self, text: impl Into<String>) -> Style {
        self.legend = Some(text.into());
        self
    }
}

#[derive(Debug, Clone)]
pub(super) enum Layer {
    Line(Vec<[f64; 2]>, Style),
    Polygon(Vec<[f64; 2]>, Style, String),
    /// A polyline drawn `2 · half_width` data units wide.
    Band(Vec<[f64; 2]>, f64, Style),
    /// From x0 to x1 at height y, with a label at its right end.
    HLine([f64; 2], f64, String, Style),
    /// A vertical mark over the whole plot height, labelled at the top.
    VTick(f64, String, Style),
    /// Points with a text beside each.
    Markers(Vec<([f64; 2], String)>, Style),
}

/// A chart under construction.
#[derive(Debug, Clone)]
pub struct Chart {
    /// The `data-plot` name of the `<svg>`, for readers and tests.
    pub name: String,
    pub title: String,
    /// Axis labels, with their units: `"x (mm)"`.
    pub x_label: String,
    pub y_label: String,
    pub width_px: f64,
    pub height_px: f64,
    pub equal_aspect: bool,
    /// Axis ranges to include whatever is drawn (e.g. 0 … 1 for a rate).
    pub x_include: Vec<f64>,
    pub y_include: Vec<f64>,
    pub(super) layers: Vec<Layer>,
}

pub(super) const LEFT: f64 = 62.0;
pub(super) const RIGHT: f64 = 16.0;
const BOTTOM: f64 = 44.0;
/// A white outline under labels drawn over data, so they stay legible.
pub(super) const HALO: &str = r#"stroke="white" stroke-width="3" paint-order="stroke""#;

impl Chart {
    pub fn new(name: &str, title: &str, x_label: &str, y_label: &str) -> Chart {
        Chart {
            name: name.to_string(),
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            width_px: 560.0,
            height_px: 420.0,
            equal_aspect: false,
            x_include: Vec::new(),
            y_include: Vec::new(),
            layers: Vec::new(),
        }
    }

    pub fn line(&mut self, points: Vec<[f64; 2]>, style: Style) {
        if points.len() >= 2 {
            self.layers.push(Layer::Line(points, style));
        }
    }

    pub fn polygon(&mut self, points: Vec<[f64; 2]>, style: Style, fill: &str) {
        if points.len() >= 3 {
            self.layers
                .push(Layer::Polygon(points, style, fill.to_string()));
        }
    }

    pub fn band(&mut self, points: Vec<[f64; 2]>, half_width: f64, style: Style) {
        if points.len() >= 2 && half_width > 0.0 {
            self.layers.push(Layer::Band(points, half_width, style));
        }
    }

    pub fn hline(&mut self, x_range: [f64; 2], y: f64, label: &str, style: Style) {
        self.layers
            .push(Layer::HLine(x_range, y, label.to_string(), style));
    }

    pub fn vtick(&mut self, x: f64, label: &str, style: Style) {
        self.layers.push(Layer::VTick(x, label.to_string(), style));
    }

    pub fn markers(&mut self, points: Vec<([f64; 2], String)>, style: Style) {
        if !points.is_empty() {
            self.layers.push(Layer::Markers(points, style));
        }
    }

    /// Data bounds of everything drawn, `[x_lo, x_hi, y_lo, y_hi]`.
    fn bounds(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut add = |x: f64, y: Option<f64>, r: f64| {
            if x.is_finite() {
                b[0] = b[0].min(x - r);
                b[1] = b[1].max(x + r);
            }
            if let Some(y) = y.filter(|y| y.is_finite()) {
                b[2] = b[2].min(y - r);
                b[3] = b[3].max(y + r);
            }
        };
        for layer in &self.layers {
            match layer {
                Layer::Line(p, _) | Layer::Polygon(p, _, _) => {
                    p.iter().for_each(|q| add(q[0], Some(q[1]), 0.0))
                }
                Layer::Band(p, r, _) => p.iter().for_each(|q| add(q[0], Some(q[1]), *r)),
                Layer::HLine(x, y, _, _) => {
                    add(x[0], Some(*y), 0.0);
                    add(x[1], Some(*y), 0.0);
                }
                Layer::VTick(x, _, _) => add(*x, None, 0.0),
                Layer::Markers(p, _) => p.iter().for_each(|q| add(q.0[0], Some(q.0[1]), 0.0)),
            }
        }
        self.x_include.iter().for_each(|&x| add(x, None, 0.0));
        for &y in &self.y_include {
            if y.is_finite() {
                b[2] = b[2].min(y);
                b[3] = b[3].max(y);
            }
        }
        if !b[0].is_finite() {
            b[0..2].copy_from_slice(&[0.0, 1.0]);
        }
        if !b[2].is_finite() {
            b[2..4].copy_from_slice(&[0.0, 1.0]);
        }
        for k in [0, 2] {
            let span = (b[k + 1] - b[k]).max(1e-9);
            let pad = if span < 1e-6 { 0.5 } else { 0.04 * span };
            b[k] -= pad;
            b[k + 1] += pad;
        }
        b
    }

    /// The SVG text (a complete `<svg>` element).
    pub fn svg(&self) -> String {
        let (w, h) = (self.width_px, self.height_px);
        // The legend's rows push the plot area down.
        let (legend, legend_bottom) = self.legend(w);
        let top = legend_bottom + 10.0;
        let (pw, ph) = (w - LEFT - RIGHT, h - top - BOTTOM);
        let mut b = self.bounds();
        if self.equal_aspect {
            // Widen the tighter axis so one data unit has one length.
            let scale = (pw / (b[1] - b[0])).min(ph / (b[3] - b[2]));
            for (k, size) in [(0, pw), (2, ph)] {
                let extra = size / scale - (b[k + 1] - b[k]);
                b[k] -= extra / 2.0;
                b[k + 1] += extra / 2.0;
            }
        }
        let sx = pw / (b[1] - b[0]);
        let sy = ph / (b[3] - b[2]);
        let px = |x: f64| LEFT + (x - b[0]) * sx;
        let py = |y: f64| top + ph - (y - b[2]) * sy;
        let pts = |p: &[[f64; 2]]| {
            p.iter()
                .map(|q| format!("{:.2},{:.2}", px(q[0]), py(q[1])))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" class="plot" data-plot="{}" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#,
            escape(&self.name)
        );
        let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = writeln!(
            out,
            r#"<text x="{LEFT}" y="16" font-size="13" font-weight="bold">{}</text>"#,
            escape(&self.title)
        );
        out.push_str(&legend);
        self.axes(&mut out, &b, top, (pw, ph), (sx, sy));
        for layer in &self.layers {
            match layer {
                Layer::Polygon(p, s, fill) => {
                    let _ = writeln!(
                        out,
                        r#"<polygon{} points="{}" fill="{}" fill-opacity="0.5" stroke="{}" stroke-width="{}"/>"#,
                        class_attr(s),
                        pts(p),
                        escape(fill),
                        escape(&s.colour),
                        s.width_px
                    );
                }
                Layer::Band(p, r, s) => {
                    let _ = writeln!(
                        out,
                        r#"<polyline{} points="{}" fill="none" stroke="{}" stroke-opacity="0.35" stroke-width="{:.2}" stroke-linejoin="round" stroke-linecap="round"/>"#,
                        class_attr(s),
                        pts(p),
                        escape(&s.colour),
                        2.0 * r * sx
                    );
                }
                Layer::Line(p, s) => {
                    let _ = writeln!(
                        out,
                        r#"<polyline{} points="{}" fill="none" stroke="{}" stroke-width="{}"{}/>"#,
                        class_attr(s),
                        pts(p),
                        escape(&s.colour),
                        s.width_px,
                        stroke_attrs(s)
                    );
                }
                Layer::HLine(x, y, label, s) => {
                    let (x0, x1, yy) = (px(x[0]), px(x[1]), py(*y));
                    let _ = writeln!(
                        out,
                        r#"<line{} x1="{x0:.2}" y1="{yy:.2}" x2="{x1:.2}" y2="{yy:.2}" stroke="{}" stroke-width="{}"{}/><text x="{:.2}" y="{:.2}" fill="{}" {HALO} text-anchor="end">{}</text>"#,
                        class_attr(s),
                        escape(&s.colour),
                        s.width_px,
                        stroke_attrs(s),
                        x1,
                        yy - 3.0,
                        escape(&s.colour),
                        escape(label)
                    );
                }
                Layer::VTick(x, label, s) => {
                    let xx = px(*x);
                    let _ = writeln!(
                        out,
                        r#"<line{} x1="{xx:.2}" y1="{top}" x2="{xx:.2}" y2="{:.2}" stroke="{}" stroke-width="{}"{}/><text x="{:.2}" y="{:.2}" fill="{}" {HALO} font-size="9">{}</text>"#,
                        class_attr(s),
                        top + ph,
                        escape(&s.colour),
                        s.width_px,
                        stroke_attrs(s),
                        xx + 2.0,
                        top + 9.0,
                        escape(&s.colour),
                        escape(label)
                    );
                }
                Layer::Markers(p, s) => {
                    for (q, label) in p {
                        let _ = writeln!(
                            out,
                            r#"<circle{} cx="{:.2}" cy="{:.2}" r="3" fill="{}"/><text x="{:.2}" y="{:.2}" fill="{}" {HALO} font-size="9">{}</text>"#,
                            class_attr(s),
                            px(q[0]),
                            py(q[1]),
                            escape(&s.colour),
                            px(q[0]) + 4.0,
                            py(q[1]) + if s.label_below { 11.0 } else { -4.0 },
                            escape(&s.colour),
                            escape(label)
                        );
                    }
                }
            }
        }
        out.push_str("</svg>\n");
        out
    }
}

pub(super) fn class_attr(s: &Style) -> String {
    s.class
        .as_ref()
        .map(|c| format!(r#" class="{}""#, escape(c)))
        .unwrap_or_default()
}

/// The dash pattern and opacity of a stroke, as attributes.
fn stroke_attrs(s: &Style) -> String {
    let mut out = s
        .dash
        .as_ref()
        .map(|d| format!(r#" stroke-dasharray="{}""#, escape(d)))
        .unwrap_or_default();
    if s.opacity < 1.0 {
        out.push_str(&format!(r#" stroke-opacity="{}""#, s.opacity.max(0.0)));
    }
    out
}

/// Text or attribute value with the XML specials escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(attr: &str, svg: &str) -> Vec<f64> {
        svg.match_indices(&format!(r#" {attr}=""#))
            .filter_map(|(i, m)| {
                let rest = &svg[i + m.len()..];
                rest[..rest.find('"')?].parse().ok()
            })
            .collect()
    }

    #[test]
    fn equal_aspect_keeps_one_scale() {
        let mut c = Chart::new("t", "square", "x (mm)", "y (mm)");
        c.equal_aspect = true;
        c.line(
            vec![[0.0, 0.0], [100.0, 0.0], [100.0, 10.0]],
            Style::new("red"),
        );
        let svg = c.svg();
        // x ticks every 20 mm from 0 to 100 and y ticks: pixel distance per
        // millimetre is the same on both axes.
        let xs = numbers("x1", &svg);
        let ys = numbers("y1", &svg);
        assert!(xs.len() > 3 && ys.len() > 3);
        let poly = svg.split("points=\"").nth(1).expect("polyline");
        let p: Vec<[f64; 2]> = poly[..poly.find('"').expect("end")]
            .split(' ')
            .map(|xy| {
                let (a, b) = xy.split_once(',').expect("pair");
                [a.parse().expect("x"), b.parse().expect("y")]
            })
            .collect();
        let dx = p[1][0] - p[0][0];
        let dy = p[1][1] - p[2][1];
        assert!(((dx / dy) - 10.0).abs() < 0.01, "{dx} {dy}");
    }
}
