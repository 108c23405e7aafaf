//! Force profiles, one chart per demonstration: the contact force magnitude
//! |f| with the tool's weight removed (as analysis/src/contact/forces.rs
//! does: `f + m g`), and for each subtask that ends on a force, the
//! component along its `until force along` direction during that subtask's
//! contact state, with the threshold as a horizontal line (§5.2, type 1).
//! The truth's contact-state changes are vertical ticks.
//!
//! The script is in the robot base frame, the demonstrations in the world
//! frame: forces are turned into the base frame with the world's placement
//! before they are projected on the script's directions.

use super::{Artefacts, Demo};
use phd_compiler::plan::{Comparison, Subtask, Termination};
use phd_sim::plot::chart::{Chart, Style};

/// Subtask colours (a qualitative palette).
const COLOURS: [&str; 8] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

/// Time after the end of a contact state still drawn with its subtask: the
/// threshold is crossed at the transition, just after the state ends.
const AFTER_STATE_S: f64 = 0.5;

pub fn comparison_symbol(c: Comparison) -> &'static str {
    match c {
        Comparison::Below => "<",
        Comparison::AtMost => "≤",
        Comparison::Above => ">",
        Comparison::AtLeast => "≥",
    }
}

/// The force predicates of a subtask: direction (None: magnitude), symbol
/// and threshold.
fn force_predicates(s: &Subtask) -> Vec<(Option<[f64; 3]>, &'static str, f64)> {
    s.until
        .iter()
        .filter_map(|t| match t {
            Termination::Force {
                direction,
                comparison,
                threshold_n,
                ..
            } => Some((
                direction.map(|d| [d.x, d.y, d.z]),
                comparison_symbol(*comparison),
                *threshold_n,
            )),
            _ => None,
        })
        .collect()
}

/// The time window of subtask `k` in a demonstration (and a little after
/// it): its samples as the analysis segmented them, else its contact
/// state's when the truth labels as many states as the script has
/// subtasks, else the whole demonstration.
fn window(
    d: &Demo,
    segment: Option<std::ops::Range<usize>>,
    k: usize,
    subtasks: usize,
) -> [f64; 2] {
    let samples = &d.file.demonstration.samples;
    let whole = [
        samples.first().map_or(0.0, |s| s.t_s),
        samples.last().map_or(0.0, |s| s.t_s),
    ];
    if let Some(r) = segment {
        let end = samples[r.end - 1].t_s + AFTER_STATE_S;
        return [samples[r.start].t_s, end.min(whole[1])];
    }
    let Some(t) = d
        .truth
        .as_ref()
        .filter(|t| t.labels.len() == samples.len() && t.contact_states.len() == subtasks)
    else {
        return whole;
    };
    let times: Vec<f64> = samples
        .iter()
        .zip(&t.labels)
        .filter(|(_, &l)| l as usize == k)
        .map(|(s, _)| s.t_s)
        .collect();
    match (times.first(), times.last()) {
        (Some(&a), Some(&b)) => [a, (b + AFTER_STATE_S).min(whole[1])],
        _ => whole,
    }
}

/// The chart of demonstration `i`.
pub fn profile(a: &Artefacts, i: usize) -> Chart {
    let d = &a.demos[i];
    let placement = a.placement();
    let gravity = d.gravity;
    let samples = &d.file.demonstration.samples;
    // Contact force in the base frame, the script's frame.
    let force: Vec<(f64, [f64; 3])> = samples
        .iter()
        .map(|s| {
            let f = gravity.contact_force(s.force_n);
            (s.t_s, placement.rotate_to_base([f.x, f.y, f.z]))
        })
        .collect();
    let norm = |f: &[f64; 3]| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    let mut c = Chart::new(
        &format!("forces-{}", d.name()),
        &format!(
            "{}: contact force (tool weight {:.2} kg removed), base frame",
            d.name(),
            gravity.tool_mass_kg
        ),
        "t (s)",
        "force (N)",
    );
    c.width_px = 900.0;
    c.height_px = 300.0;
    c.y_include = vec![0.0];
    c.line(
        force.iter().map(|(t, f)| [*t, norm(f)]).collect(),
        Style::new("#222")
            .width(0.9)
            .class("force-magnitude")
            .legend("|f|"),
    );
    let subtasks = a.subtasks();
    for (k, s) in subtasks.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let segment = a.segment(&s.name, i);
        let span = window(d, segment.clone(), k, subtasks.len());
        if let Some(r) = segment {
            let style = Style::new(colour)
                .width(0.8)
                .dashed("1 2")
                .class("segment-start");
            c.vtick(samples[r.start].t_s, &format!("{}", k + 1), style);
        }
        for (direction, symbol, threshold) in force_predicates(s) {
            let label = match direction {
                Some(dir) => {
                    let along: Vec<[f64; 2]> = force
                        .iter()
                        .filter(|(t, _)| *t >= span[0] && *t <= span[1])
                        .map(|(t, f)| [*t, f[0] * dir[0] + f[1] * dir[1] + f[2] * dir[2]])
                        .collect();
                    c.line(
                        along,
                        Style::new(colour)
                            .width(1.1)
                            .class("force-along")
                            .legend(format!(
                                "{}: f · [{:.2}, {:.2}, {:.2}]",
                                s.name, dir[0], dir[1], dir[2]
                            )),
                    );
                    format!("{} {symbol} {threshold} N", s.name)
                }
                None => format!("{}: |f| {symbol} {threshold} N", s.name),
            };
            c.hline(
                span,
                threshold,
                &label,
                Style::new(colour).dashed("5 3").class("threshold"),
            );
        }
    }
    if let Some(t) = d.truth.as_ref().filter(|t| t.labels.len() == samples.len()) {
        let mut first = true;
        for (i, w) in t.labels.windows(2).enumerate() {
            if w[0] != w[1] {
                let mut style = Style::new("#777").width(0.8).class("contact-change");
                if first {
                    style = style.legend("contact state changes (truth)");
                    first = false;
                }
                c.vtick(samples[i + 1].t_s, &format!("→{}", w[1] + 1), style);
            }
        }
    }
    c
}
