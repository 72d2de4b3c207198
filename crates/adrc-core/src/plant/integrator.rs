//! Fixed-step integrators for second-order systems `qdd = f(t, q, qd)`.

use std::str::FromStr;

use nalgebra::Vector3;

use crate::error::{AdrcError, Result};

/// Integration scheme of a plant sub-step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classical fourth-order Runge-Kutta.
    #[default]
    Rk4,
    /// Semi-implicit (symplectic) Euler: velocity first, then position with the new velocity.
    SemiImplicitEuler,
}

impl Integrator {
    /// The option's name: `"rk4"` or `"semi_implicit_euler"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::SemiImplicitEuler => "semi_implicit_euler",
        }
    }

    /// Advances `(q, qd)` from `t` by `h` under the acceleration `f(t, q, qd)`.
    #[inline]
    pub fn step<F>(self, t: f64, h: f64, q: &mut Vector3<f64>, qd: &mut Vector3<f64>, f: F)
    where
        F: Fn(f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
    {
        match self {
            Self::SemiImplicitEuler => {
                *qd += h * f(t, q, qd);
                *q += h * *qd;
            }
            Self::Rk4 => {
                let half = 0.5 * h;
                let k1q = *qd;
                let k1v = f(t, q, qd);
                let k2q = *qd + half * k1v;
                let k2v = f(t + half, &(*q + half * k1q), &k2q);
                let k3q = *qd + half * k2v;
                let k3v = f(t + half, &(*q + half * k2q), &k3q);
                let k4q = *qd + h * k3v;
                let k4v = f(t + h, &(*q + h * k3q), &k4q);
                *q += (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                *qd += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
        }
    }
}

impl FromStr for Integrator {
    type Err = AdrcError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "rk4" => Ok(Self::Rk4),
            "semi_implicit_euler" => Ok(Self::SemiImplicitEuler),
            _ => Err(AdrcError::UnknownOption {
                name: "integrator",
                expected: "'rk4', 'semi_implicit_euler'",
                got: s.to_owned(),
            }),
        }
    }
}

/// Integration scheme of the wheeled plant (`docs/plant.md`, 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WheeledIntegrator {
    /// ROS2 (Verwer et al. 1999), a two-stage linearly implicit Rosenbrock method: order 2 for
    /// any approximation of the Jacobian, L-stable with the exact one. The stiff contact,
    /// motor-friction and rolling-resistance terms are linearized per wheel, so that one
    /// sub-step per control period is stable; each stage solves a 3x3 system.
    #[default]
    Rosenbrock,
    /// Classical RK4 with explicit sub-steps (the first formulation), limited by the stiffest
    /// rate of the model (`MAX_STIFFNESS_STEP`).
    Rk4,
}

impl WheeledIntegrator {
    /// Default sub-steps per control period of the linearly implicit scheme: 1.
    pub const ROSENBROCK_SUBSTEPS: usize = 1;
    /// Default RK4 sub-steps per control period: 10 (0.1 ms at 1 kHz).
    pub const RK4_SUBSTEPS: usize = 10;

    /// The option's name: `"rosenbrock"` or `"rk4"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rosenbrock => "rosenbrock",
            Self::Rk4 => "rk4",
        }
    }

    /// The default sub-steps per control period of this scheme.
    pub fn default_substeps(self) -> usize {
        match self {
            Self::Rosenbrock => Self::ROSENBROCK_SUBSTEPS,
            Self::Rk4 => Self::RK4_SUBSTEPS,
        }
    }
}

impl FromStr for WheeledIntegrator {
    type Err = AdrcError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "rosenbrock" => Ok(Self::Rosenbrock),
            "rk4" => Ok(Self::Rk4),
            _ => Err(AdrcError::UnknownOption {
                name: "integrator",
                expected: "'rosenbrock', 'rk4'",
                got: s.to_owned(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator qdd = -q up to t = 1: RK4 error O(h^4), semi-implicit Euler O(h).
    #[test]
    fn orders_of_accuracy() {
        let t_end = 1.0f64;
        let err = |scheme: Integrator, n: usize| {
            let h = t_end / n as f64;
            let mut q = Vector3::new(1.0, 0.0, 0.0);
            let mut v = Vector3::new(0.0, 1.0, 0.0);
            for j in 0..n {
                scheme.step(j as f64 * h, h, &mut q, &mut v, |_, q, _| -q);
            }
            let exact_q = Vector3::new(t_end.cos(), t_end.sin(), 0.0);
            let exact_v = Vector3::new(-t_end.sin(), t_end.cos(), 0.0);
            (q - exact_q).norm() + (v - exact_v).norm()
        };
        let r = err(Integrator::Rk4, 100) / err(Integrator::Rk4, 200);
        assert!((r - 16.0).abs() < 1.0, "rk4 ratio {r}");
        let r = err(Integrator::SemiImplicitEuler, 1000) / err(Integrator::SemiImplicitEuler, 2000);
        assert!((r - 2.0).abs() < 0.2, "euler ratio {r}");
    }

    #[test]
    fn constant_acceleration_is_exact_for_rk4() {
        let mut q = Vector3::zeros();
        let mut v = Vector3::new(1.0, 0.0, 0.0);
        Integrator::Rk4.step(0.0, 0.5, &mut q, &mut v, |_, _, _| {
            Vector3::new(2.0, 0.0, 0.0)
        });
        assert!((q[0] - (0.5 + 0.25)).abs() < 1e-15 && (v[0] - 2.0).abs() < 1e-15);
    }
}
