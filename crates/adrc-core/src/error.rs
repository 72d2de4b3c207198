//! The one error type of the core.
//!
//! Every fallible constructor returns [`AdrcError`]; once an object is built, its per-step methods
//! cannot fail on valid state. The binding crate maps each variant to a Python exception.

use thiserror::Error;

/// Errors raised while validating parameters and inputs.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AdrcError {
    /// A value is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite { name: &'static str, value: f64 },
    /// A value must be strictly positive.
    #[error("{name} must be > 0, got {value}")]
    NonPositive { name: &'static str, value: f64 },
    /// A value must be non-negative.
    #[error("{name} must be >= 0, got {value}")]
    Negative { name: &'static str, value: f64 },
    /// A value is outside an allowed range.
    #[error("{name} must be {expected}, got {value}")]
    OutOfRange {
        name: &'static str,
        expected: String,
        value: f64,
    },
    /// An array has the wrong length or shape.
    #[error("{name} must have {expected}, got {got}")]
    Shape {
        name: &'static str,
        expected: String,
        got: String,
    },
    /// A buffer the call needs does not fit in memory.
    #[error("{name} needs {bytes:.3e} bytes, more than can be allocated")]
    OutOfMemory { name: &'static str, bytes: f64 },
    /// An option name is not one of the known ones.
    #[error("{name} must be one of {expected}, got {got:?}")]
    UnknownOption {
        name: &'static str,
        expected: &'static str,
        got: String,
    },
    /// Gains whose discrete closed loop is unstable at the control period (docs/model.md,
    /// section 10).
    #[error(
        "gains are unstable at dt = {dt} s: the closed loop's spectral radius on {axis} is \
         {radius:.4} > 1 (docs/model.md section 10); {hint}"
    )]
    Unstable {
        axis: &'static str,
        dt: f64,
        radius: f64,
        hint: String,
    },
}

/// Result alias of the core.
pub type Result<T> = std::result::Result<T, AdrcError>;

/// `value` must be finite.
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(AdrcError::NonFinite { name, value })
    }
}

/// `value` must be finite, > 0 and at most [`MAX_PARAMETER`].
pub fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        parameter(name, value)
    } else {
        Err(AdrcError::NonPositive { name, value })
    }
}

/// `value` must be finite, >= 0 and at most [`MAX_PARAMETER`].
pub fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 {
        parameter(name, value)
    } else {
        Err(AdrcError::Negative { name, value })
    }
}

/// The one magnitude bound of every physical parameter (mass, length, resistance, gain,
/// noise, ...): products of a few of them stay far from overflow, so nothing computed from
/// accepted parameters becomes infinite.
pub const MAX_PARAMETER: f64 = 1e12;

fn parameter(name: &'static str, value: f64) -> Result<f64> {
    if value.abs() <= MAX_PARAMETER {
        Ok(value)
    } else {
        Err(AdrcError::OutOfRange {
            name,
            expected: format!("<= {MAX_PARAMETER:e} in magnitude"),
            value,
        })
    }
}

/// `value` must be finite and in `[lo, hi]` (`unit` for the message).
pub fn within(name: &'static str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    finite(name, value)?;
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(AdrcError::OutOfRange {
            name,
            expected: format!("in [{lo:e}, {hi:e}] {unit}"),
            value,
        })
    }
}

/// Largest magnitude of a gain (C1, C2, C3, K1, K2) and of a force (N).
pub const MAX_GAIN: f64 = 1e12;
/// Largest magnitude of a pose, velocity or acceleration the controller accepts (m, rad, s).
pub const MAX_SIGNAL: f64 = 1e9;
/// Control periods accepted (s).
pub const DT_RANGE: (f64, f64) = (1e-7, 10.0);

/// A control or sample period: finite, in [`DT_RANGE`].
pub fn period(name: &'static str, dt: f64) -> Result<f64> {
    positive(name, dt)?;
    within(name, dt, DT_RANGE.0, DT_RANGE.1, "s")
}

/// `N` values, each finite and within `max` in magnitude (`unit` for the message).
///
/// # Errors
/// [`AdrcError::NonFinite`] or [`AdrcError::OutOfRange`] naming the argument.
pub fn bounded<const N: usize>(
    name: &'static str,
    v: &[f64; N],
    max: f64,
    unit: &str,
) -> Result<nalgebra::SVector<f64, N>> {
    for &x in v {
        within(name, x, -max, max, unit)?;
    }
    Ok((*v).into())
}

/// One signal (a voltage, a wheel rate, a heading): within [`MAX_SIGNAL`].
///
/// # Errors
/// As [`within`].
pub fn signal(name: &'static str, x: f64) -> Result<f64> {
    within(name, x, -MAX_SIGNAL, MAX_SIGNAL, "")
}

/// A pose, velocity or acceleration (m, rad, s): within [`MAX_SIGNAL`] per axis.
///
/// # Errors
/// As [`bounded`].
pub fn signal3(name: &'static str, v: &[f64; 3]) -> Result<nalgebra::Vector3<f64>> {
    bounded(name, v, MAX_SIGNAL, "(m, rad, s)")
}

/// A generalized force (N, N, N m): within [`MAX_GAIN`] per axis.
///
/// # Errors
/// As [`bounded`].
pub fn force3(name: &'static str, v: &[f64; 3]) -> Result<nalgebra::Vector3<f64>> {
    bounded(name, v, MAX_GAIN, "(N, N, N m)")
}

/// Four wheel rates (rad/s): within [`MAX_SIGNAL`] each.
///
/// # Errors
/// As [`bounded`].
pub fn signal4(name: &'static str, v: &[f64; 4]) -> Result<nalgebra::Vector4<f64>> {
    bounded(name, v, MAX_SIGNAL, "(rad/s)")
}

/// Four wheel torques (N m): within [`MAX_GAIN`] each.
///
/// # Errors
/// As [`bounded`].
pub fn force4(name: &'static str, v: &[f64; 4]) -> Result<nalgebra::Vector4<f64>> {
    bounded(name, v, MAX_GAIN, "(N m)")
}

/// Applies `check` to each component of a 3-vector.
pub fn each3(
    name: &'static str,
    v: [f64; 3],
    check: fn(&'static str, f64) -> Result<f64>,
) -> Result<[f64; 3]> {
    for x in v {
        check(name, x)?;
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_argument() {
        let e = positive("mass", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "mass must be > 0, got -1");
        assert!(matches!(
            finite("dt", f64::NAN),
            Err(AdrcError::NonFinite { name: "dt", .. })
        ));
        assert!(non_negative("c3", 0.0).is_ok());
        assert!(each3("friction", [1.0, -2.0, 0.0], non_negative).is_err());
    }
}
