//! The paper's plant (eq. 8-9): the rigid body with parametric uncertainty and an external
//! disturbance, integrated with sub-steps under a zero-order hold on the force.

use nalgebra::Vector3;

use super::{Disturbance, Integrator, Plant};
use crate::error::{period, AdrcError, Result};
use crate::model::{Robot, Uncertainty};

/// Configuration of [`PaperPlant`] besides the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperPlantConfig {
    pub uncertainty: Uncertainty,
    pub disturbance: Disturbance,
    pub integrator: Integrator,
    /// Sub-steps per control period (>= 1).
    pub substeps: usize,
}

impl PaperPlantConfig {
    /// Default integrator: classical RK4.
    pub const DEFAULT_INTEGRATOR: Integrator = Integrator::Rk4;
    /// Default sub-steps per control period.
    pub const DEFAULT_SUBSTEPS: usize = 10;
}

impl Default for PaperPlantConfig {
    fn default() -> Self {
        Self {
            uncertainty: Uncertainty::default(),
            disturbance: Disturbance::None,
            integrator: Self::DEFAULT_INTEGRATOR,
            substeps: Self::DEFAULT_SUBSTEPS,
        }
    }
}

/// The plant of eq. 8: `(M + dM) qdd + (mu + dmu) qd = tau + delta(t)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperPlant {
    robot: Robot,
    config: PaperPlantConfig,
    dt: f64,
    /// Control periods since the last reset: the clock.
    k: usize,
    h: f64,
    inv_m_true: Vector3<f64>,
    mu_true: Vector3<f64>,
    /// One sub-step under a force `f` held over it is linear in `(qd, f)`:
    /// `q' = q + sub[0] qd + sub[1] f`, `qd' = sub[2] qd + sub[3] f` (per axis).
    sub: [Vector3<f64>; 4],
    q: Vector3<f64>,
    qd: Vector3<f64>,
}

impl PaperPlant {
    /// A plant of `robot` for control period `dt` (s), at rest at the origin.
    ///
    /// # Errors
    /// `dt` not finite and positive, `substeps` zero, or an invalid disturbance.
    pub fn new(robot: &Robot, config: PaperPlantConfig, dt: f64) -> Result<Self> {
        period("dt", dt)?;
        super::substeps(config.substeps)?;
        config.disturbance.validate()?;
        let m_true = robot.inertia() + config.uncertainty.dm;
        let mu_true = robot.friction() + config.uncertainty.dmu;
        // Explicit stability of the friction pole: a h within the integrator's real-axis
        // stability limit (2 for semi-implicit Euler, 2.78 for RK4; with a margin).
        let limit = match config.integrator {
            Integrator::SemiImplicitEuler => 1.9,
            Integrator::Rk4 => 2.5,
        };
        let a = (0..3).map(|i| mu_true[i] / m_true[i]).fold(0.0, f64::max);
        let h = dt / config.substeps as f64;
        if a.is_nan() || a * h > limit {
            return Err(AdrcError::OutOfRange {
                name: "substeps",
                expected: format!(
                    ">= {} for dt = {dt} s with this friction and mass (stiffness mu/M = {a:e} 1/s)",
                    (a * dt / limit).ceil()
                ),
                value: config.substeps as f64,
            });
        }
        let inv_m_true = m_true.map(|x| 1.0 / x);
        // The sub-step's coefficients: the integrator applied to the unit velocity and to the
        // unit force (superposition; the acceleration (f - mu qd) / M is linear).
        let basis = |v0: f64, f: f64| {
            let (mut q, mut v) = (Vector3::zeros(), Vector3::repeat(v0));
            let force = Vector3::repeat(f);
            config.integrator.step(0.0, h, &mut q, &mut v, |_, _, v| {
                (force - mu_true.component_mul(v)).component_mul(&inv_m_true)
            });
            (q, v)
        };
        let ((qv, vv), (qf, vf)) = (basis(1.0, 0.0), basis(0.0, 1.0));
        Ok(Self {
            robot: *robot,
            h,
            dt,
            k: 0,
            inv_m_true,
            mu_true,
            sub: [qv, qf, vv, vf],
            config,
            q: Vector3::zeros(),
            qd: Vector3::zeros(),
        })
    }

    /// True acceleration under `tau` at time `t` in period `k`.
    #[inline]
    fn accel(&self, k: usize, t: f64, qd: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        (tau + self.config.disturbance.at(k, t) - self.mu_true.component_mul(qd))
            .component_mul(&self.inv_m_true)
    }

    /// The configuration.
    pub fn config(&self) -> &PaperPlantConfig {
        &self.config
    }

    /// The nominal robot (its M and mu; the true ones add the uncertainty).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
}

impl Plant for PaperPlant {
    fn dt(&self) -> f64 {
        self.dt
    }

    fn periods(&self) -> u64 {
        self.k as u64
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

    fn lumped_disturbance(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        let k = self.k;
        let t = k as f64 * self.dt;
        let qdd = self.accel(k, t, &self.qd, tau);
        let u = &self.config.uncertainty;
        self.config.disturbance.at(k, t) - u.dm.component_mul(&qdd) - u.dmu.component_mul(&self.qd)
    }

    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        let k = self.k;
        self.k = k.saturating_add(1);
        let (mut q, mut qd) = (self.q, self.qd);
        if let Some(d) = self.config.disturbance.held_over_period(k) {
            // The force is constant over the period: each sub-step is the linear map above
            // (the same integrator, to rounding), two multiply-adds per state on the chain.
            let f = tau + d;
            let [qv, qf, vv, vf] = self.sub;
            let (fq, fv) = (qf.component_mul(&f), vf.component_mul(&f));
            for _ in 0..self.config.substeps {
                q += qv.component_mul(&qd) + fq;
                qd = vv.component_mul(&qd) + fv;
            }
            self.q = q;
            self.qd = qd;
            return *tau;
        }
        let t0 = k as f64 * self.dt;
        for j in 0..self.config.substeps {
            let t = t0 + j as f64 * self.h;
            self.config
                .integrator
                .step(t, self.h, &mut q, &mut qd, |t, _, v| {
                    self.accel(k, t, v, tau)
                });
        }
        self.q = q;
        self.qd = qd;
        *tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From rest under a constant force F the exact velocity is (F/mu)(1 - exp(-mu t / M)).
    #[test]
    fn matches_first_order_velocity_solution() {
        let robot = Robot::paper();
        let dt = 1e-3;
        let mut p = PaperPlant::new(&robot, PaperPlantConfig::default(), dt).unwrap();
        p.reset(&Vector3::zeros(), &Vector3::zeros());
        let tau = Vector3::new(1.0, -2.0, 0.1);
        for _ in 0..1000 {
            p.advance(&tau);
        }
        let (m, mu) = (robot.inertia(), robot.friction());
        for i in 0..3 {
            let v = tau[i] / mu[i] * (1.0 - (-mu[i] / m[i] * 1.0).exp());
            assert!((p.velocity()[i] - v).abs() < 1e-10, "axis {i}");
        }
    }

    /// The linear-map sub-steps (force held over the period) against the integrator itself
    /// (a step disturbance that is on from the start takes the general path), both schemes.
    #[test]
    fn held_force_sub_steps_match_the_integrator() {
        let robot = Robot::paper();
        let unc = Uncertainty::new(&robot, [1.2, -0.5, 0.01], [0.3, 0.0, -0.05]).unwrap();
        let d = Vector3::new(2.0, -1.0, 0.05);
        for integrator in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
            let cfg = |disturbance| PaperPlantConfig {
                uncertainty: unc,
                disturbance,
                integrator,
                substeps: 7,
            };
            let mut fast = PaperPlant::new(&robot, cfg(Disturbance::Constant(d)), 1e-3).unwrap();
            let general = Disturbance::Step {
                time: -1.0,
                value: d,
            };
            let mut slow = PaperPlant::new(&robot, cfg(general), 1e-3).unwrap();
            for p in [&mut fast, &mut slow] {
                p.reset(
                    &Vector3::new(0.1, -0.2, 0.3),
                    &Vector3::new(0.5, 0.25, -1.0),
                );
            }
            for k in 0..5000 {
                let tau = Vector3::new((k as f64 * 0.01).sin(), 1.0, -0.1 * (k % 7) as f64);
                fast.advance(&tau);
                slow.advance(&tau);
                let (dq, dv) = (fast.pose() - slow.pose(), fast.velocity() - slow.velocity());
                let scale = 1.0 + slow.pose().amax() + slow.velocity().amax();
                assert!(
                    dq.amax().max(dv.amax()) < 1e-12 * scale,
                    "{integrator:?} k {k}"
                );
            }
        }
    }

    #[test]
    fn lumped_disturbance_of_mass_error() {
        let robot = Robot::paper();
        let unc = Uncertainty::new(&robot, [1.0, 0.0, 0.0], [0.0; 3]).unwrap();
        let cfg = PaperPlantConfig {
            uncertainty: unc,
            disturbance: Disturbance::Constant(Vector3::new(5.0, 0.0, 0.0)),
            ..Default::default()
        };
        let p = PaperPlant::new(&robot, cfg, 1e-3).unwrap();
        // At rest: qdd = (tau + 5) / 6, Gamma = 5 - 1 * qdd.
        let g = p.lumped_disturbance(&Vector3::new(1.0, 0.0, 0.0));
        assert!((g[0] - (5.0 - 1.0)).abs() < 1e-14);
    }
}
