//! Discrete-time stability of the closed loop at the control period (`docs/model.md`,
//! section 10): gains that validation accepts must not make the controller diverge.
//!
//! Per axis, the loop of the nominal plant (eq. 9 with the model's M and mu, exact zero-order
//! hold), the observer (either form) and the law (eq. 17, references zero) is linear in each of
//! the observer's regimes:
//!
//! - **saturated** (`|w| > h`, and every step of the explicit form): the sign term is `+-1`, a
//!   bounded input, and the filter, driven by it, is a stable filter of a bounded signal (its
//!   cut-off is below Nyquist): neither is part of the linear loop;
//! - **sliding** (implicit form, `|w| <= h`): `e = 0` and `s = w / h` is a linear function of the
//!   state, so the filter and the disturbance rejection are part of the loop.
//!
//! Each regime's one-period map is built column by column by applying the discrete update rules
//! to unit vectors; the gains are accepted when every regime's spectral radius is at most
//! `1 + MARGINAL` (marginal poles on the unit circle, e.g. no position feedback, stay allowed).
//! That each regime is stable is necessary for the switched loop; it is the condition checked.

use nalgebra::{DMatrix, Vector3};

use super::butterworth::Biquad;
use super::gains::Gains;
use super::latency::zoh;
use super::observer::ObserverKind;
use crate::error::{AdrcError, Result};
use crate::model::Robot;

/// Spectral radii up to `1 + MARGINAL` count as stable (rounding of poles on the unit circle).
pub const MARGINAL: f64 = 1e-6;

/// The constants of one axis.
#[derive(Debug, Clone, Copy)]
struct Axis {
    m: f64,
    mu: f64,
    c1: f64,
    c2: f64,
    c3: f64,
    k1: f64,
    k2: f64,
    q: Biquad,
    dt: f64,
    rejection: bool,
    /// Boundary-layer width (m, m, rad); 0 without a layer.
    delta: f64,
}

impl Axis {
    /// The law with zero references and a saturated (bounded, so left out) disturbance
    /// estimate: `tau = (mu - M K2) x2 - M K1 y`.
    fn law(&self, x2: f64, y: f64) -> f64 {
        (self.mu - self.m * self.k2) * x2 - self.m * self.k1 * y
    }

    /// Implicit form, saturated: state `(q, qd, x1, x2, tau_prev)`.
    fn implicit_saturated(&self, v: &[f64; 5]) -> [f64; 5] {
        let [q, qd, x1, x2, tp] = *v;
        let (phi, alpha, beta, gamma) = zoh(self.m, self.mu, self.dt);
        let (dt, b) = (self.dt, 1.0 / self.m);
        let g = 1.0 + self.mu * b * dt;
        let big_a = 1.0 + self.c1 * dt + self.c2 * dt * dt / g;
        let w = q - x1 - dt * (x2 + dt * b * tp) / g;
        let e = w / big_a;
        let x2n = (x2 + dt * (b * tp + self.c2 * e)) / g;
        let tau = self.law(x2n, q);
        [
            q + alpha * qd + beta * tau,
            phi * qd + gamma * tau,
            q - e,
            x2n,
            tau,
        ]
    }

    /// Implicit form, sliding: state `(q, qd, x1, x2, tau_prev, z1, z2)`, the filter in units
    /// of `C3 s` (a scaling of its states, which leaves the eigenvalues as they are): with
    /// `s = w / h` and `h = C3 dt² / g`, `C3 s = w g / dt²` whatever C3 (no underflow for a tiny
    /// C3), and the rejection term `M C3 yf` is `M` times the filtered `C3 s`.
    fn implicit_sliding(&self, v: &[f64; 7]) -> [f64; 7] {
        let [q, qd, x1, x2, tp, z1, z2] = *v;
        let (phi, alpha, beta, gamma) = zoh(self.m, self.mu, self.dt);
        let (dt, b) = (self.dt, 1.0 / self.m);
        let g = 1.0 + self.mu * b * dt;
        let w = q - x1 - dt * (x2 + dt * b * tp) / g;
        let u = w * g / (dt * dt);
        let x2n = (x2 + dt * (b * tp + u)) / g;
        let f = &self.q;
        let uf = f.b0 * u + z1;
        let rej = if self.rejection { self.m } else { 0.0 };
        let tau = (self.mu - self.m * self.k2) * x2n - self.m * self.k1 * q - rej * uf;
        [
            q + alpha * qd + beta * tau,
            phi * qd + gamma * tau,
            q,
            x2n,
            tau,
            f.b1 * u - f.a1 * uf + z2,
            f.b2 * u - f.a2 * uf,
        ]
    }

    /// Boundary form inside the layer (section 4.2): state `(q, qd, x1, x2, tau_prev, z1, z2)`,
    /// with `s = w / (h + A delta)`, `e = delta s`, the filter on `s`, and the law on the
    /// corrected velocity `x2 + C1 delta yf` and disturbance `M (C3 + (C2 + a C1) delta) yf`.
    fn boundary_layer(&self, v: &[f64; 7]) -> [f64; 7] {
        let [q, qd, x1, x2, tp, z1, z2] = *v;
        let (phi, alpha, beta, gamma) = zoh(self.m, self.mu, self.dt);
        let (dt, b) = (self.dt, 1.0 / self.m);
        let g = 1.0 + self.mu * b * dt;
        let big_a = 1.0 + self.c1 * dt + self.c2 * dt * dt / g;
        let w = q - x1 - dt * (x2 + dt * b * tp) / g;
        let band = self.c3 * dt * dt / g + big_a * self.delta;
        let s = w / band;
        let e = self.delta * s;
        let x2n = (x2 + dt * (b * tp + self.c2 * e + self.c3 * s)) / g;
        let f = &self.q;
        let yf = f.b0 * s + z1;
        let kappa = self.mu - self.m * self.k2;
        let rej = if self.rejection {
            self.m * (self.c3 + (self.c2 + self.mu * b * self.c1) * self.delta)
        } else {
            0.0
        };
        let tau = kappa * (x2n + self.c1 * self.delta * yf) - self.m * self.k1 * q - rej * yf;
        [
            q + alpha * qd + beta * tau,
            phi * qd + gamma * tau,
            q - e,
            x2n,
            tau,
            f.b1 * s - f.a1 * yf + z2,
            f.b2 * s - f.a2 * yf,
        ]
    }

    /// The boundary observer alone inside the layer, measurement and force zero: state
    /// `(x1, x2)` (its error dynamics when the model is exact).
    #[cfg(test)]
    fn layer_observer(&self, v: &[f64; 2]) -> [f64; 2] {
        let [x1, x2] = *v;
        let (dt, b) = (self.dt, 1.0 / self.m);
        let g = 1.0 + self.mu * b * dt;
        let big_a = 1.0 + self.c1 * dt + self.c2 * dt * dt / g;
        let w = -x1 - dt * x2 / g;
        let band = self.c3 * dt * dt / g + big_a * self.delta;
        let e = self.delta * w / band;
        let x2n = (x2 + dt * (self.c2 * e + self.c3 * w / band)) / g;
        [-e, x2n]
    }

    /// Explicit form: state `(q, qd, x1, x2, e_prev, tau_prev)`.
    fn explicit(&self, v: &[f64; 6]) -> [f64; 6] {
        let [q, qd, x1, x2, ep, tp] = *v;
        let (phi, alpha, beta, gamma) = zoh(self.m, self.mu, self.dt);
        let (dt, b) = (self.dt, 1.0 / self.m);
        let x1n = x1 + dt * (x2 + self.c1 * ep);
        let x2n = x2 + dt * (b * (-self.mu * x2 + tp) + self.c2 * ep);
        let tau = self.law(x2n, q);
        [
            q + alpha * qd + beta * tau,
            phi * qd + gamma * tau,
            x1n,
            x2n,
            q - x1n,
            tau,
        ]
    }
}

/// Spectral radius of the linear map `f` on `N` states (built on unit vectors). Runs at
/// construction only (a small matrix on the heap), never per step.
fn radius<const N: usize>(f: impl Fn(&[f64; N]) -> [f64; N]) -> f64 {
    let mut a = DMatrix::<f64>::zeros(N, N);
    for j in 0..N {
        let mut e = [0.0; N];
        e[j] = 1.0;
        for (i, x) in f(&e).iter().enumerate() {
            a[(i, j)] = *x;
        }
    }
    if !a.iter().all(|x| x.is_finite()) {
        return f64::INFINITY;
    }
    a.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(
            0.0,
            |r, x| if x.is_nan() { f64::INFINITY } else { r.max(x) },
        )
}

/// Per axis, the largest spectral radius over the observer's regimes of the closed loop of
/// `robot`'s nominal model with `gains` at period `dt`.
///
/// # Errors
/// A cut-off at or above Nyquist (as [`Biquad::butterworth`]).
pub fn spectral_radius(
    robot: &Robot,
    gains: &Gains,
    dt: f64,
    observer: ObserverKind,
    rejection: bool,
    width: &Vector3<f64>,
) -> Result<[f64; 3]> {
    let mut out = [0.0; 3];
    for (i, r) in out.iter_mut().enumerate() {
        let ax = axis(robot, gains, dt, rejection, width, i)?;
        *r = match observer {
            ObserverKind::Explicit => radius(|v| ax.explicit(v)),
            ObserverKind::Implicit => implicit_radius(&ax),
            ObserverKind::Boundary if ax.delta > 0.0 => {
                radius(|v| ax.implicit_saturated(v)).max(radius(|v| ax.boundary_layer(v)))
            }
            ObserverKind::Boundary => implicit_radius(&ax),
        };
    }
    Ok(out)
}

/// The implicit form's regimes: saturated, and sliding when C3 > 0.
fn implicit_radius(ax: &Axis) -> f64 {
    let sat = radius(|v| ax.implicit_saturated(v));
    // With C3 = 0 there is no sliding regime.
    if ax.c3 > 0.0 {
        sat.max(radius(|v| ax.implicit_sliding(v)))
    } else {
        sat
    }
}

/// Per axis, the two eigenvalues `(re, im)` of the boundary observer's one-period map inside
/// the layer (`docs/model.md`, section 4.2): `z = 1 / (1 - lambda dt)` for the roots `lambda` of
/// `lambda² + (C1 + a) lambda + a C1 + C2 + C3 / delta` (backward Euler of the linear observer
/// with the layer's gain `C3 / delta` added to C2). Closed form, checked against the map in the
/// tests.
pub fn layer_observer_eigenvalues(
    robot: &Robot,
    gains: &Gains,
    dt: f64,
    width: &Vector3<f64>,
) -> [[(f64, f64); 2]; 3] {
    let (m, mu) = (robot.inertia(), robot.friction());
    let o = &gains.observer;
    std::array::from_fn(|i| {
        let a = mu[i] / m[i];
        let k = a * o.c1[i] + o.c2[i] + o.c3[i] / width[i];
        let (p, disc) = (o.c1[i] + a, (o.c1[i] + a).powi(2) - 4.0 * k);
        // lambda = (-p +- sqrt(disc)) / 2; z = 1 / (1 - lambda dt), complex division.
        let z = |re: f64, im: f64| {
            let (dr, di) = (1.0 - re * dt, -im * dt);
            let n = dr * dr + di * di;
            (dr / n, -di / n)
        };
        if disc >= 0.0 {
            let r = disc.sqrt();
            [z(0.5 * (-p + r), 0.0), z(0.5 * (-p - r), 0.0)]
        } else {
            let r = (-disc).sqrt();
            [z(-0.5 * p, 0.5 * r), z(-0.5 * p, -0.5 * r)]
        }
    })
}

/// The constants of axis `i`.
fn axis(
    robot: &Robot,
    gains: &Gains,
    dt: f64,
    rejection: bool,
    width: &Vector3<f64>,
    i: usize,
) -> Result<Axis> {
    let (m, mu) = (robot.inertia(), robot.friction());
    {
        let o = &gains.observer;
        Ok(Axis {
            m: m[i],
            mu: mu[i],
            c1: o.c1[i],
            c2: o.c2[i],
            c3: o.c3[i],
            k1: gains.k1[i],
            k2: gains.k2[i],
            q: Biquad::butterworth(gains.cutoff[i], dt)?,
            dt,
            rejection,
            delta: width[i],
        })
    }
}

/// Refuses gains whose closed loop is unstable at `dt` (module documentation), naming the axis,
/// the spectral radius and the largest stable K2 for the other gains.
///
/// # Errors
/// [`AdrcError::Unstable`] naming the axis, the radius and the hint.
pub fn check(
    robot: &Robot,
    gains: &Gains,
    dt: f64,
    observer: ObserverKind,
    rejection: bool,
    width: &Vector3<f64>,
) -> Result<()> {
    let rho = spectral_radius(robot, gains, dt, observer, rejection, width)?;
    // NaN radii count as unstable.
    let Some(i) = (0..3).find(|&i| rho[i].is_nan() || rho[i] > 1.0 + MARGINAL) else {
        return Ok(());
    };
    let axis = ["x", "y", "theta"][i];
    let stable = |k2: f64| {
        let mut g = *gains;
        g.k2[i] = k2;
        spectral_radius(robot, &g, dt, observer, rejection, width)
            .map(|r| r[i] <= 1.0 + MARGINAL)
            .unwrap_or(false)
    };
    // A stable K2 below the given one (halving), then bisection to the boundary.
    let mut lo = gains.k2[i];
    let found = (0..60).any(|_| {
        lo *= 0.5;
        stable(lo)
    });
    let hint = if found {
        let mut hi = gains.k2[i];
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        format!(
            "with these K1, C1, C2, C3 and cut-off the largest stable K2 on {axis} is {lo:.4} 1/s \
             (K2 = {} given; K2 < 2 / dt = {:.4} is necessary), or shorten dt",
            gains.k2[i],
            2.0 / dt
        )
    } else {
        let explicit_c1 = if observer == ObserverKind::Explicit {
            format!(
                " (the explicit observer needs C1 dt < 2, here {:.3})",
                gains.observer.c1[i] * dt
            )
        } else {
            String::new()
        };
        format!(
            "unstable on {axis} at every K2 below the given one: lower K1, C1 or C2, or shorten \
             dt{explicit_c1}"
        )
    };
    Err(AdrcError::Unstable {
        axis,
        dt,
        radius: rho[i],
        hint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 0.0);

    fn radius_with_k2(k2: f64, kind: ObserverKind) -> f64 {
        let g = Gains {
            k2: nalgebra::Vector3::repeat(k2),
            ..Gains::paper()
        };
        spectral_radius(&Robot::paper(), &g, 1e-3, kind, true, &Z).unwrap()[0]
    }

    /// The velocity loop `e2' = (1 - K2 dt) e2` (+ O(K1 dt²)) is stable for `K2 dt < 2`.
    #[test]
    fn boundary_is_k2_dt_two() {
        for kind in [ObserverKind::Implicit, ObserverKind::Explicit] {
            assert!(radius_with_k2(1990.0, kind) < 1.0, "{kind:?}");
            assert!(radius_with_k2(2010.0, kind) > 1.0 + 1e-3, "{kind:?}");
        }
        assert!(check(
            &Robot::paper(),
            &Gains::paper(),
            1e-3,
            ObserverKind::Implicit,
            true,
            &Z
        )
        .is_ok());
    }

    /// Forward Euler on the observer alone needs `C1 dt < 2`.
    #[test]
    fn explicit_observer_needs_c1_dt_below_two() {
        let mut g = Gains::paper();
        g.observer.c1 = nalgebra::Vector3::repeat(2500.0);
        let r =
            spectral_radius(&Robot::paper(), &g, 1e-3, ObserverKind::Explicit, true, &Z).unwrap();
        assert!(r[0] > 1.0);
        let e = check(&Robot::paper(), &g, 1e-3, ObserverKind::Explicit, true, &Z).unwrap_err();
        assert!(e.to_string().contains("C1 dt < 2"), "{e}");
        // The implicit form is unconditionally stable in C1.
        assert!(check(&Robot::paper(), &g, 1e-3, ObserverKind::Implicit, true, &Z).is_ok());
    }

    #[test]
    fn message_names_the_limit() {
        let g = Gains {
            k2: nalgebra::Vector3::repeat(2500.0),
            ..Gains::paper()
        };
        let e = check(&Robot::paper(), &g, 1e-3, ObserverKind::Implicit, true, &Z).unwrap_err();
        let s = e.to_string();
        assert!(
            s.contains("largest stable K2 on x is 2000")
                || s.contains("largest stable K2 on x is 1999"),
            "{s}"
        );
    }

    /// No position feedback leaves poles on the unit circle (the plant's integrator): marginal,
    /// accepted.
    #[test]
    fn marginal_poles_are_accepted() {
        let g = Gains {
            k1: nalgebra::Vector3::zeros(),
            k2: nalgebra::Vector3::zeros(),
            ..Gains::paper()
        };
        let r =
            spectral_radius(&Robot::paper(), &g, 1e-3, ObserverKind::Implicit, true, &Z).unwrap();
        assert!(r.iter().all(|x| (x - 1.0).abs() < MARGINAL), "{r:?}");
        assert!(check(&Robot::paper(), &g, 1e-3, ObserverKind::Implicit, true, &Z).is_ok());
    }

    /// Inside the layer the boundary observer is linear: the eigenvalues of its map built on
    /// unit vectors are the closed form `1 / (1 - lambda dt)` of `layer_observer_eigenvalues`.
    #[test]
    fn layer_eigenvalues_match_the_closed_form() {
        let (r, g, dt) = (Robot::paper(), Gains::paper(), 1e-3);
        for width in [1e-6, 3e-5, 1.5e-4, 1e-2] {
            let w = Vector3::repeat(width);
            let closed = layer_observer_eigenvalues(&r, &g, dt, &w);
            for (i, pair) in closed.iter().enumerate() {
                let ax = axis(&r, &g, dt, true, &w, i).unwrap();
                let mut a = nalgebra::Matrix2::<f64>::zeros();
                for j in 0..2 {
                    let mut e = [0.0; 2];
                    e[j] = 1.0;
                    let col = ax.layer_observer(&e);
                    a[(0, j)] = col[0];
                    a[(1, j)] = col[1];
                }
                // Same trace and determinant as the closed-form pair.
                let (z0, z1) = (pair[0], pair[1]);
                let tr = z0.0 + z1.0;
                let det = z0.0 * z1.0 - z0.1 * z1.1;
                assert!((a.trace() - tr).abs() < 1e-12, "{width} {i}");
                assert!((a.determinant() - det).abs() < 1e-12, "{width} {i}");
                assert!(z0.0.hypot(z0.1) < 1.0 && z1.0.hypot(z1.1) < 1.0);
            }
        }
    }

    /// The boundary form keeps the velocity-loop limit `K2 dt < 2`, and a zero width is the
    /// implicit form exactly.
    #[test]
    fn boundary_form_has_the_same_k2_limit() {
        let w = Vector3::repeat(1.5e-4);
        for (k2, stable) in [(1990.0, true), (2010.0, false)] {
            let g = Gains {
                k2: Vector3::repeat(k2),
                ..Gains::paper()
            };
            let r = spectral_radius(&Robot::paper(), &g, 1e-3, ObserverKind::Boundary, true, &w)
                .unwrap()[0];
            assert_eq!(r <= 1.0 + MARGINAL, stable, "{k2}: {r}");
        }
        let g = Gains::from_bandwidth([20.0; 3], [1.0; 3]).unwrap();
        let (rb, ri) = (
            spectral_radius(&Robot::paper(), &g, 1e-3, ObserverKind::Boundary, true, &Z).unwrap(),
            spectral_radius(&Robot::paper(), &g, 1e-3, ObserverKind::Implicit, true, &Z).unwrap(),
        );
        assert_eq!(rb, ri);
    }
}
