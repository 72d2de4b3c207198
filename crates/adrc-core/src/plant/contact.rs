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

use crate::error::{non_negative, positive, within, AdrcError, Result};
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
    /// Rolling-resistance coefficient c_w of the wheel rolling on its rollers (N per N of normal
    /// load): the kinetic resistance `c_w N` against the rim speed `r phi'` (0: off).
    pub rolling_resistance: f64,
    /// Rolling-resistance coefficient c_n of the free rollers (N/N): the kinetic resistance
    /// `c_n N` against the contact speed along the free direction (0: off).
    pub roller_resistance: f64,
    /// Breakaway ratio b >= 1: the resistance at rest is `b` times the kinetic one (a
    /// Stribeck curve `1 + (b - 1) / (1 + (v / v_s)²)`).
    pub breakaway: f64,
    /// Stribeck speed v_s (m/s) of the fall from breakaway to kinetic resistance.
    pub stribeck_velocity: f64,
    /// Pre-rolling displacement x_0 (m): the resistance is a Dahl/LuGre state with stiffness
    /// `sigma = c N / x_0`, so that a force below breakaway creeps a finite distance and stops.
    pub presliding: f64,
    /// Rollers per wheel n_r (>= 1): the ripple is periodic in `n_r phi`.
    pub rollers: u32,
    /// Relative ripple a of the effective rolling radius, `r (1 + a cos(n_r phi))`, in [0, 0.1)
    /// (0: off).
    pub ripple: f64,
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
    /// Default c_w: 0.009, the smallest mean resistance measured on roller wheels, in the
    /// wheel's own rolling direction (0 degrees), 1.04 N at 117.7 N (Sensors 25(16) 5026, 2025).
    pub const DEFAULT_ROLLING_RESISTANCE: f64 = 0.009;
    /// Default c_n: 0.04, between that minimum and the largest mean (10.3 N, at 60 degrees) of
    /// the same measurements, for rollers rolling across the wheel.
    pub const DEFAULT_ROLLER_RESISTANCE: f64 = 0.04;
    /// Default breakaway ratio: 1.5 (static over kinetic resistance of rubber on a hard floor).
    pub const DEFAULT_BREAKAWAY: f64 = 1.5;
    /// Default Stribeck speed: 5 mm/s.
    pub const DEFAULT_STRIBECK_VELOCITY: f64 = 0.005;
    /// Default pre-rolling displacement: 0.5 mm, about a tenth of the contact-patch length of a
    /// loaded polyurethane roller.
    pub const DEFAULT_PRESLIDING: f64 = 5e-4;
    /// Default rollers per wheel: 9 (chosen: small Mecanum wheels of r = 30 mm carry about 8-12).
    pub const DEFAULT_ROLLERS: u32 = 9;
    /// Default ripple: 0.5 % of the radius (0.15 mm on r = 30 mm), the hub height change as the
    /// contact passes from one roller to the next.
    pub const DEFAULT_RIPPLE: f64 = 0.005;
    /// Most rollers per wheel accepted.
    pub const MAX_ROLLERS: u32 = 64;
    /// Largest ripple accepted.
    pub const MAX_RIPPLE: f64 = 0.1;

    /// The contact of the first model: no rolling resistance, no ripple (the defaults
    /// otherwise).
    pub fn ideal_rollers() -> Self {
        Self {
            rolling_resistance: 0.0,
            roller_resistance: 0.0,
            ripple: 0.0,
            ..Self::default()
        }
    }

    /// Whether the rolling-resistance states are integrated.
    pub fn has_rolling_resistance(&self) -> bool {
        self.rolling_resistance > 0.0 || self.roller_resistance > 0.0
    }

    /// Checks the parameters: mu_c, v_eps, g > 0, c_r >= 0, all finite.
    ///
    /// # Errors
    /// [`crate::AdrcError`] naming the field.
    pub fn validate(&self) -> Result<()> {
        positive("friction", self.friction)?;
        positive("slip_velocity", self.slip_velocity)?;
        non_negative("roller_damping", self.roller_damping)?;
        positive("gravity", self.gravity)?;
        non_negative("rolling_resistance", self.rolling_resistance)?;
        non_negative("roller_resistance", self.roller_resistance)?;
        within("breakaway", self.breakaway, 1.0, 10.0, "")?;
        positive("stribeck_velocity", self.stribeck_velocity)?;
        positive("presliding", self.presliding)?;
        if !(1..=Self::MAX_ROLLERS).contains(&self.rollers) {
            return Err(AdrcError::OutOfRange {
                name: "rollers",
                expected: format!("an integer in [1, {}]", Self::MAX_ROLLERS),
                value: f64::from(self.rollers),
            });
        }
        non_negative("ripple", self.ripple)?;
        if self.ripple >= Self::MAX_RIPPLE {
            return Err(AdrcError::OutOfRange {
                name: "ripple",
                expected: format!("in [0, {})", Self::MAX_RIPPLE),
                value: self.ripple,
            });
        }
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
            rolling_resistance: Self::DEFAULT_ROLLING_RESISTANCE,
            roller_resistance: Self::DEFAULT_ROLLER_RESISTANCE,
            breakaway: Self::DEFAULT_BREAKAWAY,
            stribeck_velocity: Self::DEFAULT_STRIBECK_VELOCITY,
            presliding: Self::DEFAULT_PRESLIDING,
            rollers: Self::DEFAULT_ROLLERS,
            ripple: Self::DEFAULT_RIPPLE,
        }
    }
}

/// The rolling-resistance law of one rolling element (a LuGre model without bristle damping):
/// the resistance `R` (N, opposing the speed v) is a state,
///
/// ```text
/// dR/dt = sigma (v - |v| R / g(v)),   g(v) = F_c (1 + (b - 1) / (1 + (v / v_s)²)),
/// sigma = F_c / x_0
/// ```
///
/// At constant speed R settles at `g(v) sign(v)` (kinetic `F_c`, breakaway `b F_c` at rest);
/// under a constant force below `b F_c` the element creeps `-(b F_c / sigma) ln(1 - F / (b
/// F_c))` and stops. Passive: `R v - d/dt (R² / (2 sigma)) = |v| R² / g >= 0`.
///
/// The force transmitted is `R + sigma_1 dz/dt` with the bristle deflection `z = R / sigma`
/// (LuGre's micro-damping): `sigma_1 = 2 sqrt(sigma m)` damps the pre-rolling oscillation of
/// the share `m` of the mass it carries critically; its power `sigma_1 (v² - |v| v R / g)` is
/// `>= 0` while `|R| <= g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resistance {
    /// Kinetic resistance F_c (N).
    pub kinetic: f64,
    /// Stiffness sigma (N/m).
    pub sigma: f64,
    /// `b - 1`.
    pub excess: f64,
    /// `1 / v_s²`.
    pub inv_vs2: f64,
    /// `sigma_1 / sigma` (s).
    pub damping_time: f64,
}

impl Resistance {
    /// The law with kinetic resistance `kinetic` (N) and the contact's breakaway, Stribeck speed
    /// and pre-rolling displacement, damped critically for the mass `mass` (kg; 0: undamped).
    pub fn new(kinetic: f64, c: &Contact, mass: f64) -> Self {
        let sigma = kinetic / c.presliding;
        let damping_time = if sigma > 0.0 {
            2.0 * (sigma * mass).sqrt() / sigma
        } else {
            0.0
        };
        Self {
            kinetic,
            sigma,
            excess: c.breakaway - 1.0,
            inv_vs2: 1.0 / (c.stribeck_velocity * c.stribeck_velocity),
            damping_time,
        }
    }

    /// `(dR/dt, transmitted force R + sigma_1 dz/dt)` at resistance `r` (N), speed `v` (m/s).
    #[inline]
    pub fn force(&self, r: f64, v: f64) -> (f64, f64) {
        let rate = self.rate(r, v);
        (rate, r + self.damping_time * rate)
    }

    /// `g(v)` (N).
    #[inline]
    pub fn level(&self, v: f64) -> f64 {
        self.kinetic * (1.0 + self.excess / (1.0 + v * v * self.inv_vs2))
    }

    /// The partial derivatives of `dR/dt` at `(r, v)`: `(d/dv, -d/dR)` =
    /// `(sigma (1 - sgn(v) R / g + |v| R g' / g²), sigma |v| / g)` (1/s times N/(m/s), 1/s);
    /// zeros when the law is off.
    #[inline]
    pub fn slopes(&self, r: f64, v: f64) -> (f64, f64) {
        if self.kinetic == 0.0 {
            return (0.0, 0.0);
        }
        let q = 1.0 + v * v * self.inv_vs2;
        let g = self.kinetic * (1.0 + self.excess / q);
        let dg = -2.0 * self.kinetic * self.excess * v * self.inv_vs2 / (q * q);
        let a = v.abs();
        let sgn = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        (
            self.sigma * (1.0 - sgn * r / g + a * r * dg / (g * g)),
            self.sigma * a / g,
        )
    }

    /// `dR/dt` at resistance `r` (N) and speed `v` (m/s).
    #[inline]
    pub fn rate(&self, r: f64, v: f64) -> f64 {
        if self.kinetic == 0.0 {
            return 0.0;
        }
        self.sigma * (v - v.abs() * r / self.level(v))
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
        self.contact_velocity_rim(i, vx, vy, w, self.r * phid)
    }

    /// [`Self::contact_velocity`] for the rim speed `rim` (m/s, `r_eff phi'`).
    #[inline]
    pub fn contact_velocity_rim(&self, i: usize, vx: f64, vy: f64, w: f64, rim: f64) -> (f64, f64) {
        let cx = vx - w * self.py[i] - rim;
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

    /// Integrates the law along a speed history (RK4 on R alone).
    fn run(law: &Resistance, v: impl Fn(f64) -> f64, t_end: f64, h: f64) -> (f64, f64, f64) {
        let (mut r, mut x, mut work) = (0.0, 0.0, 0.0);
        let n = (t_end / h).round() as usize;
        for k in 0..n {
            let t = k as f64 * h;
            let (v0, vm, v1) = (v(t), v(t + 0.5 * h), v(t + h));
            let k1 = law.rate(r, v0);
            let k2 = law.rate(r + 0.5 * h * k1, vm);
            let k3 = law.rate(r + 0.5 * h * k2, vm);
            let k4 = law.rate(r + h * k3, v1);
            let r1 = r + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            // Work done against the resistance, trapezoidal in R v (Simpson on the speed).
            work += h / 6.0 * (r * v0 + 4.0 * 0.5 * (r + r1) * vm + r1 * v1);
            x += h / 6.0 * (v0 + 4.0 * vm + v1);
            r = r1;
        }
        (r, x, work)
    }

    #[test]
    fn resistance_settles_at_the_stribeck_level_and_is_passive() {
        let c = Contact::default();
        let law = Resistance::new(0.5, &c, 0.0);
        // Constant speed: R -> g(v), kinetic far above v_s, breakaway level near 0.
        // The approach is exponential in the distance travelled, on the scale x_0 g / F_c.
        for v in [0.2, -0.05, 2e-3] {
            let (r, _, _) = run(&law, |_| v, 2.0, 1e-5);
            let g = law.level(v);
            let tol = g * (-(v.abs() * 2.0) / (c.presliding * g / law.kinetic)).exp() + 1e-9;
            assert!((r - g.copysign(v)).abs() < tol, "{v}: {r}");
        }
        assert!((law.level(0.0) - c.breakaway * 0.5).abs() < 1e-15);
        assert!((law.level(1.0) - 0.5).abs() < 0.5 * (c.breakaway - 1.0) * 3e-5);
        // Passivity: the work done against the law exceeds the energy it stores, for an
        // oscillating speed history with reversals.
        let v = |t: f64| 0.01 * (7.0 * t).sin() + 0.004 * (31.0 * t).cos();
        for t_end in [0.05, 0.3, 1.0, 2.0] {
            let (r, _, work) = run(&law, v, t_end, 1e-5);
            let stored = r * r / (2.0 * law.sigma);
            assert!(work - stored >= -1e-12, "t = {t_end}: {work} < {stored}");
        }
    }

    /// The slopes are the derivatives of the rate (central differences), away from v = 0.
    #[test]
    fn slopes_are_the_rate_derivatives() {
        let law = Resistance::new(0.5, &Contact::default(), 1.0);
        for (r, v) in [(0.3, 0.004), (-0.6, -0.02), (0.74, 0.001), (0.1, 0.3)] {
            let (dv, lam) = law.slopes(r, v);
            let (er, ev) = (1e-7, 1e-9);
            let num_v = (law.rate(r, v + ev) - law.rate(r, v - ev)) / (2.0 * ev);
            let num_r = (law.rate(r + er, v) - law.rate(r - er, v)) / (2.0 * er);
            assert!(
                (dv - num_v).abs() < 1e-5 * law.sigma,
                "{r} {v}: {dv} {num_v}"
            );
            assert!(
                (lam + num_r).abs() < 1e-6 * law.sigma,
                "{r} {v}: {lam} {num_r}"
            );
        }
        assert_eq!(
            Resistance::new(0.0, &Contact::default(), 1.0).slopes(0.1, 0.2),
            (0.0, 0.0)
        );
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
