//! Anti-windup for a known per-wheel torque limit (`docs/model.md`, section 6.2): the law's
//! position term is conditioned on a braking curve, and the force is scaled as a whole so that
//! no wheel torque exceeds the limit (its direction kept); the observer takes the scaled force
//! as applied.

use nalgebra::Vector3;

use super::kernel::{Lanes, LANES};
use crate::error::{AdrcError, Result};
use crate::model::{Kinematics, Robot};

/// Share of the guaranteed per-axis force that the braking curve may use; the rest is left to
/// the disturbance rejection and the velocity loop (`docs/model.md`, section 6.2).
pub const BRAKING_SHARE: f64 = 0.5;

/// Checked torque limit (N m per wheel): `> 0`, infinite turns it off.
///
/// # Errors
/// [`AdrcError`] naming `torque_limit`.
pub fn torque_limit(limit: f64) -> Result<f64> {
    if limit.is_nan() || limit <= 0.0 {
        return Err(AdrcError::NonPositive {
            name: "torque_limit",
            value: limit,
        });
    }
    if limit.is_finite() {
        crate::error::within(
            "torque_limit",
            limit,
            0.0,
            crate::error::MAX_PARAMETER,
            "N m",
        )?;
    }
    Ok(limit)
}

/// Checked available decelerations (m/s², m/s², rad/s²): finite and `> 0`.
///
/// # Errors
/// [`AdrcError`] naming `braking`.
pub fn braking(b: [f64; 3]) -> Result<Vector3<f64>> {
    for x in crate::error::each3("braking", b, crate::error::positive)? {
        crate::error::within(
            "braking",
            x,
            0.0,
            crate::error::MAX_PARAMETER,
            "m/s^2, rad/s^2",
        )?;
    }
    Ok(b.into())
}

/// The limit and what follows from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Windup {
    /// Per-wheel torque limit (N m); infinite: off.
    limit: f64,
    /// The declared available deceleration (m/s², m/s², rad/s²), if any.
    declared: Option<Vector3<f64>>,
    kin: Kinematics,
    /// Braking deceleration per axis (m/s², m/s², rad/s²).
    brake: Lanes,
    /// `M K1` and `M K2 sqrt(2 a_b)` per axis: the conditioning term is
    /// `M sign(e) max(0, K1 |e| - K2 sqrt(2 a_b |e|))`.
    mk1: Lanes,
    mk2s: Lanes,
    /// A finite limit or a deceleration is set: `limit` and `declared` are fixed at
    /// construction (private), so this is computed once and tested on every step.
    on: bool,
}

impl Windup {
    /// For `robot` (kinematics and M) with gains `k1`, `k2`, per-wheel `limit` (N m) and the
    /// declared deceleration the robot can brake at per axis (traction, ...), if any: the
    /// braking curve uses [`BRAKING_SHARE`] of the lower of it and the limit's.
    pub(super) fn new(
        robot: &Robot,
        k1: &Vector3<f64>,
        k2: &Vector3<f64>,
        limit: f64,
        declared: Option<Vector3<f64>>,
    ) -> Self {
        let kin = Kinematics::new(robot);
        let m = robot.inertia();
        // Guaranteed per-axis force at any heading with all three axes at it at once:
        // sqrt 2 (|Fx| + |Fy|) + |Fm| / d <= 4 limit / r (section 6.2).
        let total = 4.0 * limit / robot.wheel_radius() / (2.0 * std::f64::consts::SQRT_2 + 1.0);
        let force = [total, total, total * robot.d()];
        let mut brake = [0.0; LANES];
        let (mut mk1, mut mk2s) = ([0.0; LANES], [0.0; LANES]);
        for i in 0..3 {
            let available = declared.map_or(f64::INFINITY, |b| b[i]);
            brake[i] = BRAKING_SHARE * (force[i] / m[i]).min(available);
            // Without a velocity loop (K2 = 0) there is no velocity command to condition.
            if k2[i] > 0.0 {
                mk1[i] = m[i] * k1[i];
                mk2s[i] = m[i] * k2[i] * (2.0 * brake[i]).sqrt();
            }
        }
        Self {
            limit,
            declared,
            kin,
            brake,
            mk1,
            mk2s,
            on: limit.is_finite() || declared.is_some(),
        }
    }

    /// Whether a finite limit or a deceleration is set.
    #[inline]
    pub(super) fn is_on(&self) -> bool {
        self.on
    }

    /// Per-wheel torque limit (N m); infinite: off.
    pub(super) fn limit(&self) -> f64 {
        self.limit
    }

    /// The declared available deceleration (m/s², m/s², rad/s²), if any.
    #[inline]
    pub(super) fn declared(&self) -> Option<Vector3<f64>> {
        self.declared
    }

    /// Braking deceleration per axis (m/s², m/s², rad/s²).
    pub(super) fn braking(&self) -> Vector3<f64> {
        Vector3::new(self.brake[0], self.brake[1], self.brake[2])
    }

    /// Conditions `tau` (the linear law's force) for the position error `e` (m, m, rad): on
    /// each axis where the linear velocity command `(K1 / K2) |e|` exceeds the braking curve
    /// `sqrt(2 a_b |e|)`, the command is the curve. Then scales the force as a whole so that
    /// no wheel torque at heading `theta` exceeds the limit.
    #[inline]
    pub(super) fn apply(&self, tau: &mut Lanes, e: &Lanes, theta: f64) {
        for i in 0..3 {
            let a = e[i].abs();
            let excess = self.mk1[i] * a - self.mk2s[i] * a.sqrt();
            if excess > 0.0 {
                tau[i] += excess.copysign(e[i]);
            }
        }
        if !self.limit.is_finite() {
            return;
        }
        let f = Vector3::new(tau[0], tau[1], tau[2]);
        let peak = self.kin.wheel_torques_world(&f, theta).amax();
        if peak > self.limit {
            let k = self.limit / peak;
            for t in tau.iter_mut().take(3) {
                *t *= k;
            }
        }
    }
}
