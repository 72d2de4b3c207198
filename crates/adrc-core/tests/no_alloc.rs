//! The per-step paths allocate nothing: a counting global allocator around them. The count is
//! per thread, so that the test harness's own threads (output capture, timers) cannot make the
//! test fail.

use adrc_core::{
    Controller, ControllerOptions, Disturbance, Gains, Integrator, ObserverKind, PaperPlant,
    PaperPlantConfig, Plant, Robot, Uncertainty, WheeledPlant, WheeledPlantConfig,
};
use nalgebra::Vector3;

mod common;
use common::allocations;

#[test]
fn controller_and_plant_steps_do_not_allocate() {
    let robot = Robot::paper();
    let disturbances = [
        Disturbance::Constant(Vector3::new(1.0, 0.0, 0.0)),
        Disturbance::Sine {
            amplitude: Vector3::repeat(1.0),
            omega: Vector3::repeat(2.0),
            phase: Vector3::zeros(),
        },
        Disturbance::Samples(vec![Vector3::repeat(0.5); 100]),
    ];
    for observer in [
        ObserverKind::Implicit,
        ObserverKind::Explicit,
        ObserverKind::Boundary,
    ] {
        for (integrator, latency, latency_time) in [
            (Integrator::Rk4, 0, None),
            (Integrator::SemiImplicitEuler, 0, None),
            (Integrator::Rk4, 5, None),
            (Integrator::Rk4, 0, Some(3.4e-3)),
        ] {
            for d in &disturbances {
                let noise = if observer == ObserverKind::Boundary {
                    Vector3::new(1e-5, 1e-5, 1e-4)
                } else {
                    Vector3::zeros()
                };
                let opts = ControllerOptions {
                    observer,
                    noise,
                    latency: (latency > 0).then_some(latency), // 0: not declared in periods
                    latency_time,
                    torque_limit: if latency > 0 { 1.5 } else { f64::INFINITY },
                    ..Default::default()
                };
                let mut c = Controller::new(robot, Gains::paper(), opts).unwrap();
                let cfg = PaperPlantConfig {
                    uncertainty: Uncertainty::new(&robot, [0.5, 0.5, 0.01], [0.1; 3]).unwrap(),
                    disturbance: d.clone(),
                    integrator,
                    substeps: 10,
                };
                let mut p = PaperPlant::new(&robot, cfg, opts.dt).unwrap();
                let target = Vector3::new(-0.2, 0.2, 0.0);
                let z = Vector3::zeros();
                let before = allocations();
                let mut sum = 0.0;
                c.set_shaping([200.0; 3], [1e4; 3]).unwrap();
                for k in 0..10_000 {
                    let tau = c.step(&p.pose(), &target, &z, &z);
                    sum += p.lumped_disturbance(&tau)[0];
                    p.advance(&tau);
                    // The guarded path: dropouts, jittering timestamps (clamped or not).
                    let mut y = p.pose();
                    if k % 7 == 0 {
                        y[1] = f64::NAN;
                    }
                    let t = (k as f64 + 0.2 * ((k % 5) as f64 - 2.0) / 2.0) * 1e-3;
                    let tau = c.step_at(&y, &target, &z, &z, Some(t)).unwrap();
                    sum += tau[0];
                    c.set_applied_force(&(0.9 * tau));
                }
                let after = allocations();
                assert_eq!(
                    after - before,
                    0,
                    "{observer:?} {integrator:?} {latency} {latency_time:?} {d:?}"
                );
                assert!(sum.is_finite());
            }
        }
    }
    wheeled_plant_steps_do_not_allocate();
}

/// The wheeled plant on both integrators (the default ROS2 and RK4), driven by the controller,
/// with the disturbance and wheel signals read every period (`tests/wheeled.rs` covers the
/// pose sources and the delay line). Called from the test above: the counter is global, so the
/// two must not run at the same time.
fn wheeled_plant_steps_do_not_allocate() {
    let robot = Robot::paper();
    for cfg in [WheeledPlantConfig::default(), WheeledPlantConfig::rk4()] {
        let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
        let mut p = WheeledPlant::new(&robot, cfg, 1e-3).unwrap();
        let (target, z) = (Vector3::new(-0.2, 0.2, 0.1), Vector3::zeros());
        let before = allocations();
        let mut sum = 0.0;
        for _ in 0..2_000 {
            let tau = c.step(&p.measure(), &target, &z, &z);
            sum += p.lumped_disturbance(&tau)[0];
            let applied = p.advance(&tau);
            if applied != tau {
                c.set_applied_force(&applied);
            }
            sum += p.wheel_signals().map_or(0.0, |w| w.current[0] + w.slip[1]);
            p.advance_voltages(&[2.0, -1.0, 0.5, 0.0]);
        }
        let after = allocations();
        assert_eq!(after - before, 0, "{:?}", cfg.integrator);
        assert!(sum.is_finite());
    }
}
