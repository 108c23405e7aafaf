//! The demonstrations over the world, seen from above (x–y) and from the
//! side (x–z), world frame: the pieces at their nominal pose, every
//! demonstration, the obstacle-free region of the planar analysis (thesis
//! §2.2.3) and its buffered interior (§2.2.5), the recomputed path with its
//! buffer drawn as a band of width 2b, and the path of `task.phd` mapped back
//! from the robot base frame.

use super::{Artefacts, FreeMotion};
use phd_compiler::plan::{Motion, PointFrame};
use phd_sim::plot::chart::{Chart, Style};

/// Demonstration colours: evenly spaced hues.
pub fn demo_colour(i: usize, n: usize) -> String {
    format!("hsl({:.0},65%,42%)", 360.0 * i as f64 / n.max(1) as f64)
}

/// The world-frame paths of `task.phd` (its `path`s given in the base frame).
fn script_paths(a: &Artefacts) -> Vec<Vec<[f64; 3]>> {
    let placement = a.placement();
    a.subtasks()
        .iter()
        .filter_map(|s| match &s.motion {
            Motion::Path {
                frame: PointFrame::World,
                points_mm,
                ..
            } => Some(
                points_mm
                    .iter()
                    .map(|p| placement.to_world([p.x, p.y, p.z]))
                    .collect(),
            ),
            _ => None,
        })
        .collect()
}

/// One view on the axes `(u, v)` of the world frame.
pub fn view(a: &Artefacts, fm: &FreeMotion, u: usize, v: usize) -> Chart {
    const AXES: [&str; 3] = ["x", "y", "z"];
    let (name, what) = if v == 1 {
        ("top-view", "top view")
    } else {
        ("side-view", "side view")
    };
    let title = format!(
        "{}: {what} ({}–{}), world frame",
        a.world
            .as_ref()
            .map_or("demonstrations", |w| w.spec.name.as_str()),
        AXES[u],
        AXES[v]
    );
    let mut c = Chart::new(
        name,
        &title,
        &format!("{} (mm)", AXES[u]),
        &format!("{} (mm)", AXES[v]),
    );
    c.equal_aspect = true;
    c.height_px = 460.0;
    if let Some(w) = &a.world {
        for (k, outline) in phd_sim::plot::piece_outlines(w, u, v)
            .into_iter()
            .enumerate()
        {
            let mut style = Style::new("#888").class("piece");
            if k == 0 {
                style = style.legend("workpiece and obstacles (nominal pose)");
            }
            c.polygon(outline, style, "#d0d0d0");
        }
    }
    if v == 1 {
        if let Some(region) = &fm.region {
            c.polygon(
                region.clone(),
                Style::new("#2a8a2a")
                    .class("region")
                    .legend("obstacle-free region"),
                "#bfe8bf",
            );
        }
        if let Some(inner) = &fm.buffered {
            let mut closed = inner.clone();
            if let Some(&first) = inner.first() {
                closed.push(first);
            }
            c.line(
                closed,
                Style::new("#2a8a2a")
                    .dashed("4 3")
                    .class("buffered-region")
                    .legend("region less the buffer"),
            );
        }
    }
    let n = a.demos.len();
    for (i, d) in a.demos.iter().enumerate() {
        let points = d
            .file
            .demonstration
            .samples
            .iter()
            .map(|s| [s.position_mm[u], s.position_mm[v]])
            .collect();
        let mut style = Style::new(demo_colour(i, n))
            .width(0.8)
            .opacity(0.7)
            .class("demo");
        if i == 0 {
            style = style.legend(format!("{n} demonstrations"));
        }
        c.line(points, style);
    }
    if let Some(plan) = &fm.plan {
        let path: Vec<[f64; 2]> = plan.path_mm.iter().map(|p| [p[u], p[v]]).collect();
        c.band(
            path.clone(),
            plan.buffer_mm,
            Style::new("#1f5fd0")
                .class("buffer")
                .legend(format!("buffer ±{} mm", plan.buffer_mm)),
        );
        c.line(
            path.clone(),
            Style::new("#0b2d6b")
                .width(1.6)
                .class("plan-path")
                .legend("planned path (recomputed)"),
        );
        if let (Some(start), Some(end)) = (path.first(), path.last()) {
            c.markers(
                vec![(*start, "start".into()), (*end, "target".into())],
                Style::new("#0b2d6b").class("ends"),
            );
        }
    }
    for (k, p) in script_paths(a).into_iter().enumerate() {
        let mut style = Style::new("#e07000")
            .width(1.4)
            .dashed("6 3")
            .class("script-path");
        if k == 0 {
            style = style.legend("path in task.phd");
        }
        c.line(p.iter().map(|q| [q[u], q[v]]).collect(), style);
    }
    c
}
