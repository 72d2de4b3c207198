//! The gains of the scheme and the controller's options (`docs/model.md`, sections 4-6).

use nalgebra::Vector3;

use super::observer::{ObserverGains, ObserverKind};
use crate::error::{each3, non_negative, positive, within, AdrcError, Result, MAX_GAIN};

/// Every gain of the scheme, per axis (x, y, theta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Observer gains C1, C2, C3.
    pub observer: ObserverGains,
    /// Butterworth cut-offs w_c (rad/s).
    pub cutoff: Vector3<f64>,
    /// Position gain K1 (1/s²).
    pub k1: Vector3<f64>,
    /// Velocity gain K2 (1/s).
    pub k2: Vector3<f64>,
}

impl Gains {
    /// Paper cut-offs (17.5, 25, 20) rad/s.
    pub const PAPER_CUTOFF: [f64; 3] = [17.5, 25.0, 20.0];
    /// Closed-loop natural frequency of [`Gains::paper`] and of [`Gains::from_bandwidth`]'s
    /// default (rad/s), not in the paper.
    pub const DEFAULT_WN: f64 = 5.0;
    /// Closed-loop natural frequency of the library's defaults, [`Gains::default`] (rad/s).
    pub const DEFAULT_BANDWIDTH: f64 = 20.0;
    /// Disturbance-filter cut-off of [`Gains::default`] (rad/s, every axis).
    pub const DEFAULT_CUTOFF: f64 = 200.0;
    /// C3 of [`Gains::default`] (m/s² on x and y, rad/s² on theta; every axis).
    pub const DEFAULT_C3: f64 = 5.0;
    /// Default closed-loop damping ratio, not in the paper (critically damped).
    pub const DEFAULT_ZETA: f64 = 1.0;

    /// Validated gains. C1, C2, C3, K1, K2 finite and >= 0; cut-offs finite and > 0.
    ///
    /// # Errors
    /// [`AdrcError`] naming the gain.
    pub fn new(
        c1: [f64; 3],
        c2: [f64; 3],
        c3: [f64; 3],
        cutoff: [f64; 3],
        k1: [f64; 3],
        k2: [f64; 3],
    ) -> Result<Self> {
        for (name, v) in [("k1", k1), ("k2", k2)] {
            for x in each3(name, v, non_negative)? {
                within(name, x, 0.0, MAX_GAIN, "")?;
            }
        }
        for x in each3("cutoff", cutoff, positive)? {
            within("cutoff", x, 1e-9, 1e9, "rad/s")?;
        }
        Ok(Self {
            observer: ObserverGains::new(c1, c2, c3)?,
            cutoff: cutoff.into(),
            k1: k1.into(),
            k2: k2.into(),
        })
    }

    /// `K1 = wn²`, `K2 = 2 zeta wn` per axis, with the paper's observer gains and cut-offs.
    ///
    /// # Errors
    /// `wn` not finite and positive, `zeta` negative or non-finite.
    pub fn from_bandwidth(wn: [f64; 3], zeta: [f64; 3]) -> Result<Self> {
        for x in each3("wn", wn, positive)? {
            within("wn", x, 1e-9, 1e6, "rad/s")?;
        }
        for x in each3("zeta", zeta, non_negative)? {
            within("zeta", x, 0.0, 1e6, "")?;
        }
        for i in 0..3 {
            if 2.0 * zeta[i] * wn[i] > MAX_GAIN {
                return Err(AdrcError::OutOfRange {
                    name: "zeta",
                    expected: format!("such that K2 = 2 zeta wn <= {MAX_GAIN:e}"),
                    value: zeta[i],
                });
            }
        }
        let wn = Vector3::from(wn);
        let zeta = Vector3::from(zeta);
        Ok(Self {
            observer: ObserverGains::paper(),
            cutoff: Self::PAPER_CUTOFF.into(),
            k1: wn.component_mul(&wn),
            k2: 2.0 * zeta.component_mul(&wn),
        })
    }

    /// The paper's observer gains and cut-offs with the default wn = 5 rad/s, zeta = 1.
    pub fn paper() -> Self {
        let k = Self::DEFAULT_WN;
        Self {
            observer: ObserverGains::paper(),
            cutoff: Self::PAPER_CUTOFF.into(),
            k1: Vector3::repeat(k * k),
            k2: Vector3::repeat(2.0 * Self::DEFAULT_ZETA * k),
        }
    }
}

impl Default for Gains {
    /// The library's defaults (`docs/tuning.md`, "The default gains"), not the paper's: the
    /// paper's observer gains C1 = 250 1/s, C2 = 15 1/s², with C3 = 5, cut-offs
    /// 200 rad/s and wn = 20 rad/s at zeta = 1 (K1 = 400 1/s², K2 = 40 1/s). The paper's own:
    /// [`Gains::paper`].
    fn default() -> Self {
        Self {
            observer: ObserverGains {
                c3: Vector3::repeat(Self::DEFAULT_C3),
                ..ObserverGains::paper()
            },
            cutoff: Vector3::repeat(Self::DEFAULT_CUTOFF),
            k1: Vector3::repeat(Self::DEFAULT_BANDWIDTH * Self::DEFAULT_BANDWIDTH),
            k2: Vector3::repeat(2.0 * Self::DEFAULT_ZETA * Self::DEFAULT_BANDWIDTH),
        }
    }
}

/// Options of a controller besides the gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOptions {
    /// Control period (s).
    pub dt: f64,
    /// Observer discretization.
    pub observer: ObserverKind,
    /// Subtract the disturbance estimate (the ADRC term) from the control law.
    pub rejection: bool,
    /// Declared standard deviation of the measurement noise (m, m, rad); sets the boundary
    /// observer's layer width `ObserverKind::BOUNDARY_SIGMAS * noise` (`docs/model.md`,
    /// section 4.2). Zero (the default) with the other observers.
    pub noise: Vector3<f64>,
    /// Declared measurement latency (whole control periods, at most
    /// [`super::latency::MAX_LATENCY`]): the measurement of step k is the pose of step k - d;
    /// the controller predicts over it (`docs/model.md`, section 6.1). `None` (default) or
    /// `Some(0)`: none.
    pub latency: Option<usize>,
    /// Declared measurement latency in seconds instead (`None`, the default: `latency`
    /// applies): finite, >= 0, at most [`super::latency::MAX_LATENCY`] periods; a whole number
    /// of periods (within [`super::latency::WHOLE_PERIODS`]) is the case above, and a
    /// fractional `(d + f) dt` is compensated too. Not together with `latency > 0`.
    pub latency_time: Option<f64>,
    /// Per-wheel torque limit known to the controller (N m; infinite, the default: none): the
    /// law is conditioned on a braking curve and the force scaled as a whole to respect it
    /// (`docs/model.md`, section 6.2).
    pub torque_limit: f64,
    /// The deceleration the robot can brake at per axis (m/s², m/s², rad/s²; traction, ...),
    /// when lower than the torque limit's; `None` (default): the torque limit's.
    pub braking: Option<Vector3<f64>>,
}

impl ControllerOptions {
    /// Default control period: 1 ms (1 kHz).
    pub const DEFAULT_DT: f64 = 1e-3;

    /// The boundary layer's width per axis (m, m, rad): `BOUNDARY_SIGMAS * noise` for the
    /// boundary observer, zero for the others.
    ///
    /// # Errors
    /// A noise that is negative, non-finite or too large ([`AdrcError`] naming `noise`), or a
    /// non-zero noise declared with an observer that does not use it.
    pub fn boundary_width(&self) -> Result<Vector3<f64>> {
        let max = super::observer::MAX_BOUNDARY_WIDTH / ObserverKind::BOUNDARY_SIGMAS;
        for x in each3("noise", self.noise.into(), non_negative)? {
            within("noise", x, 0.0, max, "(m, m, rad)")?;
        }
        match self.observer {
            ObserverKind::Boundary => Ok(ObserverKind::BOUNDARY_SIGMAS * self.noise),
            _ if self.noise != Vector3::zeros() => Err(AdrcError::OutOfRange {
                name: "noise",
                expected: "zero unless observer = 'boundary' (the only form that uses it)".into(),
                value: self.noise.amax(),
            }),
            _ => Ok(Vector3::zeros()),
        }
    }
}

impl Default for ControllerOptions {
    fn default() -> Self {
        Self {
            dt: Self::DEFAULT_DT,
            observer: ObserverKind::DEFAULT,
            rejection: true,
            noise: Vector3::zeros(),
            latency: None,
            latency_time: None,
            torque_limit: f64::INFINITY,
            braking: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_gains_are_the_documented_bandwidth_set() {
        // wn = 20 rad/s, zeta = 1: K1 = wn^2, K2 = 2 zeta wn; the paper's C1, C2.
        let d = Gains::default();
        let bw = Gains::from_bandwidth([20.0; 3], [1.0; 3]).unwrap();
        assert_eq!((d.k1, d.k2), (bw.k1, bw.k2));
        assert_eq!(d.cutoff, Vector3::repeat(200.0));
        assert_eq!(d.observer.c3, Vector3::repeat(5.0));
        let p = ObserverGains::paper();
        assert_eq!((d.observer.c1, d.observer.c2), (p.c1, p.c2));
        assert_ne!(d, Gains::paper());
    }

    #[test]
    fn gains_from_bandwidth() {
        let g = Gains::from_bandwidth([5.0, 4.0, 2.0], [1.0, 0.5, 0.7]).unwrap();
        assert_eq!(g.k1, Vector3::new(25.0, 16.0, 4.0));
        assert_eq!(g.k2, Vector3::new(10.0, 4.0, 2.8));
        assert_eq!(
            Gains::paper(),
            Gains::from_bandwidth([5.0; 3], [1.0; 3]).unwrap()
        );
        assert!(Gains::from_bandwidth([0.0, 1.0, 1.0], [1.0; 3]).is_err());
        // The declared noise: used by the boundary observer only, checked by name.
        let mut o = ControllerOptions {
            noise: Vector3::new(1e-5, 2e-5, 1e-4),
            ..Default::default()
        };
        let e = o.boundary_width().unwrap_err();
        assert!(
            matches!(e, AdrcError::OutOfRange { name: "noise", .. }),
            "{e}"
        );
        o.observer = ObserverKind::Boundary;
        assert_eq!(o.boundary_width().unwrap(), 3.0 * o.noise);
        o.noise[1] = -1.0;
        let e = o.boundary_width().unwrap_err();
        assert!(
            matches!(e, AdrcError::Negative { name: "noise", .. }),
            "{e}"
        );
        assert!(Gains::new(
            [250.0; 3],
            [15.0; 3],
            [2.5; 3],
            [17.5, 25.0, f64::NAN],
            [1.0; 3],
            [1.0; 3]
        )
        .is_err());
    }
}
