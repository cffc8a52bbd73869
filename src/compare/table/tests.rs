//! Tests of the comparison table: interpolation, held impact point, finals and sigma agreement.

use super::*;
use approx::assert_relative_eq;

#[test]
fn hermite_is_exact_for_cubics_and_rows_hold_the_impact_point() {
    // x(t) = t^3 - t: Hermite with exact velocities is exact.
    let mut sim = SimulatedPath::default();
    for k in 0..=10 {
        let t = f64::from(k) * 0.1;
        sim.times_s.push(t);
        sim.positions_m
            .push(Vec3::new(1.0 + t * t * t - t, 0.0, 0.5));
        sim.velocities_mps
            .push(Vec3::new(3.0 * t * t - 1.0, 0.0, 0.0));
    }
    sim.landed = true;
    let p = sim.position_at(0.537).unwrap();
    assert_relative_eq!(p[0], 1.0 + 0.537f64.powi(3) - 0.537, epsilon = 1e-12);
    let exp = Experiment {
        source: "e.csv".into(),
        times_s: vec![0.0, 0.5, 1.0, 1.2],
        radial_m: vec![1.1, 1.0, 1.2, 1.3],
        positions_m: None,
        thesis_m: Some(vec![1.1, 1.05, f64::NAN, 1.2]),
        sigma_radial_m: None,
        sigma_xyz_m: None,
    };
    let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
    assert_eq!(c.rows.len(), 4);
    assert_eq!(c.rows_after_landing, 1);
    assert_eq!(c.rows_beyond_simulation, 0);
    assert_eq!(c.rows[2].thesis_m, None);
    assert!(!c.rows[2].simulated_landed && c.rows[3].simulated_landed);
    // After landing the simulation stays at its impact point x(1) = 1.
    assert_relative_eq!(
        c.rows[3].numerical_m,
        (1.0f64 + 0.25).sqrt(),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        c.rows[3].percent,
        percent_difference((1.25f64).sqrt(), 1.3),
        epsilon = 1e-12
    );
    // A simulation cut by its time limit compares nothing after its end.
    sim.landed = false;
    let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
    assert_eq!(
        (c.rows.len(), c.rows_after_landing, c.rows_beyond_simulation),
        (3, 0, 1)
    );
    assert_relative_eq!(c.final_time.numerical, 1.0);
    assert_relative_eq!(c.final_time.experimental, 1.2);
    assert!(!c.final_time.measured);
    // Measured finals replace the figures read off the frames.
    let finals = MeasuredFinals {
        time_s: Some(1.25),
        velocity_mps: Some(2.0),
    };
    let m = compare(&exp, &sim, None, finals).unwrap();
    assert_relative_eq!(m.final_time.experimental, 1.25);
    assert_relative_eq!(m.final_time.percent, 100.0 * (1.0 - 1.25) / 1.25);
    let v = m.final_velocity.unwrap();
    assert!(m.final_time.measured && v.measured);
    assert_relative_eq!(v.experimental, 2.0);
    assert_eq!(m.rows, c.rows);
    let r1 = &c.rows[1];
    assert_relative_eq!(
        r1.percent,
        100.0 * (r1.numerical_m - 1.0) / 1.0,
        epsilon = 1e-12
    );
}

#[test]
fn rows_with_a_sigma_say_whether_the_simulation_is_within_two() {
    // The simulation sits at radial location 1.0 m throughout.
    let mut sim = SimulatedPath::default();
    for k in 0..=10 {
        sim.times_s.push(f64::from(k) * 0.1);
        sim.positions_m.push(Vec3::new(0.6, 0.0, 0.8));
        sim.velocities_mps.push(Vec3::zeros());
    }
    let exp = Experiment {
        source: "e.csv".into(),
        times_s: vec![0.0, 0.1, 0.2, 0.3],
        radial_m: vec![1.01, 1.03, 0.99, 1.2],
        positions_m: None,
        thesis_m: None,
        // 0.01 off with 2 sigma 0.012 (in); 0.03 off with 2 sigma 0.02
        // (out); no sigma; 0.2 off with 2 sigma 0.4 (in).
        sigma_radial_m: Some(vec![0.006, 0.01, f64::NAN, 0.2]),
        sigma_xyz_m: None,
    };
    let c = compare(&exp, &sim, None, MeasuredFinals::default()).unwrap();
    let within: Vec<Option<bool>> = c.rows.iter().map(|r| r.within_sigmas).collect();
    assert_eq!(within, [Some(true), Some(false), None, Some(true)]);
    assert_eq!(c.rows[2].sigma_m, None);
    assert_relative_eq!(c.rows[3].sigma_m.unwrap(), 0.2);
    assert_eq!(
        c.sigma_agreement,
        Some(SigmaAgreement { within: 2, rows: 3 })
    );
    let bare = Experiment {
        sigma_radial_m: None,
        ..exp
    };
    let c = compare(&bare, &sim, None, MeasuredFinals::default()).unwrap();
    assert_eq!(c.sigma_agreement, None);
    assert!(c.rows.iter().all(|r| r.within_sigmas.is_none()));
}
