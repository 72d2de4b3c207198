//! 10^7 control steps with measurement noise, dropouts and disturbances stay finite and bounded.

use adrc_core::{Controller, ControllerOptions, Gains, Rng, Robot};
use nalgebra::Vector3;

/// A unit-mass-like point plant advanced by semi-implicit Euler, cheap enough for 10^7 steps.
#[test]
fn ten_million_steps_stay_finite_and_bounded() {
    let robot = Robot::paper();
    let (m, mu) = (robot.inertia(), robot.friction());
    let dt = ControllerOptions::DEFAULT_DT;
    let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
    let mut rng = Rng::new(42);
    let (mut q, mut v) = (Vector3::new(0.0, 0.2, 0.0), Vector3::<f64>::zeros());
    c.reset(&q, &v);
    let mut worst = 0.0f64;
    let n = 10_000_000usize;
    for k in 0..n {
        let t = k as f64 * dt;
        let target = Vector3::new(
            0.2 * (0.1 * t).sin(),
            0.2 * (0.13 * t).cos(),
            0.1 * (0.07 * t).sin(),
        );
        let mut y = q + Vector3::from_fn(|_, _| 1e-5 * rng.normal());
        if rng.uniform() < 0.01 {
            y[0] = f64::NAN; // 1 % dropouts
        }
        let tau = c
            .step_at(&y, &target, &Vector3::zeros(), &Vector3::zeros(), None)
            .unwrap();
        let delta = Vector3::new(3.0 * (0.5 * t).sin(), -2.0, 0.1 * (0.3 * t).cos());
        let acc = (tau + delta - mu.component_mul(&v)).component_div(&m);
        v += dt * acc;
        q += dt * v;
        worst = worst.max((q - target).amax());
        assert!(tau.iter().all(|x| x.is_finite()), "step {k}");
    }
    assert!(worst < 0.05, "worst tracking error {worst} m");
    assert!(c
        .disturbance()
        .iter()
        .all(|x| x.is_finite() && x.abs() < 20.0));
    assert!(c.fault_count() > n as u64 / 200);
}
