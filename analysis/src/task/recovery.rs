//! The default `on failure` of a contact subtask: back off the contact
//! along its normal, far enough to clear it wherever the misaligned
//! workpiece put it, at the subtask's own (demonstrated, supervised) speed.

use phd_compiler::syntax::ast::{
    Direction, EvidenceEntry, EvidenceValue, Item, Quantity, Recovery, RecoveryItem, Retract,
    RetractTarget, SubtaskItem,
};
use phd_compiler::syntax::build::{block, commented, ident, item, quantity, BuildError, Measure};
use phd_compiler::units::Unit;
use phd_compiler::Span;

/// The shortest retract written, mm: a sensor's noise and the compliance's
/// settling are about a millimetre.
const MIN_RETRACT_MM: f64 = 2.0;

fn value(evidence: &[EvidenceEntry], key: &str) -> Option<f64> {
    evidence.iter().find_map(|e| match &e.value {
        EvidenceValue::Scalar(Quantity { value, unit, .. }) if e.key.name == key => Some(
            unit.as_ref()
                .and_then(|u| Unit::parse(&u.text))
                .map_or(*value, |u| u.to_base(*value)),
        ),
        _ => None,
    })
}

/// `on failure { retract D mm along -normal at V mm/s }` with
/// D = b + φ·d rounded up to a millimetre: the buffer b the robot may stand
/// off the demonstrated path, plus the depth by which a surface tilted by
/// the demonstrated misalignment φ (rad) is nearer or farther over the
/// state's length d (the lateral error of eq. 3.26/3.29). `buffer_mm` is
/// the analysis' buffer when the evidence has none. Also D, mm (the
/// workspace's margin covers it).
pub(super) fn default_recovery(
    evidence: &[EvidenceEntry],
    buffer_mm: f64,
    speed_mm_s: f64,
) -> Result<(Item<SubtaskItem>, f64), BuildError> {
    let b = value(evidence, "buffer").unwrap_or(buffer_mm).max(0.0);
    let phi_rad = value(evidence, "misalignment").unwrap_or(0.0).abs();
    let d = value(evidence, "d").unwrap_or(0.0).max(0.0);
    let depth_mm = phi_rad * d;
    let distance_mm = (b + depth_mm).ceil().max(MIN_RETRACT_MM);
    let retract = Retract {
        target: RetractTarget::Along {
            distance: quantity(distance_mm, Measure::Length)?,
            reversed: true,
            direction: Direction::Named(ident("normal")),
        },
        speed: quantity(speed_mm_s, Measure::Speed)?,
        span: Span::DETACHED,
    };
    let why = format!(
        "On failure (a supervise limit, no termination in time, a stale state, lost contact):\n\
         off the contact along its normal by the buffer {b:.1} mm plus the misalignment's\n\
         depth error {:.1} deg x {d:.0} mm = {depth_mm:.1} mm, at the subtask's speed.",
        phi_rad.to_degrees()
    );
    let body = block(vec![item(RecoveryItem::Retract(retract))]);
    let recovery = commented(
        SubtaskItem::Recovery(Recovery {
            body,
            span: Span::DETACHED,
        }),
        &why,
    );
    Ok((recovery, distance_mm))
}
