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
    // The wheeled plant: the default (linearly implicit ROS2, one sub-step per period) and the
    // first formulation (RK4, 10 sub-steps), on the defaults' physics and on the first model's
    // (no rolling resistance, no ripple, full compensation).
    let first = WheeledPlantConfig {
        contact: Contact::ideal_rollers(),
        compensation_fraction: 1.0,
        ..WheeledPlantConfig::default()
    };
    let rk4 = WheeledPlantConfig::rk4();
    for (name, cfg) in [
        ("wheeled_ros2_1", WheeledPlantConfig::default()),
        ("wheeled_rk4_10", rk4),
        ("wheeled_ros2_1_ideal_rollers", first),
        (
            "wheeled_rk4_10_ideal_rollers",
            WheeledPlantConfig {
                integrator: rk4.integrator,
                substeps: rk4.substeps,
                ..first
            },
        ),
    ] {
        let mut w = WheeledPlant::new(&robot, cfg, common::DT).unwrap();
        c.bench_function(name, |b| {
            b.iter(|| black_box(w.advance(black_box(&Vector3::new(0.5, 0.5, 0.0)))))
        });
    }
}

criterion_group!(plant, bench);
criterion_main!(plant);
