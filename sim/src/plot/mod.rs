//! An SVG picture of demonstrations over their world (`phd plot`): a top
//! view (x–y) for planar demonstrations, top and side (x–z) views otherwise,
//! and the force magnitude against time, each a [`chart`] with unit-labelled
//! axes. Hand-written SVG, no dependencies; the caller reads and writes the
//! files. [`chart`] is also what `phd report` draws with.

mod axes;
pub mod chart;

use crate::world::World;
use chart::{escape, Chart, Style};
use phd_demo::Demonstration;

/// One demonstration to draw, with the tool mass whose weight is removed
/// from the force (0 if unknown).
#[derive(Debug, Clone, Copy)]
pub struct Drawn<'a> {
    pub demo: &'a Demonstration,
    pub tool_mass_kg: f64,
    pub gravity_m_per_s2: [f64; 3],
}

const PANEL: f64 = 480.0;
const FORCE_HEIGHT: f64 = 260.0;
const TITLE: f64 = 28.0;

fn colour(i: usize, n: usize) -> String {
    format!("hsl({:.0},65%,42%)", 360.0 * i as f64 / n.max(1) as f64)
}

/// One view of the demonstrations on the world axes `(a, b)`.
fn view(demos: &[Drawn], world: Option<&World>, (a, b): (usize, usize), title: &str) -> Chart {
    const AXES: [&str; 3] = ["x", "y", "z"];
    let name = if b == 1 { "top-view" } else { "side-view" };
    let mut c = Chart::new(
        name,
        title,
        &format!("{} (mm)", AXES[a]),
        &format!("{} (mm)", AXES[b]),
    );
    c.equal_aspect = true;
    c.width_px = PANEL;
    c.height_px = PANEL;
    if let Some(w) = world {
        for outline in piece_outlines(w, a, b) {
            c.polygon(outline, Style::new("#888").class("piece"), "#d8d8d8");
        }
    }
    for (i, d) in demos.iter().enumerate() {
        let points = d
            .demo
            .samples
            .iter()
            .map(|s| [s.position_mm[a], s.position_mm[b]])
            .collect();
        c.line(points, Style::new(colour(i, demos.len())).class("demo"));
    }
    c
}

/// The force magnitude with the tool's weight removed (`f + m g`).
fn forces(demos: &[Drawn], width: f64) -> Chart {
    let mut c = Chart::new(
        "forces",
        "force magnitude (tool weight removed)",
        "t (s)",
        "|f| (N)",
    );
    c.width_px = width;
    c.height_px = FORCE_HEIGHT;
    c.y_include = vec![0.0];
    for (i, d) in demos.iter().enumerate() {
        let g = d.gravity_m_per_s2;
        let points = d
            .demo
            .samples
            .iter()
            .map(|s| {
                let f: f64 = (0..3)
                    .map(|k| (s.force_n[k] + d.tool_mass_kg * g[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                [s.t_s, f]
            })
            .collect();
        c.line(
            points,
            Style::new(colour(i, demos.len())).width(0.8).class("force"),
        );
    }
    c
}

/// Places a chart's `<svg>` at `(x, y)` inside the picture.
fn nested(chart: &Chart, x: f64, y: f64) -> String {
    chart
        .svg()
        .replacen("<svg ", &format!(r#"<svg x="{x}" y="{y}" "#), 1)
}

/// The SVG text.
pub fn svg(demos: &[Drawn], world: Option<&World>) -> String {
    let planar = demos.iter().all(|d| {
        let z = d.demo.samples.iter().map(|s| s.position_mm[2]);
        let (lo, hi) = z.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        hi - lo < 10.0
    });
    let mut views = vec![view(demos, world, (0, 1), "top view (x–y)")];
    if !planar {
        views.push(view(demos, world, (0, 2), "side view (x–z)"));
    }
    let width = PANEL * views.len() as f64;
    let height = TITLE + PANEL + FORCE_HEIGHT;
    let name = world.map_or("demonstrations", |w| w.spec.name.as_str());
    let mut out = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">
<rect width="100%" height="100%" fill="white"/>
<text x="12" y="19" font-size="14">{} — {} demonstration(s)</text>
"#,
        escape(name),
        demos.len()
    );
    for (k, v) in views.iter().enumerate() {
        out.push_str(&nested(v, k as f64 * PANEL, TITLE));
    }
    out.push_str(&nested(&forces(demos, width), 0.0, TITLE + PANEL));
    out.push_str("</svg>\n");
    out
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
