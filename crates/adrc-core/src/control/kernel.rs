//! The controller's fused per-period kernel: observer (either form), Butterworth filter and
//! control law for the three axes at once, on four `f64` lanes (x, y, theta and a zero padding
//! lane) in structure-of-arrays layout, branch-free, so that the compiler turns each line into
//! one or two vector instructions.
//!
//! The equations are those of `docs/model.md` (sections 4.1, 5 and 6), with the per-period
//! constants folded (section 9 of `docs/model.md` lists the folded form). The standalone
//! [`crate::Observer`] and [`crate::Butterworth3`] implement the same steps in the unfolded
//! form; the kernel's tests check that both agree.
//!
//! On x86-64 CPUs with AVX the kernel runs in a copy compiled for AVX (selected once, when a
//! controller is built). Rust does not contract `a * b + c` into fused multiply-adds, so both
//! copies perform the same IEEE operations in the same order and give bit-identical results.

use nalgebra::Vector3;

use super::butterworth::Biquad;
use super::gains::Gains;
use super::observer::{Interval, ObserverKind};
use crate::error::Result;
use crate::model::Robot;

/// Number of lanes: the three axes and one padding lane that stays at zero.
pub(super) const LANES: usize = 4;
/// One value per lane.
pub(super) type Lanes = [f64; LANES];

/// `v` as lanes, the padding lane zero.
#[inline(always)]
pub(super) fn lanes(v: &Vector3<f64>) -> Lanes {
    [v[0], v[1], v[2], 0.0]
}

/// The three axes of `l`.
#[inline(always)]
pub(super) fn axes(l: &Lanes) -> Vector3<f64> {
    Vector3::new(l[0], l[1], l[2])
}

/// The constants of one sample interval `dt`, per lane (padding lanes zero). No alignment
/// beyond `f64`'s is asked for: Python allocates the objects that hold a controller with 16-byte
/// alignment only, so an over-aligned type there would be misplaced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Coeffs {
    pub dt: f64,
    // Explicit observer (section 4.1, forward Euler).
    c1: Lanes,
    c2: Lanes,
    c3: Lanes,
    b: Lanes,
    mu: Lanes,
    // Implicit observer (backward Euler), folded: with g = 1 + (mu / M) dt,
    // prediction = x1 + alpha x2 + beta tau, x2' = inv_g x2 + bx tau + ce e + cs s.
    alpha: Lanes,
    beta: Lanes,
    inv_g: Lanes,
    bx: Lanes,
    ce: Lanes,
    cs: Lanes,
    h: Lanes,
    inv_h: Lanes,
    inv_a: Lanes,
    // Boundary layer (section 4.2): the band of |w| inside which s = w / band and e = A delta s
    // / A; without a layer band = h and inv_band = inv_h.
    band: Lanes,
    inv_band: Lanes,
    a_delta: Lanes,
    // Butterworth biquads (transposed direct form II).
    b0: Lanes,
    b1: Lanes,
    b2: Lanes,
    a1: Lanes,
    a2: Lanes,
    // Law: tau = kappa x2 + M a + M K2 v - M K1 (y - p) - mc3r yf.
    kappa: Lanes,
    m: Lanes,
    mk1: Lanes,
    mk2: Lanes,
    /// `M C3`: the disturbance estimate is `M C3 yf`. With a boundary layer of width delta,
    /// `M (C3 + (C2 + a C1) delta)` (section 4.2).
    pub mc3: Lanes,
    /// The boundary form's velocity correction `C1 delta` (the law's velocity estimate is
    /// `x2 + vgain yf`); 0 without a layer.
    pub vgain: Lanes,
    /// The law's coefficient of `yf`: `mc3` with rejection on, 0 with it off; with a boundary
    /// layer minus `kappa C1 delta` (the velocity estimate's correction `C1 delta yf`).
    mc3r: Lanes,
    // Next prediction expanded in the implicit step's (e, s):
    // pred' = y + ak xb + beta f - bm z1 + pe (e / inv_a) + ps s.
    ak: Lanes,
    bm: Lanes,
    pe: Lanes,
    ps: Lanes,
}

impl Coeffs {
    /// The constants for `robot` and `gains` at interval `dt` (s), with boundary-layer width
    /// `width` (m, m, rad; zero: the set-valued sign).
    ///
    /// # Errors
    /// A cut-off at or above Nyquist at `dt`, as [`Biquad::butterworth`].
    pub(super) fn new(
        robot: &Robot,
        gains: &Gains,
        dt: f64,
        rejection: bool,
        width: &Vector3<f64>,
    ) -> Result<Self> {
        let q = [
            Biquad::butterworth(gains.cutoff[0], dt)?,
            Biquad::butterworth(gains.cutoff[1], dt)?,
            Biquad::butterworth(gains.cutoff[2], dt)?,
        ];
        let (m3, mu3) = (robot.inertia(), robot.friction());
        let o = &gains.observer;
        let lane = |f: &dyn Fn(usize) -> f64| -> Lanes { [f(0), f(1), f(2), 0.0] };
        let m = lanes(&m3);
        let mu = lanes(&mu3);
        let b = lane(&|i| 1.0 / m3[i]);
        // The implicit solve's constants, as the standalone observer has them.
        let iv = Interval::with_layer(&mu3.component_div(&m3), o, dt, width);
        let kappa = lane(&|i| mu3[i] - m3[i] * gains.k2[i]);
        let (inv_g, h, inv_h, inv_a) = (
            lanes(&iv.inv_g),
            lanes(&iv.h),
            lanes(&iv.inv_h),
            lanes(&iv.inv_big_a),
        );
        let alpha = lane(&|i| dt * inv_g[i]);
        let beta = lane(&|i| dt * dt * b[i] * inv_g[i]);
        let ce = lane(&|i| dt * o.c2[i] * inv_g[i]);
        let cs = lane(&|i| dt * o.c3[i] * inv_g[i]);
        let a3 = mu3.component_div(&m3);
        // Without a layer exactly M C3 (bit for bit the implicit form's constants).
        let mc3 = lane(&|i| {
            if width[i] > 0.0 {
                m3[i] * (o.c3[i] + (o.c2[i] + a3[i] * o.c1[i]) * width[i])
            } else {
                m3[i] * o.c3[i]
            }
        });
        let rejected = if rejection { mc3 } else { [0.0; LANES] };
        let mc3r = lane(&|i| {
            if width[i] > 0.0 {
                rejected[i] - kappa[i] * o.c1[i] * width[i]
            } else {
                rejected[i]
            }
        });
        let b0 = lane(&|i| q[i].b0);
        Ok(Self {
            dt,
            c1: lanes(&o.c1),
            c2: lanes(&o.c2),
            c3: lanes(&o.c3),
            b,
            mu,
            alpha,
            beta,
            inv_g,
            bx: lane(&|i| dt * b[i] * inv_g[i]),
            ce,
            cs,
            h,
            inv_h,
            inv_a,
            band: lanes(&iv.band),
            inv_band: lanes(&iv.inv_band),
            a_delta: lanes(&iv.a_delta),
            b0,
            b1: lane(&|i| q[i].b1),
            b2: lane(&|i| q[i].b2),
            a1: lane(&|i| q[i].a1),
            a2: lane(&|i| q[i].a2),
            kappa,
            m,
            mk1: lane(&|i| m3[i] * gains.k1[i]),
            mk2: lane(&|i| m3[i] * gains.k2[i]),
            mc3,
            vgain: lane(&|i| o.c1[i] * width[i]),
            mc3r,
            ak: lane(&|i| alpha[i] + beta[i] * kappa[i]),
            bm: lane(&|i| beta[i] * mc3r[i]),
            pe: lane(&|i| (-1.0 + (alpha[i] + beta[i] * kappa[i]) * ce[i]) * inv_a[i]),
            ps: lane(&|i| (alpha[i] + beta[i] * kappa[i]) * cs[i] - beta[i] * mc3r[i] * b0[i]),
        })
    }

    /// The filter coefficients of axis `i`.
    pub(super) fn biquad(&self, i: usize) -> Biquad {
        Biquad {
            b0: self.b0[i],
            b1: self.b1[i],
            b2: self.b2[i],
            a1: self.a1[i],
            a2: self.a2[i],
        }
    }

    /// The change of the law's output when its pose moves by `dq` (m, m, rad) and its velocity
    /// estimate by `dv` (m/s, m/s, rad/s): `kappa dv - M K1 dq` (section 6.1).
    #[inline]
    pub(super) fn law_shift(&self, dq: &Lanes, dv: &Lanes) -> Lanes {
        let mut t = [0.0; LANES];
        for (i, t) in t.iter_mut().enumerate() {
            *t = self.kappa[i] * dv[i] - self.mk1[i] * dq[i];
        }
        t
    }

    /// The implicit observer's prediction of the next measurement, `x1 + alpha x2 + beta tau`.
    #[inline]
    pub(super) fn prediction(&self, st: &State) -> Lanes {
        let mut p = [0.0; LANES];
        for (i, p) in p.iter_mut().enumerate() {
            *p = st.x1[i] + self.alpha[i] * st.x2[i] + self.beta[i] * st.tau[i];
        }
        p
    }
}

/// The controller's state, per lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct State {
    /// Position estimate xh1 (m, m, rad).
    pub x1: Lanes,
    /// Velocity estimate xh2 (m/s, m/s, rad/s).
    pub x2: Lanes,
    /// Innovation of the last update (m, m, rad).
    pub e: Lanes,
    /// Sign term of the last update (the filter input).
    pub s: Lanes,
    /// Filter state (transposed direct form II).
    pub z1: Lanes,
    pub z2: Lanes,
    /// Force applied over the current period (N, N, N m).
    pub tau: Lanes,
    /// Filter output of the last step (the disturbance estimate is `M C3 yf`).
    pub yf: Lanes,
    /// Implicit observer: prediction of the next measurement over the nominal period.
    pub pred: Lanes,
}

/// The inputs of one period: measured pose and reference position, velocity, acceleration.
/// The kernel reads them into lanes itself, so that the loads happen in the (possibly AVX)
/// kernel function.
pub(super) struct Inputs<'a> {
    pub y: &'a Vector3<f64>,
    pub p: &'a Vector3<f64>,
    pub v: &'a Vector3<f64>,
    pub a: &'a Vector3<f64>,
}

/// Four lanes as a value with element-wise arithmetic. Every operation is written out for the
/// four lanes, and choices are bit masks, not branches, so that the compiler emits the same
/// straight-line (vectorized) code whatever it inlines the kernel into: a branch on the sign of
/// the innovation would be mispredicted about every other step in a sliding regime.
#[derive(Clone, Copy)]
struct V(Lanes);

/// Per-lane masks, all ones or all zeros.
#[derive(Clone, Copy)]
struct Mask([u64; LANES]);

macro_rules! lanewise {
    ($trait:ident, $f:ident, $op:tt) => {
        impl std::ops::$trait for V {
            type Output = V;
            #[inline(always)]
            fn $f(self, o: V) -> V {
                let (a, b) = (self.0, o.0);
                V([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

impl V {
    const ZERO: V = V([0.0; LANES]);
    const ONE: V = V([1.0; LANES]);

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> V {
        let a = self.0;
        V([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }
    #[inline(always)]
    fn bits(self) -> [u64; LANES] {
        let a = self.0;
        [
            a[0].to_bits(),
            a[1].to_bits(),
            a[2].to_bits(),
            a[3].to_bits(),
        ]
    }
    #[inline(always)]
    fn from_bits(b: [u64; LANES]) -> V {
        V([
            f64::from_bits(b[0]),
            f64::from_bits(b[1]),
            f64::from_bits(b[2]),
            f64::from_bits(b[3]),
        ])
    }
    /// `|x|`: the sign bit cleared.
    #[inline(always)]
    fn abs(self) -> V {
        V::from_bits(self.bits().map(|b| b & !SIGN))
    }
    /// `self`'s magnitudes with the signs of `o` (`copysign`).
    #[inline(always)]
    fn with_sign_of(self, o: V) -> V {
        let (a, b) = (self.bits(), o.bits());
        V::from_bits([
            (a[0] & !SIGN) | (b[0] & SIGN),
            (a[1] & !SIGN) | (b[1] & SIGN),
            (a[2] & !SIGN) | (b[2] & SIGN),
            (a[3] & !SIGN) | (b[3] & SIGN),
        ])
    }
    /// Lanes where `self > o` (false for NaN).
    #[inline(always)]
    fn gt(self, o: V) -> Mask {
        let (a, b) = (self.0, o.0);
        let m = |x: f64, y: f64| u64::from(x > y).wrapping_neg();
        Mask([m(a[0], b[0]), m(a[1], b[1]), m(a[2], b[2]), m(a[3], b[3])])
    }
}

const SIGN: u64 = 1 << 63;

impl Mask {
    /// `a` where the mask is set, `b` elsewhere.
    #[inline(always)]
    fn select(self, a: V, b: V) -> V {
        let (a, b, m) = (a.bits(), b.bits(), self.0);
        V::from_bits([
            (a[0] & m[0]) | (b[0] & !m[0]),
            (a[1] & m[1]) | (b[1] & !m[1]),
            (a[2] & m[2]) | (b[2] & !m[2]),
            (a[3] & m[3]) | (b[3] & !m[3]),
        ])
    }
}

/// [`flush`] on four lanes, as a mask.
#[inline(always)]
fn flush4(x: V) -> V {
    V([f64::MIN_POSITIVE; LANES]).gt(x.abs()).select(V::ZERO, x)
}

/// Filter (section 5) on the sign term, then the law (section 6) on the new velocity estimate,
/// both already in `st`. Returns `(F, z1)` (the law's reference part and the filter state before
/// the step) for the prediction.
#[inline(always)]
fn filter_and_law(c: &Coeffs, st: &mut State, inp: &Inputs) -> (V, V) {
    let (y, p, v, a) = (
        V(lanes(inp.y)),
        V(lanes(inp.p)),
        V(lanes(inp.v)),
        V(lanes(inp.a)),
    );
    let s = V(st.s);
    let z1 = V(st.z1);
    let yf = V(c.b0) * s + z1;
    st.z1 = flush4(V(c.b1) * s - V(c.a1) * yf + V(st.z2)).0;
    st.z2 = flush4(V(c.b2) * s - V(c.a2) * yf).0;
    let f = V(c.m) * a + V(c.mk2) * v - V(c.mk1) * (y - p);
    st.tau = (V(c.kappa) * V(st.x2) + f - V(c.mc3r) * yf).0;
    st.yf = yf.0;
    (f, z1)
}

/// One implicit period (section 4.1): the set-valued sign solved in closed form, then the
/// filter and the law; `st.pred` must hold the prediction for this interval. With `LAYER`, the
/// boundary form (section 4.2): inside the band the saturation is linear, `e = delta s`.
#[inline(always)]
fn implicit_body<const LAYER: bool>(c: &Coeffs, st: &mut State, inp: &Inputs) {
    let y = V(lanes(inp.y));
    let w = y - V(st.pred);
    // |w| <= band (h without a layer): inside, s = w / band and e = 0 (sliding) or delta s
    // (layer); outside, s = sign(w).
    let outside = w.abs().gt(V(c.band));
    // sign(w) and h sign(w) as sign copies (exact, and shorter than a multiply).
    let s = outside.select(V::ONE.with_sign_of(w), w * V(c.inv_band));
    let inside = if LAYER { V(c.a_delta) * s } else { V::ZERO };
    let ee = outside.select(w - V(c.h).with_sign_of(w), inside);
    let e = ee * V(c.inv_a);
    let xb = V(c.inv_g) * V(st.x2) + V(c.bx) * V(st.tau);
    st.x2 = (xb + V(c.ce) * e + V(c.cs) * s).0;
    st.x1 = (y - e).0;
    st.e = e.0;
    st.s = s.0;
    let (f, z1) = filter_and_law(c, st, inp);
    // The terms known before this step's (e, s) first, so that they add last.
    let known = y + V(c.ak) * xb + V(c.beta) * f - V(c.bm) * z1;
    st.pred = (known + (V(c.pe) * ee + V(c.ps) * s)).0;
}

/// One explicit period (section 4.1, forward Euler, `sign(0) = 0`), then the filter and law.
#[inline(always)]
fn explicit_body(c: &Coeffs, st: &mut State, inp: &Inputs) {
    let y = V(lanes(inp.y));
    let dt = V([c.dt; LANES]);
    let (x1, x2, e, s) = (V(st.x1), V(st.x2), V(st.e), V(st.s));
    let x1n = x1 + dt * (x2 + V(c.c1) * e);
    let drift = V(c.b) * (V(c.mu).map(|m| -m) * x2 + V(st.tau));
    let x2n = x2 + dt * (drift + V(c.c2) * e + V(c.c3) * s);
    let en = y - x1n;
    st.x1 = x1n.0;
    st.x2 = x2n.0;
    st.e = en.0;
    st.s = (en.gt(V::ZERO).select(V::ONE, V::ZERO) - V::ZERO.gt(en).select(V::ONE, V::ZERO)).0;
    filter_and_law(c, st, inp);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn implicit_avx(c: &Coeffs, st: &mut State, inp: &Inputs) {
    implicit_body::<false>(c, st, inp);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn boundary_avx(c: &Coeffs, st: &mut State, inp: &Inputs) {
    implicit_body::<true>(c, st, inp);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn explicit_avx(c: &Coeffs, st: &mut State, inp: &Inputs) {
    explicit_body(c, st, inp);
}

/// Whether this CPU runs the AVX copy of the kernel.
pub(super) fn simd_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// One period of the kernel. `simd` must come from [`simd_available`].
#[inline(always)]
pub(super) fn step(kind: ObserverKind, simd: bool, c: &Coeffs, st: &mut State, inp: &Inputs) {
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: `simd` is true only when the CPU reports AVX (`simd_available`), the one
        // requirement of these functions; they are otherwise ordinary safe code.
        unsafe {
            match kind {
                ObserverKind::Implicit => implicit_avx(c, st, inp),
                ObserverKind::Explicit => explicit_avx(c, st, inp),
                ObserverKind::Boundary => boundary_avx(c, st, inp),
            }
        }
        return;
    }
    let _ = simd;
    match kind {
        ObserverKind::Implicit => implicit_portable(c, st, inp),
        ObserverKind::Explicit => explicit_portable(c, st, inp),
        ObserverKind::Boundary => boundary_portable(c, st, inp),
    }
}

/// The portable copies, kept out of line like the AVX ones so that every caller runs the same
/// code whatever it is inlined into.
#[inline(never)]
fn implicit_portable(c: &Coeffs, st: &mut State, inp: &Inputs) {
    implicit_body::<false>(c, st, inp);
}

#[inline(never)]
fn boundary_portable(c: &Coeffs, st: &mut State, inp: &Inputs) {
    implicit_body::<true>(c, st, inp);
}

#[inline(never)]
fn explicit_portable(c: &Coeffs, st: &mut State, inp: &Inputs) {
    explicit_body(c, st, inp);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Butterworth3, Controller, ControllerOptions, Observer, ObserverKind, Rng, Robot};

    fn noise(rng: &mut Rng, scale: f64) -> Vector3<f64> {
        Vector3::from_fn(|_, _| scale * (rng.uniform() - 0.5))
    }

    /// The declared noise of the boundary form in these tests (m, m, rad): its layer
    /// (3 sigma) is wider than the sliding band C3 dt² (2.5e-6 m), so both branches occur.
    const NOISE: Vector3<f64> = Vector3::new(2e-6, 1e-6, 5e-6);

    fn options(kind: ObserverKind, rejection: bool) -> ControllerOptions {
        let noise = if kind == ObserverKind::Boundary {
            NOISE
        } else {
            Vector3::new(0.0, 0.0, 0.0)
        };
        ControllerOptions {
            observer: kind,
            rejection,
            noise,
            ..Default::default()
        }
    }

    fn controllers(kind: ObserverKind, rejection: bool) -> Controller {
        let opts = options(kind, rejection);
        Controller::new(Robot::paper(), Gains::paper(), opts).unwrap()
    }

    /// The AVX and the portable copies perform the same operations: bit-identical outputs,
    /// with timestamps (other intervals) and shaping in the mix.
    #[test]
    fn simd_and_portable_copies_agree_bit_for_bit() {
        for kind in [
            ObserverKind::Implicit,
            ObserverKind::Explicit,
            ObserverKind::Boundary,
        ] {
            let mut a = controllers(kind, true);
            let mut b = a;
            a.set_portable(false);
            b.set_portable(true);
            let mut rng = Rng::new(7);
            let (mut t, z) = (0.0, Vector3::zeros());
            for k in 0..20_000 {
                if k == 10_000 {
                    a.set_shaping([50.0; 3], [4000.0; 3]).unwrap();
                    b.set_shaping([50.0; 3], [4000.0; 3]).unwrap();
                }
                let y = Vector3::new(0.1, -0.1, 0.02) * (k as f64 * 1e-4).min(1.0)
                    + noise(&mut rng, 1e-4);
                let p = noise(&mut rng, 1.0);
                let (ta, tb) = if k % 3 == 0 {
                    t += 1e-3 * (1.0 + 0.3 * (rng.uniform() - 0.5));
                    (
                        a.step_at(&y, &p, &z, &z, Some(t)).unwrap(),
                        b.step_at(&y, &p, &z, &z, Some(t)).unwrap(),
                    )
                } else {
                    (a.step(&y, &p, &z, &z), b.step(&y, &p, &z, &z))
                };
                let bits = |v: Vector3<f64>| v.map(f64::to_bits);
                assert_eq!(bits(ta), bits(tb), "{kind:?} step {k}");
            }
            assert_eq!(a.state, b.state);
        }
    }

    /// The folded kernel against the unfolded components: the standalone observer, the
    /// standalone filter and the law of eq. 17 written out, over a noisy run in both forms.
    #[test]
    fn folded_kernel_matches_the_unfolded_components() {
        let robot = Robot::paper();
        let g = Gains::from_bandwidth([5.0, 4.0, 3.0], [1.0, 0.7, 0.5]).unwrap();
        let (m, mu, dt) = (robot.inertia(), robot.friction(), 1e-3);
        for kind in [
            ObserverKind::Implicit,
            ObserverKind::Explicit,
            ObserverKind::Boundary,
        ] {
            for rejection in [true, false] {
                let opts = ControllerOptions {
                    dt,
                    ..options(kind, rejection)
                };
                let mut c = Controller::new(robot, g, opts).unwrap();
                let mut obs = Observer::new(&robot, g.observer, dt, kind).unwrap();
                if kind == ObserverKind::Boundary {
                    obs = obs.with_boundary_width((3.0 * NOISE).into()).unwrap();
                }
                let mut filt = Butterworth3::new(g.cutoff.into(), dt).unwrap();
                let mut tau = Vector3::zeros();
                let mut rng = Rng::new(11);
                let mut worst: f64 = 0.0;
                for k in 0..5000 {
                    // A ramp with noise: the implicit observer both slides and leaves the band.
                    let y = Vector3::new(-2e-5, 2e-5, 1e-5) * k as f64 + noise(&mut rng, 2e-6);
                    let (p, v, a) = (
                        noise(&mut rng, 0.2),
                        noise(&mut rng, 0.1),
                        noise(&mut rng, 0.1),
                    );
                    let s = obs.update(&y, &tau);
                    let z = filt.step(&s);
                    // Section 4.2: with a layer of width delta, the velocity estimate
                    // x2 + C1 delta LPF(s) and the disturbance M (C3 + (C2 + a C1) delta) LPF(s).
                    let delta = obs.boundary_width();
                    let o = &g.observer;
                    let x2 = obs.x2() + o.c1.component_mul(&delta).component_mul(&z);
                    let k = o.c3
                        + (o.c2 + mu.component_div(&m).component_mul(&o.c1)).component_mul(&delta);
                    let law = a - g.k1.component_mul(&(y - p)) - g.k2.component_mul(&(x2 - v));
                    tau = mu.component_mul(&x2) + m.component_mul(&law);
                    if rejection {
                        tau -= m.component_mul(&k).component_mul(&z);
                    }
                    let got = c.step(&y, &p, &v, &a);
                    let scale = 1.0 + tau.amax();
                    worst = worst.max((got - tau).amax() / scale);
                    tau = got; // both go on from the same force
                }
                assert!(worst < 1e-9, "{kind:?} rejection {rejection}: {worst:e}");
            }
        }
    }

    /// Without input the filter decays; it must end at exact zeros, never in subnormals.
    #[test]
    fn decayed_state_is_flushed_not_subnormal() {
        let mut c = controllers(ObserverKind::Implicit, true);
        let z = Vector3::zeros();
        c.step(&Vector3::new(1e-3, -1e-3, 1e-4), &z, &z, &z);
        for _ in 0..200_000 {
            c.step(&z, &z, &z, &z);
        }
        let st = c.state;
        for v in [
            st.x1, st.x2, st.e, st.s, st.z1, st.z2, st.tau, st.yf, st.pred,
        ] {
            for x in v {
                assert!(
                    x == 0.0 || x.abs() >= f64::MIN_POSITIVE,
                    "subnormal {x:e} in {st:?}"
                );
            }
        }
        let mut f = Butterworth3::new([17.5, 25.0, 20.0], 1e-3).unwrap();
        f.step(&Vector3::repeat(1.0));
        for _ in 0..200_000 {
            f.step(&Vector3::zeros());
        }
        assert_eq!(f.state(), (Vector3::zeros(), Vector3::zeros()));
    }

    /// The prediction carried from step to step equals the one computed from the state.
    #[test]
    fn carried_prediction_matches_the_state() {
        let mut c = controllers(ObserverKind::Implicit, true);
        let mut rng = Rng::new(3);
        let z = Vector3::zeros();
        for _ in 0..2000 {
            c.step(&noise(&mut rng, 1e-3), &noise(&mut rng, 0.5), &z, &z);
            let fresh = c.coeffs.prediction(&c.state);
            for (i, f) in fresh.iter().enumerate().take(3) {
                let tol = 1e-15 * (1.0 + f.abs() + c.state.x1[i].abs());
                assert!((c.state.pred[i] - f).abs() <= tol);
            }
        }
    }
}
