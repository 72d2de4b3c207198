//! Extended state observer with the sign term (eq. 13): explicit and implicit discretizations,
//! and the implicit one with a boundary layer (saturation instead of sign).
//!
//! See `docs/model.md`, sections 4.1 and 4.2, for the update rules implemented here.

use std::str::FromStr;

use nalgebra::Vector3;

use crate::error::{each3, non_negative, AdrcError, Result};
use crate::model::Robot;
use crate::num::sign;

/// How the observer's continuous equations are discretized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObserverKind {
    /// Forward Euler with `sign(0) = 0`: faithful to the paper, chatters at the sample rate.
    Explicit,
    /// Backward Euler with the set-valued sign (chattering-free). The default.
    #[default]
    Implicit,
    /// Backward Euler with `sat(e / width)` instead of `sign(e)`: a boundary layer whose width
    /// comes from the declared measurement noise (`docs/model.md`, section 4.2).
    Boundary,
}

impl ObserverKind {
    /// The default form: implicit (chattering-free).
    pub const DEFAULT: Self = Self::Implicit;

    /// Boundary-layer width per declared noise standard deviation: `width = k sigma`, k = 3
    /// (`docs/model.md`, section 4.2).
    pub const BOUNDARY_SIGMAS: f64 = 3.0;

    /// The option's name: `"explicit"`, `"implicit"` or `"boundary"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Explicit => "explicit",
            Self::Implicit => "implicit",
            Self::Boundary => "boundary",
        }
    }
}

impl FromStr for ObserverKind {
    type Err = AdrcError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "explicit" => Ok(Self::Explicit),
            "implicit" => Ok(Self::Implicit),
            "boundary" => Ok(Self::Boundary),
            _ => Err(AdrcError::UnknownOption {
                name: "observer",
                expected: "'explicit', 'implicit', 'boundary'",
                got: s.to_owned(),
            }),
        }
    }
}

/// Largest boundary-layer width (m, m, rad): far beyond any sensor's noise, and small enough
/// that the band's reciprocal stays a normal number.
pub const MAX_BOUNDARY_WIDTH: f64 = 1e3;

/// Checked boundary-layer widths (m, m, rad): finite, `>= 0`, at most [`MAX_BOUNDARY_WIDTH`].
///
/// # Errors
/// [`AdrcError`] naming `boundary_width`.
pub fn boundary_width(width: [f64; 3]) -> Result<Vector3<f64>> {
    for x in each3("boundary_width", width, non_negative)? {
        crate::error::within("boundary_width", x, 0.0, MAX_BOUNDARY_WIDTH, "(m, m, rad)")?;
    }
    Ok(width.into())
}

/// Observer gains (per axis): C1 (1/s), C2 (1/s²), C3 (m/s² on x, y; rad/s² on theta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    pub c1: Vector3<f64>,
    pub c2: Vector3<f64>,
    pub c3: Vector3<f64>,
}

impl ObserverGains {
    /// The paper's gains: C1 = 250, C2 = 15, C3 = 2.5 on every axis.
    pub fn paper() -> Self {
        Self {
            c1: Vector3::repeat(250.0),
            c2: Vector3::repeat(15.0),
            c3: Vector3::repeat(2.5),
        }
    }

    /// Validated gains (finite, >= 0).
    ///
    /// # Errors
    /// A gain is negative or non-finite.
    pub fn new(c1: [f64; 3], c2: [f64; 3], c3: [f64; 3]) -> Result<Self> {
        for (name, v) in [("c1", c1), ("c2", c2), ("c3", c3)] {
            for x in each3(name, v, non_negative)? {
                crate::error::within(name, x, 0.0, crate::error::MAX_GAIN, "")?;
            }
        }
        Ok(Self {
            c1: c1.into(),
            c2: c2.into(),
            c3: c3.into(),
        })
    }
}

/// The per-period constants of the implicit form (section 4.1) for one sample interval:
/// `g = 1 + a dt`, `A`, `h = C3 dt² / g`, and the reciprocals the step multiplies by; with a
/// boundary layer of width `delta` (section 4.2), the band `h + A delta` of `|w|` inside which
/// the saturation is linear, its reciprocal, and `A delta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Interval {
    pub dt: f64,
    pub inv_g: Vector3<f64>,
    pub inv_big_a: Vector3<f64>,
    pub h: Vector3<f64>,
    pub inv_h: Vector3<f64>,
    pub band: Vector3<f64>,
    pub inv_band: Vector3<f64>,
    pub a_delta: Vector3<f64>,
}

impl Interval {
    /// The constants for the decay rates `a = mu / M` (1/s) at interval `dt` (s), without a
    /// boundary layer.
    pub(crate) fn new(a: &Vector3<f64>, gains: &ObserverGains, dt: f64) -> Self {
        Self::with_layer(a, gains, dt, &Vector3::zeros())
    }

    /// [`Self::new`] with a boundary layer of width `delta` (m, m, rad; 0: the sign).
    pub(crate) fn with_layer(
        a: &Vector3<f64>,
        gains: &ObserverGains,
        dt: f64,
        delta: &Vector3<f64>,
    ) -> Self {
        let g = a.map(|ai| 1.0 + ai * dt);
        let big_a = Vector3::from_fn(|i, _| 1.0 + gains.c1[i] * dt + gains.c2[i] * dt * dt / g[i]);
        // A C3 so small that h underflows (or 1/h overflows) acts as C3 = 0.
        let h = Vector3::from_fn(|i, _| {
            let h = gains.c3[i] * dt * dt / g[i];
            if h > 0.0 && (1.0 / h).is_finite() {
                h
            } else {
                0.0
            }
        });
        let inv_h = h.map(|x| if x > 0.0 { 1.0 / x } else { 0.0 });
        // Without a layer the band is h itself (bit for bit the implicit form).
        let a_delta = Vector3::from_fn(|i, _| big_a[i] * delta[i]);
        let band = Vector3::from_fn(|i, _| {
            if delta[i] > 0.0 {
                h[i] + a_delta[i]
            } else {
                h[i]
            }
        });
        let inv_band = Vector3::from_fn(|i, _| {
            if delta[i] > 0.0 {
                1.0 / band[i]
            } else {
                inv_h[i]
            }
        });
        Self {
            dt,
            inv_g: g.map(|x| 1.0 / x),
            inv_big_a: big_a.map(|x| 1.0 / x),
            h,
            inv_h,
            band,
            inv_band,
            a_delta,
        }
    }
}

/// The extended state observer for all three axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer {
    kind: ObserverKind,
    gains: ObserverGains,
    mu: Vector3<f64>,
    a: Vector3<f64>,
    b: Vector3<f64>,
    /// Boundary-layer width (m, m, rad) of the boundary form; zero otherwise.
    delta: Vector3<f64>,
    nominal: Interval,
    x1: Vector3<f64>,
    x2: Vector3<f64>,
    e_prev: Vector3<f64>,
    s_prev: Vector3<f64>,
}

impl Observer {
    /// An observer of `robot`'s nominal model at period `dt` (s), state at zero.
    ///
    /// # Errors
    /// `dt` not finite and positive.
    pub fn new(robot: &Robot, gains: ObserverGains, dt: f64, kind: ObserverKind) -> Result<Self> {
        crate::error::period("dt", dt)?;
        let m = robot.inertia();
        let mu = robot.friction();
        let a = mu.component_div(&m);
        Ok(Self {
            kind,
            gains,
            mu,
            a,
            b: m.map(|x| 1.0 / x),
            delta: Vector3::zeros(),
            nominal: Interval::new(&a, &gains, dt),
            x1: Vector3::zeros(),
            x2: Vector3::zeros(),
            e_prev: Vector3::zeros(),
            s_prev: Vector3::zeros(),
        })
    }

    /// The boundary form (section 4.2) with layer width `width` (m, m, rad), each finite and
    /// `>= 0` (0: the set-valued sign on that axis).
    ///
    /// # Errors
    /// The observer is not of kind [`ObserverKind::Boundary`], or a width is negative, not
    /// finite or beyond [`MAX_BOUNDARY_WIDTH`].
    pub fn with_boundary_width(mut self, width: [f64; 3]) -> Result<Self> {
        if self.kind != ObserverKind::Boundary {
            return Err(AdrcError::OutOfRange {
                name: "boundary_width",
                expected: "used by the boundary observer only".into(),
                value: width[0],
            });
        }
        self.delta = boundary_width(width)?;
        self.nominal = Interval::with_layer(&self.a, &self.gains, self.nominal.dt, &self.delta);
        Ok(self)
    }

    /// Sets the estimate to position `y0` and velocity `v0`, with no stored innovation.
    pub fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.x1 = *y0;
        self.x2 = *v0;
        self.e_prev = Vector3::zeros();
        self.s_prev = Vector3::zeros();
    }

    /// The full state `(x1, x2, e_prev, s_prev)`.
    pub fn state(&self) -> [Vector3<f64>; 4] {
        [self.x1, self.x2, self.e_prev, self.s_prev]
    }

    /// Restores a state taken with [`Self::state`].
    pub fn set_state(&mut self, state: [Vector3<f64>; 4]) {
        [self.x1, self.x2, self.e_prev, self.s_prev] = state;
    }

    /// Advances the estimate by one nominal period to the time of measurement `y`, `tau_prev`
    /// (N, N, N m) being the force applied over that period. Returns the sign term `s_k` (the
    /// filter input).
    #[inline]
    pub fn update(&mut self, y: &Vector3<f64>, tau_prev: &Vector3<f64>) -> Vector3<f64> {
        let iv = self.nominal;
        self.update_with(y, tau_prev, &iv)
    }

    /// [`Self::update`] over an interval of `dt` seconds instead of the nominal period (for
    /// jittering timestamps and held measurements). `dt` must be finite and positive.
    #[inline]
    pub fn update_dt(
        &mut self,
        y: &Vector3<f64>,
        tau_prev: &Vector3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        let iv = if dt == self.nominal.dt {
            self.nominal
        } else {
            Interval::with_layer(&self.a, &self.gains, dt, &self.delta)
        };
        self.update_with(y, tau_prev, &iv)
    }

    #[inline]
    fn update_with(
        &mut self,
        y: &Vector3<f64>,
        tau_prev: &Vector3<f64>,
        iv: &Interval,
    ) -> Vector3<f64> {
        let dt = iv.dt;
        let ObserverGains { c1, c2, c3 } = self.gains;
        let mut s = Vector3::zeros();
        match self.kind {
            ObserverKind::Explicit => {
                for i in 0..3 {
                    let x1 = self.x1[i] + dt * (self.x2[i] + c1[i] * self.e_prev[i]);
                    let x2 = self.x2[i]
                        + dt * (self.b[i] * (-self.mu[i] * self.x2[i] + tau_prev[i])
                            + c2[i] * self.e_prev[i]
                            + c3[i] * self.s_prev[i]);
                    let e = y[i] - x1;
                    s[i] = sign(e);
                    self.x1[i] = x1;
                    self.x2[i] = x2;
                    self.e_prev[i] = e;
                }
            }
            ObserverKind::Boundary => {
                for i in 0..3 {
                    let bt = self.b[i] * tau_prev[i];
                    let w = y[i] - self.x1[i] - dt * (self.x2[i] + dt * bt) * iv.inv_g[i];
                    // Inside the band A e = w - (h / delta) e; outside, the sign saturates.
                    let e = if iv.band[i] > 0.0 && w.abs() <= iv.band[i] {
                        s[i] = w * iv.inv_band[i];
                        self.delta[i] * s[i]
                    } else {
                        s[i] = sign(w);
                        (w - iv.h[i] * s[i]) * iv.inv_big_a[i]
                    };
                    self.x2[i] = (self.x2[i] + dt * (bt + c2[i] * e + c3[i] * s[i])) * iv.inv_g[i];
                    self.x1[i] = y[i] - e;
                    self.e_prev[i] = e;
                }
            }
            ObserverKind::Implicit => {
                for i in 0..3 {
                    let (inv_g, h) = (iv.inv_g[i], iv.h[i]);
                    let bt = self.b[i] * tau_prev[i];
                    let w = y[i] - self.x1[i] - dt * (self.x2[i] + dt * bt) * inv_g;
                    let e = if h > 0.0 && w.abs() <= h {
                        s[i] = w * iv.inv_h[i];
                        0.0
                    } else {
                        s[i] = sign(w);
                        (w - h * s[i]) * iv.inv_big_a[i]
                    };
                    self.x2[i] = (self.x2[i] + dt * (bt + c2[i] * e + c3[i] * s[i])) * inv_g;
                    self.x1[i] = y[i] - e;
                    self.e_prev[i] = e;
                }
            }
        }
        self.s_prev = s;
        s
    }

    /// Nominal period (s).
    pub fn dt(&self) -> f64 {
        self.nominal.dt
    }
    /// Boundary-layer width (m, m, rad); zero unless the form is the boundary one.
    pub fn boundary_width(&self) -> Vector3<f64> {
        self.delta
    }
    /// Discretization in use.
    pub fn kind(&self) -> ObserverKind {
        self.kind
    }
    /// Gains in use.
    pub fn gains(&self) -> &ObserverGains {
        &self.gains
    }
    /// Position estimate xh1 (m, m, rad).
    pub fn x1(&self) -> Vector3<f64> {
        self.x1
    }
    /// Velocity estimate xh2 (m/s, m/s, rad/s).
    pub fn x2(&self) -> Vector3<f64> {
        self.x2
    }
    /// Innovation `y - xh1` of the last update (m, m, rad).
    pub fn innovation(&self) -> Vector3<f64> {
        self.e_prev
    }
    /// Sign term of the last update (dimensionless, in [-1, 1]).
    pub fn sign_term(&self) -> Vector3<f64> {
        self.s_prev
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A robot at rest under a constant force: the observer must hold its state.
    #[test]
    fn rest_is_a_fixed_point() {
        for kind in [
            ObserverKind::Explicit,
            ObserverKind::Implicit,
            ObserverKind::Boundary,
        ] {
            let mut o = Observer::new(&Robot::paper(), ObserverGains::paper(), 1e-3, kind).unwrap();
            if kind == ObserverKind::Boundary {
                o = o.with_boundary_width([3e-5; 3]).unwrap();
            }
            let y = Vector3::new(0.1, -0.2, 0.3);
            o.reset(&y, &Vector3::zeros());
            for _ in 0..100 {
                let s = o.update(&y, &Vector3::zeros());
                assert_eq!(s, Vector3::zeros());
            }
            assert_eq!(o.x1(), y);
            assert_eq!(o.x2(), Vector3::zeros());
        }
    }

    /// Implicit form, constant acceleration inside the C3 bound: the sign term settles exactly on
    /// the equivalent value b Gamma / C3 and the position estimate equals the measurement.
    #[test]
    fn implicit_sign_term_settles_on_equivalent_value() {
        let r = Robot::paper();
        let dt = 1e-3;
        let mut o = Observer::new(&r, ObserverGains::paper(), dt, ObserverKind::Implicit).unwrap();
        o.reset(&Vector3::zeros(), &Vector3::zeros());
        // A robot held at rest by a force balancing a 5 N disturbance on x: tau = -5 N.
        let tau = Vector3::new(-5.0, 0.0, 0.0);
        let y = Vector3::zeros();
        let mut s = Vector3::zeros();
        for _ in 0..20_000 {
            s = o.update(&y, &tau);
        }
        let expected = 5.0 / r.inertia()[0] / 2.5;
        assert!((s[0] - expected).abs() < 1e-12, "{s}");
        assert!(o.x1()[0].abs() < 1e-15 && o.x2()[0].abs() < 1e-12);
    }

    #[test]
    fn parses_kind() {
        assert_eq!(
            "explicit".parse::<ObserverKind>().unwrap(),
            ObserverKind::Explicit
        );
        assert!("euler".parse::<ObserverKind>().is_err());
        assert_eq!(
            "boundary".parse::<ObserverKind>().unwrap(),
            ObserverKind::Boundary
        );
        let o = Observer::new(
            &Robot::paper(),
            ObserverGains::paper(),
            1e-3,
            ObserverKind::Implicit,
        );
        assert!(o.unwrap().with_boundary_width([1e-5; 3]).is_err());
        assert!(ObserverGains::new([1.0; 3], [1.0; 3], [-1.0, 0.0, 0.0]).is_err());
    }
}
