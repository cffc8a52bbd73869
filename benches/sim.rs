//! Criterion bench: the study's Test-1 sphere flight through the thesis
//! vortex to ground impact (rk4, dt 0.0035 s), and a small turbulent ensemble.

use criterion::{criterion_group, criterion_main, Criterion};
use debristrack::flight::{Flight, FlightModel};
use debristrack::object::{ObjectKind, ObjectSpec, RotationMode, StartSpec};
use debristrack::sim::{Integrator, RunConfig, SampleMode, TurbulenceSpec};
use debristrack::wind::VortexConfig;
use std::hint::black_box;

fn sim(c: &mut Criterion) {
    let wind = VortexConfig::thesis_vane5().build().expect("vortex");
    let object = ObjectSpec::new(
        ObjectKind::Sphere,
        0.0254,
        None,
        0.19e-3,
        RotationMode::Fixed,
    )
    .expect("object");
    let start = StartSpec::new(&object, 0.305, 0.2795, 0.0).expect("start");
    let rk4 = RunConfig {
        integrator: Integrator::Rk4 { dt: 0.0035 },
        t_max_s: 3.0,
        sample: SampleMode::EveryStep,
        ..RunConfig::default()
    };
    let model = FlightModel {
        run: rk4,
        ..FlightModel::default()
    };
    let flight = Flight::new(object, wind.as_ref(), &model).expect("flight");
    c.bench_function("test1_sphere_rk4_to_impact", |b| {
        b.iter(|| {
            flight.fly(&start, 0, &mut |s| {
                black_box(s);
            })
        })
    });
    let turbulent = FlightModel {
        run: RunConfig {
            sample: SampleMode::Rate(30.0),
            t_max_s: 1.5,
            ..rk4
        },
        turbulence: Some(TurbulenceSpec {
            intensity_inside: 0.2,
            intensity_outside: 0.1,
            time_scale_inside_s: 0.03,
            time_scale_outside_s: 0.06,
        }),
        ..FlightModel::default()
    };
    let tflight = Flight::new(object, wind.as_ref(), &turbulent).expect("flight");
    let times: Vec<f64> = (0..=45).map(|k| f64::from(k) / 30.0).collect();
    let mut group = c.benchmark_group("ensemble");
    group.sample_size(10);
    group.bench_function("test1_turbulent_1000_members", |b| {
        b.iter(|| tflight.run_ensemble(&start, 1000, 7, &times, &debristrack::sim::no_progress))
    });
    group.finish();
}

criterion_group!(benches, sim);
criterion_main!(benches);
