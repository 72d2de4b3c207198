//! Wheel-ground contact of a Mecanum wheel: the 45-degree roller geometry consistent with J
//! (`kinematics.rs`), friction-limited traction along the roller axis and a small viscous
//! resistance of the free rollers. See `docs/plant.md`, section 3.
//!
//! Wheel i sits at `p_i = (px_i, py_i)` in the body frame; the roller axis (the traction
//! direction, on the ground) is `u_i = (1, s_i) / sqrt 2`, the free rolling direction
//! `n_i = (-s_i, 1) / sqrt 2`. The velocity of the contact patch is the hub velocity minus the
//! rim speed, `c_i = (vx - w py_i - r phi'_i, vy + w px_i)`. Pure rolling (`c_i . u_i = 0`) is
//! `r phi'_i = (J nu)_i`, eq. 1 of the paper, with these signs:
//!
//! | wheel | p_i | s_i |
//! |---|---|---|
//! | front_left | (+d1, +d2) | -1 |
//! | front_right | (+d1, -d2) | +1 |
//! | rear_left | (-d1, +d2) | +1 |
//! | rear_right | (-d1, -d2) | -1 |

use std::f64::consts::FRAC_1_SQRT_2;

use crate::error::{non_negative, positive, Result};
use crate::model::Robot;

/// Contact parameters, the same for the four wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Coulomb friction coefficient mu_c of the roller on the ground (dimensionless).
    pub friction: f64,
    /// Slip speed v_eps (m/s) of the regularized friction law `F = -mu_c N tanh(v_s / v_eps)`.
    pub slip_velocity: f64,
    /// Viscous resistance c_r (N s/m) of the rollers against the contact speed along the free
    /// direction.
    pub roller_damping: f64,
    /// Gravity g (m/s²); the normal load per wheel is the static split `N = m g / 4`.
    pub gravity: f64,
}

impl Contact {
    /// Default mu_c: 0.7, rubber or polyurethane rollers on a hard floor.
    pub const DEFAULT_FRICTION: f64 = 0.7;
    /// Default v_eps: 10 mm/s (creep of rubber rollers; about 1.5 % of the top speed).
    pub const DEFAULT_SLIP_VELOCITY: f64 = 0.01;
    /// Default c_r: 0.25 N s/m, so that the no-slip lateral damping `8 c_r` equals the nominal
    /// mu_y = 2 N s/m of the paper's model.
    pub const DEFAULT_ROLLER_DAMPING: f64 = 0.25;
    /// Standard gravity (m/s²).
    pub const GRAVITY: f64 = 9.80665;

    /// Checks the parameters: mu_c, v_eps, g > 0, c_r >= 0, all finite.
    ///
    /// # Errors
    /// [`crate::AdrcError`] naming the field.
    pub fn validate(&self) -> Result<()> {
        positive("friction", self.friction)?;
        positive("slip_velocity", self.slip_velocity)?;
        non_negative("roller_damping", self.roller_damping)?;
        positive("gravity", self.gravity)?;
        Ok(())
    }
}

impl Default for Contact {
    fn default() -> Self {
        Self {
            friction: Self::DEFAULT_FRICTION,
            slip_velocity: Self::DEFAULT_SLIP_VELOCITY,
            roller_damping: Self::DEFAULT_ROLLER_DAMPING,
            gravity: Self::GRAVITY,
        }
    }
}

/// Positions and roller directions of the four wheels (order of the rows of J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelGeometry {
    /// Wheel radius r (m).
    pub r: f64,
    /// x of each wheel centre in the body frame (m).
    pub px: [f64; 4],
    /// y of each wheel centre in the body frame (m).
    pub py: [f64; 4],
    /// Roller sign s_i: traction direction u_i = (1, s_i) / sqrt 2.
    pub s: [f64; 4],
}

impl WheelGeometry {
    /// The geometry of `robot`: wheels at (+-d1, +-d2).
    pub fn new(robot: &Robot) -> Self {
        let (a, b) = (robot.d1(), robot.d2());
        Self {
            r: robot.wheel_radius(),
            px: [a, a, -a, -a],
            py: [b, -b, b, -b],
            s: [-1.0, 1.0, 1.0, -1.0],
        }
    }

    /// Contact-patch velocity components (along u_i, along n_i) (m/s) of wheel `i` for the body
    /// twist (vx, vy, w) and the wheel rate `phid` (rad/s).
    #[inline]
    pub fn contact_velocity(&self, i: usize, vx: f64, vy: f64, w: f64, phid: f64) -> (f64, f64) {
        let cx = vx - w * self.py[i] - self.r * phid;
        let cy = vy + w * self.px[i];
        let s = self.s[i];
        ((cx + s * cy) * FRAC_1_SQRT_2, (cy - s * cx) * FRAC_1_SQRT_2)
    }

    /// Body-frame force (Fx, Fy) of a contact force with components `ft` along u_i and `fn_`
    /// along n_i.
    #[inline]
    pub fn force(&self, i: usize, ft: f64, fn_: f64) -> (f64, f64) {
        let s = self.s[i];
        (
            (ft - s * fn_) * FRAC_1_SQRT_2,
            (s * ft + fn_) * FRAC_1_SQRT_2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::Kinematics;
    use nalgebra::Vector3;

    /// Wheel rates of eq. 1 give zero slip along every roller axis, for any twist.
    #[test]
    fn pure_rolling_is_equation_one() {
        let robot = Robot::paper();
        let g = WheelGeometry::new(&robot);
        let kin = Kinematics::new(&robot);
        for nu in [
            Vector3::new(0.3, 0.0, 0.0),
            Vector3::new(0.0, -0.2, 0.0),
            Vector3::new(0.0, 0.0, 0.7),
            Vector3::new(0.2, 0.1, -0.4),
        ] {
            let rates = kin.wheel_rates(&nu);
            for i in 0..4 {
                let (st, sn) = g.contact_velocity(i, nu[0], nu[1], nu[2], rates[i]);
                assert!(st.abs() < 1e-14, "wheel {i} twist {nu:?}");
                // The free rollers take sqrt 2 times the lateral hub speed.
                let vy_hub = nu[1] + nu[2] * g.px[i];
                assert!((sn - 2f64.sqrt() * vy_hub).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn force_directions_are_orthonormal() {
        let g = WheelGeometry::new(&Robot::paper());
        for i in 0..4 {
            let (ux, uy) = g.force(i, 1.0, 0.0);
            let (nx, ny) = g.force(i, 0.0, 1.0);
            assert!((ux * ux + uy * uy - 1.0).abs() < 1e-15);
            assert!((nx * nx + ny * ny - 1.0).abs() < 1e-15);
            assert!((ux * nx + uy * ny).abs() < 1e-15);
        }
        assert!(Contact {
            friction: 0.0,
            ..Contact::default()
        }
        .validate()
        .is_err());
    }
}
