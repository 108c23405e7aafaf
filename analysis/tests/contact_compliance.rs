//! The compliance bounds against the thesis's own numbers (§3.6, eq. 3.37,
//! 3.38), the geometry of Fig. 3.18, and hand-edit checks.

use phd_analysis::contact::compliance::intersect;
use phd_analysis::contact::{
    check_stated, derive_bounds, Axis, ComplianceError, ComplianceEvidence, StatedCompliance,
    StatedRange, Violation,
};

/// Fifth contact state of the thesis experiment (§3.6): φ_max 1.5°,
/// b = 10 mm, d_start = 15 mm, d = 189 mm, f_max = 12 N, μ_max = 0.66.
fn fifth_state() -> ComplianceEvidence {
    ComplianceEvidence::OneSurface {
        misalignment_deg: 1.5,
        buffer_mm: 10.0,
        d_start_mm: 15.0,
        d_mm: 189.0,
        f_max_n: 12.0,
        mu: 0.66,
    }
}

#[test]
fn fifth_state_reproduces_eq_3_37_and_3_38() {
    let bounds = derive_bounds(&fifth_state()).expect("non-empty");
    let printed = bounds.rounded_like_thesis();
    let lower = |a: Axis| printed.axis(a).at_least.map(|b| b.stiffness_n_per_mm);
    let upper = |a: Axis| printed.axis(a).at_most.map(|b| b.stiffness_n_per_mm);
    // eq. 3.37: k_xz >= 0.8 N/mm
    assert!((lower(Axis::X).expect("x bound") - 0.8).abs() < 1e-9);
    assert!((lower(Axis::Z).expect("z bound") - 0.8).abs() < 1e-9);
    // eq. 3.38: k_y <= 1.2 N/mm
    assert!((upper(Axis::Y).expect("y bound") - 1.2).abs() < 1e-9);
    assert_eq!(upper(Axis::X), None);
    assert_eq!(lower(Axis::Y), None);
    assert_eq!(bounds.x.at_least.map(|b| b.equation), Some("3.26"));
    assert_eq!(bounds.y.at_most.map(|b| b.equation), Some("3.29"));
    // DESIGN.md's example script: force 6 N along the normal (f_max / 2).
    assert!((bounds.nominal_force_n - 6.0).abs() < 1e-12);
    // The exact values the thesis rounds: 0.823 and 1.213 N/mm.
    let exact_x = bounds.x.at_least.expect("x").stiffness_n_per_mm;
    let exact_y = bounds.y.at_most.expect("y").stiffness_n_per_mm;
    assert!((0.82..0.83).contains(&exact_x), "{exact_x}");
    assert!((1.21..1.22).contains(&exact_y), "{exact_y}");
}

#[test]
fn the_thesis_numbers_fix_the_reading_of_the_equations() {
    // φ in radians and μ included: any other reading misses 0.8 / 1.2.
    let round = |v: f64| (v * 10.0).round() / 10.0;
    let with = |misalignment_deg: f64, mu: f64, d_mm: f64| {
        let e = ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm: 10.0,
            d_start_mm: 15.0,
            d_mm,
            f_max_n: 12.0,
            mu,
        };
        let b = derive_bounds(&e).expect("non-empty");
        (
            round(b.x.at_least.expect("x").stiffness_n_per_mm),
            round(b.y.at_most.expect("y").stiffness_n_per_mm),
        )
    };
    assert_eq!(with(1.5, 0.66, 189.0), (0.8, 1.2));
    // Without friction eq. 3.26 would give 0.0 N/mm.
    assert_eq!(with(1.5, 0.0, 189.0).0, 0.0);
    // d measured from d_start (189 − 15 = 174 mm) would give 1.3 N/mm.
    assert_eq!(with(1.5, 0.66, 189.0 - 15.0).1, 1.3);
}

#[test]
fn two_surface_force_fits_the_circle_of_figure_3_18() {
    let (phi_deg, theta_b_deg, d, f_max) = (1.0, 12.0, 41.0, 12.0);
    let e = ComplianceEvidence::TwoSurfaces {
        misalignment_deg: phi_deg,
        buffer_angle_deg: theta_b_deg,
        d_mm: d,
        f_max_n: f_max,
    };
    let b = derive_bounds(&e).expect("non-empty");
    let k = b.y.at_most.expect("k_yz bound").stiffness_n_per_mm;
    assert_eq!(b.z.at_most.expect("k_z").stiffness_n_per_mm, k);
    assert_eq!(b.x.at_least, None);
    // Fig. 3.18: the circle of radius Δf = k φ d (eq. 3.30) about fⁿ touches
    // the arc f_max and the lines at ±θ_b from the nominal force.
    let delta_f = k * phi_deg.to_radians() * d;
    let f_n = b.nominal_force_n;
    assert!((f_n + delta_f - f_max).abs() < 1e-9, "touches the arc");
    assert!(
        (delta_f / f_n - theta_b_deg.to_radians().sin()).abs() < 1e-12,
        "touches the lines"
    );
}

#[test]
fn conflicting_readings_report_the_inequalities_and_the_gap() {
    // An ambiguous-looking state read both ways: the one-surface reading
    // needs k_z >= 0.823 (eq. 3.26), the two-surface one allows k_z <= 0.3.
    let one = derive_bounds(&fifth_state()).expect("one surface");
    let two = derive_bounds(&ComplianceEvidence::TwoSurfaces {
        misalignment_deg: 1.5,
        buffer_angle_deg: 2.0,
        d_mm: 189.0,
        f_max_n: 12.0,
    })
    .expect("two surfaces");
    let upper_z = two.z.at_most.expect("3.33").stiffness_n_per_mm;
    let lower_z = one.z.at_least.expect("3.26").stiffness_n_per_mm;
    let err = intersect(&one, &two).expect_err("the ranges do not meet");
    match &err {
        ComplianceError::EmptyRange { axis, lower, upper } => {
            assert_eq!(*axis, Axis::Z);
            assert_eq!((lower.equation, upper.equation), ("3.26", "3.33"));
        }
        other => panic!("unexpected {other:?}"),
    }
    // f_max sinθ_b / (φ d (1 + sinθ_b)) by hand: 12·0.0349/(0.0262·189·1.0349)
    let by_hand = 12.0 * 2f64.to_radians().sin()
        / (1.5f64.to_radians() * 189.0 * (1.0 + 2f64.to_radians().sin()));
    assert!((upper_z - by_hand).abs() < 1e-12);
    let gap = err.conflict_n_per_mm().expect("a gap");
    assert!((gap - (lower_z - by_hand)).abs() < 1e-12);
    let text = err.to_string();
    assert!(
        text.contains("eq. 3.26")
            && text.contains("eq. 3.33")
            && text.contains(&format!("{gap:.3}")),
        "{text}"
    );
}

#[test]
fn unusable_evidence_is_named() {
    let e = ComplianceEvidence::OneSurface {
        misalignment_deg: 1.5,
        buffer_mm: 0.0,
        d_start_mm: 15.0,
        d_mm: 189.0,
        f_max_n: 12.0,
        mu: 0.66,
    };
    let err = derive_bounds(&e).expect_err("b = 0 leaves no stiffness");
    assert!(
        matches!(
            err,
            ComplianceError::InvalidEvidence {
                field: "buffer",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("buffer"));
}

#[test]
fn ambiguous_two_stage_stiffness_is_eq_3_36() {
    let e = ComplianceEvidence::Ambiguous {
        phi_x_deg: 2.0,
        phi_y_deg: 1.0,
        phi_z_deg: 0.5,
        d_start_mm: 15.0,
        d_mm: 120.0,
        f_max_n: 12.0,
    };
    let b = derive_bounds(&e).expect("non-empty");
    // eq. 3.36: k_z = φ_x f_max / (φ_y d_start) = 2 · 12 / 15
    let k_z = 2.0 * 12.0 / 15.0;
    assert!((b.z.at_least.expect("lower").stiffness_n_per_mm - k_z).abs() < 1e-12);
    assert!((b.z.at_most.expect("upper").stiffness_n_per_mm - k_z).abs() < 1e-12);
    // φ_z < φ_y: k_y may equal k_z.
    assert!((b.y.at_most.expect("k_y").stiffness_n_per_mm - k_z).abs() < 1e-12);
    assert_eq!(b.first_stage_mm, Some(15.0));
    // A larger rotation about z lowers k_y (§3.5.2.3).
    let b2 = derive_bounds(&ComplianceEvidence::Ambiguous {
        phi_x_deg: 2.0,
        phi_y_deg: 1.0,
        phi_z_deg: 4.0,
        d_start_mm: 15.0,
        d_mm: 120.0,
        f_max_n: 12.0,
    })
    .expect("non-empty");
    assert!(
        (b2.y.at_most.expect("k_y").stiffness_n_per_mm - 2.0 * 12.0 / (4.0 * 15.0)).abs() < 1e-12
    );
}

fn stated(
    x_min: Option<f64>,
    y_max: Option<f64>,
    z_min: Option<f64>,
    force: Option<f64>,
) -> StatedCompliance {
    StatedCompliance {
        x: StatedRange {
            at_least_n_per_mm: x_min,
            at_most_n_per_mm: None,
        },
        y: StatedRange {
            at_least_n_per_mm: None,
            at_most_n_per_mm: y_max,
        },
        z: StatedRange {
            at_least_n_per_mm: z_min,
            at_most_n_per_mm: None,
        },
        nominal_force_n: force,
    }
}

#[test]
fn hand_edits_that_break_the_bounds_are_reported() {
    let tol = 0.05; // half the thesis's print resolution
    let ok = check_stated(
        &fifth_state(),
        &stated(Some(0.8), Some(1.2), Some(0.8), Some(6.0)),
        tol,
    )
    .expect("evidence ok");
    assert!(ok.is_empty(), "the thesis's own block passes: {ok:?}");

    let v = check_stated(
        &fifth_state(),
        &stated(Some(0.8), Some(2.0), Some(0.8), Some(6.0)),
        tol,
    )
    .expect("evidence ok");
    assert!(
        // A stiffer k_y also lets the force leave [0, f_max] (eq. 3.27/3.28):
        // 2.0 · 0.0262 · 189 = 9.9 N either way of 6 N.
        matches!(v.as_slice(), [
            Violation::AboveMaximum { axis: Axis::Y, stated: Some(s), .. },
            Violation::ForceOutOfRange { .. },
        ] if *s == 2.0),
        "{v:?}"
    );
    assert!(v[0].to_string().contains("3.29"));

    let v = check_stated(
        &fifth_state(),
        &stated(Some(0.5), Some(1.2), None, Some(6.0)),
        tol,
    )
    .expect("evidence ok");
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(matches!(
        v[0],
        Violation::BelowMinimum {
            axis: Axis::X,
            stated: Some(_),
            ..
        }
    ));
    assert!(matches!(
        v[1],
        Violation::BelowMinimum {
            axis: Axis::Z,
            stated: None,
            ..
        }
    ));

    // 10 N with k_y up to 1.2 N/mm: 10 + 1.2 · 0.0262 · 189 = 15.9 > 12 N.
    let v = check_stated(
        &fifth_state(),
        &stated(Some(0.8), Some(1.2), Some(0.8), Some(10.0)),
        tol,
    )
    .expect("evidence ok");
    match v.as_slice() {
        [Violation::ForceOutOfRange {
            high_n, equation, ..
        }] => {
            assert!((high_n - (12.0 - 1.2 * 1.5f64.to_radians() * 189.0)).abs() < 1e-9);
            assert_eq!(*equation, "3.27/3.28");
        }
        other => panic!("{other:?}"),
    }
}
