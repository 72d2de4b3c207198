//! Latency compensation (`docs/model.md`, section 6.1) against its analytic property: on the
//! noiseless nominal plant (a double integrator, and one with friction) with a pure delay of d
//! periods and no disturbance, the implicit observer slides exactly on the delayed pose, the
//! predictor carries it over the delay with the exact zero-order hold of the model and the
//! forces sent since, so the predicted pose is the true current pose and the compensated loop
//! is the undelayed one, to rounding.

use adrc_core::{Controller, ControllerOptions, Gains, PaperPlant, PaperPlantConfig, Plant, Robot};
use nalgebra::Vector3;

/// The diagonal S-curve (cubic) of 0.5 m in 2 s: position, velocity, acceleration at t.
fn reference(t: f64) -> [Vector3<f64>; 3] {
    let tt = 2.0;
    let s = (t / tt).clamp(0.0, 1.0);
    let (p, v, a) = if t < tt {
        (
            3.0 * s * s - 2.0 * s * s * s,
            (6.0 * s - 6.0 * s * s) / tt,
            (6.0 - 12.0 * s) / (tt * tt),
        )
    } else {
        (1.0, 0.0, 0.0)
    };
    let d = Vector3::new(0.5, 0.5, 0.1);
    [d * p, d * v, d * a]
}

/// Runs `steps` periods with the measurement delayed by `d` periods and `latency` declared;
/// returns the true poses and the controller's predicted poses.
fn run(
    robot: Robot,
    d: usize,
    latency: usize,
    steps: usize,
) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let dt = 1e-3;
    let opts = ControllerOptions {
        rejection: false,
        latency,
        ..Default::default()
    };
    let gains = Gains::from_bandwidth([20.0; 3], [1.0; 3]).unwrap();
    let mut c = Controller::new(robot, gains, opts).unwrap();
    let mut plant = PaperPlant::new(&robot, PaperPlantConfig::default(), dt).unwrap();
    plant.reset(&Vector3::zeros(), &Vector3::zeros());
    c.reset(&Vector3::zeros(), &Vector3::zeros());
    let mut line = vec![Vector3::zeros(); d + 1]; // the sensor's delay line
    let (mut truth, mut predicted) = (Vec::new(), Vec::new());
    for k in 0..steps {
        line.rotate_right(1);
        line[0] = plant.pose();
        let y = line[d.min(k)];
        let [p, v, a] = reference(k as f64 * dt);
        let tau = c.step(&y, &p, &v, &a);
        truth.push(plant.pose());
        predicted.push(c.predicted_pose());
        plant.advance(&tau);
    }
    (truth, predicted)
}

#[test]
fn compensated_delay_gives_the_true_pose_and_the_undelayed_loop() {
    let frictionless = Robot::new(4.7, 0.03, 0.255, 0.085, 0.1573, 6.75e-5, [0.0; 3]).unwrap();
    for robot in [frictionless, Robot::paper()] {
        let (undelayed, _) = run(robot, 0, 0, 3000);
        for d in [1, 5, 20] {
            let (truth, predicted) = run(robot, d, d, 3000);
            for k in 0..truth.len() {
                let scale = 1.0 + truth[k].amax();
                assert!(
                    (predicted[k] - truth[k]).amax() < 1e-12 * scale,
                    "d {d} step {k}"
                );
                assert!(
                    (undelayed[k] - truth[k]).amax() < 1e-12 * scale,
                    "d {d} step {k}"
                );
            }
            // Undeclared, the same delay is not compensated: the loop is visibly different.
            let (plain, _) = run(robot, d, 0, 3000);
            let worst = (0..plain.len()).map(|k| (plain[k] - undelayed[k]).amax());
            assert!(worst.fold(0.0, f64::max) > 1e-6, "d {d}");
        }
    }
}

#[test]
fn latency_is_checked() {
    let opts = ControllerOptions {
        latency: 65,
        ..Default::default()
    };
    let e = Controller::new(Robot::paper(), Gains::paper(), opts).unwrap_err();
    assert!(e.to_string().contains("latency"), "{e}");
}
