//! Closed-loop simulation: controller + observer + filter + plant over N control periods.
//! See `docs/model.md`, section 8.

use nalgebra::Vector3;

use super::matching_periods;
use crate::control::Control;
use crate::error::{within, AdrcError, Result, MAX_SIGNAL};
use crate::plant::Plant;

/// A reference trajectory as three row-major `N x 3` arrays (position, velocity, acceleration).
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    pos: &'a [f64],
    vel: &'a [f64],
    acc: &'a [f64],
}

impl<'a> Reference<'a> {
    /// Validates shapes (equal lengths, a multiple of 3, at least one row) and finiteness.
    ///
    /// # Errors
    /// [`AdrcError::Shape`] or [`AdrcError::NonFinite`] naming the array.
    pub fn new(pos: &'a [f64], vel: &'a [f64], acc: &'a [f64]) -> Result<Self> {
        if pos.is_empty() || pos.len() % 3 != 0 {
            return Err(AdrcError::Shape {
                name: "pos",
                expected: "shape (N, 3) with N >= 1".into(),
                got: format!("{} values", pos.len()),
            });
        }
        for (name, a) in [("vel", vel), ("acc", acc)] {
            if a.len() != pos.len() {
                return Err(AdrcError::Shape {
                    name,
                    expected: format!("shape ({}, 3) like pos", pos.len() / 3),
                    got: format!("{} values", a.len()),
                });
            }
        }
        for (name, a) in [("pos", pos), ("vel", vel), ("acc", acc)] {
            for &x in a {
                within(name, x, -MAX_SIGNAL, MAX_SIGNAL, "(m, rad, s)")?;
            }
        }
        Ok(Self { pos, vel, acc })
    }

    /// Number of rows N.
    pub fn len(&self) -> usize {
        self.pos.len() / 3
    }

    /// Always false: a reference has at least one row.
    pub fn is_empty(&self) -> bool {
        false
    }

    #[inline]
    fn row3(a: &[f64], k: usize) -> Vector3<f64> {
        Vector3::new(a[3 * k], a[3 * k + 1], a[3 * k + 2])
    }

    /// Position, velocity and acceleration of row `k < len()`.
    #[inline]
    pub fn row(&self, k: usize) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (
            Self::row3(self.pos, k),
            Self::row3(self.vel, k),
            Self::row3(self.acc, k),
        )
    }
}

/// Everything a simulation records, each `N x 3` array row-major in a flat vector.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimResult {
    /// t_k = k dt (s), N values.
    pub time: Vec<f64>,
    /// Pose q_k (m, m, rad).
    pub pose: Vec<f64>,
    /// Velocity (m/s, m/s, rad/s).
    pub velocity: Vec<f64>,
    /// Generalized force tau_k (N, N, N m).
    pub tau: Vec<f64>,
    /// True lumped disturbance Gamma_k (N, N, N m).
    pub gamma: Vec<f64>,
    /// Estimate Gamma_hat_k (N, N, N m).
    pub gamma_hat: Vec<f64>,
    /// Observer position estimate after step k (m, m, rad).
    pub x1_hat: Vec<f64>,
    /// Observer velocity estimate after step k (m/s, m/s, rad/s).
    pub x2_hat: Vec<f64>,
    /// Sign term s_k, the filter input (dimensionless).
    pub observer_input: Vec<f64>,
    /// Measurement y_k the controller received (m, m, rad).
    pub measured: Vec<f64>,
    /// Generalized force the actuators delivered over period k (N, N, N m).
    pub applied: Vec<f64>,
    /// Armature voltages per wheel (V), N x 4; empty for plants without wheels.
    pub wheel_voltage: Vec<f64>,
    /// Armature currents per wheel (A), N x 4; empty for plants without wheels.
    pub wheel_current: Vec<f64>,
    /// Wheel slip speeds (m/s), N x 4; empty for plants without wheels.
    pub wheel_slip: Vec<f64>,
}

impl SimResult {
    /// Buffers for `n` periods, reserved fallibly: a run too long for the memory is refused
    /// with the size it would need instead of aborting.
    fn with_capacity(n: usize, wheels: bool) -> Result<Self> {
        let mut out = Self::default();
        let per_row = 11 * 3 + 1 + if wheels { 12 } else { 0 };
        let oom = || AdrcError::OutOfMemory {
            name: "simulation",
            bytes: (n as f64) * (per_row as f64) * 8.0,
        };
        let rows = n.checked_mul(3).ok_or_else(oom)?;
        out.time.try_reserve_exact(n).map_err(|_| oom())?;
        for v in [
            &mut out.pose,
            &mut out.velocity,
            &mut out.tau,
            &mut out.gamma,
            &mut out.gamma_hat,
            &mut out.x1_hat,
            &mut out.x2_hat,
            &mut out.observer_input,
            &mut out.measured,
            &mut out.applied,
        ] {
            v.try_reserve_exact(rows).map_err(|_| oom())?;
        }
        if wheels {
            let quads = n.checked_mul(4).ok_or_else(oom)?;
            for v in [
                &mut out.wheel_voltage,
                &mut out.wheel_current,
                &mut out.wheel_slip,
            ] {
                v.try_reserve_exact(quads).map_err(|_| oom())?;
            }
        }
        Ok(out)
    }
}

fn push3(out: &mut Vec<f64>, v: &Vector3<f64>) {
    out.extend_from_slice(v.as_slice());
}

/// Runs `controller` (a copy: the argument is left untouched) against `plant` over the reference.
/// The plant and the controller start at `q0` (default: the first reference position), at rest,
/// with the plant's clock at 0. When the plant delivers a force other than the one commanded
/// (saturation), the controller is told (anti-windup); [`simulate_with`] can turn that off.
///
/// # Errors
/// The plant's period differs from the controller's, `q0` out of range, or the buffers do not
/// fit in memory.
pub fn simulate<C: Control + Clone, P: Plant>(
    controller: &C,
    plant: &mut P,
    reference: &Reference<'_>,
    q0: Option<[f64; 3]>,
) -> Result<SimResult> {
    simulate_with(controller, plant, reference, q0, true)
}

/// [`simulate`] with the anti-windup feedback of the delivered force on (`anti_windup`) or off
/// (the observer then believes the commanded force was applied, as a loop without actuator
/// feedback does).
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with<C: Control + Clone, P: Plant>(
    controller: &C,
    plant: &mut P,
    reference: &Reference<'_>,
    q0: Option<[f64; 3]>,
    anti_windup: bool,
) -> Result<SimResult> {
    matching_periods(controller.dt(), plant.dt())?;
    let n = reference.len();
    let q0 = match q0 {
        Some(q) => {
            for x in q {
                within("q0", x, -MAX_SIGNAL, MAX_SIGNAL, "(m, rad)")?;
            }
            Vector3::from(q)
        }
        None => reference.row(0).0,
    };
    let mut ctrl = controller.clone();
    let zero = Vector3::zeros();
    ctrl.reset(&q0, &zero);
    plant.reset(&q0, &zero);
    let mut out = SimResult::with_capacity(n, plant.wheel_signals().is_some())?;
    for k in 0..n {
        let q = plant.pose();
        let y = plant.measure();
        let (p, v, a) = reference.row(k);
        let tau = ctrl.step(&y, &p, &v, &a);
        out.time.push(plant.time());
        push3(&mut out.pose, &q);
        push3(&mut out.measured, &y);
        push3(&mut out.velocity, &plant.velocity());
        push3(&mut out.tau, &tau);
        push3(&mut out.gamma, &plant.lumped_disturbance(&tau));
        push3(&mut out.gamma_hat, &ctrl.disturbance());
        push3(&mut out.x1_hat, &ctrl.position_estimate());
        push3(&mut out.x2_hat, &ctrl.velocity_estimate());
        push3(&mut out.observer_input, &ctrl.observer_input());
        let applied = plant.advance(&tau);
        if anti_windup && applied != tau {
            ctrl.set_applied_force(&applied);
        }
        push3(&mut out.applied, &applied);
        if let Some(w) = plant.wheel_signals() {
            out.wheel_voltage.extend_from_slice(&w.voltage);
            out.wheel_current.extend_from_slice(&w.current);
            out.wheel_slip.extend_from_slice(&w.slip);
        }
    }
    Ok(out)
}
