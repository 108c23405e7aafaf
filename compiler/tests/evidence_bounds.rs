//! The compliance formulas of thesis §3.5.2 (the one implementation, in
//! `phd_compiler::check::evidence`) against the thesis's own numbers and
//! against the equations evaluated by hand.

use phd_compiler::check::evidence::{derive_bounds, AxisRange, Bound, ComplianceEvidence};

/// The thesis's fifth contact state (§3.6): φ = 1.5°, b = 10 mm,
/// d_start = 15 mm, d = 189 mm, f_max = 12 N, μ = 0.66 give
/// k_xz ≥ 0.8 N/mm (eq. 3.37) and k_y ≤ 1.2 N/mm (eq. 3.38) as the thesis
/// rounds them, from the exact 0.823 and 1.213.
#[test]
fn reproduces_the_thesis_fifth_state() {
    let b = derive_bounds(&ComplianceEvidence::OneSurface {
        misalignment_deg: 1.5,
        buffer_mm: 10.0,
        d_start_mm: 15.0,
        d_mm: 189.0,
        f_max_n: 12.0,
        mu: 0.66,
    })
    .expect("non-empty");
    let k_xz = b.x.at_least.map(|b| b.stiffness_n_per_mm);
    let k_y = b.y.at_most.map(|b| b.stiffness_n_per_mm);
    assert_eq!(k_xz, b.z.at_least.map(|b| b.stiffness_n_per_mm));
    let (k_xz, k_y) = (k_xz.unwrap_or(f64::NAN), k_y.unwrap_or(f64::NAN));
    assert!((0.82..0.83).contains(&k_xz), "{k_xz}");
    assert!((1.21..1.22).contains(&k_y), "{k_y}");
    let printed = b.rounded_like_thesis();
    let near =
        |v: Option<Bound>, want: f64| v.is_some_and(|b| (b.stiffness_n_per_mm - want).abs() < 1e-9);
    assert!(near(printed.x.at_least, 0.8) && near(printed.z.at_least, 0.8));
    assert!(near(printed.y.at_most, 1.2));
    assert_eq!(b.nominal_force_n, 6.0); // f_max / 2
}

/// eq. 3.32/3.33 by hand: θ_b = 30°, so sin θ_b = 1/2; φ = 2°, d = 50 mm,
/// f_max = 12 N ⇒ fⁿ = 12 / 1.5 = 8 N, k_yz ≤ 12 · 0.5 / (φ · 50 · 1.5).
#[test]
fn two_constraints_by_hand() {
    let b = derive_bounds(&ComplianceEvidence::TwoSurfaces {
        misalignment_deg: 2.0,
        buffer_angle_deg: 30.0,
        d_mm: 50.0,
        f_max_n: 12.0,
    })
    .expect("non-empty");
    let want = 6.0 / (2f64.to_radians() * 75.0);
    let k = b.y.at_most.map_or(f64::NAN, |b| b.stiffness_n_per_mm);
    assert!((k - want).abs() < 1e-9 * want, "{k} vs {want}");
    assert!((b.nominal_force_n - 8.0).abs() < 1e-12);
    assert_eq!(b.x, AxisRange::default());
}

/// eq. 3.34–3.36 by hand: φ_x = 1°, φ_y = 2°, φ_z = 4°, d_start = 15 mm,
/// f_max = 12 N ⇒ k_z = φ_x f_max / (φ_y d_start) = 0.4 N/mm exactly and
/// k_y ≤ φ_x f_max / (φ_z d_start) = 0.2 N/mm.
#[test]
fn ambiguous_two_stage_by_hand() {
    let b = derive_bounds(&ComplianceEvidence::Ambiguous {
        phi_x_deg: 1.0,
        phi_y_deg: 2.0,
        phi_z_deg: 4.0,
        d_start_mm: 15.0,
        d_mm: 50.0,
        f_max_n: 12.0,
    })
    .expect("non-empty");
    let z = |r: Option<Bound>| r.map_or(f64::NAN, |b| b.stiffness_n_per_mm);
    assert!((z(b.z.at_least) - 0.4).abs() < 1e-12);
    assert!((z(b.z.at_most) - 0.4).abs() < 1e-12);
    assert!((z(b.y.at_most) - 0.2).abs() < 1e-12);
    assert_eq!(b.first_stage_mm, Some(15.0));
}
