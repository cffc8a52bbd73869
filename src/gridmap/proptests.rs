//! Property tests: arbitrary dot sets never make the grid map panic.

use super::testcam::Camera;
use super::*;
use proptest::prelude::*;

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-6i32..6).prop_map(|k| k as f64 * 0.127),
        1 => proptest::num::f64::ANY,
        1 => -1e3..1e3f64,
        1 => Just(0.0),
    ]
}

fn pixel() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -100.0..2000.0f64,
        1 => proptest::num::f64::ANY,
        1 => Just(0.0),
    ]
}

fn check_mapper(m: &GridMapper, probes: &[(f64, f64)]) {
    for &(u, v) in probes {
        for mode in [MapMode::Local, MapMode::Global] {
            match m.map(mode, u, v) {
                Ok(p) => assert!(p.d_m.is_finite() && p.h_m.is_finite()),
                Err(e) => assert!(matches!(e, GridError::AtInfinity { .. }), "{e}"),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn garbage_never_panics(
        dots in proptest::collection::vec((coord(), coord(), pixel(), pixel()), 0..40),
        probes in proptest::collection::vec((pixel(), pixel()), 0..20),
    ) {
        let dots: Vec<GridDot> = dots
            .into_iter()
            .map(|(d_m, h_m, u_px, v_px)| GridDot { d_m, h_m, u_px, v_px })
            .collect();
        if let Ok(m) = GridMapper::build(&dots) {
            check_mapper(&m, &probes);
            let _ = m.report().to_owned();
        }
    }

    #[test]
    fn random_masks_and_noise_never_panic(
        mask in proptest::collection::vec(proptest::bool::weighted(0.8), 64),
        noise in proptest::collection::vec(-1.0..1.0f64, 128),
        scale in prop_oneof![Just(0.0), Just(2.0), Just(60.0)],
        k1 in -0.3..0.1f64,
        probes in proptest::collection::vec((pixel(), pixel()), 0..20),
    ) {
        let cam = Camera::new(k1);
        let mut dots = Vec::new();
        for k in 0..64 {
            if !mask[k] {
                continue;
            }
            let (i, j) = ((k % 8) as f64, (k / 8) as f64);
            let (d, h) = (i * 0.3 - 1.0, j * 0.3 - 1.0);
            if let Some(p) = cam.pixel_of(d + 0.5, h + 1.0) {
                dots.push(GridDot {
                    d_m: d + 0.5,
                    h_m: h + 1.0,
                    u_px: p[0] + scale * noise[2 * k],
                    v_px: p[1] + scale * noise[2 * k + 1],
                });
            }
        }
        if let Ok(m) = GridMapper::build(&dots) {
            check_mapper(&m, &probes);
            if scale == 0.0 {
                for g in &dots {
                    let p = m.map(MapMode::Local, g.u_px, g.v_px).unwrap();
                    if !p.outside_grid {
                        prop_assert!((p.d_m - g.d_m).hypot(p.h_m - g.h_m) < 1e-6);
                    }
                }
            }
        }
    }
}
