//! DC gear motor of one wheel: armature, gearbox and friction (the forward model the plant
//! integrates), and the inverse model of the motor driver (wheel torque demand -> voltage).
//! See `docs/plant.md`, section 2.
//!
//! Armature without inductance (L/R is well below the 1 ms control period): `i = (V - Ke w_m) / R`.
//! Motor-shaft torque `Kt i - f(w_m)`, friction `f(w) = tau_c tanh(w / w_eps) + b w`. The gearbox
//! multiplies the net torque by `eta G` in both power directions (a constant-efficiency model),
//! and the rotor inertia reflects to the wheel as `eta G² J_r`. `w_m = G w_wheel`.

use crate::error::{finite, non_negative, positive, AdrcError, Result};
use crate::num::smooth_sign;

/// Datasheet values of a DC gear motor, from which [`Motor`] is derived (`docs/plant.md`, 2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorDatasheet {
    /// Rated (test) voltage (V).
    pub voltage: f64,
    /// No-load speed at the gearbox output (rad/s).
    pub no_load_speed: f64,
    /// No-load current (A).
    pub no_load_current: f64,
    /// Stall current (A).
    pub stall_current: f64,
    /// Stall torque at the gearbox output (N m).
    pub stall_torque: f64,
    /// Gear ratio G (motor turns per output turn).
    pub gear_ratio: f64,
    /// Gearbox efficiency eta, in (0, 1].
    pub efficiency: f64,
    /// Share of the no-load friction torque that is viscous, in [0, 1] (the rest is Coulomb).
    pub viscous_fraction: f64,
    /// Rotor inertia J_r on the motor side (kg m²).
    pub rotor_inertia: f64,
}

impl MotorDatasheet {
    /// The default class: a 12 V, 47:1, 25 mm brushed gear motor (220 rpm and 0.3 A at no load,
    /// 5 A and 1.5 N m at stall), eta = 0.65 (four spur stages of about 0.9), half of the no-load
    /// loss viscous, J_r = 3e-7 kg m² (typical of 24-28 mm can motors).
    pub const DEFAULT: Self = Self {
        voltage: 12.0,
        no_load_speed: 220.0 * std::f64::consts::PI / 30.0,
        no_load_current: 0.3,
        stall_current: 5.0,
        stall_torque: 1.5,
        gear_ratio: 47.0,
        efficiency: 0.65,
        viscous_fraction: 0.5,
        rotor_inertia: 3e-7,
    };

    /// Validates the datasheet and derives the motor constants:
    ///
    /// ```text
    /// R   = V / I_stall
    /// Ke  = (V - R I_nl) / (G w_nl)
    /// Kt  = tau_stall / (eta G (I_stall - (1 - f_v) I_nl))      (stall: Kt I_stall - tau_c = tau_stall / (eta G))
    /// tau_c = (1 - f_v) Kt I_nl,   b = f_v Kt I_nl / (G w_nl)   (no load: Kt I_nl = tau_c + b G w_nl)
    /// ```
    ///
    /// # Errors
    /// A value non-finite or out of range (names as the fields), or `stall_current <=
    /// no_load_current`.
    pub fn motor(&self) -> Result<Motor> {
        positive("voltage", self.voltage)?;
        positive("no_load_speed", self.no_load_speed)?;
        positive("no_load_current", self.no_load_current)?;
        positive("stall_current", self.stall_current)?;
        positive("stall_torque", self.stall_torque)?;
        positive("gear_ratio", self.gear_ratio)?;
        unit_interval("efficiency", self.efficiency, false)?;
        unit_interval("viscous_fraction", self.viscous_fraction, true)?;
        non_negative("rotor_inertia", self.rotor_inertia)?;
        if self.stall_current <= self.no_load_current {
            return Err(AdrcError::OutOfRange {
                name: "stall_current",
                expected: format!("> no_load_current = {}", self.no_load_current),
                value: self.stall_current,
            });
        }
        let m = self.derive();
        m.validate()?;
        Ok(m)
    }

    fn derive(&self) -> Motor {
        let g = self.gear_ratio;
        let r = self.voltage / self.stall_current;
        let ke = (self.voltage - r * self.no_load_current) / (g * self.no_load_speed);
        let fv = self.viscous_fraction;
        let kt = self.stall_torque
            / (self.efficiency * g * (self.stall_current - (1.0 - fv) * self.no_load_current));
        let loss = kt * self.no_load_current;
        Motor {
            resistance: r,
            torque_constant: kt,
            back_emf_constant: ke,
            gear_ratio: g,
            efficiency: self.efficiency,
            coulomb_friction: (1.0 - fv) * loss,
            viscous_friction: fv * loss / (g * self.no_load_speed),
            rotor_inertia: self.rotor_inertia,
            friction_smoothing: Motor::DEFAULT_FRICTION_SMOOTHING,
        }
    }
}

impl Default for MotorDatasheet {
    fn default() -> Self {
        Self::DEFAULT
    }
}

fn unit_interval(name: &'static str, x: f64, closed_at_zero: bool) -> Result<f64> {
    finite(name, x)?;
    let ok = x <= 1.0 && (x > 0.0 || (closed_at_zero && x == 0.0));
    if ok {
        Ok(x)
    } else {
        Err(AdrcError::OutOfRange {
            name,
            expected: if closed_at_zero {
                "in [0, 1]".into()
            } else {
                "in (0, 1]".into()
            },
            value: x,
        })
    }
}

/// Physical constants of one DC gear motor (SI units; "motor shaft" before the gearbox).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Armature resistance R (ohm).
    pub resistance: f64,
    /// Torque constant Kt (N m / A), motor shaft.
    pub torque_constant: f64,
    /// Back-EMF constant Ke (V s / rad), motor shaft.
    pub back_emf_constant: f64,
    /// Gear ratio G.
    pub gear_ratio: f64,
    /// Gearbox efficiency eta in (0, 1].
    pub efficiency: f64,
    /// Coulomb friction tau_c (N m), motor shaft.
    pub coulomb_friction: f64,
    /// Viscous friction b (N m s / rad), motor shaft.
    pub viscous_friction: f64,
    /// Rotor inertia J_r (kg m²), motor shaft.
    pub rotor_inertia: f64,
    /// Speed scale w_eps of the regularized Coulomb friction `tau_c tanh(w_m / w_eps)` (rad/s,
    /// motor shaft).
    pub friction_smoothing: f64,
}

impl Motor {
    /// Default w_eps: 1 rad/s at the motor shaft, 0.1 % of the no-load speed.
    pub const DEFAULT_FRICTION_SMOOTHING: f64 = 1.0;

    /// Checks every constant (finite; R, Kt, Ke, G, w_eps > 0; eta in (0, 1]; frictions and
    /// J_r >= 0).
    ///
    /// # Errors
    /// [`AdrcError`] naming the field.
    pub fn validate(&self) -> Result<()> {
        positive("resistance", self.resistance)?;
        positive("torque_constant", self.torque_constant)?;
        positive("back_emf_constant", self.back_emf_constant)?;
        positive("gear_ratio", self.gear_ratio)?;
        unit_interval("efficiency", self.efficiency, false)?;
        non_negative("coulomb_friction", self.coulomb_friction)?;
        non_negative("viscous_friction", self.viscous_friction)?;
        non_negative("rotor_inertia", self.rotor_inertia)?;
        positive("friction_smoothing", self.friction_smoothing)?;
        Ok(())
    }

    /// Friction torque (N m) at motor speed `wm` (rad/s), motor shaft.
    #[inline]
    pub fn friction(&self, wm: f64) -> f64 {
        self.coulomb_friction * smooth_sign(wm / self.friction_smoothing)
            + self.viscous_friction * wm
    }

    /// Forward model: (torque at the wheel (N m), armature current (A)) at armature voltage `v`
    /// (V) and wheel rate `w` (rad/s); the rotor inertia is not included (see
    /// [`Self::reflected_inertia`]).
    #[inline]
    pub fn wheel_torque(&self, v: f64, w: f64) -> (f64, f64) {
        let wm = self.gear_ratio * w;
        let i = (v - self.back_emf_constant * wm) / self.resistance;
        let t = self.efficiency * self.gear_ratio * (self.torque_constant * i - self.friction(wm));
        (t, i)
    }

    /// Inverse model of the driver: the voltage (V, unsaturated) that delivers wheel torque `t`
    /// (N m) at the measured wheel rate `w` (rad/s), `V = R i + Ke w_m` with
    /// `i = (t / (eta G) + f_c f(w_m)) / Kt`, with the compensated fraction `f_c` of the
    /// nominal friction (`compensation`, in [0, 1]; 0 leaves the friction term out).
    #[inline]
    pub fn voltage_for(&self, t: f64, w: f64, compensation: f64) -> f64 {
        let wm = self.gear_ratio * w;
        let mut tm = t / (self.efficiency * self.gear_ratio);
        if compensation == 1.0 {
            tm += self.friction(wm);
        } else if compensation != 0.0 {
            tm += compensation * self.friction(wm);
        }
        self.resistance * tm / self.torque_constant + self.back_emf_constant * wm
    }

    /// The exact inverse of [`Self::voltage_for`]: the wheel torque (N m) the driver's model
    /// expects from voltage `v` at the measured rate `w`.
    #[inline]
    pub fn expected_torque(&self, v: f64, w: f64, compensation: f64) -> f64 {
        let wm = self.gear_ratio * w;
        let mut tm = self.torque_constant * (v - self.back_emf_constant * wm) / self.resistance;
        if compensation == 1.0 {
            tm -= self.friction(wm);
        } else if compensation != 0.0 {
            tm -= compensation * self.friction(wm);
        }
        self.efficiency * self.gear_ratio * tm
    }

    /// Rotor inertia reflected to the wheel, `eta G² J_r` (kg m²).
    pub fn reflected_inertia(&self) -> f64 {
        self.efficiency * self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// Speed-dependence of the delivered torque at fixed voltage, at the wheel:
    /// `eta G² (Kt Ke / R + f b)` (N m s/rad) with the fraction `f` in [0, 1] of the viscous
    /// friction (1: all of it; 0: the back-EMF part only).
    pub fn emf_damping(&self, viscous: f64) -> f64 {
        let b = viscous * self.viscous_friction;
        self.efficiency
            * self.gear_ratio
            * self.gear_ratio
            * (self.torque_constant * self.back_emf_constant / self.resistance + b)
    }

    /// Steady wheel rate (rad/s) with no load at voltage `v` (V), taking `tanh = 1` (valid when
    /// `G w >> w_eps`): `(Kt v / R - tau_c) / (G (Kt Ke / R + b))`; 0 if friction wins.
    pub fn no_load_wheel_rate(&self, v: f64) -> f64 {
        let drive = self.torque_constant * v.abs() / self.resistance - self.coulomb_friction;
        if drive <= 0.0 {
            return 0.0;
        }
        let damp =
            self.torque_constant * self.back_emf_constant / self.resistance + self.viscous_friction;
        (drive / (self.gear_ratio * damp)).copysign(v)
    }

    /// Wheel torque at stall (N m) at voltage `v` >= 0: `eta G (Kt v / R - tau_c)`.
    pub fn stall_wheel_torque(&self, v: f64) -> f64 {
        self.efficiency
            * self.gear_ratio
            * (self.torque_constant * v / self.resistance - self.coulomb_friction)
    }
}

/// [`Motor::wheel_torque`] with the divisions done once: the plant's inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorCoefficients {
    inv_r: f64,
    emf: f64,
    kt: f64,
    coulomb: f64,
    coulomb_gain: f64,
    viscous: f64,
}

impl MotorCoefficients {
    /// (torque at the wheel (N m), armature current (A)) at voltage `v` (V), wheel rate `w`
    /// (rad/s); equal to [`Motor::wheel_torque`] up to rounding.
    #[inline]
    pub fn wheel_torque(&self, v: f64, w: f64) -> (f64, f64) {
        let i = v * self.inv_r - self.emf * w;
        let t = self.kt * i - self.coulomb * smooth_sign(self.coulomb_gain * w) - self.viscous * w;
        (t, i)
    }

    /// The Coulomb torque's slope `eta G tau_c d tanh(w / w_eps') / dw` (N m s/rad) as the
    /// tangent at `w0` and as the secant from `w0` to `w1` (the tangent when they coincide);
    /// `s0` is `tanh(w0 / w_eps')`, the fourth value of [`Self::wheel_torque_damping`].
    #[inline]
    pub fn coulomb_slopes(&self, w0: f64, s0: f64, w1: f64) -> (f64, f64) {
        secant_slopes(self.coulomb, self.coulomb_gain, w0, s0, w1)
    }

    /// The armature current (A) of [`Self::wheel_torque`] alone.
    #[inline]
    pub fn wheel_torque_current(&self, v: f64, w: f64) -> f64 {
        v * self.inv_r - self.emf * w
    }

    /// [`Self::wheel_torque`] (the same arithmetic), the speed damping at fixed voltage,
    /// `-d torque / d w = eta G² (Kt Ke / R + b) + eta G² tau_c (1 - tanh²) / w_eps` (N m s/rad),
    /// and the Coulomb law's `tanh` value.
    #[inline]
    pub fn wheel_torque_damping(&self, v: f64, w: f64) -> (f64, f64, f64, f64) {
        let i = v * self.inv_r - self.emf * w;
        let ss = smooth_sign(self.coulomb_gain * w);
        let t = self.kt * i - self.coulomb * ss - self.viscous * w;
        let d = self.kt * self.emf
            + self.coulomb * self.coulomb_gain * (1.0 - ss) * (1.0 + ss)
            + self.viscous;
        (t, i, d, ss)
    }
}

/// `a tanh(g w)`: its slope in w as the tangent at `w0` and as the secant from `w0` to `w1`
/// (the tangent where `g |w1 - w0| < 1e-6`), given `s0 = tanh(g w0)`.
#[inline]
pub fn secant_slopes(a: f64, g: f64, w0: f64, s0: f64, w1: f64) -> (f64, f64) {
    let tangent = a * g * (1.0 - s0) * (1.0 + s0);
    let dw = w1 - w0;
    if (g * dw).abs() < 1e-6 {
        (tangent, tangent)
    } else {
        (tangent, a * (smooth_sign(g * w1) - s0) / dw)
    }
}

impl Motor {
    /// The coefficients of the forward model at the wheel.
    pub fn coefficients(&self) -> MotorCoefficients {
        let eg = self.efficiency * self.gear_ratio;
        MotorCoefficients {
            inv_r: 1.0 / self.resistance,
            emf: self.back_emf_constant * self.gear_ratio / self.resistance,
            kt: eg * self.torque_constant,
            coulomb: eg * self.coulomb_friction,
            coulomb_gain: self.gear_ratio / self.friction_smoothing,
            viscous: eg * self.viscous_friction * self.gear_ratio,
        }
    }
}

impl Default for Motor {
    /// [`MotorDatasheet::DEFAULT`] derived.
    fn default() -> Self {
        MotorDatasheet::DEFAULT.derive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn datasheet_round_trip() {
        let d = MotorDatasheet::DEFAULT;
        let m = d.motor().unwrap();
        assert_eq!(m, Motor::default());
        assert!((m.resistance - 2.4).abs() < 1e-15);
        // No load: zero output torque at w_nl and V, current I_nl.
        let (t, i) = m.wheel_torque(d.voltage, d.no_load_speed);
        assert!(t.abs() < 1e-12 && (i - d.no_load_current).abs() < 1e-12);
        assert!((m.no_load_wheel_rate(d.voltage) - d.no_load_speed).abs() < 1e-9);
        // Stall: tanh(0) = 0 leaves no Coulomb term in the forward model at exactly w = 0, so
        // check the formula that takes the friction at break-away.
        assert!((m.stall_wheel_torque(d.voltage) - d.stall_torque).abs() < 1e-12);
        // Kt and Ke from independent data agree within 3 % (SI: ideally equal).
        assert!((m.torque_constant / m.back_emf_constant - 1.0).abs() < 0.03);
    }

    #[test]
    fn coefficients_are_the_forward_model() {
        let m = Motor::default();
        let c = m.coefficients();
        for (v, w) in [(12.0, 3.0), (-5.0, 20.0), (0.0, 0.0), (1.0, -1e-3)] {
            let (a, b) = (m.wheel_torque(v, w), c.wheel_torque(v, w));
            assert!((a.0 - b.0).abs() < 1e-14 && (a.1 - b.1).abs() < 1e-14);
        }
    }

    /// The damping is minus the derivative of the torque (central differences).
    #[test]
    fn damping_is_the_torque_slope() {
        let c = Motor::default().coefficients();
        for (v, w) in [(12.0, 3.0), (-5.0, 0.01), (0.0, 0.0), (1.0, -0.03)] {
            let (t, i, d, s0) = c.wheel_torque_damping(v, w);
            assert_eq!(s0, smooth_sign(Motor::default().gear_ratio * w));
            assert_eq!((t, i), c.wheel_torque(v, w));
            let e = 1e-6;
            let slope = (c.wheel_torque(v, w + e).0 - c.wheel_torque(v, w - e).0) / (2.0 * e);
            assert!((d + slope).abs() < 1e-6 * d, "{v} {w}: {d} {slope}");
        }
    }

    #[test]
    fn inverse_model_inverts() {
        let m = Motor::default();
        for comp in [0.0, 0.5, 1.0] {
            for (t, w) in [(0.3, 5.0), (-0.2, -10.0), (0.05, 0.0)] {
                let v = m.voltage_for(t, w, comp);
                assert!((m.expected_torque(v, w, comp) - t).abs() < 1e-12);
            }
        }
        // With compensation and the true speed the forward model delivers the demand.
        let v = m.voltage_for(0.4, 12.0, 1.0);
        assert!((m.wheel_torque(v, 12.0).0 - 0.4).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_values() {
        let bad = MotorDatasheet {
            stall_current: 0.2,
            ..MotorDatasheet::DEFAULT
        };
        assert!(matches!(
            bad.motor(),
            Err(AdrcError::OutOfRange {
                name: "stall_current",
                ..
            })
        ));
        let bad = MotorDatasheet {
            efficiency: 1.2,
            ..MotorDatasheet::DEFAULT
        };
        assert!(bad.motor().is_err());
        let m = Motor {
            resistance: -1.0,
            ..Motor::default()
        };
        assert!(matches!(
            m.validate(),
            Err(AdrcError::NonPositive {
                name: "resistance",
                ..
            })
        ));
    }
}
