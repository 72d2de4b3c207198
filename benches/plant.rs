//! One control period of the plants: `cargo bench -p adrc-core --bench plant`.
//!
//! The paper plant with the force held over the period (sub-steps as the integrator's linear
//! map) and with a sine disturbance (evaluated at every stage); the wheel-level plant.

use std::hint::black_box;

use adrc_core::{
    Contact, Disturbance, Integrator, PaperPlant, PaperPlantConfig, Plant, Robot, WheeledPlant,
    WheeledPlantConfig,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

mod common;

fn bench(c: &mut Criterion) {
    let robot = Robot::paper();
    let sine = Disturbance::Sine {
        amplitude: Vector3::new(2.0, 1.0, 0.0),
        omega: Vector3::new(3.0, 5.0, 1.0),
        phase: Vector3::zeros(),
    };
    for (name, integrator, disturbance) in [
        ("paper_rk4_10", Integrator::Rk4, Disturbance::None),
        (
            "paper_euler_10",
            Integrator::SemiImplicitEuler,
            Disturbance::None,
        ),
        ("paper_rk4_10_sine_disturbance", Integrator::Rk4, sine),
    ] {
        let cfg = PaperPlantConfig {
            integrator,
            disturbance,
            ..Default::default()
        };
        let mut p = PaperPlant::new(&robot, cfg, common::DT).unwrap();
        c.bench_function(name, |b| {
            b.iter(|| black_box(p.advance(black_box(&Vector3::new(0.1, 0.2, 0.0)))))
        });
    }
    let mut w = WheeledPlant::new(&robot, WheeledPlantConfig::default(), common::DT).unwrap();
    c.bench_function("wheeled_rk4_10", |b| {
        b.iter(|| black_box(w.advance(black_box(&Vector3::new(0.5, 0.5, 0.0)))))
    });
    // The first model's physics (no rolling resistance, no ripple, full compensation).
    let first = WheeledPlantConfig {
        contact: Contact::ideal_rollers(),
        compensation_fraction: 1.0,
        ..WheeledPlantConfig::default()
    };
    let mut w = WheeledPlant::new(&robot, first, common::DT).unwrap();
    c.bench_function("wheeled_rk4_10_ideal_rollers", |b| {
        b.iter(|| black_box(w.advance(black_box(&Vector3::new(0.5, 0.5, 0.0)))))
    });
}

criterion_group!(plant, bench);
criterion_main!(plant);
