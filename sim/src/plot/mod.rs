//! An SVG picture of demonstrations over their world: a top view (x–y) for
//! planar demonstrations, top and side (x–z) views otherwise, and the force
//! magnitude against time. Hand-written SVG, no dependencies; the caller
//! reads and writes the files. [`chart`] is the general chart (axes with
//! units and ticks) that `phd report` draws with.

mod axes;
pub mod chart;

use crate::geometry::Vec3;
use crate::world::World;
use phd_demo::Demonstration;
use std::fmt::Write;

/// One demonstration to draw, with the tool mass whose weight is removed
/// from the force (0 if unknown).
#[derive(Debug, Clone, Copy)]
pub struct Drawn<'a> {
    pub demo: &'a Demonstration,
    pub tool_mass_kg: f64,
    pub gravity_m_per_s2: [f64; 3],
}

const PANEL: f64 = 460.0;
const MARGIN: f64 = 40.0;

/// The SVG text.
pub fn svg(demos: &[Drawn], world: Option<&World>) -> String {
    let planar = demos.iter().all(|d| {
        let z = d.demo.samples.iter().map(|s| s.position_mm[2]);
        let (lo, hi) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        hi - lo < 10.0
    });
    let views: Vec<(usize, usize, &str)> = if planar {
        vec![(0, 1, "top view (x–y)")]
    } else {
        vec![(0, 1, "top view (x–y)"), (0, 2, "side view (x–z)")]
    };
    let width = MARGIN + views.len() as f64 * (PANEL + MARGIN);
    let force_h = 220.0;
    let height = MARGIN * 2.0 + PANEL + MARGIN + force_h + MARGIN;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let name = world.map_or("demonstrations", |w| w.spec.name.as_str());
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="20" font-size="14">{} — {} demonstration(s)</text>"#,
        escape(name),
        demos.len()
    );
    let pieces: Vec<Vec<Vec3>> = world
        .map(|w| {
            let pose = w.workpiece_pose(&phd_demo::Misalignment::default());
            w.placed_pieces(&pose)
                .into_iter()
                .map(|p| p.vertices)
                .collect()
        })
        .unwrap_or_default();
    for (k, &(a, b, title)) in views.iter().enumerate() {
        let x0 = MARGIN + k as f64 * (PANEL + MARGIN);
        let y0 = MARGIN * 1.5;
        // Bounds from the demonstrations, widened to show nearby pieces.
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for d in demos {
            for s in &d.demo.samples {
                for (i, axis) in [a, b].into_iter().enumerate() {
                    lo[i] = lo[i].min(s.position_mm[axis]);
                    hi[i] = hi[i].max(s.position_mm[axis]);
                }
            }
        }
        if !lo[0].is_finite() {
            lo = [0.0, 0.0];
            hi = [1.0, 1.0];
        }
        let pad = 0.15 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
        for i in 0..2 {
            lo[i] -= pad;
            hi[i] += pad;
        }
        let scale = PANEL / (hi[0] - lo[0]).max(hi[1] - lo[1]);
        // Equal scales on both axes; the shorter extent is centred.
        let pad = [
            (PANEL - (hi[0] - lo[0]) * scale) / 2.0,
            (PANEL - (hi[1] - lo[1]) * scale) / 2.0,
        ];
        let map = |u: f64, v: f64| {
            (
                x0 + pad[0] + (u - lo[0]) * scale,
                y0 + PANEL - pad[1] - (v - lo[1]) * scale,
            )
        };
        let _ = writeln!(
            out,
            r#"<g><rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" fill="none" stroke="black"/><text x="{x0}" y="{}">{title}, mm</text>"#,
            y0 - 6.0
        );
        let _ = writeln!(
            out,
            r#"<clipPath id="clip{k}"><rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}"/></clipPath><g clip-path="url(#clip{k})">"#
        );
        for verts in &pieces {
            let pts: Vec<(f64, f64)> = hull_2d(verts.iter().map(|p| (p[a], p[b])).collect());
            let d: Vec<String> = pts
                .iter()
                .map(|&(u, v)| {
                    let (px, py) = map(u, v);
                    format!("{px:.1},{py:.1}")
                })
                .collect();
            let _ = writeln!(
                out,
                r##"<polygon points="{}" fill="#d8d8d8" fill-opacity="0.6" stroke="#888"/>"##,
                d.join(" ")
            );
        }
        for (i, d) in demos.iter().enumerate() {
            let pts: Vec<String> = d
                .demo
                .samples
                .iter()
                .map(|s| {
                    let (px, py) = map(s.position_mm[a], s.position_mm[b]);
                    format!("{px:.1},{py:.1}")
                })
                .collect();
            let _ = writeln!(
                out,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1"/>"#,
                pts.join(" "),
                colour(i, demos.len())
            );
        }
        let _ = writeln!(out, "</g>");
        let (lx, ly) = (x0, y0 + PANEL + 14.0);
        let _ = writeln!(
            out,
            r#"<text x="{lx}" y="{ly}">{:.0} … {:.0} (horizontal), {:.0} … {:.0} (vertical)</text></g>"#,
            lo[0], hi[0], lo[1], hi[1]
        );
    }
    force_panel(
        &mut out,
        demos,
        MARGIN,
        MARGIN * 2.5 + PANEL + 10.0,
        width - 2.0 * MARGIN,
        force_h,
    );
    out.push_str("</svg>\n");
    out
}

fn force_panel(out: &mut String, demos: &[Drawn], x0: f64, y0: f64, w: f64, h: f64) {
    let series: Vec<Vec<(f64, f64)>> = demos
        .iter()
        .map(|d| {
            let g = d.gravity_m_per_s2;
            d.demo
                .samples
                .iter()
                .map(|s| {
                    let f: f64 = (0..3)
                        .map(|k| (s.force_n[k] + d.tool_mass_kg * g[k]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    (s.t_s, f)
                })
                .collect()
        })
        .collect();
    let t_max = series.iter().flatten().map(|p| p.0).fold(1e-9, f64::max);
    let f_max = series.iter().flatten().map(|p| p.1).fold(1.0, f64::max);
    let _ = writeln!(
        out,
        r#"<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/><text x="{x0}" y="{}">force magnitude (tool weight removed), 0 … {f_max:.1} N, against time 0 … {t_max:.1} s</text>"#,
        y0 - 6.0
    );
    for (i, s) in series.iter().enumerate() {
        let pts: Vec<String> = s
            .iter()
            .map(|&(t, f)| format!("{:.1},{:.1}", x0 + t / t_max * w, y0 + h - f / f_max * h))
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="0.8"/>"#,
            pts.join(" "),
            colour(i, demos.len())
        );
    }
}

fn colour(i: usize, n: usize) -> String {
    format!("hsl({:.0},70%,40%)", 360.0 * i as f64 / n.max(1) as f64)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Outlines of the world's pieces at their nominal pose (no misalignment),
/// projected on the axes `a` and `b` (0 = x, 1 = y, 2 = z): the convex hull
/// of each piece's projected vertices, world frame, mm.
pub fn piece_outlines(world: &World, a: usize, b: usize) -> Vec<Vec<[f64; 2]>> {
    let pose = world.workpiece_pose(&phd_demo::Misalignment::default());
    world
        .placed_pieces(&pose)
        .into_iter()
        .map(|p| {
            hull_2d(p.vertices.iter().map(|v| (v[a], v[b])).collect())
                .into_iter()
                .map(|(u, v)| [u, v])
                .collect()
        })
        .collect()
}

/// Convex hull of projected vertices (monotone chain), counter-clockwise.
fn hull_2d(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_an_inside_point() {
        let h = hull_2d(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
    }

    #[test]
    fn planar_demos_get_one_view_3d_demos_two() {
        let world = crate::worlds::builtin("obstacles2d").expect("world");
        let runs = crate::demonstrate(&world, 2, 3);
        let drawn: Vec<Drawn> = runs
            .iter()
            .map(|(d, t)| Drawn {
                demo: d,
                tool_mass_kg: t.tool_mass_kg,
                gravity_m_per_s2: t.gravity_m_per_s2,
            })
            .collect();
        let text = svg(&drawn, Some(&world));
        assert_eq!(text.matches("top view").count(), 1);
        assert_eq!(text.matches("side view").count(), 0);
        // Three obstacles drawn, two demonstrations in the view and in the force panel.
        assert_eq!(text.matches("<polygon").count(), 3);
        assert_eq!(text.matches("<polyline").count(), 4);
        let w3 = crate::worlds::builtin("obstacles3d").expect("world");
        let runs = crate::demonstrate(&w3, 1, 3);
        let drawn = [Drawn {
            demo: &runs[0].0,
            tool_mass_kg: 0.35,
            gravity_m_per_s2: [0.0, 0.0, -9.81],
        }];
        let text = svg(&drawn, Some(&w3));
        assert_eq!(text.matches("side view").count(), 1);
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }
}
