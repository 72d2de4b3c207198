//! Sensors of the wheeled plant: quantizing wheel encoders (with the speed estimate the motor
//! driver uses), an external pose tracker, an IMU yaw with bias, odometry, and a measurement
//! delay of whole control periods. All noise comes from a seeded [`Rng`]. See `docs/plant.md`,
//! section 4.

use std::f64::consts::TAU;
use std::str::FromStr;

use nalgebra::{Vector3, Vector4};

use crate::error::{finite, non_negative, AdrcError, Result};
use crate::model::kinematics::{body_to_world, Kinematics};
use crate::rng::Rng;

/// Where the pose measurement `y` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PoseSource {
    /// External tracker for x, y (Gaussian noise), IMU for theta (noise and bias).
    Tracker,
    /// Dead reckoning from the encoders alone: x, y and theta through the pseudo-inverse J*.
    Odometry,
    /// The paper's sensor set: x, y from the encoders, rotated by the IMU yaw; theta from the IMU.
    /// The default (as in the CLI's and `Config`'s default experiment).
    #[default]
    OdometryImu,
}

impl PoseSource {
    /// The option's name: `"tracker"`, `"odometry"` or `"odometry_imu"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Tracker => "tracker",
            Self::Odometry => "odometry",
            Self::OdometryImu => "odometry_imu",
        }
    }
}

impl FromStr for PoseSource {
    type Err = AdrcError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "tracker" => Ok(Self::Tracker),
            "odometry" => Ok(Self::Odometry),
            "odometry_imu" => Ok(Self::OdometryImu),
            _ => Err(AdrcError::UnknownOption {
                name: "source",
                expected: "'tracker', 'odometry', 'odometry_imu'",
                got: s.to_owned(),
            }),
        }
    }
}

/// Sensor configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensors {
    /// Source of the pose measurement.
    pub source: PoseSource,
    /// Standard deviation of the tracker's x and y noise (m).
    pub tracker_noise: f64,
    /// Standard deviation of the IMU yaw noise (rad).
    pub imu_noise: f64,
    /// Constant IMU yaw bias (rad).
    pub imu_bias: f64,
    /// Encoder counts per wheel revolution (quadrature edges at the gearbox output).
    pub encoder_counts: u32,
    /// Window of the encoder speed estimate, in control periods (>= 1).
    pub speed_window: usize,
    /// Delay of the pose measurement, in whole control periods.
    pub delay: usize,
}

impl Sensors {
    /// Default tracker noise: 0.5 mm (a motion-capture or UWB-plus-filter class tracker).
    pub const DEFAULT_TRACKER_NOISE: f64 = 5e-4;
    /// Default IMU yaw noise: 0.5 mrad (0.03 degree).
    pub const DEFAULT_IMU_NOISE: f64 = 5e-4;
    /// Default IMU yaw bias: 1 mrad (0.06 degree of residual heading offset).
    pub const DEFAULT_IMU_BIAS: f64 = 1e-3;
    /// Default encoder: 48 counts per motor turn (12-pole Hall, 4x decoding) times G = 47.
    pub const DEFAULT_ENCODER_COUNTS: u32 = 48 * 47;
    /// Default speed window: 10 periods (10 ms at 1 kHz).
    pub const DEFAULT_SPEED_WINDOW: usize = 10;
    /// Largest speed window and delay accepted (periods).
    pub const MAX_PERIODS: usize = 100_000;

    /// Noise-free sensors without delay, encoders of 2^30 counts per turn and a one-period speed
    /// window: the reference for comparisons with the ideal plant.
    pub fn ideal() -> Self {
        Self {
            source: PoseSource::Tracker,
            tracker_noise: 0.0,
            imu_noise: 0.0,
            imu_bias: 0.0,
            encoder_counts: 1 << 30,
            speed_window: 1,
            delay: 0,
        }
    }

    /// Checks the configuration: noise levels >= 0, bias finite, `encoder_counts` >= 1,
    /// `speed_window` in 1..=100000, `delay` <= 100000.
    ///
    /// # Errors
    /// [`AdrcError`] naming the field.
    pub fn validate(&self) -> Result<()> {
        non_negative("tracker_noise", self.tracker_noise)?;
        non_negative("imu_noise", self.imu_noise)?;
        finite("imu_bias", self.imu_bias)?;
        if self.encoder_counts == 0 {
            return Err(AdrcError::NonPositive {
                name: "encoder_counts",
                value: 0.0,
            });
        }
        if self.speed_window == 0 || self.speed_window > Self::MAX_PERIODS {
            return Err(AdrcError::OutOfRange {
                name: "speed_window",
                expected: format!("in 1..={}", Self::MAX_PERIODS),
                value: self.speed_window as f64,
            });
        }
        if self.delay > Self::MAX_PERIODS {
            return Err(AdrcError::OutOfRange {
                name: "delay",
                expected: format!("in 0..={}", Self::MAX_PERIODS),
                value: self.delay as f64,
            });
        }
        Ok(())
    }

    /// Quantization step of the encoder angle, `2 pi / encoder_counts` (rad).
    pub fn encoder_step(&self) -> f64 {
        TAU / f64::from(self.encoder_counts)
    }
}

impl Default for Sensors {
    fn default() -> Self {
        Self {
            source: PoseSource::OdometryImu,
            tracker_noise: Self::DEFAULT_TRACKER_NOISE,
            imu_noise: Self::DEFAULT_IMU_NOISE,
            imu_bias: Self::DEFAULT_IMU_BIAS,
            encoder_counts: Self::DEFAULT_ENCODER_COUNTS,
            speed_window: Self::DEFAULT_SPEED_WINDOW,
            delay: 0,
        }
    }
}

/// Run-time state of the sensors: count history, odometry, delay line and noise generator.
/// Buffers are allocated once, in [`SensorState::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct SensorState {
    cfg: Sensors,
    seed: u64,
    rng: Rng,
    step: f64,
    dt: f64,
    /// Ring of the last `speed_window + 1` count samples; `head` is the newest.
    counts: Vec<[i64; 4]>,
    head: usize,
    filled: usize,
    speed: [f64; 4],
    odometry: Vector3<f64>,
    imu: f64,
    /// Ring of the last `delay + 1` pose samples; `dhead` is the newest.
    delayed: Vec<Vector3<f64>>,
    dhead: usize,
}

impl SensorState {
    /// Sensors `cfg` sampled every `dt` (s), noise from `seed`.
    ///
    /// # Errors
    /// An invalid configuration (see [`Sensors::validate`]).
    pub fn new(cfg: Sensors, dt: f64, seed: u64) -> Result<Self> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            seed,
            rng: Rng::new(seed),
            step: cfg.encoder_step(),
            dt,
            counts: vec![[0; 4]; cfg.speed_window + 1],
            head: 0,
            filled: 1,
            speed: [0.0; 4],
            odometry: Vector3::zeros(),
            imu: 0.0,
            delayed: vec![Vector3::zeros(); cfg.delay + 1],
            dhead: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &Sensors {
        &self.cfg
    }

    /// The seed of the noise.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    #[inline]
    fn quantize(&self, phi: &[f64; 4]) -> [i64; 4] {
        // `as` saturates on overflow and maps NaN to 0: no undefined behaviour on any state.
        phi.map(|p| (p / self.step).floor() as i64)
    }

    /// Back to time 0 at the true pose `q` with wheel angles `phi` (rad) turning at `rates`
    /// (rad/s, taken as the initial speed estimate); the noise generator restarts from the seed,
    /// the odometry starts at `q`, the delay line is filled with the first sample.
    pub fn reset(&mut self, q: &Vector3<f64>, phi: &[f64; 4], rates: &[f64; 4]) {
        self.rng = Rng::new(self.seed);
        let c = self.quantize(phi);
        self.counts.fill(c);
        self.head = 0;
        self.filled = 1;
        self.speed = *rates;
        self.odometry = *q;
        let (y, imu) = self.pose_sample(q);
        self.imu = imu;
        let y = match self.cfg.source {
            PoseSource::Tracker => y,
            PoseSource::Odometry => *q,
            PoseSource::OdometryImu => Vector3::new(q[0], q[1], imu),
        };
        self.delayed.fill(y);
        self.dhead = 0;
    }

    /// Tracker + IMU reading of the true pose (three normal draws, always in this order).
    #[inline]
    fn pose_sample(&mut self, q: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let nx = self.rng.normal();
        let ny = self.rng.normal();
        let nz = self.rng.normal();
        let imu = q[2] + self.cfg.imu_bias + self.cfg.imu_noise * nz;
        let y = Vector3::new(
            q[0] + self.cfg.tracker_noise * nx,
            q[1] + self.cfg.tracker_noise * ny,
            imu,
        );
        (y, imu)
    }

    /// Samples every sensor at the end of a control period: true pose `q`, wheel angles `phi`.
    #[inline]
    pub fn sample(&mut self, kin: &Kinematics, q: &Vector3<f64>, phi: &[f64; 4]) {
        let c = self.quantize(phi);
        let prev = self.counts[self.head];
        let len = self.counts.len();
        self.head = (self.head + 1) % len;
        self.counts[self.head] = c;
        self.filled = (self.filled + 1).min(len);
        let oldest = self.counts[(self.head + len + 1 - self.filled) % len];
        let span = (self.filled - 1) as f64 * self.dt;
        for i in 0..4 {
            self.speed[i] = c[i].wrapping_sub(oldest[i]) as f64 * self.step / span;
        }
        // wrapping: never a panic, even on a non-finite state (counts saturate).
        let dphi = Vector4::from_fn(|i, _| c[i].wrapping_sub(prev[i]) as f64 * self.step);
        let d = kin.body_twist(&dphi); // body displacement over the period (m, m, rad)
        let (tracker, imu) = self.pose_sample(q);
        let heading = match self.cfg.source {
            PoseSource::OdometryImu => 0.5 * (self.imu + imu),
            _ => self.odometry[2] + 0.5 * d[2],
        };
        let dw = body_to_world(&d, heading);
        self.odometry[0] += dw[0];
        self.odometry[1] += dw[1];
        self.odometry[2] += d[2];
        self.imu = imu;
        let y = match self.cfg.source {
            PoseSource::Tracker => tracker,
            PoseSource::Odometry => self.odometry,
            PoseSource::OdometryImu => Vector3::new(self.odometry[0], self.odometry[1], imu),
        };
        let dl = self.delayed.len();
        self.dhead = (self.dhead + 1) % dl;
        self.delayed[self.dhead] = y;
    }

    /// The pose measurement of the current period: the sample taken `delay` periods ago (the
    /// first sample while fewer exist) (m, m, rad).
    #[inline]
    pub fn measurement(&self) -> Vector3<f64> {
        // The slot after the newest is the oldest of a full ring of delay + 1 samples.
        self.delayed[(self.dhead + 1) % self.delayed.len()]
    }

    /// Encoder speed estimate per wheel (rad/s): count difference over the window (over the
    /// samples so far, right after a reset: the initial rates).
    #[inline]
    pub fn wheel_speed(&self) -> [f64; 4] {
        self.speed
    }

    /// Latest encoder counts.
    pub fn counts(&self) -> [i64; 4] {
        self.counts[self.head]
    }

    /// Latest encoder angles `counts * 2 pi / encoder_counts` (rad).
    pub fn encoder_angles(&self) -> [f64; 4] {
        self.counts[self.head].map(|c| c as f64 * self.step)
    }

    /// Dead-reckoned pose (m, m, rad) from the encoders (heading from the IMU for
    /// [`PoseSource::OdometryImu`]), whatever the pose source.
    pub fn odometry(&self) -> Vector3<f64> {
        self.odometry
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Robot;

    #[test]
    fn delay_line_returns_the_sample_of_delay_periods_ago() {
        let kin = Kinematics::new(&Robot::paper());
        let cfg = Sensors {
            delay: 3,
            ..Sensors::ideal()
        };
        let mut s = SensorState::new(cfg, 1e-3, 1).unwrap();
        s.reset(&Vector3::zeros(), &[0.0; 4], &[0.0; 4]);
        let mut out = vec![s.measurement()[0]];
        for k in 1..8 {
            s.sample(&kin, &Vector3::new(k as f64, 0.0, 0.0), &[0.0; 4]);
            out.push(s.measurement()[0]);
        }
        assert_eq!(out, [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn speed_estimate_over_the_window() {
        let kin = Kinematics::new(&Robot::paper());
        let cfg = Sensors {
            encoder_counts: 1000,
            speed_window: 4,
            ..Sensors::ideal()
        };
        let mut s = SensorState::new(cfg, 1e-3, 1).unwrap();
        s.reset(&Vector3::zeros(), &[0.0; 4], &[7.0; 4]);
        assert_eq!(s.wheel_speed(), [7.0; 4]);
        let step = TAU / 1000.0;
        // Wheel 0 advances 3 counts per period (3.5 counts with a floor).
        for k in 1..=6 {
            let phi = [3.5 * step * k as f64, 0.0, 0.0, 0.0];
            s.sample(&kin, &Vector3::zeros(), &phi);
        }
        // counts 0, 3, 7, 10, 14, 17, 21: the last window (4 periods) spans 21 - 7 = 14 counts.
        assert!((s.wheel_speed()[0] - 14.0 * step / 4e-3).abs() < 1e-9);
        assert!(Sensors {
            speed_window: 0,
            ..Sensors::default()
        }
        .validate()
        .is_err());
        assert!("gps".parse::<PoseSource>().is_err());
    }
}
