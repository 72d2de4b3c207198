//! The external disturbance delta(t) of eq. 8 (N, N, N m).

use nalgebra::Vector3;

use crate::error::{finite, within, AdrcError, Result, MAX_GAIN};

/// External disturbance delta(t) (N, N, N m).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Disturbance {
    /// No disturbance.
    #[default]
    None,
    /// A constant force.
    Constant(Vector3<f64>),
    /// Zero before `time` (s), `value` from `time` on.
    Step { time: f64, value: Vector3<f64> },
    /// `amplitude * sin(omega t + phase)` per axis; omega in rad/s, phase in rad.
    Sine {
        amplitude: Vector3<f64>,
        omega: Vector3<f64>,
        phase: Vector3<f64>,
    },
    /// Row k held over control period k; the last row held after the end.
    Samples(Vec<Vector3<f64>>),
}

fn finite3(name: &'static str, v: &Vector3<f64>) -> Result<()> {
    for x in v.iter() {
        within(name, *x, -MAX_GAIN, MAX_GAIN, "")?;
    }
    Ok(())
}

impl Disturbance {
    /// Checks that every parameter is finite and that `samples` is not empty.
    ///
    /// # Errors
    /// [`AdrcError`] naming the parameter.
    pub fn validate(&self) -> Result<()> {
        match self {
            Self::None => Ok(()),
            Self::Constant(v) => finite3("value", v),
            Self::Step { time, value } => {
                finite("time", *time)?;
                finite3("value", value)
            }
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => {
                finite3("amplitude", amplitude)?;
                finite3("omega", omega)?;
                finite3("phase", phase)
            }
            Self::Samples(rows) => {
                if rows.is_empty() {
                    return Err(AdrcError::Shape {
                        name: "samples",
                        expected: "at least one row of 3".into(),
                        got: "0 rows".into(),
                    });
                }
                rows.iter().try_for_each(|r| finite3("samples", r))
            }
        }
    }

    /// Samples from flat row-major `N x 3` values (N >= 1), each within [`MAX_GAIN`].
    ///
    /// # Errors
    /// No rows, a length that is not a multiple of 3, a value out of range, or more rows than
    /// fit in memory.
    pub fn samples(flat: &[f64]) -> Result<Self> {
        if flat.is_empty() || flat.len() % 3 != 0 {
            return Err(AdrcError::Shape {
                name: "samples",
                expected: "shape (N, 3) with N >= 1".into(),
                got: format!("{} values", flat.len()),
            });
        }
        let mut rows = Vec::new();
        rows.try_reserve_exact(flat.len() / 3)
            .map_err(|_| AdrcError::OutOfMemory {
                name: "samples",
                bytes: flat.len() as f64 * 8.0,
            })?;
        rows.extend(flat.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])));
        let d = Self::Samples(rows);
        d.validate()?;
        Ok(d)
    }

    /// The kind's name: none, constant, step, sine or samples.
    pub fn name(&self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Constant(_) => "constant",
            Self::Step { .. } => "step",
            Self::Sine { .. } => "sine",
            Self::Samples(_) => "samples",
        }
    }

    /// delta at time `t` (s) inside control period `k`.
    #[inline]
    pub fn at(&self, k: usize, t: f64) -> Vector3<f64> {
        match self {
            Self::None => Vector3::zeros(),
            Self::Constant(v) => *v,
            Self::Step { time, value } => {
                if t >= *time {
                    *value
                } else {
                    Vector3::zeros()
                }
            }
            Self::Sine {
                amplitude,
                omega,
                phase,
            } => Vector3::from_fn(|i, _| amplitude[i] * (omega[i] * t + phase[i]).sin()),
            Self::Samples(rows) => rows[k.min(rows.len() - 1)],
        }
    }

    /// The disturbance over period `k` when it does not change within the period (none,
    /// constant, samples); `None` when it may (step, sine).
    #[inline]
    pub fn held_over_period(&self, k: usize) -> Option<Vector3<f64>> {
        match self {
            Self::None => Some(Vector3::zeros()),
            Self::Constant(v) => Some(*v),
            Self::Samples(rows) => Some(rows[k.min(rows.len() - 1)]),
            Self::Step { .. } | Self::Sine { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disturbance_kinds() {
        let s = Disturbance::Step {
            time: 0.5,
            value: Vector3::new(1.0, 2.0, 3.0),
        };
        assert_eq!(s.at(0, 0.49), Vector3::zeros());
        assert_eq!(s.at(0, 0.5), Vector3::new(1.0, 2.0, 3.0));
        let rows = Disturbance::Samples(vec![Vector3::repeat(1.0), Vector3::repeat(2.0)]);
        assert_eq!(rows.at(5, 0.0), Vector3::repeat(2.0));
        assert!(Disturbance::Samples(vec![]).validate().is_err());
        assert!(Disturbance::Constant(Vector3::new(f64::NAN, 0.0, 0.0))
            .validate()
            .is_err());
    }
}
