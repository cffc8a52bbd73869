//! Tests of the whole grid map on synthetic cameras with known truth.

use super::testcam::{Camera, HEIGHT, SPACING, WIDTH};
use super::*;
use crate::rng::Rng;

/// Errors (m) of `mapper` in `mode` at `n` random plane points whose pixels
/// fall inside a cell; also returns how many points were extrapolated.
fn errors(
    mapper: &GridMapper,
    cam: &Camera,
    mode: MapMode,
    n: usize,
    seed: u64,
) -> (Vec<f64>, usize) {
    let mut rng = Rng::seed_from(seed);
    let mut errs = Vec::new();
    let mut outside = 0;
    for _ in 0..n {
        let (d, h) = (rng.uniform_in(-2.2, 3.2), rng.uniform_in(-0.5, 2.5));
        let Some(p) = cam.pixel_of(d, h) else {
            continue;
        };
        if !Camera::in_image(p) {
            continue;
        }
        let local = mapper.map(MapMode::Local, p[0], p[1]).unwrap();
        if local.outside_grid {
            outside += 1;
            continue;
        }
        let g = mapper.map(mode, p[0], p[1]).unwrap();
        assert!(!g.outside_grid);
        errs.push((g.d_m - d).hypot(g.h_m - h));
    }
    (errs, outside)
}

fn max(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(*x))
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn mapper_is_send_and_sync() {
    fn check<T: Send + Sync + Clone + std::fmt::Debug>() {}
    check::<GridMapper>();
}

#[test]
fn exact_for_a_pure_projective_camera() {
    let cam = Camera::new(0.0);
    let dots = cam.dots();
    let m = GridMapper::build(&dots).unwrap();
    let r = m.report();
    assert_eq!(r.dot_count, dots.len());
    assert_eq!(r.skipped_cells, 0);
    approx::assert_relative_eq!(m.spacing_m(), SPACING, epsilon = 1e-12);
    assert!(r.global_max_mm < 1e-6, "{r:?}");
    assert!(r.loo_max_mm < 1e-6, "{r:?}");
    for mode in [MapMode::Local, MapMode::Global] {
        let (e, _) = errors(&m, &cam, mode, 4000, 7);
        assert!(e.len() > 2000, "{}", e.len());
        assert!(max(&e) < 1e-9, "{mode:?}: {}", max(&e));
    }
}

#[test]
fn local_map_beats_the_global_one_under_barrel_distortion() {
    let cam = Camera::new(-0.08);
    let dots = cam.dots();
    let m = GridMapper::build(&dots).unwrap();
    let plain = GridMapper::build_with(&dots, false, None).unwrap();
    let (el, _) = errors(&m, &cam, MapMode::Local, 20_000, 11);
    let (ep, _) = errors(&plain, &cam, MapMode::Local, 20_000, 11);
    let (eg, _) = errors(&m, &cam, MapMode::Global, 20_000, 11);
    let mm = |v: &[f64]| (max(v) * 1e3, rms(v) * 1e3);
    println!(
        "{} dots, {} cells ({} corrected); errors over {} interior points (max, rms) mm: \
         local corrected {:?}, local plain {:?}, global {:?}",
        dots.len(),
        m.report().cell_count,
        m.corrected_cells(),
        el.len(),
        mm(&el),
        mm(&ep),
        mm(&eg)
    );
    println!("report: {:?}", m.report());
    assert!(max(&ep) < 0.5e-3);
    assert!(max(&el) < 0.5e-3);
    assert!(
        max(&eg) > 2e-3,
        "global should be several mm off at the edges"
    );
    assert!(max(&el) * 10.0 < max(&eg));
    assert!(max(&el) < 0.5 * max(&ep), "correction must lower the error");
    assert!(rms(&el) < 0.5 * rms(&ep));
    // Exact at the dots.
    for g in &dots {
        let p = m.map(MapMode::Local, g.u_px, g.v_px).unwrap();
        assert!(!p.outside_grid);
        assert!(
            (p.d_m - g.d_m).hypot(p.h_m - g.h_m) < 1e-9,
            "{g:?} -> {p:?}"
        );
    }
    let r = m.report();
    assert!(r.loo_count > dots.len() / 2);
    assert!(r.loo_rms_mm < r.global_rms_mm, "{r:?}");
    assert!(r.loo_max_mm < r.global_max_mm, "{r:?}");
}

#[test]
fn holes_and_outside_points_are_extrapolated() {
    let cam = Camera::new(-0.08);
    let all = cam.dots();
    // Remove the dot at grid (d, h) = (0.5 + 0.127*3, 1.0 + 0.127*2) and its
    // right-hand neighbour: a hole of 6 cells.
    let gone = |g: &GridDot| {
        ((g.d_m - (0.5 + 3.0 * SPACING)).abs() < 1e-9
            || (g.d_m - (0.5 + 4.0 * SPACING)).abs() < 1e-9)
            && (g.h_m - (1.0 + 2.0 * SPACING)).abs() < 1e-9
    };
    let dots: Vec<GridDot> = all.iter().copied().filter(|g| !gone(g)).collect();
    assert_eq!(dots.len() + 2, all.len());
    let full = GridMapper::build(&all).unwrap();
    let m = GridMapper::build(&dots).unwrap();
    assert_eq!(m.report().cell_count + 6, full.report().cell_count);
    let hole = all.iter().find(|g| gone(g)).unwrap();
    for mode in [MapMode::Local, MapMode::Global] {
        let p = m.map(mode, hole.u_px + 3.0, hole.v_px - 2.0).unwrap();
        assert!(p.outside_grid);
        // A few cells away all is well.
        let q = cam
            .pixel_of(hole.d_m - 2.5 * SPACING, hole.h_m + 0.5 * SPACING)
            .unwrap();
        assert!(!m.map(mode, q[0], q[1]).unwrap().outside_grid);
    }
    for (u, v) in [
        (-300.0, 500.0),
        (WIDTH + 50.0, HEIGHT + 50.0),
        (960.0, -2.0e4),
    ] {
        let p = m.map(MapMode::Local, u, v).unwrap();
        assert!(p.outside_grid, "({u}, {v})");
        let g = m.map(MapMode::Global, u, v).unwrap();
        assert_eq!(p, g);
    }
}

#[test]
fn l_shaped_and_composited_grids_build() {
    let cam = Camera::new(-0.08);
    let all = cam.dots();
    let mid_d = 0.5;
    let mid_h = 1.0;
    let l: Vec<GridDot> = all
        .iter()
        .copied()
        .filter(|g| g.d_m < mid_d + 1e-9 || g.h_m < mid_h + 1e-9)
        .collect();
    let m = GridMapper::build(&l).unwrap();
    let mut rng = Rng::seed_from(5);
    let (mut inside, mut out) = (0, 0);
    for _ in 0..5000 {
        let (d, h) = (rng.uniform_in(-2.0, 3.0), rng.uniform_in(-0.5, 2.5));
        let Some(p) = cam.pixel_of(d, h) else {
            continue;
        };
        if !Camera::in_image(p) {
            continue;
        }
        let r = m.map(MapMode::Local, p[0], p[1]).unwrap();
        // Strictly inside the L (not its outermost ring of cells): mapped.
        let in_l = d < mid_d - 1e-6 || h < mid_h - 1e-6;
        if d > mid_d + 1e-6 && h > mid_h + 1e-6 {
            assert!(r.outside_grid, "({d}, {h}) in the missing quadrant");
            out += 1;
        } else if in_l && d > -1.8 && d < 2.2 && h > 0.0 && h < 2.0 {
            assert!(!r.outside_grid, "({d}, {h}) inside the L");
            assert!((r.d_m - d).hypot(r.h_m - h) < 0.5e-3);
            inside += 1;
        }
    }
    assert!(inside > 1000 && out > 500, "{inside} {out}");

    // Two separate patches (one lattice) composited into one grid.
    let two: Vec<GridDot> = all
        .iter()
        .copied()
        .filter(|g| g.d_m < 0.0 || (g.d_m > 1.0 && g.h_m > 1.2))
        .collect();
    let m2 = GridMapper::build(&two).unwrap();
    assert!(m2.report().cell_count > 50);
    let q = cam.pixel_of(0.5, 1.0).unwrap();
    assert!(m2.map(MapMode::Local, q[0], q[1]).unwrap().outside_grid);
}

#[test]
fn a_non_convex_cell_is_skipped() {
    let cam = Camera::new(-0.08);
    let mut dots = cam.dots();
    let k = dots.len() / 2;
    // Drag one dot half a cell diagonally: its cells fold or turn reflex.
    dots[k].u_px += 40.0;
    dots[k].v_px += 40.0;
    let m = GridMapper::build(&dots).unwrap();
    let r = m.report();
    assert!(r.skipped_cells >= 1, "{r:?}");
    let full = GridMapper::build(&cam.dots()).unwrap().report();
    assert_eq!(r.cell_count + r.skipped_cells, full.cell_count);
}

fn sq(n: usize) -> Vec<GridDot> {
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            GridDot {
                d_m: i * 0.1,
                h_m: j * 0.1,
                u_px: 100.0 + 50.0 * i + 2.0 * j,
                v_px: 500.0 - 50.0 * j + 1.0 * i,
            }
        })
        .collect()
}

#[test]
fn every_error_is_reachable() {
    let good = sq(3);
    assert!(GridMapper::build(&good).is_ok());
    assert_eq!(
        GridMapper::build(&good[..3]).unwrap_err(),
        GridError::TooFewDots { count: 3 }
    );

    let mut nan = good.clone();
    nan[4].v_px = f64::NAN;
    assert_eq!(
        GridMapper::build(&nan).unwrap_err(),
        GridError::NonFinite { index: 4 }
    );

    let mut off = good.clone();
    off[8].d_m += 0.03;
    assert!(matches!(
        GridMapper::build(&off).unwrap_err(),
        GridError::NotALattice { .. }
    ));

    let mut dup = good.clone();
    dup.push(GridDot {
        u_px: 900.0,
        ..good[2]
    });
    assert_eq!(
        GridMapper::build(&dup).unwrap_err(),
        GridError::DuplicateDot {
            d_m: good[2].d_m,
            h_m: good[2].h_m
        }
    );

    // A checkerboard: a lattice, but no four dots around one cell.
    let checker: Vec<GridDot> = sq(4)
        .into_iter()
        .enumerate()
        .filter(|(k, _)| (k % 4 + k / 4) % 2 == 0)
        .map(|(_, g)| g)
        .collect();
    assert_eq!(
        GridMapper::build(&checker).unwrap_err(),
        GridError::NoCells { dots: 8 }
    );

    let mut flat = good.clone();
    for g in &mut flat {
        g.v_px = 300.0 + 0.5 * g.u_px;
    }
    assert!(matches!(
        GridMapper::build(&flat).unwrap_err(),
        GridError::Degenerate { .. }
    ));

    let mut wide = good.clone();
    wide.push(GridDot {
        d_m: 500.0,
        h_m: 500.0,
        u_px: 0.0,
        v_px: 0.0,
    });
    assert!(matches!(
        GridMapper::build(&wide).unwrap_err(),
        GridError::LatticeTooLarge { .. }
    ));

    let cam = Camera::new(-0.08);
    let m = GridMapper::build(&cam.dots()).unwrap();
    assert!(matches!(
        m.map(MapMode::Local, f64::NAN, 3.0),
        Err(GridError::AtInfinity { .. })
    ));
    // A pixel on the global homography's horizon line.
    let h = m.global_homography().matrix();
    let u = 960.0;
    let v = -(h[6] * u + h[8]) / h[7];
    for mode in [MapMode::Local, MapMode::Global] {
        assert!(
            matches!(m.map(mode, u, v), Err(GridError::AtInfinity { .. })),
            "{v}"
        );
    }
    // Messages say what was wrong.
    let msg = GridError::NoCells { dots: 8 }.to_string();
    assert!(msg.contains("do not form a mesh"), "{msg}");
}

#[test]
fn point_location_agrees_with_brute_force() {
    let cam = Camera::new(-0.08);
    let all = cam.dots();
    // An L with a hole, so the walk meets edges, holes and concave corners.
    let dots: Vec<GridDot> = all
        .iter()
        .copied()
        .filter(|g| g.d_m < 0.9 || g.h_m < 1.3)
        .filter(|g| !((g.d_m + 0.5).abs() < 0.2 && (g.h_m - 0.6).abs() < 0.2))
        .collect();
    let mut rng = Rng::seed_from(17);
    for m in [
        GridMapper::build(&all).unwrap(),
        GridMapper::build(&dots).unwrap(),
    ] {
        let mut inside = 0;
        for _ in 0..20_000 {
            let (u, v) = (
                rng.uniform_in(-100.0, WIDTH + 100.0),
                rng.uniform_in(-100.0, HEIGHT + 100.0),
            );
            let p = m.map(MapMode::Local, u, v).unwrap();
            assert_eq!(p.outside_grid, !m.in_any_cell(u, v), "({u}, {v})");
            inside += usize::from(!p.outside_grid);
        }
        assert!(inside > 8000, "{inside}");
    }
}
