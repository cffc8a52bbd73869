//! Per-call cost, measured by hand: `cargo test --release -- --ignored
//! --nocapture aero::timing`. No timing assertions.

use super::cylinder::*;
use super::*;
use std::hint::black_box;
use std::time::Instant;

const CALLS: usize = 1_000_000;

fn ns_per_call(mut f: impl FnMut(usize) -> f64) -> f64 {
    let mut sink = 0.0;
    for i in 0..CALLS / 10 {
        sink += f(i);
    }
    let t0 = Instant::now();
    for i in 0..CALLS {
        sink += f(i);
    }
    let ns = t0.elapsed().as_nanos() as f64 / CALLS as f64;
    black_box(sink);
    ns
}

#[test]
#[ignore = "timing, run by hand"]
fn per_call_cost() {
    let curve = StandardDragCurve;
    let drag = ns_per_call(|i| {
        let u = black_box([3.0 + (i % 7) as f64, -2.0, 0.5]);
        sphere_drag(u.into(), 0.0254, 1.2, 1.52e-5, &curve)[0]
    });
    let quad = SphereQuadrature::default();
    let p = |x: crate::Vec3| 2.0 * x[0] - x[1] + 0.5 * x[2];
    let pressure = ns_per_call(|i| {
        let c = black_box([0.3 + (i % 5) as f64 * 0.01, 0.1, 0.2]);
        sphere_pressure_force(c.into(), 0.0127, &p, &quad)[0]
    });
    let table = CylinderCoefficients::builtin();
    let att = attitude_from_pitch_yaw(0.3, -0.4);
    let cyl = ns_per_call(|i| {
        let u = black_box([5.0, -3.0 + (i % 11) as f64 * 0.5, 1.2]);
        cylinder_loads(&att, u.into(), 0.0445, 0.1334, 1.2, &table).force_world[0]
    });
    println!("sphere_drag           {drag:8.1} ns/call");
    println!(
        "sphere_pressure_force {pressure:8.1} ns/call ({} points)",
        quad.len()
    );
    println!("cylinder_loads        {cyl:8.1} ns/call");
}
