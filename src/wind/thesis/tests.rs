//! Tests of [`super`]: the study's equations at and between the stations,
//! continuity, pressure, parameters and edge cases.

use super::*;
use crate::wind::checks::{
    assert_cyclostrophic, assert_gradient_matches_difference, worst_divergence, Sampling,
};
use crate::wind::to_cylindrical;
use approx::assert_relative_eq;

fn vane5() -> ThesisVortex {
    ThesisVortex::new(0.40, 9.7, &TABLE_3_1, 1.2).unwrap()
}

#[test]
fn flat_end_is_where_the_power_law_meets_one() {
    assert_relative_eq!(
        FLAT_END_OVER_RC,
        1.2f64.powf(1.0 / 0.9),
        max_relative = 1e-15
    );
    assert_relative_eq!(1.2 * FLAT_END_OVER_RC.powf(-0.9), 1.0, max_relative = 1e-15);
    // The printed 1.224 would leave a 0.04 % step.
    assert_relative_eq!(
        1.2 * FLAT_END_PRINTED_OVER_RC.powf(-0.9),
        1.000_41,
        epsilon = 1e-5
    );
}

#[test]
fn tangential_follows_eq_3_1_to_3_3() {
    let w = vane5();
    let vt = |r: f64| w.cylindrical(r, 0.2)[1];
    assert_relative_eq!(vt(0.0), 0.0);
    assert_relative_eq!(vt(0.2), 0.5 * 9.7, max_relative = 1e-14);
    assert_relative_eq!(vt(0.4), 9.7, max_relative = 1e-14);
    assert_relative_eq!(vt(0.45), 9.7, max_relative = 1e-14);
    assert_relative_eq!(vt(0.8), 1.2 * 2f64.powf(-0.9) * 9.7, max_relative = 1e-14);
    assert_relative_eq!(vt(2.0), 1.2 * 5f64.powf(-0.9) * 9.7, max_relative = 1e-14);
    // Same at every height.
    assert_relative_eq!(w.cylindrical(0.8, 1.5)[1], vt(0.8));
}

#[test]
fn radial_matches_eq_3_4_at_the_stations() {
    let w = vane5();
    for st in TABLE_3_1 {
        let r = st.r_over_rc * 0.4;
        for z in [0.01, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5] {
            let want = st.profile(z / 0.4) * 9.7 * v_theta_shape(st.r_over_rc);
            let got = w.cylindrical(r, z)[0];
            assert!(
                (got - want).abs() < 2e-10 * 9.7,
                "r/rc {} z {z}: {got} vs {want}",
                st.r_over_rc
            );
        }
    }
    // Past the last station: Eq. 3.4 with its constants and Vmax(r) = Vtheta(r).
    let st = TABLE_3_1[3];
    let want = st.profile(0.3 / 0.4) * 9.7 * v_theta_shape(6.0);
    assert!((w.cylindrical(2.4, 0.3)[0] - want).abs() < 1e-9 * 9.7);
}

#[test]
fn radial_and_vertical_are_continuous_and_vanish_on_the_axis() {
    let w = vane5();
    let eps = 1e-9;
    for z in [0.02, 0.1, 0.3, 1.0] {
        assert_eq!(w.cylindrical(0.0, z)[0], 0.0);
        assert!(w.cylindrical(1e-7, z)[0].abs() < 1e-5);
        for xb in [1.0, FLAT_END_OVER_RC, 2.0, 3.0, 4.0] {
            let r = xb * 0.4;
            let a = w.cylindrical(r - eps, z);
            let b = w.cylindrical(r + eps, z);
            for c in 0..3 {
                assert!(
                    (a[c] - b[c]).abs() < 1e-6,
                    "component {c} jumps at r/rc = {xb}, z = {z}: {a:?} {b:?}"
                );
            }
        }
    }
}

#[test]
fn vertical_is_zero_on_the_floor_and_below() {
    let w = vane5();
    for r in [0.0, 0.1, 0.4, 0.9, 1.7, 3.0] {
        assert_eq!(w.cylindrical(r, 0.0)[2], 0.0);
        assert_eq!(w.cylindrical(r, -0.5), w.cylindrical(r, 0.0));
    }
}

/// Largest continuity residual over random points, in units of Vmax/rc.
fn worst_residual(w: &ThesisVortex, seed: u64) -> f64 {
    let s = Sampling {
        seed,
        count: 400,
        r_min_m: 0.005,
        r_span_m: 2.5,
        z_min_m: 0.005,
        z_span_m: 1.5,
    };
    // Vtheta kinks: the Cartesian stencil straddles them.
    let kink = |r: f64| {
        [1.0, FLAT_END_OVER_RC]
            .iter()
            .any(|k| (r / 0.4 - k).abs() < 1e-3)
    };
    worst_divergence(w, &s, &kink) / (9.7 / 0.4)
}

#[test]
fn continuity_holds_and_improves_with_the_table() {
    let coarse = ThesisVortex::with_table_cells(0.40, 9.7, &TABLE_3_1, 1.2, 32).unwrap();
    let fine = vane5();
    let (ec, ef) = (worst_residual(&coarse, 7), worst_residual(&fine, 7));
    assert!(ef < 1e-5, "fine residual {ef}");
    assert!(ef < ec / 100.0, "coarse {ec} fine {ef}");
}

#[test]
fn cyclostrophic_pressure_balances_the_swirl() {
    let w = vane5();
    let radii = [0.05, 0.3, 0.45, 0.7, 1.2, 2.5];
    assert_cyclostrophic(&w, 1.2, &radii, &[0.3], 0.7, 1e-5 * 1.2 * 9.7 * 9.7 / 0.4);
    assert!(w.pressure(Vec3::new(50.0, 0.0, 0.0), 0.0).abs() < 0.1);
    let p0 = -1.2 * 9.7 * 9.7 * (0.5 + FLAT_END_OVER_RC.ln() + 1.0 / 1.8);
    assert_relative_eq!(
        w.pressure(Vec3::new(0.0, 0.0, 0.7), 0.0),
        p0,
        max_relative = 1e-12
    );
}

#[test]
fn analytic_gradient_matches_the_difference_default() {
    let points = [[0.1, 0.2, 0.3], [0.5, -0.1, 0.0], [-1.0, 1.3, 2.0]];
    assert_gradient_matches_difference(&vane5(), &points, 1e-5);
}

#[test]
fn height_integral_of_a_linear_profile_is_exact() {
    // n = 1: int_0^inf zeta erfc(c zeta) d zeta = 1 / (4 c^2).
    let st = [RadialStation {
        r_over_rc: 2.0,
        c1: 1.0,
        c2: 3.74,
        n: 1.0,
    }];
    let w = ThesisVortex::new(1.0, 1.0, &st, 1.2).unwrap();
    let top = w.tables.zeta_max();
    let (mut m, mut g) = ([0.0; MAX_STATIONS], [0.0; MAX_STATIONS]);
    w.tables.eval(top, 0, 0, &w.weights, &mut m, &mut g);
    let wgt = 2.0 * v_theta_shape(2.0);
    assert_relative_eq!(g[0], wgt / (4.0 * 3.74 * 3.74), max_relative = 1e-12);
}

#[test]
fn vz_is_sensible_for_vane_5() {
    // Outflow at rc near the floor feeds a downdraft in the core; the
    // inflow at 2-4 rc rises.
    let w = vane5();
    let at = |r: f64, z: f64| {
        to_cylindrical(Vec3::new(r, 0.0, z), w.velocity(Vec3::new(r, 0.0, z), 0.0))
    };
    assert!(at(0.4, 0.2)[0] > 0.0);
    assert!(at(0.8, 0.05)[0] < 0.0);
    // Inside the core Vr = (r/rc) Vr(rc), so the downdraft is uniform there.
    assert_relative_eq!(
        at(0.1, 0.3)[0],
        0.25 * at(0.4, 0.3)[0],
        max_relative = 1e-12
    );
    assert_relative_eq!(at(0.0, 0.6)[2], at(0.3, 0.6)[2], max_relative = 1e-12);
    assert!(at(0.0, 0.6)[2] < 0.0);
    for r in [0.0, 0.2, 0.4, 0.8, 1.2, 1.6, 2.4] {
        for z in [0.1, 0.5, 1.5] {
            let v = at(r, z);
            assert!(
                v.iter().all(|c| c.is_finite() && c.abs() < 3.0 * 9.7),
                "{r} {z}: {v:?}"
            );
        }
    }
}

#[test]
fn bad_parameters_are_rejected() {
    assert!(ThesisVortex::new(0.0, 9.7, &TABLE_3_1, 1.2).is_err());
    assert!(ThesisVortex::new(0.4, f64::NAN, &TABLE_3_1, 1.2).is_err());
    let mut st = TABLE_3_1;
    st[2].r_over_rc = 1.5;
    let e = ThesisVortex::new(0.4, 9.7, &st, 1.2).unwrap_err();
    assert_eq!(e.key, "radial.r_over_rc[2]");
    let mut st = TABLE_3_1;
    st[1].c2 = 0.0;
    assert_eq!(
        ThesisVortex::new(0.4, 9.7, &st, 1.2).unwrap_err().key,
        "radial.c2[1]"
    );
    assert!(ThesisVortex::new(0.4, 9.7, &[], 1.2).is_err());
}

#[test]
fn non_finite_points_do_not_panic() {
    let w = vane5();
    for p in [
        [f64::NAN, 0.0, 0.1],
        [0.1, 0.1, f64::INFINITY],
        [f64::INFINITY, 0.0, 0.0],
    ] {
        let p = Vec3::from(p);
        let _ = w.velocity(p, 0.0);
        let _ = w.pressure(p, 0.0);
        let _ = w.pressure_gradient(p, 0.0);
    }
}

#[test]
fn other_station_sets_work() {
    let one = [RadialStation {
        r_over_rc: 1.5,
        c1: -1.0,
        c2: 1.0,
        n: 0.5,
    }];
    let two = [
        RadialStation {
            r_over_rc: 0.5,
            c1: 2.0,
            c2: 2.0,
            n: 0.0,
        },
        RadialStation {
            r_over_rc: 3.0,
            c1: -1.0,
            c2: 0.5,
            n: 0.3,
        },
    ];
    for st in [&one[..], &two[..]] {
        let w = ThesisVortex::with_table_cells(0.3, 5.0, st, 1.2, 64).unwrap();
        for x in [0.0, 0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0] {
            for z in [0.0, 0.01, 0.3, 2.0, 100.0] {
                let c = w.cylindrical(x * 0.3, z);
                assert!(c.iter().all(|v| v.is_finite()), "{x} {z}: {c:?}");
            }
            let a = w.cylindrical(x * 0.3 - 1e-9, 0.2)[0];
            let b = w.cylindrical(x * 0.3 + 1e-9, 0.2)[0];
            assert!((a - b).abs() < 1e-6);
        }
        assert_eq!(w.cylindrical(0.0, 0.2)[0], 0.0);
    }
    // The Debug form stays short (no table dump).
    assert!(format!("{:?}", vane5()).len() < 2000);
}
