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
        latency: Some(latency),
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
        latency: Some(65),
        ..Default::default()
    };
    let e = Controller::new(Robot::paper(), Gains::paper(), opts).unwrap_err();
    assert!(e.to_string().contains("latency"), "{e}");
}

/// The nominal plant `M qdd + mu qd = tau` per axis, integrated exactly over each period under
/// the held force, written here from the equations (independent of the core's predictor):
/// `v(h) = v e^(-a h) + tau / mu (1 - e^(-a h))`, `q(h) = q + v (1 - e^(-a h)) / a + tau / mu
/// (h - (1 - e^(-a h)) / a)` with `a = mu / M`; `a = 0`: `q + v h + tau h² / (2 M)`.
struct Exact {
    m: [f64; 3],
    mu: [f64; 3],
    /// State (q, v) at every period boundary t_j, and the force held from t_j.
    q: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    tau: Vec<[f64; 3]>,
}

impl Exact {
    fn new(robot: &Robot) -> Self {
        Self {
            m: robot.inertia().into(),
            mu: robot.friction().into(),
            q: vec![[0.0; 3]],
            v: vec![[0.0; 3]],
            tau: Vec::new(),
        }
    }

    /// Pose and velocity of axis i after h (s) from (q, v) under force f.
    fn flow(&self, i: usize, q: f64, v: f64, f: f64, h: f64) -> (f64, f64) {
        let (m, mu) = (self.m[i], self.mu[i]);
        if mu == 0.0 {
            return (q + v * h + f * h * h / (2.0 * m), v + f * h / m);
        }
        let a = mu / m;
        let one_minus = -(-a * h).exp_m1(); // 1 - e^(-a h)
        let q1 = q + v * one_minus / a + f / mu * (h - one_minus / a);
        (q1, v * (1.0 - one_minus) + f / mu * one_minus)
    }

    /// The pose at time t (s): at rest at the origin before 0, the held forces after.
    fn pose_at(&self, t: f64, dt: f64) -> Vector3<f64> {
        if t <= 0.0 {
            return Vector3::zeros();
        }
        let j = ((t / dt).floor() as usize).min(self.tau.len().saturating_sub(1));
        let h = t - j as f64 * dt;
        Vector3::from_fn(|i, _| {
            self.flow(i, self.q[j][i], self.v[j][i], self.tau[j][i], h)
                .0
        })
    }

    fn advance(&mut self, tau: &Vector3<f64>, dt: f64) {
        let (q, v) = (*self.q.last().unwrap(), *self.v.last().unwrap());
        let mut q1 = [0.0; 3];
        let mut v1 = [0.0; 3];
        for i in 0..3 {
            (q1[i], v1[i]) = self.flow(i, q[i], v[i], tau[i], dt);
        }
        self.tau.push([tau[0], tau[1], tau[2]]);
        self.q.push(q1);
        self.v.push(v1);
    }
}

/// The loop on the exact plant with the measurement of step k taken at `t_k - lag` (s), the
/// latency declared in seconds (`declared`, or none); true and predicted poses.
fn run_fractional(
    robot: Robot,
    lag: f64,
    declared: Option<f64>,
    steps: usize,
) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let dt = 1e-3;
    let opts = ControllerOptions {
        rejection: false,
        latency_time: declared,
        ..Default::default()
    };
    let gains = Gains::from_bandwidth([20.0; 3], [1.0; 3]).unwrap();
    let mut c = Controller::new(robot, gains, opts).unwrap();
    c.reset(&Vector3::zeros(), &Vector3::zeros());
    let mut plant = Exact::new(&robot);
    let (mut truth, mut predicted) = (Vec::new(), Vec::new());
    for k in 0..steps {
        let t = k as f64 * dt;
        let y = plant.pose_at(t - lag, dt);
        let [p, v, a] = reference(t);
        let tau = c.step(&y, &p, &v, &a);
        truth.push(plant.pose_at(t, dt));
        predicted.push(c.predicted_pose());
        plant.advance(&tau, dt);
    }
    (truth, predicted)
}

#[test]
fn fractional_delay_is_predicted_exactly() {
    // The measurement at t_k - (d + f) dt falls f dt before a period boundary: the predictor
    // carries the delayed estimate over the partial period under the force held in it, then
    // over the whole ones. On the nominal plant the prediction is the true pose, and the loop
    // the undelayed one, to rounding.
    let frictionless = Robot::new(4.7, 0.03, 0.255, 0.085, 0.1573, 6.75e-5, [0.0; 3]).unwrap();
    let viscous = Robot::new(4.7, 0.03, 0.255, 0.085, 0.1573, 6.75e-5, [30.0, 20.0, 2.0]).unwrap();
    for robot in [frictionless, Robot::paper(), viscous] {
        let (undelayed, _) = run_fractional(robot, 0.0, None, 3000);
        for periods in [0.3, 1.5, 2.5, 7.25, 19.9, 63.5] {
            let lag = periods * 1e-3;
            let (truth, predicted) = run_fractional(robot, lag, Some(lag), 3000);
            let mut worst: f64 = 0.0;
            for k in 0..truth.len() {
                let scale = 1.0 + truth[k].amax();
                worst = worst.max((predicted[k] - truth[k]).amax() / scale);
                assert!(
                    (undelayed[k] - truth[k]).amax() < 1e-10 * scale,
                    "{periods} periods, step {k}"
                );
            }
            assert!(worst < 1e-10, "{periods} periods: {worst:e}");
            eprintln!("{periods} periods: prediction off the true pose by {worst:.1e} relative");
            // Rounded to whole periods, the compensation is visibly off.
            for whole in [periods.floor(), periods.ceil()] {
                let (rounded, _) = run_fractional(robot, lag, Some(whole * 1e-3), 3000);
                let off = (0..3000).map(|k| (rounded[k] - undelayed[k]).amax());
                let off = off.fold(0.0, f64::max);
                eprintln!(
                    "  declared as {whole} periods: the loop off the undelayed one by {off:.1e} m"
                );
                assert!(off > 1e-7, "{periods} as {whole}");
            }
        }
    }
}

#[test]
fn latency_time_is_checked_and_reported() {
    let c = |latency: usize, t: Option<f64>| {
        let opts = ControllerOptions {
            latency: (latency > 0).then_some(latency), // 0: not declared in periods
            latency_time: t,
            ..Default::default()
        };
        Controller::new(Robot::paper(), Gains::paper(), opts)
    };
    let x = c(0, Some(2.5e-3)).unwrap();
    assert_eq!((x.latency(), x.latency_time()), (2, 2.5e-3));
    assert!((x.latency_periods() - 2.5).abs() < 1e-12);
    let x = c(0, Some(3e-3)).unwrap(); // a whole number of periods: the case in periods
    assert_eq!((x.latency(), x.latency_periods()), (3, 3.0));
    let x = c(4, None).unwrap();
    assert_eq!((x.latency(), x.latency_time()), (4, 4e-3));
    for (l, t) in [
        (0, Some(f64::NAN)),
        (0, Some(-1e-4)),
        (0, Some(0.0641)),
        (2, Some(2e-3)),
    ] {
        let e = c(l, t).unwrap_err().to_string();
        assert!(e.starts_with("latency_time"), "{e}");
    }
}
