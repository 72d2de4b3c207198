//! The wheel-level plant (`docs/plant.md`): no-slip limit against the ideal plant of eq. 9, top
//! speed under the voltage limit, the slip threshold, sensor statistics, validation, and no
//! allocation per step. Every expected number is computed here from the model's equations.

use std::f64::consts::{SQRT_2, TAU};

use adrc_core::{
    simulate, AdrcError, Contact, Controller, ControllerOptions, Gains, Motor, MotorDatasheet,
    Multipliers, PaperPlant, PaperPlantConfig, Plant, PoseSource, Reference, Robot, Sensors,
    Uncertainty, WheeledPlant, WheeledPlantConfig,
};
use nalgebra::Vector3;

mod common;
use common::allocations;

const DT: f64 = 1e-3;

/// Quintic rest-to-rest move from 0 to `goal` in `t_move` s, then held; N rows of 3.
fn quintic(n: usize, t_move: f64, goal: [f64; 3]) -> [Vec<f64>; 3] {
    let (mut p, mut v, mut a) = (vec![], vec![], vec![]);
    for k in 0..n {
        let u = (k as f64 * DT / t_move).min(1.0);
        let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / t_move;
        let sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (t_move * t_move);
        for g in goal {
            p.push(g * s);
            v.push(g * sd);
            a.push(g * sdd);
        }
    }
    [p, v, a]
}

/// The plant of the first model, on which the tests of sections 5-7 of `docs/plant.md` were
/// derived: no rolling resistance, no ripple, the full nominal friction compensated.
fn legacy() -> WheeledPlantConfig {
    WheeledPlantConfig {
        contact: Contact::ideal_rollers(),
        compensation_fraction: 1.0,
        ..WheeledPlantConfig::default()
    }
}

/// Generous friction, ideal sensors, enough sub-steps for the stiffer contact.
fn no_slip_config() -> WheeledPlantConfig {
    WheeledPlantConfig {
        sensors: Sensors::ideal(),
        contact: Contact {
            friction: 10.0,
            ..Contact::ideal_rollers()
        },
        substeps: 20,
        ..legacy()
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> [f64; 3] {
    let mut out = [0.0f64; 3];
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        out[k % 3] = out[k % 3].max((x - y).abs());
    }
    out
}

/// Closed-loop poses of the wheeled plant and of the paper's plant with inertia `m_eq` and
/// friction `mu_eq`, under the same controller and reference.
fn closed_loop_pair(
    cfg: WheeledPlantConfig,
    rejection: bool,
    goal: [f64; 3],
    m_eq: Vector3<f64>,
    mu_eq: Vector3<f64>,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let robot = Robot::paper();
    let [p, v, a] = quintic(3000, 2.0, goal);
    let r = Reference::new(&p, &v, &a).unwrap();
    let opts = ControllerOptions {
        rejection,
        ..Default::default()
    };
    let c = Controller::new(robot, Gains::paper(), opts).unwrap();
    let mut wp = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let rw = simulate(&c, &mut wp, &r, None).unwrap();
    let unc = Uncertainty::new(
        &robot,
        (m_eq - robot.inertia()).into(),
        (mu_eq - robot.friction()).into(),
    )
    .unwrap();
    let pc = PaperPlantConfig {
        uncertainty: unc,
        ..Default::default()
    };
    let mut pp = PaperPlant::new(&robot, pc, DT).unwrap();
    let rp = simulate(&c, &mut pp, &r, None).unwrap();
    (rw.pose, rp.pose, rw.wheel_slip)
}

/// The equivalent inertia and friction, computed here from the parameters (`docs/plant.md` 5).
fn equivalent(cfg: &WheeledPlantConfig, lag: bool) -> (Vector3<f64>, Vector3<f64>) {
    let robot = Robot::paper();
    let mo = &cfg.motor;
    let (r, d, d1) = (robot.wheel_radius(), robot.d(), robot.d1());
    let g2 = mo.efficiency * mo.gear_ratio * mo.gear_ratio;
    let mut iw = robot.wheel_inertia() + g2 * mo.rotor_inertia;
    if lag {
        // Speed estimate over W periods lags by (W + 1) dt / 2 on average over a period.
        let w = cfg.sensors.speed_window as f64;
        let c_emf =
            g2 * (mo.torque_constant * mo.back_emf_constant / mo.resistance + mo.viscous_friction);
        iw += c_emf * (w + 1.0) * DT / 2.0;
    }
    let lin = robot.mass() + 4.0 * iw / (r * r);
    let rot = robot.platform_inertia() + 4.0 * d * d * iw / (r * r);
    let c_r = cfg.contact.roller_damping;
    (
        Vector3::new(lin, lin, rot),
        Vector3::new(0.0, 8.0 * c_r, 8.0 * c_r * d1 * d1),
    )
}

#[test]
fn equivalent_model_matches_the_formulas() {
    let cfg = no_slip_config();
    let p = WheeledPlant::new(&Robot::paper(), cfg, DT).unwrap();
    let eq = p.equivalent_model();
    let (m, mu) = equivalent(&cfg, true);
    assert!((eq.inertia - m).norm() < 1e-12 && (eq.friction - mu).norm() < 1e-15);
    // Default numbers: Iw + eta G² J_r = 6.75e-5 + 0.65 * 47² * 3e-7 kg m².
    assert!((eq.wheel_inertia - (6.75e-5 + 0.65 * 2209.0 * 3e-7)).abs() < 1e-15);
}

/// No-slip limit (docs/plant.md, 5 and 7.1). The wheeled plant under the paper's loop, without
/// rejection so that the tracking error shows the plant's inertia, against eq. 9 with the
/// equivalent M and mu. A motor without Coulomb friction makes the equivalence exact up to
/// second-order terms: agreement 1e-5 m, below 0.5 % of the difference the nominal model leaves.
/// With the default Coulomb friction (regularized, compensated from the lagging speed estimate
/// near zero wheel speed) the equivalent model must still explain 95 % of that difference.
#[test]
fn no_slip_limit_matches_the_ideal_plant_with_equivalent_m_and_mu() {
    let robot = Robot::paper();
    let goal = [-0.2, 0.2, 0.0];
    let smooth = WheeledPlantConfig {
        motor: Motor {
            coulomb_friction: 0.0,
            ..Motor::default()
        },
        ..no_slip_config()
    };
    for (cfg, rel, abs) in [(smooth, 0.005, 1e-5), (no_slip_config(), 0.05, 3e-4)] {
        let (m_eq, mu_eq) = equivalent(&cfg, true);
        let (wheeled, ideal, slip) = closed_loop_pair(cfg, false, goal, m_eq, mu_eq);
        let (_, nominal, _) = closed_loop_pair(cfg, false, goal, robot.inertia(), robot.friction());
        let (m_nolag, _) = equivalent(&cfg, false);
        let (_, nolag, _) = closed_loop_pair(cfg, false, goal, m_nolag, mu_eq);
        let d_eq = max_abs_diff(&wheeled, &ideal);
        let d_nom = max_abs_diff(&wheeled, &nominal);
        let d_nolag = max_abs_diff(&wheeled, &nolag);
        println!("no-slip: |wheeled - eq| {d_eq:?}, without lag term {d_nolag:?}, |wheeled - nominal| {d_nom:?}");
        for i in 0..2 {
            assert!(d_eq[i] < abs, "axis {i}: {d_eq:?}");
            assert!(d_eq[i] < rel * d_nom[i], "axis {i}: {d_eq:?} vs {d_nom:?}");
            assert!(d_eq[i] < d_nolag[i], "the lag term must help");
        }
        // Symmetric diagonal move: theta is never excited.
        assert!(d_eq[2] < 1e-12);
        let max_slip = slip.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        assert!(max_slip < 1e-3 * cfg.contact.slip_velocity * 100.0);
    }
}

/// The no-slip limit in the world frame for any heading (docs/plant.md, 5.2): with the
/// constraint `phi' = (1/r) J R^T q'` the wheels' spin inertia I does not turn with the body, and
/// eliminating the contact forces gives
/// `M q'' = tau - R mu_b R^T q' + (4 I / r²) theta' (-y', x', 0)`,
/// eq. 9 plus a gyroscopic force (no work, perpendicular to the velocity) that the paper's model
/// lacks. This plant integrates that equation with RK4.
#[derive(Clone)]
struct NoSlipPlant {
    m: Vector3<f64>,
    mu_body: Vector3<f64>,
    gyro: f64,
    q: Vector3<f64>,
    qd: Vector3<f64>,
    k: u64,
}

impl NoSlipPlant {
    fn accel(&self, q: &Vector3<f64>, qd: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = q[2].sin_cos();
        let vb = Vector3::new(c * qd[0] + s * qd[1], -s * qd[0] + c * qd[1], qd[2]);
        let fb = self.mu_body.component_mul(&vb);
        let friction = Vector3::new(c * fb[0] - s * fb[1], s * fb[0] + c * fb[1], fb[2]);
        let gyro = self.gyro * qd[2] * Vector3::new(-qd[1], qd[0], 0.0);
        (tau - friction + gyro).component_div(&self.m)
    }
}

impl Plant for NoSlipPlant {
    fn dt(&self) -> f64 {
        DT
    }
    fn periods(&self) -> u64 {
        self.k
    }
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.q = *q0;
        self.qd = *v0;
        self.k = 0;
    }
    fn pose(&self) -> Vector3<f64> {
        self.q
    }
    fn velocity(&self) -> Vector3<f64> {
        self.qd
    }
    fn lumped_disturbance(&self, _tau: &Vector3<f64>) -> Vector3<f64> {
        Vector3::zeros()
    }
    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        self.k += 1;
        let n = 20;
        let h = DT / n as f64;
        for _ in 0..n {
            let (q, v) = (self.q, self.qd);
            let a1 = self.accel(&q, &v, tau);
            let (q2, v2) = (q + 0.5 * h * v, v + 0.5 * h * a1);
            let a2 = self.accel(&q2, &v2, tau);
            let (q3, v3) = (q + 0.5 * h * v2, v + 0.5 * h * a2);
            let a3 = self.accel(&q3, &v3, tau);
            let (q4, v4) = (q + h * v3, v + h * a3);
            let a4 = self.accel(&q4, &v4, tau);
            self.q += h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
            self.qd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        }
        *tau
    }
}

/// Turning by 0.6 rad while translating: the wheeled plant agrees with the no-slip equation
/// above to 0.5 % of its difference from the nominal model; eq. 9 with the equivalent M and mu
/// (no gyroscopic term) is measurably off in x and y, exact in theta.
#[test]
fn no_slip_limit_while_turning_has_the_gyroscopic_wheel_term() {
    let robot = Robot::paper();
    let cfg = WheeledPlantConfig {
        motor: Motor {
            coulomb_friction: 0.0,
            ..Motor::default()
        },
        ..no_slip_config()
    };
    let (m_eq, mu_eq) = equivalent(&cfg, true);
    let goal = [0.15, 0.1, 0.6];
    let [p, v, a] = quintic(3000, 2.0, goal);
    let r = Reference::new(&p, &v, &a).unwrap();
    let opts = ControllerOptions {
        rejection: false,
        ..Default::default()
    };
    let c = Controller::new(robot, Gains::paper(), opts).unwrap();
    let mut wp = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let wheeled = simulate(&c, &mut wp, &r, None).unwrap().pose;
    let mut ns = NoSlipPlant {
        m: m_eq,
        mu_body: mu_eq,
        gyro: m_eq[0] - robot.mass(),
        q: Vector3::zeros(),
        qd: Vector3::zeros(),
        k: 0,
    };
    let exact = simulate(&c, &mut ns, &r, None).unwrap().pose;
    ns.gyro = 0.0;
    let eq9 = simulate(&c, &mut ns, &r, None).unwrap().pose;
    ns.m = robot.inertia();
    ns.mu_body = robot.friction();
    let nominal = simulate(&c, &mut ns, &r, None).unwrap().pose;
    let d_exact = max_abs_diff(&wheeled, &exact);
    let d_eq9 = max_abs_diff(&wheeled, &eq9);
    let d_nom = max_abs_diff(&wheeled, &nominal);
    println!(
        "turning: |wheeled - no-slip eq.| {d_exact:?}, |wheeled - eq. 9 equivalent| {d_eq9:?}, \
         |wheeled - nominal| {d_nom:?}"
    );
    for i in 0..3 {
        assert!(
            d_exact[i] < 0.005 * d_nom[i],
            "axis {i}: {d_exact:?} vs {d_nom:?}"
        );
    }
    for i in 0..2 {
        assert!(
            d_eq9[i] > 20.0 * d_exact[i],
            "the gyroscopic term is visible on axis {i}"
        );
    }
}

/// Top speed: all four motors at V_b, straight along x, steady state. In pure x motion the
/// rollers do not turn and no traction is needed, so each wheel runs at the motor's no-load
/// speed for V_b: `w = (Kt V_b / R - tau_c) / (G (Kt Ke / R + b))`. At V_b = 12 V (the rated
/// voltage) that is the datasheet's 220 rpm: v = 0.030 * 220 * 2 pi / 60 = 0.6912 m/s.
#[test]
fn top_speed_under_the_voltage_limit() {
    let robot = Robot::paper();
    for vb in [12.0, 9.0] {
        let cfg = WheeledPlantConfig {
            battery_voltage: vb,
            ..legacy()
        };
        let m = cfg.motor;
        let w = (m.torque_constant * vb / m.resistance - m.coulomb_friction)
            / (m.gear_ratio
                * (m.torque_constant * m.back_emf_constant / m.resistance + m.viscous_friction));
        let expected = robot.wheel_radius() * w;
        if vb == 12.0 {
            let datasheet = 0.030 * 220.0 * TAU / 60.0;
            assert!((expected - datasheet).abs() < 1e-12);
        }
        // Open loop: the voltages themselves.
        let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
        assert!((p.top_speed() - expected).abs() < 1e-12);
        for _ in 0..1500 {
            p.advance_voltages(&[vb; 4]);
        }
        let v = p.velocity();
        println!(
            "top speed at {vb} V: computed {expected:.9} m/s, simulated {:.9} m/s",
            v[0]
        );
        assert!((v[0] - expected).abs() < 1e-6 * expected, "{v:?}");
        assert!(v[1].abs() < 1e-9 && v[2].abs() < 1e-9);
        // Through the driver: a huge forward force saturates every wheel at +V_b.
        let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
        let tau = Vector3::new(1e4, 0.0, 0.0);
        let mut applied = Vector3::zeros();
        for _ in 0..1500 {
            applied = p.advance(&tau);
        }
        let s = p.wheel_signals().unwrap();
        assert!(s.voltage.iter().all(|&x| x == vb));
        assert!(
            applied[0] < 0.01 * tau[0],
            "the driver reports the saturated force"
        );
        assert!((p.velocity()[0] - expected).abs() < 1e-6 * expected);
    }
}

/// Open loop from rest along direction `dir` (unit, world = body at theta 0) with the force that
/// gives acceleration `a` to the equivalent inertia; returns (time, slip speeds) samples.
fn push(a: f64, dir: [f64; 2], periods: usize) -> (WheeledPlant, Vec<[f64; 4]>) {
    let robot = Robot::paper();
    let cfg = WheeledPlantConfig {
        sensors: Sensors::ideal(),
        ..legacy()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let m_eq = p.equivalent_model().inertia[0];
    let tau = Vector3::new(m_eq * a * dir[0], m_eq * a * dir[1], 0.0);
    let mut slips = vec![];
    for _ in 0..periods {
        p.advance(&tau);
        slips.push(p.slip());
    }
    (p, slips)
}

/// Extra slip (in units of v_eps) of the onset through the regularization layer:
/// `ds/dt = A - C tanh(s / v_eps)` with `A / C = a / a*` has the asymptote
/// `s = (A - C) t + v_eps int_0^inf (1 - tanh x) / (a/a* - tanh x) dx` (Simpson's rule here).
fn onset(ratio: f64) -> f64 {
    let (n, x_end) = (20_000, 40.0);
    let h = x_end / n as f64;
    let f = |x: f64| (1.0 - x.tanh()) / (ratio - x.tanh());
    let mut sum = f(0.0) + f(x_end);
    for j in 1..n {
        sum += f(j as f64 * h) * if j % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

/// Slip threshold (docs/plant.md, 3.2). Traction acts along the 45-degree roller axes, so along x
/// the four wheels give at most `4 mu N / sqrt 2`: `a* = mu_c g / sqrt 2` (4.85 m/s² at
/// mu_c = 0.7); along the diagonal only two wheels pull: `a* = mu_c g / 2`.
/// Below a*, the contact only creeps: `|v_s| = v_eps atanh(a / a*)`. Above, the slip speed grows
/// at `(a - a*) (1 + m r² / (4 I))`, divided by sqrt 2 along an axis (I the wheel's effective
/// inertia, with the lag term), after an onset of [`onset`] v_eps.
#[test]
fn slip_threshold() {
    let robot = Robot::paper();
    let c = Contact::ideal_rollers();
    let v_eps = c.slip_velocity;
    let (m, r) = (robot.mass(), robot.wheel_radius());
    let axis = c.friction * c.gravity / SQRT_2;
    // (direction, a*, wheels with traction, d|v_s|/dt per (a - a*) (1 + m r² / (4 I))).
    let cases: [([f64; 2], f64, &[usize], f64); 4] = [
        ([1.0, 0.0], axis, &[0, 1, 2, 3], 1.0 / SQRT_2),
        ([-1.0, 0.0], axis, &[0, 1, 2, 3], 1.0 / SQRT_2),
        ([0.0, 1.0], axis, &[0, 1, 2, 3], 1.0 / SQRT_2),
        // Along (1, 1) / sqrt 2 only front_right and rear_left (s = +1) carry traction, their
        // roller axes along the motion: a* = 2 mu N / m = mu_c g / 2.
        (
            [1.0 / SQRT_2, 1.0 / SQRT_2],
            c.friction * c.gravity / 2.0,
            &[1, 2],
            1.0,
        ),
    ];
    for (dir, a_star, wheels, factor) in cases {
        for ratio in [0.5, 0.9] {
            // Creep: 40 ms of steady acceleration, well below voltage saturation.
            let (_, slips) = push(ratio * a_star, dir, 40);
            let creep = v_eps * ratio.atanh();
            let last = slips[slips.len() - 1];
            println!("dir {dir:?} a = {ratio} a*: slip {last:?}, creep law {creep:.5}");
            for &i in wheels {
                // The rollers' viscous force adds a little traction in y: 3 % tolerance.
                assert!(
                    (last[i].abs() - creep).abs() < 0.03 * creep,
                    "{dir:?} {ratio} wheel {i}: {} vs {creep}",
                    last[i]
                );
            }
            assert!(slips.iter().flatten().all(|s| s.abs() < 1.5 * creep));
        }
        for ratio in [1.1, 1.5] {
            let t = 0.03;
            let (p, slips) = push(ratio * a_star, dir, 30);
            let iw = p.equivalent_model().wheel_inertia + p.equivalent_model().lag_inertia;
            let rate = (ratio - 1.0) * a_star * (1.0 + m * r * r / (4.0 * iw)) * factor;
            let expected = rate * t + onset(ratio) * v_eps;
            let last = slips[slips.len() - 1];
            println!("dir {dir:?} a = {ratio} a*: slip {last:?} after {t} s, law {expected:.5}");
            for &i in wheels {
                assert!(
                    (last[i].abs() - expected).abs() < 0.05 * expected,
                    "{dir:?} {ratio} wheel {i}: {} vs {expected}",
                    last[i]
                );
                // Clearly above any creep below a* (1.47 v_eps at 0.9 a*).
                assert!(last[i].abs() > 3.0 * v_eps);
            }
            // Still no saturation of the motors over these 30 ms.
            assert!(p
                .wheel_signals()
                .unwrap()
                .voltage
                .iter()
                .all(|v| v.abs() < 12.0));
        }
    }
}

/// Encoders: angle quantized to 2 pi / counts (floor), speed estimate quantized to
/// 2 pi / (counts W dt) and within one step of the true mean rate over the window.
#[test]
fn encoder_quantization() {
    let robot = Robot::paper();
    let sensors = Sensors::default();
    let cfg = WheeledPlantConfig {
        sensors,
        ..legacy()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let step = TAU / f64::from(sensors.encoder_counts);
    let w = sensors.speed_window;
    let speed_step = step / (w as f64 * DT);
    let mut history = vec![p.wheel_angles()];
    for k in 0..400 {
        p.advance_voltages(&[3.0, -2.0, 1.0 + (k as f64 * 0.01).sin(), 0.5]);
        let true_phi = p.wheel_angles();
        history.push(true_phi);
        let counts = p.sensors().counts();
        let q = p.sensors().encoder_angles();
        let est = p.sensors().wheel_speed();
        for i in 0..4 {
            assert_eq!(q[i], counts[i] as f64 * step);
            let err = true_phi[i] - q[i];
            assert!((0.0..step).contains(&err), "{err} vs {step}");
            if k + 1 >= w {
                let n = (est[i] / speed_step).round();
                assert!((est[i] - n * speed_step).abs() < 1e-9 * speed_step.max(est[i].abs()));
                let mean = (true_phi[i] - history[history.len() - 1 - w][i]) / (w as f64 * DT);
                assert!((est[i] - mean).abs() < speed_step, "{} vs {mean}", est[i]);
            }
        }
    }
}

/// Tracker and IMU noise: sample mean and standard deviation of `y - q` against the configured
/// bias and sigma, 5-sigma tolerances from the sample size (sd of the mean sigma / sqrt n, of
/// the sample sd about sigma / sqrt(2 n)).
#[test]
fn pose_noise_statistics() {
    let robot = Robot::paper();
    let sensors = Sensors {
        source: PoseSource::Tracker,
        tracker_noise: 2e-3,
        imu_noise: 4e-3,
        imu_bias: 0.01,
        ..Sensors::default()
    };
    let cfg = WheeledPlantConfig {
        sensors,
        seed: 12345,
        ..legacy()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    p.reset(&Vector3::new(0.5, -0.3, 0.2), &Vector3::zeros());
    let n = 40_000;
    let mut sum = [0.0f64; 3];
    let mut sq = [0.0f64; 3];
    let mut first = vec![];
    for k in 0..n {
        let e = p.measure() - p.pose();
        if k < 5 {
            first.push(p.measure());
        }
        for i in 0..3 {
            sum[i] += e[i];
            sq[i] += e[i] * e[i];
        }
        p.advance_voltages(&[0.0; 4]);
    }
    let nf = n as f64;
    for (i, (sigma, bias)) in [
        (sensors.tracker_noise, 0.0),
        (sensors.tracker_noise, 0.0),
        (sensors.imu_noise, sensors.imu_bias),
    ]
    .into_iter()
    .enumerate()
    {
        let mean = sum[i] / nf;
        let sd = (sq[i] / nf - mean * mean).sqrt();
        println!("axis {i}: mean {mean:.3e} (bias {bias}), sd {sd:.4e} (sigma {sigma})");
        assert!((mean - bias).abs() < 5.0 * sigma / nf.sqrt());
        assert!((sd - sigma).abs() < 5.0 * sigma / (2.0 * nf).sqrt());
    }
    // Same seed after reset: the same noise.
    p.reset(&Vector3::new(0.5, -0.3, 0.2), &Vector3::zeros());
    for y in &first {
        assert_eq!(p.measure(), *y);
        p.advance_voltages(&[0.0; 4]);
    }
    // Another seed: different noise.
    let mut other = WheeledPlant::new(&robot, WheeledPlantConfig { seed: 1, ..cfg }, DT).unwrap();
    other.reset(&Vector3::new(0.5, -0.3, 0.2), &Vector3::zeros());
    assert_ne!(other.measure(), first[0]);
}

/// The measurement of period k is the exact pose of period k - delay (the first one before).
#[test]
fn measurement_delay() {
    let robot = Robot::paper();
    let cfg = WheeledPlantConfig {
        sensors: Sensors {
            delay: 4,
            ..Sensors::ideal()
        },
        ..legacy()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let mut poses = vec![];
    for k in 0..50usize {
        poses.push(p.pose());
        let y = p.measure();
        assert_eq!(y, poses[k.saturating_sub(4)], "period {k}");
        p.advance_voltages(&[4.0, 3.0, 2.0, 1.0]);
    }
}

/// Odometry: without slip it follows the body to the creep; under slip it over-counts.
#[test]
fn odometry_follows_without_slip_and_drifts_with_slip() {
    let robot = Robot::paper();
    for source in [PoseSource::Odometry, PoseSource::OdometryImu] {
        let cfg = WheeledPlantConfig {
            sensors: Sensors {
                source,
                ..Sensors::ideal()
            },
            contact: Contact {
                friction: 10.0,
                ..Contact::ideal_rollers()
            },
            substeps: 20,
            ..legacy()
        };
        let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
        for _ in 0..1000 {
            p.advance(&Vector3::new(2.0, -1.0, 0.05));
        }
        let err = p.measure() - p.pose();
        assert!(
            err.norm() < 1e-4 * p.pose().norm().max(1.0),
            "{source:?} {err:?}"
        );
    }
    // Slip along x at 1.5 a* (a* = mu_c g / sqrt 2): the wheels turn faster than the body moves.
    let c = Contact::ideal_rollers();
    let cfg = WheeledPlantConfig {
        sensors: Sensors {
            source: PoseSource::Odometry,
            ..Sensors::ideal()
        },
        ..legacy()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let a = 1.5 * c.friction * c.gravity / SQRT_2;
    let tau = Vector3::new(p.equivalent_model().inertia[0] * a, 0.0, 0.0);
    for _ in 0..50 {
        p.advance(&tau);
    }
    assert!(p.measure()[0] > 1.2 * p.pose()[0]);
}

/// Gamma = M qdd + mu qd - tau_applied with the nominal M and mu: under a steady push without
/// slip, qdd = F / M_eq, so Gamma_x = (M_x / M_eq - 1) F + mu_x v. The motor here has a
/// negligible back-EMF and no viscous or Coulomb friction, so that the speed-estimate lag does
/// not modulate the torque within a period (docs/plant.md, 5.3).
#[test]
fn lumped_disturbance_is_the_nominal_residual() {
    let robot = Robot::paper();
    let cfg = WheeledPlantConfig {
        motor: Motor {
            back_emf_constant: 1e-9,
            coulomb_friction: 0.0,
            viscous_friction: 0.0,
            ..Motor::default()
        },
        ..no_slip_config()
    };
    let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
    let m_eq = p.equivalent_model().inertia[0];
    let f = 6.0;
    let tau = Vector3::new(f, 0.0, 0.0);
    for _ in 0..200 {
        p.advance(&tau);
    }
    let g = p.lumped_disturbance(&tau);
    let expected = (robot.inertia()[0] / m_eq - 1.0) * f + robot.friction()[0] * p.velocity()[0];
    assert!(
        (g[0] - expected).abs() < 1e-3 * expected.abs(),
        "{g:?} vs {expected}"
    );
    assert!(g[1].abs() < 1e-9 && g[2].abs() < 1e-9, "{g:?}");
}

#[test]
fn bad_parameters_are_rejected_with_their_name() {
    let robot = Robot::paper();
    let base = legacy();
    let name = |cfg: WheeledPlantConfig, dt: f64| match WheeledPlant::new(&robot, cfg, dt) {
        Err(
            AdrcError::NonFinite { name, .. }
            | AdrcError::NonPositive { name, .. }
            | AdrcError::Negative { name, .. }
            | AdrcError::OutOfRange { name, .. },
        ) => name,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(name(base, 0.0), "dt");
    assert_eq!(name(base, f64::NAN), "dt");
    let cases: [(WheeledPlantConfig, &str); 11] = [
        (
            WheeledPlantConfig {
                battery_voltage: -1.0,
                ..base
            },
            "battery_voltage",
        ),
        (
            WheeledPlantConfig {
                substeps: 0,
                ..base
            },
            "substeps",
        ),
        (
            WheeledPlantConfig {
                motor: Motor {
                    resistance: 0.0,
                    ..base.motor
                },
                ..base
            },
            "resistance",
        ),
        (
            WheeledPlantConfig {
                motor: Motor {
                    efficiency: 1.5,
                    ..base.motor
                },
                ..base
            },
            "efficiency",
        ),
        (
            WheeledPlantConfig {
                motor: Motor {
                    coulomb_friction: -1e-3,
                    ..base.motor
                },
                ..base
            },
            "coulomb_friction",
        ),
        (
            WheeledPlantConfig {
                contact: Contact {
                    friction: f64::INFINITY,
                    ..base.contact
                },
                ..base
            },
            "friction",
        ),
        (
            WheeledPlantConfig {
                contact: Contact {
                    slip_velocity: 0.0,
                    ..base.contact
                },
                ..base
            },
            "slip_velocity",
        ),
        (
            WheeledPlantConfig {
                sensors: Sensors {
                    tracker_noise: -1.0,
                    ..base.sensors
                },
                ..base
            },
            "tracker_noise",
        ),
        (
            WheeledPlantConfig {
                multipliers: Multipliers {
                    mass: 0.0,
                    ..base.multipliers
                },
                ..base
            },
            "mass",
        ),
        (
            WheeledPlantConfig {
                multipliers: Multipliers {
                    efficiency: 1.6,
                    ..base.multipliers
                },
                ..base
            },
            "efficiency",
        ),
        // A stiff contact (v_eps = 0.1 mm/s) needs far more than 10 RK4 sub-steps (the
        // linearly implicit default has no such limit).
        (
            WheeledPlantConfig {
                contact: Contact {
                    slip_velocity: 1e-4,
                    ..base.contact
                },
                ..WheeledPlantConfig::rk4()
            },
            "substeps",
        ),
    ];
    let stiff = WheeledPlantConfig {
        contact: Contact {
            slip_velocity: 1e-4,
            ..base.contact
        },
        ..base
    };
    assert!(WheeledPlant::new(&robot, stiff, DT).is_ok());
    for (cfg, expected) in cases {
        assert_eq!(name(cfg, DT), expected);
    }
    let e = WheeledPlant::new(
        &robot,
        WheeledPlantConfig {
            substeps: 0,
            ..base
        },
        DT,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("substeps"), "{e}");
    assert!(MotorDatasheet {
        no_load_current: -0.3,
        ..MotorDatasheet::DEFAULT
    }
    .motor()
    .is_err());
}

/// Parametric uncertainty acts on the plant, not on the driver: a 20 % heavier robot accelerates
/// 1 / (1 + 0.2 m / M_eq) as fast under the same force.
#[test]
fn multipliers_change_the_true_plant_only() {
    let robot = Robot::paper();
    let heavy = WheeledPlantConfig {
        multipliers: Multipliers {
            mass: 1.2,
            ..Multipliers::default()
        },
        ..no_slip_config()
    };
    let mut a = WheeledPlant::new(&robot, no_slip_config(), DT).unwrap();
    let mut b = WheeledPlant::new(&robot, heavy, DT).unwrap();
    let m_a = a.equivalent_model().inertia[0];
    let m_b = b.equivalent_model().inertia[0];
    assert!((m_b - m_a - 0.2 * robot.mass()).abs() < 1e-12);
    let tau = Vector3::new(3.0, 0.0, 0.0);
    for _ in 0..100 {
        a.advance(&tau);
        b.advance(&tau);
    }
    let ratio = b.velocity()[0] / a.velocity()[0];
    assert!((ratio - m_a / m_b).abs() < 2e-3, "{ratio} vs {}", m_a / m_b);
}

#[test]
fn advance_and_measure_do_not_allocate() {
    let robot = Robot::paper();
    // The first model, and the defaults (rolling resistance, ripple, fractional compensation).
    for (source, base) in [
        (PoseSource::Tracker, legacy()),
        (PoseSource::Odometry, legacy()),
        (PoseSource::OdometryImu, legacy()),
        (PoseSource::OdometryImu, WheeledPlantConfig::default()),
        (PoseSource::Tracker, WheeledPlantConfig::rk4()),
    ] {
        let cfg = WheeledPlantConfig {
            sensors: Sensors {
                source,
                delay: 3,
                ..Sensors::default()
            },
            ..base
        };
        let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
        let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
        p.reset(&Vector3::zeros(), &Vector3::zeros());
        c.reset(&Vector3::zeros(), &Vector3::zeros());
        let target = Vector3::new(-0.2, 0.2, 0.0);
        let z = Vector3::zeros();
        let before = allocations();
        let mut sum = 0.0;
        for _ in 0..5_000 {
            let y = p.measure();
            let tau = c.step(&y, &target, &z, &z);
            sum += p.lumped_disturbance(&tau)[0];
            let applied = p.advance(&tau);
            if applied != tau {
                c.set_applied_force(&applied);
            }
            sum += p.wheel_signals().map_or(0.0, |s| s.current[0]);
            p.advance_voltages(&[1.0, -1.0, 0.5, 0.0]);
        }
        assert_eq!(
            allocations() - before,
            0,
            "{source:?} {:?}",
            base.integrator
        );
        assert!(sum.is_finite());
    }
}

/// Cost of one control period: `cargo test --release -p adrc-core --test wheeled -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn cost_of_advance() {
    let robot = Robot::paper();
    use adrc_core::WheeledIntegrator::{Rk4, Rosenbrock};
    for (name, integrator, substeps, base) in [
        ("first model", Rk4, 10, legacy()),
        ("first model", Rk4, 20, legacy()),
        (
            "default (rolling, ripple)",
            Rk4,
            10,
            WheeledPlantConfig::default(),
        ),
        (
            "default (rolling, ripple)",
            Rosenbrock,
            1,
            WheeledPlantConfig::default(),
        ),
    ] {
        let cfg = WheeledPlantConfig {
            integrator,
            substeps,
            ..base
        };
        let mut p = WheeledPlant::new(&robot, cfg, DT).unwrap();
        let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
        c.reset(&Vector3::zeros(), &Vector3::zeros());
        let target = Vector3::new(-0.3, 0.3, 0.0);
        let z = Vector3::zeros();
        let n = 100_000;
        let t0 = std::time::Instant::now();
        for _ in 0..n {
            let y = p.measure();
            let tau = c.step(&y, &target, &z, &z);
            let applied = p.advance(&tau);
            if applied != tau {
                c.set_applied_force(&applied);
            }
        }
        let el = t0.elapsed();
        println!(
            "{name}: {n} control periods, {substeps} {} sub-steps: {el:?}, {:.2} us per period",
            integrator.name(),
            el.as_secs_f64() * 1e6 / n as f64
        );
        assert!(p.pose().iter().all(|x| x.is_finite()));
    }
}

/// `advance` cannot fail: non-finite inputs propagate (like `PaperPlant`) but never panic.
#[test]
fn non_finite_inputs_do_not_panic() {
    let robot = Robot::paper();
    let mut p = WheeledPlant::new(&robot, legacy(), DT).unwrap();
    p.advance_voltages(&[f64::INFINITY, f64::NEG_INFINITY, 0.0, 1.0]);
    assert_eq!(p.wheel_signals().unwrap().voltage, [12.0, -12.0, 0.0, 1.0]);
    for _ in 0..5 {
        p.advance(&Vector3::new(f64::NAN, 0.0, f64::INFINITY));
        let _ = p.measure();
        let _ = p.lumped_disturbance(&Vector3::repeat(f64::NAN));
    }
    assert!(p.pose()[0].is_nan());
    p.reset(&Vector3::zeros(), &Vector3::zeros());
    assert_eq!(p.pose(), Vector3::zeros());
}
