//! Benchmarks: `cargo bench --bench sim`. Wall time per simulated second is what
//! studies pay; see README "Speed".

use std::hint::black_box;
use std::path::Path;

use ahcsim::Scene;
use ahcsim::env::sea::{IrregularSea, Spectrum};
use ahcsim::env::vessel::ShipMotion;
use ahcsim::input::LineSolver;
use criterion::{Criterion, criterion_group, criterion_main};

fn sea_synthesis(c: &mut Criterion) {
    let spec = Spectrum::PiersonMoskowitz { hs_m: 1.7, g: 9.81 };
    c.bench_function("sea/synthesize 512 components", |b| {
        b.iter(|| IrregularSea::synthesize(black_box(&spec), 0.2, 4.0, 512, 7, true))
    });
    let sea = IrregularSea::synthesize(&spec, 0.2, 4.0, 512, 7, true);
    c.bench_function("sea/elevation, 512 components, one instant", |b| {
        b.iter(|| sea.elevation(black_box(123.4)))
    });
}

fn rigid_model(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scene = Scene::load(&root.join("scenes/examples/ss4-jonswap-rao-rigid.toml")).unwrap();
    scene.simulation.duration_s = 10.0;
    let motion = ShipMotion::from_scene(&scene).unwrap();
    c.bench_function(
        "rigid/10 s simulated, RAO ship, 512 components, dt 0.01",
        |b| b.iter(|| ahcsim::model::run::run(black_box(&scene), &motion)),
    );
}

fn flexible_model(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut group = c.benchmark_group("flexible");
    group.sample_size(10);
    for (name, rel) in [
        (
            "bare 1000 m line, 50 segments, 1 s simulated",
            "scenes/bare/line-1000m-still.toml",
        ),
        (
            "paper 55 kN / 1000 m / level 3, AHC ideal, 1 s simulated",
            "scenes/paper/table5-level3-55kN-1000m-ahc-on.toml",
        ),
        (
            "55 kN / 1000 m / sea state 3, AHC ideal, sheave contact, 1 s simulated",
            "scenes/contact/ss3-55kN-ahc-contact.toml",
        ),
        (
            "55 kN / 1000 m / sea state 3, AHC ideal, sheave and drum contact, 1 s simulated",
            "scenes/contact/ss3-55kN-ahc-drum-contact.toml",
        ),
    ] {
        let mut scene = Scene::load(&root.join(rel)).unwrap();
        scene.simulation.duration_s = 1.0;
        let motion = ShipMotion::from_scene(&scene).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| ahcsim::model::run::run(black_box(&scene), &motion))
        });
    }
    // The contact scene with rapier's joints and contacts (the earlier model).
    let mut scene = Scene::load(&root.join("scenes/contact/ss3-55kN-ahc-contact.toml")).unwrap();
    scene.simulation.duration_s = 1.0;
    scene.simulation.line_solver = LineSolver::Rapier;
    let motion = ShipMotion::from_scene(&scene).unwrap();
    group.bench_function(
        "55 kN / 1000 m / sea state 3, AHC ideal, sheave contact, rapier joints and contacts, 1 s simulated",
        |b| b.iter(|| ahcsim::model::run::run(black_box(&scene), &motion)),
    );
    // The same line with the direct solve at its taut-line step (docs/convergence.md).
    let mut scene = Scene::load(&root.join("scenes/bare/line-1000m-still.toml")).unwrap();
    scene.simulation.duration_s = 1.0;
    scene.simulation.line_solver = LineSolver::Direct;
    scene.simulation.dt_s = 0.02;
    scene.simulation.output_interval_s = 0.02;
    scene.simulation.substeps = 1;
    let motion = ShipMotion::calm();
    group.bench_function(
        "bare 1000 m line, 50 segments, direct solver, dt 20 ms, 1 s simulated",
        |b| b.iter(|| ahcsim::model::run::run(black_box(&scene), &motion)),
    );
    group.finish();
}

/// Cost against segment count: the bare 1000 m line held still, 0.1 s simulated
/// (50 steps) at dt 2 ms, with the cheapest substeps × PGS iterations found to hold
/// the static tension within 2 % over 0.5 s (measured, README): 8 × 1 for 50 and 200
/// segments, 16 × 4 for 1000, 16 × 16 for 2000 (at 8 × 1, 1000 segments stop on the
/// convergence check).
fn segment_count(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut group = c.benchmark_group("segments");
    group.sample_size(10);
    for (n, substeps, pgs) in [
        (50usize, 8u32, 1u32),
        (200, 8, 1),
        (1000, 16, 4),
        (2000, 16, 16),
    ] {
        let mut scene = Scene::load(&root.join("scenes/bare/line-1000m-still.toml")).unwrap();
        scene.simulation.duration_s = 0.1;
        scene.simulation.line_solver = LineSolver::Rapier;
        scene.simulation.substeps = substeps;
        scene.simulation.pgs_iterations = pgs;
        let seg = scene.rope.length_m / n as f64;
        scene.rope.segments.fine_length_m = seg;
        scene.rope.segments.coarse_length_m = seg;
        let motion = ShipMotion::calm();
        group.bench_function(
            format!("{n} segments, {substeps} substeps × {pgs} PGS, 0.1 s simulated"),
            |b| {
                b.iter(|| {
                    let (_, err) = ahcsim::model::run::run(black_box(&scene), &motion);
                    assert!(err.is_none(), "{n} segments: {err:?}");
                })
            },
        );
    }
    group.finish();
    // The direct solve: one block-tridiagonal solve per step, exact for any count,
    // at the same dt 2 ms and no substeps.
    let mut group = c.benchmark_group("segments-direct");
    group.sample_size(10);
    for n in [50usize, 200, 1000, 2000] {
        let mut scene = Scene::load(&root.join("scenes/bare/line-1000m-still.toml")).unwrap();
        scene.simulation.duration_s = 0.1;
        scene.simulation.line_solver = LineSolver::Direct;
        scene.simulation.substeps = 1;
        let seg = scene.rope.length_m / n as f64;
        scene.rope.segments.fine_length_m = seg;
        scene.rope.segments.coarse_length_m = seg;
        let motion = ShipMotion::calm();
        group.bench_function(format!("{n} segments, direct, 0.1 s simulated"), |b| {
            b.iter(|| {
                let (_, err) = ahcsim::model::run::run(black_box(&scene), &motion);
                assert!(err.is_none(), "{n} segments: {err:?}");
            })
        });
    }
    group.finish();
    // The generalized-α solve (second order, Newton): a heaving line at dt 20 ms
    // (its speed setting), 1 s simulated, from 50 to 10 000 segments.
    let mut group = c.benchmark_group("segments-generalized-alpha");
    group.sample_size(10);
    for n in [50usize, 200, 1000, 10_000] {
        let mut scene =
            Scene::load(&root.join("scenes/bare/line-1000m-heave-direct.toml")).unwrap();
        scene.simulation.duration_s = 1.0;
        scene.simulation.line_solver = LineSolver::GeneralizedAlpha;
        let seg = scene.rope.length_m / n as f64;
        scene.rope.segments.fine_length_m = seg;
        scene.rope.segments.coarse_length_m = seg;
        let motion = ShipMotion::calm();
        group.bench_function(
            format!("{n} segments, generalized-alpha, dt 20 ms, 1 s simulated"),
            |b| {
                b.iter(|| {
                    let (_, err) = ahcsim::model::run::run(black_box(&scene), &motion);
                    assert!(err.is_none(), "{n} segments: {err:?}");
                })
            },
        );
    }
    group.finish();
}

/// The floor under any line solver: one rapier step of the bare line's 51 bodies
/// (50 capsule segments of 20 m and the load's mass) with no joints and no
/// colliders, at dt 2 ms, with rapier's CCD pass and without it (the line world
/// runs without it).
fn rapier_floor(c: &mut Criterion) {
    use rapier3d_f64::prelude::*;
    let mut group = c.benchmark_group("rapier floor");
    for ccd in [true, false] {
        let mut w = PhysicsWorld::new();
        w.gravity = Vector::new(0.0, 0.0, -9.81);
        w.integration_parameters.dt = 0.002;
        w.integration_parameters.num_solver_iterations = 1;
        if !ccd {
            w.integration_parameters.max_ccd_substeps = 0;
        }
        for i in 0..51 {
            let mass = if i < 50 { 82.0 } else { 9071.62 };
            w.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(0.0, 0.0, -20.0 * i as f64))
                    .can_sleep(false)
                    .additional_mass_properties(
                        ColliderBuilder::capsule_y(9.98, 0.016)
                            .mass(mass)
                            .build()
                            .mass_properties(),
                    )
                    .build(),
            );
        }
        let name = format!(
            "51 free bodies, one step, CCD {}",
            if ccd { "on" } else { "off" }
        );
        group.bench_function(name, |b| b.iter(|| w.step()));
    }
    group.finish();
}

criterion_group!(
    benches,
    rapier_floor,
    sea_synthesis,
    rigid_model,
    flexible_model,
    segment_count
);
criterion_main!(benches);
