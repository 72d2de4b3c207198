//! Mecanum kinematics (eqs. 1-2), the world/body rotation and the wheel-torque allocation.
//!
//! Wheel order (the paper's theta_1..theta_4): front_left, front_right, rear_left, rear_right, in
//! the REP-103 body frame (x forward, y left, theta counter-clockwise). See `docs/model.md`, section 2.

use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Vector3, Vector4};

use super::robot::Robot;

/// Wheel names in the order of the rows of J.
pub const WHEEL_NAMES: [&str; 4] = ["front_left", "front_right", "rear_left", "rear_right"];

/// Kinematics of a robot with wheel radius `r` (m) and lever arm `d = d1 + d2` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    r: f64,
    d: f64,
}

impl Kinematics {
    /// Kinematics of `robot`.
    pub fn new(robot: &Robot) -> Self {
        Self {
            r: robot.wheel_radius(),
            d: robot.d(),
        }
    }

    /// The matrix J of eq. 1 (without the factor 1/r): `wheel_rates = (1/r) J nu`.
    pub fn jacobian(&self) -> Matrix4x3<f64> {
        let d = self.d;
        Matrix4x3::new(
            1.0, -1.0, -d, //
            1.0, 1.0, d, //
            1.0, 1.0, -d, //
            1.0, -1.0, d,
        )
    }

    /// The pseudo-inverse J* of `(1/r) J`: `nu = J* wheel_rates` (corrected eq. 2).
    pub fn pseudo_inverse(&self) -> Matrix3x4<f64> {
        let q = self.r / 4.0;
        let w = q / self.d;
        Matrix3x4::new(
            q, q, q, q, //
            -q, q, q, -q, //
            -w, w, -w, w,
        )
    }

    /// Wheel rates (rad/s) from a body twist (m/s, m/s, rad/s), eq. 1.
    pub fn wheel_rates(&self, body_twist: &Vector3<f64>) -> Vector4<f64> {
        let (vx, vy, w) = (body_twist[0], body_twist[1], body_twist[2] * self.d);
        Vector4::new(vx - vy - w, vx + vy + w, vx + vy - w, vx - vy + w) / self.r
    }

    /// Body twist (m/s, m/s, rad/s) from wheel rates (rad/s), the least-squares inverse of eq. 1.
    pub fn body_twist(&self, wheel_rates: &Vector4<f64>) -> Vector3<f64> {
        self.pseudo_inverse() * wheel_rates
    }

    /// Wheel torques (N m) that produce the body generalized force `f_body` (N, N, N m) with the
    /// least sum of squares: `r (J^+)^T f_body`, the inverse of [`Self::body_force`].
    pub fn wheel_torques(&self, f_body: &Vector3<f64>) -> Vector4<f64> {
        // r (J^+)^T = r (J*/r)^T = (J*)^T.
        self.pseudo_inverse().transpose() * f_body
    }

    /// Body generalized force (N, N, N m) of wheel torques (N m), by virtual work: `(1/r) J^T tau_w`.
    pub fn body_force(&self, wheel_torques: &Vector4<f64>) -> Vector3<f64> {
        self.jacobian().transpose() * wheel_torques / self.r
    }

    /// Wheel torques (N m) for a world-frame generalized force (N, N, N m) at heading `theta` (rad).
    pub fn wheel_torques_world(&self, tau_world: &Vector3<f64>, theta: f64) -> Vector4<f64> {
        self.wheel_torques(&world_to_body(tau_world, theta))
    }
}

/// R(theta): body-frame components to world-frame components (theta about z).
pub fn rotation(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R(theta)^T v`: world-frame (x, y, theta) components to the body frame.
pub fn world_to_body(v: &Vector3<f64>, theta: f64) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    Vector3::new(c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2])
}

/// `R(theta) v`: body-frame (x, y, theta) components to the world frame.
pub fn body_to_world(v: &Vector3<f64>, theta: f64) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    Vector3::new(c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin() -> Kinematics {
        Kinematics::new(&Robot::paper())
    }

    #[test]
    fn pseudo_inverse_is_left_inverse() {
        let k = kin();
        let p = k.pseudo_inverse() * k.jacobian() / 0.030;
        assert!((p - Matrix3::identity()).abs().max() < 1e-14);
        // Equals the Moore-Penrose pseudo-inverse computed by SVD.
        let pinv = (k.jacobian() / 0.030).pseudo_inverse(1e-12).unwrap();
        assert!((pinv - k.pseudo_inverse()).abs().max() < 1e-12);
    }

    #[test]
    fn jj_star_is_rank_three_projector() {
        let k = kin();
        let p = k.jacobian() / 0.030 * k.pseudo_inverse();
        assert!((p * p - p).abs().max() < 1e-13);
        assert!((p - p.transpose()).abs().max() < 1e-13);
        assert!((p.trace() - 3.0).abs() < 1e-13);
    }

    #[test]
    fn allocation_is_consistent_with_virtual_work() {
        let k = kin();
        let f = Vector3::new(3.0, -2.0, 0.7);
        let tw = k.wheel_torques(&f);
        assert!((k.body_force(&tw) - f).norm() < 1e-12);
        let nu = Vector3::new(0.3, 0.1, -0.4);
        let power_wheels = tw.dot(&k.wheel_rates(&nu));
        assert!((power_wheels - f.dot(&nu)).abs() < 1e-12);
    }

    #[test]
    fn rotation_round_trip() {
        let v = Vector3::new(1.0, 2.0, 3.0);
        let b = world_to_body(&v, 0.8);
        assert!((body_to_world(&b, 0.8) - v).norm() < 1e-14);
        assert!((rotation(0.8).transpose() * v - b).norm() < 1e-14);
    }
}
