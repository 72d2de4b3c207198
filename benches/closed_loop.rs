//! The closed-loop step: controller + paper plant with 10 sub-steps, under a constant 2 N
//! disturbance (force held over the period) and a sine one (evaluated at every stage):
//! `cargo bench -p adrc-core --bench closed_loop`.

use std::hint::black_box;

use adrc_core::{
    Controller, ControllerOptions, Disturbance, Gains, Integrator, PaperPlant, PaperPlantConfig,
    Plant, Robot,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

mod common;

fn bench(c: &mut Criterion) {
    let robot = Robot::paper();
    let target = Vector3::new(-0.2, 0.2, 0.0);
    let z = Vector3::zeros();
    let constant = Disturbance::Constant(Vector3::new(2.0, 0.0, 0.0));
    let sine = Disturbance::Sine {
        amplitude: Vector3::new(2.0, 1.0, 0.0),
        omega: Vector3::new(3.0, 5.0, 1.0),
        phase: Vector3::zeros(),
    };
    let mut group = c.benchmark_group("closed_loop_step");
    for (name, integrator, disturbance) in [
        ("euler_10", Integrator::SemiImplicitEuler, &constant),
        ("rk4_10", Integrator::Rk4, &constant),
        ("rk4_10_sine_disturbance", Integrator::Rk4, &sine),
    ] {
        for portable in [false, true] {
            let cfg = PaperPlantConfig {
                integrator,
                disturbance: disturbance.clone(),
                ..Default::default()
            };
            let mut plant = PaperPlant::new(&robot, cfg, common::DT).unwrap();
            let mut ctrl =
                Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
            ctrl.set_portable(portable);
            let mut step = 0usize;
            let name = format!("{name}{}", if portable { "_portable" } else { "" });
            group.bench_function(name, |b| {
                b.iter(|| {
                    let tau = ctrl.step(&plant.pose(), &target, &z, &z);
                    plant.advance(&tau);
                    step += 1;
                    black_box(tau)
                })
            });
        }
    }
    group.finish();
}

criterion_group!(closed_loop, bench);
criterion_main!(closed_loop);
