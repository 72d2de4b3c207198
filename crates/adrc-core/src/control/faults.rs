//! What the controller does when its inputs go wrong in a running loop (see
//! `docs/reliability.md`): the fault policy and the status flags it reports.

use crate::error::{finite, period, positive, AdrcError, Result};

/// Status flags of the last step (bit set). 0: a normal step.
pub mod status {
    /// The measurement had a NaN or infinite component: the observer and filter were left
    /// untouched and the last output was held.
    pub const MEASUREMENT_INVALID: u32 = 1;
    /// The measurement was further from the observer's prediction than the innovation gate:
    /// treated like an invalid one (held).
    pub const INNOVATION_GATED: u32 = 2;
    /// The sample interval (from timestamps, or accumulated over held steps) was outside
    /// `[dt_min, dt_max]` and was clamped.
    pub const DT_CLAMPED: u32 = 4;
    /// This step followed at least one held step: the estimate is recovering.
    pub const RECOVERING: u32 = 8;
    /// The state became non-finite (gains outside the discrete stability region, a state far
    /// beyond what the inputs allow): the last finite output is held on every later step until
    /// a reset (`reset`, or `rebase`, which then resets fully at the given pose). Sticky.
    pub const DIVERGED: u32 = 16;
}

/// The fault policy of a controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultPolicy {
    /// Raise instead of holding: an invalid or gated measurement is an error.
    pub strict: bool,
    /// Smallest sample interval used (s); shorter ones are clamped and flagged.
    pub dt_min: f64,
    /// Largest sample interval used (s); longer ones are clamped and flagged.
    pub dt_max: f64,
    /// Largest accepted `|y - prediction|` per axis (m, m, rad); `inf` turns the gate off.
    pub innovation_gate: f64,
}

impl FaultPolicy {
    /// The default for a nominal period `dt`: hold and flag, intervals in `[dt/2, 2 dt]`, no
    /// innovation gate.
    pub fn for_period(dt: f64) -> Self {
        Self {
            strict: false,
            dt_min: 0.5 * dt,
            dt_max: 2.0 * dt,
            innovation_gate: f64::INFINITY,
        }
    }

    /// Validated against the nominal period and the filter cut-offs: `0 < dt_min <= dt <=
    /// dt_max`, every cut-off below Nyquist at `dt_max`, gate `> 0` (may be infinite).
    ///
    /// # Errors
    /// [`AdrcError`] naming the field.
    pub fn validate(&self, dt: f64, max_cutoff: f64) -> Result<()> {
        period("dt", dt)?;
        positive("max_cutoff", max_cutoff)?;
        positive("dt_min", self.dt_min)?;
        positive("dt_max", self.dt_max)?;
        if self.dt_min > dt {
            return Err(AdrcError::OutOfRange {
                name: "dt_min",
                expected: format!("<= dt = {dt}"),
                value: self.dt_min,
            });
        }
        if self.dt_max < dt {
            return Err(AdrcError::OutOfRange {
                name: "dt_max",
                expected: format!(">= dt = {dt}"),
                value: self.dt_max,
            });
        }
        let limit = std::f64::consts::PI / max_cutoff;
        if self.dt_max >= limit {
            return Err(AdrcError::OutOfRange {
                name: "dt_max",
                expected: format!(
                    "< pi / max(cutoff) = {limit} s, the Nyquist limit of the {max_cutoff} rad/s \
                     cut-off (dt_max, the longest sample interval accepted, is 2 dt unless set): \
                     lower the cut-offs (e.g. Gains.tune(robot, dt)) or shorten dt"
                ),
                value: self.dt_max,
            });
        }
        if self.innovation_gate.is_nan() || self.innovation_gate <= 0.0 {
            return Err(AdrcError::NonPositive {
                name: "innovation_gate",
                value: self.innovation_gate,
            });
        }
        Ok(())
    }
}

/// Checks a timestamp interval: finite and > 0.
pub(crate) fn interval(t: f64, t_last: f64) -> Result<f64> {
    finite("t", t)?;
    let d = t - t_last;
    if d > 0.0 {
        Ok(d)
    } else {
        Err(AdrcError::OutOfRange {
            name: "t",
            expected: format!("> the previous timestamp {t_last} s"),
            value: t,
        })
    }
}
