//! Criterion bench: pixel->grid mapping of both cameras plus triangulation,
//! on a seeded synthetic scene (k1 = -0.08, 1920x1080, f = 1700 px).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use debristrack::gridmap::{GridMapper, MapMode};
use debristrack::synth::score::sample_pixel_pairs;
use debristrack::synth::{generate_scene, SceneSpec};
use debristrack::triangulate::{triangulate, GridHit, Method};
use std::hint::black_box;

fn stereo(c: &mut Criterion) {
    let spec = SceneSpec::default();
    let scene = generate_scene(&spec).expect("scene");
    let g1 = GridMapper::build(&scene.grids[0]).expect("grid 1");
    let g2 = GridMapper::build(&scene.grids[1]).expect("grid 2");
    let pairs = sample_pixel_pairs(&scene.cameras, &spec.rig, 10_000, 5);
    let mut group = c.benchmark_group("stereo");
    group.throughput(Throughput::Elements(pairs.len() as u64));
    for method in [Method::Midpoint, Method::Thesis] {
        group.bench_function(format!("map+triangulate/{}", method.name()), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for (p1, p2) in &pairs {
                    let a = g1.map(MapMode::Local, p1[0], p1[1]).expect("map");
                    let b2 = g2.map(MapMode::Local, p2[0], p2[1]).expect("map");
                    let t = triangulate(
                        &spec.rig,
                        method,
                        GridHit {
                            d_m: a.d_m,
                            h_m: a.h_m,
                        },
                        GridHit {
                            d_m: b2.d_m,
                            h_m: b2.h_m,
                        },
                    )
                    .expect("triangulate");
                    acc += t.point_rig_m[0];
                }
                black_box(acc)
            })
        });
    }
    group.bench_function("map/local", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for (p1, _) in &pairs {
                acc += g1.map(MapMode::Local, p1[0], p1[1]).expect("map").d_m;
            }
            black_box(acc)
        })
    });
    group.finish();
}

criterion_group!(benches, stereo);
criterion_main!(benches);
