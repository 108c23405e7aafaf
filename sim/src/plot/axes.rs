//! The chart's frame: the legend above the plot, the axes with their
//! labels (units included) and "nice" tick values, 1–2–5 × 10ᵏ, so that a
//! reader can read a value off the plot.

use super::chart::{escape, Chart, Layer, Style, LEFT, RIGHT};
use std::fmt::Write;

impl Chart {
    /// The legend's SVG and the baseline of its last row.
    pub(super) fn legend(&self, w: f64) -> (String, f64) {
        let mut out = String::new();
        let entries: Vec<&Style> = self
            .layers
            .iter()
            .filter_map(|l| match l {
                Layer::Line(_, s)
                | Layer::Polygon(_, s, _)
                | Layer::Band(_, _, s)
                | Layer::HLine(_, _, _, s)
                | Layer::VTick(_, _, s)
                | Layer::Markers(_, s) => s.legend.as_ref().map(|_| s),
            })
            .collect();
        let (mut x, mut y) = (LEFT, 31.0);
        for s in entries {
            let text = s.legend.as_deref().unwrap_or_default();
            let width = 26.0 + 6.0 * text.chars().count() as f64;
            if x + width > w - RIGHT && x > LEFT {
                x = LEFT;
                y += 12.0;
            }
            let _ = writeln!(
                &mut out,
                r#"<g class="legend"><line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="3"/><text x="{:.1}" y="{y:.1}" font-size="10">{}</text></g>"#,
                y - 4.0,
                x + 16.0,
                y - 4.0,
                escape(&s.colour),
                x + 20.0,
                escape(text)
            );
            x += width;
        }
        (out, y)
    }

    pub(super) fn axes(
        &self,
        out: &mut String,
        b: &[f64; 4],
        top: f64,
        (pw, ph): (f64, f64),
        (sx, sy): (f64, f64),
    ) {
        let _ = writeln!(
            out,
            r##"<rect x="{LEFT}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
        );
        for v in nice_ticks(b[0], b[1], (pw / 80.0).max(2.0) as usize) {
            let x = LEFT + (v - b[0]) * sx;
            let _ = writeln!(
                out,
                r##"<g class="tick" data-axis="x"><line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="#444"/><text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text></g>"##,
                top + ph,
                top + ph + 4.0,
                top + ph + 15.0,
                tick_label(v)
            );
        }
        for v in nice_ticks(b[2], b[3], (ph / 50.0).max(2.0) as usize) {
            let y = top + ph - (v - b[2]) * sy;
            let _ = writeln!(
                out,
                r##"<g class="tick" data-axis="y"><line x1="{:.2}" y1="{y:.2}" x2="{LEFT}" y2="{y:.2}" stroke="#444"/><text x="{:.2}" y="{:.2}" text-anchor="end">{}</text></g>"##,
                LEFT - 4.0,
                LEFT - 6.0,
                y + 4.0,
                tick_label(v)
            );
        }
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            top + ph + 34.0,
            escape(&self.x_label)
        );
        let (lx, ly) = (14.0, top + ph / 2.0);
        let _ = writeln!(
            out,
            r#"<text x="{lx}" y="{ly:.1}" text-anchor="middle" transform="rotate(-90 {lx} {ly:.1})">{}</text>"#,
            escape(&self.y_label)
        );
    }
}

/// Tick values inside `[lo, hi]`: multiples of 1, 2 or 5 × 10ᵏ, about
/// `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick value as written: no trailing zeros, no `-0`.
pub fn tick_label(v: f64) -> String {
    let rounded = (v * 1e6).round() / 1e6;
    let text = format!("{rounded}");
    if text == "-0" {
        "0".into()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(nice_ticks(-3.0, 97.0, 4), vec![0.0, 50.0]);
        let t = nice_ticks(0.013, 0.061, 5);
        assert_eq!(t.len(), 5, "{t:?}");
        assert_eq!(tick_label(t[0]), "0.02");
        assert_eq!(tick_label(-0.0), "0");
    }
}
