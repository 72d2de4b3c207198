//! Robot parameters and the rigid-body model of eqs. 6-9.
//!
//! `M qdd + mu qd = tau + Gamma` with diagonal `M` and `mu` (see `docs/model.md`, sections 1 and 3).

use nalgebra::Vector3;

use crate::error::{each3, non_negative, positive, within, AdrcError, Result};

/// Physical parameters of a four-wheel Mecanum robot. Lengths in m, masses in kg, inertias in
/// kg m², viscous friction in N s/m (x, y) and N m s/rad (theta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robot {
    mass: f64,
    wheel_radius: f64,
    d1: f64,
    d2: f64,
    platform_inertia: f64,
    wheel_inertia: f64,
    friction: Vector3<f64>,
}

impl Robot {
    /// Paper, Table 1: 4.7 kg.
    pub const PAPER_MASS: f64 = 4.7;
    /// Paper, Table 1: 30 mm.
    pub const PAPER_WHEEL_RADIUS: f64 = 0.030;
    /// Paper, Table 1: 255 mm.
    pub const PAPER_D1: f64 = 0.255;
    /// Paper, Table 1: 85 mm.
    pub const PAPER_D2: f64 = 0.085;
    /// Not in the paper: a solid 4.7 kg box of 578 x 260 mm, `m (L² + W²) / 12`.
    pub const DEFAULT_PLATFORM_INERTIA: f64 = 4.7 * (0.578 * 0.578 + 0.260 * 0.260) / 12.0;
    /// Not in the paper: a 0.15 kg disc of radius 30 mm, `m_w r² / 2`.
    pub const DEFAULT_WHEEL_INERTIA: f64 = 0.5 * 0.15 * 0.030 * 0.030;
    /// Not in the paper: chosen viscous friction (N s/m, N s/m, N m s/rad).
    pub const DEFAULT_FRICTION: [f64; 3] = [2.0, 2.0, 0.2];

    /// Builds a robot, validating every parameter.
    ///
    /// # Errors
    /// [`AdrcError`] naming the parameter when a value is non-finite, `mass`, `wheel_radius`,
    /// `platform_inertia` or `wheel_inertia` is not positive, `d1`, `d2` or a friction coefficient
    /// is negative, or `d1 + d2` is zero.
    pub fn new(
        mass: f64,
        wheel_radius: f64,
        d1: f64,
        d2: f64,
        platform_inertia: f64,
        wheel_inertia: f64,
        friction: [f64; 3],
    ) -> Result<Self> {
        positive("mass", mass)?;
        within("mass", mass, 1e-6, 1e6, "kg")?;
        positive("wheel_radius", wheel_radius)?;
        within("wheel_radius", wheel_radius, 1e-4, 10.0, "m")?;
        non_negative("d1", d1)?;
        within("d1", d1, 0.0, 1e3, "m")?;
        non_negative("d2", d2)?;
        within("d2", d2, 0.0, 1e3, "m")?;
        positive("d1 + d2", d1 + d2)?;
        within("d1 + d2", d1 + d2, 1e-4, 2e3, "m")?;
        positive("platform_inertia", platform_inertia)?;
        within("platform_inertia", platform_inertia, 1e-12, 1e9, "kg m^2")?;
        positive("wheel_inertia", wheel_inertia)?;
        within("wheel_inertia", wheel_inertia, 1e-15, 1e6, "kg m^2")?;
        each3("friction", friction, non_negative)?;
        for f in friction {
            within("friction", f, 0.0, 1e9, "N s/m or N m s/rad")?;
        }
        Ok(Self {
            mass,
            wheel_radius,
            d1,
            d2,
            platform_inertia,
            wheel_inertia,
            friction: Vector3::from(friction),
        })
    }

    /// The paper's robot (Table 1) with the documented estimates for what the paper omits.
    pub fn paper() -> Self {
        Self {
            mass: Self::PAPER_MASS,
            wheel_radius: Self::PAPER_WHEEL_RADIUS,
            d1: Self::PAPER_D1,
            d2: Self::PAPER_D2,
            platform_inertia: Self::DEFAULT_PLATFORM_INERTIA,
            wheel_inertia: Self::DEFAULT_WHEEL_INERTIA,
            friction: Vector3::from(Self::DEFAULT_FRICTION),
        }
    }

    /// Mass of the robot (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }
    /// Wheel radius r (m).
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }
    /// Distance d1 (m).
    pub fn d1(&self) -> f64 {
        self.d1
    }
    /// Distance d2 (m).
    pub fn d2(&self) -> f64 {
        self.d2
    }
    /// Lever arm d = d1 + d2 (m).
    pub fn d(&self) -> f64 {
        self.d1 + self.d2
    }
    /// Platform yaw inertia Ip (kg m²).
    pub fn platform_inertia(&self) -> f64 {
        self.platform_inertia
    }
    /// Wheel spin inertia Iw (kg m²).
    pub fn wheel_inertia(&self) -> f64 {
        self.wheel_inertia
    }
    /// Viscous friction diag(mu) (N s/m, N s/m, N m s/rad).
    pub fn friction(&self) -> Vector3<f64> {
        self.friction
    }

    /// Diagonal of the inertia matrix M of eq. 7 (kg, kg, kg m²).
    pub fn inertia(&self) -> Vector3<f64> {
        let r2 = self.wheel_radius * self.wheel_radius;
        let lin = self.mass + 4.0 * self.wheel_inertia / r2;
        let d = self.d();
        let rot = self.platform_inertia + 4.0 * d * d * self.wheel_inertia / r2;
        Vector3::new(lin, lin, rot)
    }
}

impl Default for Robot {
    fn default() -> Self {
        Self::paper()
    }
}

/// Parametric uncertainty of eq. 8: the true plant has `M + dm` and `mu + dmu`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Uncertainty {
    /// Inertia error dM (kg, kg, kg m²).
    pub dm: Vector3<f64>,
    /// Friction error dmu (N s/m, N s/m, N m s/rad).
    pub dmu: Vector3<f64>,
}

impl Uncertainty {
    /// Validates the errors against a robot: `M + dm > 0` and `mu + dmu >= 0` per axis.
    ///
    /// # Errors
    /// [`AdrcError`] naming `mass_error` or `friction_error`.
    pub fn new(robot: &Robot, dm: [f64; 3], dmu: [f64; 3]) -> Result<Self> {
        let m = robot.inertia();
        let mu = robot.friction();
        for i in 0..3 {
            crate::error::finite("mass_error", dm[i])?;
            crate::error::finite("friction_error", dmu[i])?;
            within("friction_error", dmu[i], -1e9, 1e9, "N s/m or N m s/rad")?;
            // The true inertia stays between 0.1 % and 10^6 times the model's.
            if m[i] + dm[i] < 1e-3 * m[i] || m[i] + dm[i] > 1e6 * m[i] {
                return Err(AdrcError::OutOfRange {
                    name: "mass_error",
                    expected: format!(
                        "such that M + mass_error is in [1e-3 M, 1e6 M], M[{i}] = {}",
                        m[i]
                    ),
                    value: dm[i],
                });
            }
            if mu[i] + dmu[i] < 0.0 {
                return Err(AdrcError::OutOfRange {
                    name: "friction_error",
                    expected: format!(">= -mu[{i}] = {}", -mu[i]),
                    value: dmu[i],
                });
            }
        }
        Ok(Self {
            dm: Vector3::from(dm),
            dmu: Vector3::from(dmu),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_inertia_matches_formula() {
        let r = Robot::paper();
        let m = r.inertia();
        // 4 Iw / r² = 4 * 0.5 * 0.15 = 0.3 kg exactly.
        assert!((m[0] - 5.0).abs() < 1e-12);
        assert_eq!(m[0], m[1]);
        let expected =
            4.7 * (0.578f64.powi(2) + 0.26f64.powi(2)) / 12.0 + 4.0 * 0.34 * 0.34 * 0.15 / 2.0;
        assert!((m[2] - expected).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_parameters() {
        let ok = |m, r| Robot::new(m, r, 0.1, 0.1, 0.1, 1e-4, [1.0; 3]);
        assert!(ok(1.0, 0.05).is_ok());
        assert!(matches!(
            ok(0.0, 0.05),
            Err(AdrcError::NonPositive { name: "mass", .. })
        ));
        assert!(matches!(
            ok(1.0, f64::NAN),
            Err(AdrcError::NonFinite {
                name: "wheel_radius",
                ..
            })
        ));
        assert!(Robot::new(1.0, 0.05, 0.0, 0.0, 0.1, 1e-4, [1.0; 3]).is_err());
        assert!(Robot::new(1.0, 0.05, 0.1, 0.1, 0.1, 1e-4, [1.0, -1.0, 0.0]).is_err());
        let r = Robot::paper();
        assert!(Uncertainty::new(&r, [-5.0, 0.0, 0.0], [0.0; 3]).is_err());
        assert!(Uncertainty::new(&r, [1.0, 0.0, 0.0], [-3.0, 0.0, 0.0]).is_err());
        assert!(Uncertainty::new(&r, [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]).is_ok());
    }
}
