//! Small numeric helpers shared by the controller and the plants.

/// `sign(x)` with `sign(0) = 0`.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `x`, or 0 when `x` is subnormal: a filter left without input decays geometrically into
/// subnormal numbers, on which arithmetic is one to two orders of magnitude slower.
/// A bit mask, not arithmetic, so that no operation ever takes the subnormal as an operand.
#[inline(always)]
pub fn flush(x: f64) -> f64 {
    let keep = u64::from(x.abs() >= f64::MIN_POSITIVE || x.is_nan()).wrapping_neg();
    f64::from_bits(x.to_bits() & keep)
}

/// `tanh(x)` through one `exp` (about twice as fast as the library's `tanh`; absolute error
/// below 3e-16): the regularized sign of the friction laws, evaluated some 300 times per control
/// period.
#[inline]
pub fn smooth_sign(x: f64) -> f64 {
    let a = x.abs();
    if a > 19.1 {
        // tanh(19.1) rounds to 1.
        return 1f64.copysign(x);
    }
    let e = (2.0 * a).exp();
    (1.0 - 2.0 / (e + 1.0)).copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_sign_is_tanh() {
        for i in -4000..=4000 {
            let x = f64::from(i) * 0.01;
            assert!((smooth_sign(x) - x.tanh()).abs() < 3e-16, "{x}");
        }
        assert_eq!(smooth_sign(0.0), 0.0);
        assert_eq!(smooth_sign(-1e300), -1.0);
    }

    #[test]
    fn sign_and_flush() {
        assert_eq!((sign(2.0), sign(-0.5), sign(0.0)), (1.0, -1.0, 0.0));
        assert_eq!(flush(1e-310), 0.0);
        assert_eq!(flush(-2.5e-308), -2.5e-308);
        assert!(flush(f64::NAN).is_nan());
    }
}
