//! The ADRC controller of eq. 17 (corrected, see `docs/model.md`, section 6): observer, disturbance
//! filter and control law with feedforward of the reference acceleration.

use nalgebra::Vector3;

use super::faults::{self, status, FaultPolicy};
use super::gains::{ControllerOptions, Gains};
use super::kernel::{self, axes, lanes, Coeffs, Inputs, State};
use super::latency::{self, Delay};
use super::shaping::Shaper;
use super::stability;
use super::windup::{self, Windup};
use crate::error::{finite, period, within, AdrcError, Result, MAX_SIGNAL};
use crate::model::Robot;

/// The full ADRC loop for the three axes. `step` never allocates and cannot fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    pub(super) robot: Robot,
    pub(super) gains: Gains,
    pub(super) options: ControllerOptions,
    pub(super) policy: FaultPolicy,
    /// Kernel constants of the nominal period.
    pub(super) coeffs: Coeffs,
    /// Boundary-layer width (m, m, rad) of the boundary observer; zero otherwise.
    pub(super) width: Vector3<f64>,
    /// Latency compensation: the ring of sent forces and the predictor.
    pub(super) delay: Delay,
    /// Torque limit: braking-curve conditioning and direction-keeping scaling.
    pub(super) windup: Windup,
    /// Observer, filter and output state (see `kernel`).
    pub(super) state: State,
    /// Run the AVX copy of the kernel.
    simd: bool,
    pub(super) shaper: Shaper,
    /// Time of the last accepted timestamped measurement (s); NaN: none since the reset.
    pub(super) t_last: f64,
    /// Time accumulated over held steps without timestamps (s).
    pub(super) pending: f64,
    pub(super) status: u32,
    pub(super) held: u32,
    pub(super) fault_count: u64,
}

impl Controller {
    /// A controller for `robot` with `gains`, at rest at the origin.
    ///
    /// # Errors
    /// `dt` not finite and positive, or a cut-off at or above the Nyquist frequency `pi / dt`.
    pub fn new(robot: Robot, gains: Gains, options: ControllerOptions) -> Result<Self> {
        let dt = period("dt", options.dt)?;
        let policy = FaultPolicy::for_period(dt);
        let width = options.boundary_width()?;
        let (periods, fraction) = latency::declared(options.latency, options.latency_time, dt)?;
        let delay = Delay::new(&robot, dt, periods, fraction);
        let limit = windup::torque_limit(options.torque_limit)?;
        let declared = options
            .braking
            .map(|b| windup::braking(b.into()))
            .transpose()?;
        let windup = Windup::new(&robot, &gains.k1, &gains.k2, limit, declared);
        stability::check(
            &robot,
            &gains,
            dt,
            options.observer,
            options.rejection,
            &width,
        )?;
        let coeffs = Coeffs::new(&robot, &gains, dt, options.rejection, &width)?;
        policy.validate(dt, gains.cutoff.max())?;
        Ok(Self {
            robot,
            gains,
            options,
            policy,
            coeffs,
            width,
            delay,
            windup,
            state: State::default(),
            simd: kernel::simd_available(),
            shaper: Shaper::off(),
            t_last: f64::NAN,
            pending: 0.0,
            status: 0,
            held: 0,
            fault_count: 0,
        })
    }

    /// Observer at `y0` (m, m, rad) moving at `v0` (m/s, m/s, rad/s), filter at rest, no previous
    /// force: the next `step` continues from there without a jump in the estimate.
    pub fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.state = State {
            x1: lanes(y0),
            x2: lanes(v0),
            ..State::default()
        };
        self.sync_prediction();
        self.delay.clear();
        self.delay.q = self.state.x1;
        self.delay.v = self.state.x2;
        self.shaper.set_state(Vector3::zeros(), Vector3::zeros());
        self.t_last = f64::NAN;
        self.pending = 0.0;
        self.status = 0;
        self.held = 0;
        self.fault_count = 0;
    }

    /// Bumpless reset: the position estimate jumps to `y0` (and the velocity estimate to `v0`
    /// when given), while the disturbance estimate, the filter and the last force are kept, so
    /// the output does not jump. Starts a new time base for timestamps.
    pub fn rebase(&mut self, y0: &Vector3<f64>, v0: Option<&Vector3<f64>>) {
        if self.status & status::DIVERGED != 0 {
            // Nothing of a diverged state is worth keeping: start afresh at y0.
            self.reset(y0, v0.unwrap_or(&Vector3::zeros()));
            return;
        }
        self.state.x1 = lanes(y0);
        if let Some(v) = v0 {
            self.state.x2 = lanes(v);
        }
        self.state.e = [0.0; kernel::LANES];
        self.sync_prediction();
        self.t_last = f64::NAN;
        self.pending = 0.0;
        self.held = 0;
        self.status = 0;
    }

    /// Changes the gains while running, without a jump in the disturbance estimate: observer
    /// state kept, filter restarted at the steady state of its current output (rescaled when
    /// C3 changes, so that `M C3 LPF` is unchanged). The feedback terms change at once.
    ///
    /// # Errors
    /// A cut-off at or above Nyquist at this period or at the policy's `dt_max`; the
    /// controller is left unchanged.
    pub fn set_gains(&mut self, gains: Gains) -> Result<()> {
        let dt = self.options.dt;
        let coeffs = Coeffs::new(&self.robot, &gains, dt, self.options.rejection, &self.width)?;
        stability::check(
            &self.robot,
            &gains,
            dt,
            self.options.observer,
            self.options.rejection,
            &self.width,
        )?;
        self.policy.validate(dt, gains.cutoff.max())?;
        let m_c3 = coeffs.mc3;
        let z = Vector3::from_fn(|i, _| {
            let z = self.disturbance()[i] / m_c3[i];
            if m_c3[i] > 0.0 && z.is_finite() {
                z
            } else {
                0.0
            }
        });
        // The filter restarts at the steady state of output z.
        for i in 0..3 {
            (self.state.z1[i], self.state.z2[i]) = coeffs.biquad(i).steady_state(z[i]);
        }
        self.gains = gains;
        self.coeffs = coeffs;
        let w = &self.windup;
        self.windup = Windup::new(&self.robot, &gains.k1, &gains.k2, w.limit(), w.declared());
        self.state.yf = lanes(&z);
        self.sync_prediction();
        Ok(())
    }

    /// Replaces the fault policy.
    ///
    /// # Errors
    /// As [`FaultPolicy::validate`]; the controller is left unchanged.
    pub fn set_policy(&mut self, policy: FaultPolicy) -> Result<()> {
        policy.validate(self.options.dt, self.gains.cutoff.max())?;
        self.policy = policy;
        Ok(())
    }

    /// One control period under the fault policy (see `docs/reliability.md`): the measurement
    /// `y` (m, m, rad) may be invalid (non-finite) or gated, then the last output is held and
    /// [`Self::status`] says so; `t` (s) is the measurement's timestamp, whose interval to the
    /// previous accepted one sets the observer and filter step (clamped to `[dt_min, dt_max]`).
    ///
    /// # Errors
    /// Non-finite reference; a timestamp that is not finite or not after the previous one; in
    /// strict mode, an invalid or gated measurement. The state is left untouched.
    pub fn step_at(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
        t: Option<f64>,
    ) -> Result<Vector3<f64>> {
        let in_range = |v: &Vector3<f64>| v.iter().all(|x| x.abs() <= MAX_SIGNAL);
        if !(in_range(pos_ref) && in_range(vel_ref) && in_range(acc_ref)) {
            for (name, v) in [
                ("pos_ref", pos_ref),
                ("vel_ref", vel_ref),
                ("acc_ref", acc_ref),
            ] {
                for x in v.iter() {
                    within(name, *x, -MAX_SIGNAL, MAX_SIGNAL, "(m, rad, s)")?;
                }
            }
        }
        let raw_dt = match t {
            Some(t) if !self.t_last.is_nan() => faults::interval(t, self.t_last)?,
            Some(t) => finite("t", t).map(|_| self.options.dt)?,
            None => self.pending + self.options.dt,
        };
        let recovering = if self.held > 0 { status::RECOVERING } else { 0 };
        // NaN, inf, or beyond MAX_SIGNAL (1e9 m): no real pose; a sensor fault.
        let bad = y
            .iter()
            .copied()
            .find(|x| x.is_nan() || x.abs() > MAX_SIGNAL);
        let pred = self.position_estimate() + raw_dt * self.velocity_estimate();
        let jump = (y - pred).amax();
        let gated = bad.is_none() && jump > self.policy.innovation_gate;
        if bad.is_some() || gated {
            if self.policy.strict {
                return Err(match bad {
                    Some(value) => AdrcError::NonFinite { name: "y", value },
                    None => AdrcError::OutOfRange {
                        name: "y",
                        expected: format!(
                            "within the innovation gate {} of the prediction",
                            self.policy.innovation_gate
                        ),
                        value: jump,
                    },
                });
            }
            if t.is_none() {
                self.pending = raw_dt;
            }
            self.held = self.held.saturating_add(1);
            self.fault_count += 1;
            let flag = if gated {
                status::INNOVATION_GATED
            } else {
                status::MEASUREMENT_INVALID
            };
            self.status = flag | (self.status & status::DIVERGED);
            if self.delay.is_on() {
                // The held force is sent again: the ring counts periods.
                let tau = self.state.tau;
                self.delay.push(&tau);
            }
            return Ok(self.last_force());
        }
        let dt = raw_dt.clamp(self.policy.dt_min, self.policy.dt_max);
        let clamped = if dt != raw_dt { status::DT_CLAMPED } else { 0 };
        if let Some(t) = t {
            self.t_last = t;
        }
        self.pending = 0.0;
        self.held = 0;
        self.status = clamped | recovering | (self.status & status::DIVERGED);
        if dt == self.options.dt {
            return Ok(self.step(y, pos_ref, vel_ref, acc_ref));
        }
        // Another interval: its own constants (always valid: the policy keeps dt_max below
        // Nyquist), the prediction over it, and afterwards the nominal prediction again.
        let c = Coeffs::new(
            &self.robot,
            &self.gains,
            dt,
            self.options.rejection,
            &self.width,
        )
        .unwrap_or(self.coeffs);
        self.state.pred = c.prediction(&self.state);
        self.run(Some(&c), y, pos_ref, vel_ref, acc_ref);
        Ok(self.finish(true))
    }

    /// The kernel over the nominal period, or over another one with its constants `other`.
    /// Inlined into the step; the optional stages (latency, torque limit) are out of line, so
    /// that the default path stays as short as before they existed (docs/benchmarks.md).
    #[inline(always)]
    fn run(
        &mut self,
        other: Option<&Coeffs>,
        y: &Vector3<f64>,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        a: &Vector3<f64>,
    ) {
        if self.status & status::DIVERGED != 0 {
            return; // holds the last finite output until a reset
        }
        let held = self.state.tau;
        let c = other.unwrap_or(&self.coeffs);
        if self.delay.is_on() {
            delayed_input(&mut self.state, &self.delay, c);
        }
        kernel::step(
            self.options.observer,
            self.simd,
            c,
            &mut self.state,
            &Inputs { y, p, v, a },
        );
        if self.delay.is_on() {
            self.compensate(y);
        }
        if self.windup.is_on() {
            self.limit_torque(y, p);
        }
        let t = &self.state.tau;
        // x * 0 is 0 for every finite x and NaN for inf and NaN: one compare for three lanes.
        if t[0] * 0.0 + t[1] * 0.0 + t[2] * 0.0 != 0.0 {
            self.diverged(held);
        }
    }

    /// Latency: the kernel's law used the delayed measurement and velocity estimate; move it to
    /// the pose and mean velocity predicted for now (section 6.1; the law is affine in both).
    #[inline(never)]
    fn compensate(&mut self, y: &Vector3<f64>) {
        let st = &self.state;
        let c = &self.coeffs;
        let mut vbar = st.x2;
        let mut extra = [0.0; kernel::LANES];
        for i in 0..3 {
            vbar[i] += c.vgain[i] * st.yf[i];
            if self.options.rejection {
                extra[i] = c.mc3[i] * st.yf[i];
            }
        }
        let (q, v) = self.delay.predict(&st.x1, &vbar, &extra);
        let y = lanes(y);
        let mut dq = [0.0; kernel::LANES];
        let mut dv = [0.0; kernel::LANES];
        for i in 0..3 {
            dq[i] = q[i] - y[i];
            dv[i] = v[i] - vbar[i];
        }
        let shift = c.law_shift(&dq, &dv);
        for (t, s) in self.state.tau.iter_mut().zip(shift) {
            *t += s;
        }
    }

    /// Torque limit (section 6.2): braking-curve conditioning on the position error of the pose
    /// the law used, scaling to the limit at its heading; the observer takes the result as
    /// applied.
    #[inline(never)]
    fn limit_torque(&mut self, y: &Vector3<f64>, p: &Vector3<f64>) {
        let q = if self.delay.is_on() {
            self.delay.q
        } else {
            lanes(y)
        };
        let mut e = [0.0; kernel::LANES];
        for i in 0..3 {
            e[i] = q[i] - p[i];
        }
        self.windup.apply(&mut self.state.tau, &e, q[2]);
        self.sync_prediction();
    }

    /// The kernel produced a non-finite force: hold the last finite one and flag it.
    #[cold]
    #[inline(never)]
    fn diverged(&mut self, held: kernel::Lanes) {
        self.state.tau = held;
        self.status |= status::DIVERGED;
    }

    /// After a step with latency: the force sent is recorded (after shaping).
    #[inline]
    fn record_sent(&mut self) {
        if self.delay.is_on() {
            let tau = self.state.tau;
            self.delay.push(&tau);
        }
    }

    /// After the kernel: shaping, and the prediction recomputed when the output was changed
    /// or the step used another interval.
    #[inline]
    fn finish(&mut self, recompute: bool) -> Vector3<f64> {
        if self.shaper.is_on() {
            let tau = self.shaper.apply(&axes(&self.state.tau), self.options.dt);
            self.state.tau = lanes(&tau);
            self.sync_prediction();
        } else if recompute {
            self.sync_prediction();
        }
        self.record_sent();
        axes(&self.state.tau)
    }

    /// The implicit observer's prediction over the nominal period, from the state.
    fn sync_prediction(&mut self) {
        self.state.pred = self.coeffs.prediction(&self.state);
    }

    /// Status flags of the last [`Self::step_at`] (see [`crate::faults::status`]).
    pub fn status(&self) -> u32 {
        self.status
    }
    /// Consecutive held steps so far (0 after an accepted measurement).
    pub fn held_steps(&self) -> u32 {
        self.held
    }
    /// Held steps since construction or the last full reset.
    pub fn fault_count(&self) -> u64 {
        self.fault_count
    }
    /// The fault policy in use.
    pub fn policy(&self) -> &FaultPolicy {
        &self.policy
    }

    /// One control period: measured pose `y` (m, m, rad), reference position, velocity and
    /// acceleration; returns the generalized force `tau` (N, N, N m), world frame.
    #[inline]
    pub fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.run(None, y, pos_ref, vel_ref, acc_ref);
        self.finish(false)
    }

    /// Actuator-signal shaping: rate (N/s) and jerk (N/s²) limits on the output force, per
    /// axis (infinite: off). The shaped force is what `step` returns and what the observer
    /// takes as applied. Starts from the last output.
    ///
    /// # Errors
    /// A limit that is NaN or not positive.
    pub fn set_shaping(&mut self, rate: [f64; 3], jerk: [f64; 3]) -> Result<()> {
        let mut s = Shaper::new(rate, jerk)?;
        s.set_state(self.last_force(), Vector3::zeros());
        self.shaper = s;
        Ok(())
    }

    /// The shaping limiter (limits and state).
    pub fn shaper(&self) -> &Shaper {
        &self.shaper
    }

    /// [`Self::step_at`] (without timestamps) once per row of flat row-major `N x 3` slices
    /// (`vel` and `acc` zero when `None`); returns the forces, `N x 3` row-major.
    ///
    /// # Errors
    /// Slices of different lengths or not a multiple of 3; an output that does not fit in
    /// memory; as [`Self::step_at`] (the rows before the failing one have been applied).
    pub fn step_batch(
        &mut self,
        y: &[f64],
        pos: &[f64],
        vel: Option<&[f64]>,
        acc: Option<&[f64]>,
    ) -> Result<Vec<f64>> {
        let len = y.len();
        if len % 3 != 0 {
            return Err(AdrcError::Shape {
                name: "y",
                expected: "shape (N, 3)".into(),
                got: format!("{len} values"),
            });
        }
        for (name, a) in [("pos_ref", Some(pos)), ("vel_ref", vel), ("acc_ref", acc)] {
            if let Some(a) = a.filter(|a| a.len() != len) {
                return Err(AdrcError::Shape {
                    name,
                    expected: format!("shape ({}, 3) like y", len / 3),
                    got: format!("shape ({}, 3)", a.len() / 3),
                });
            }
        }
        let mut out = Vec::new();
        out.try_reserve_exact(len)
            .map_err(|_| AdrcError::OutOfMemory {
                name: "step_batch",
                bytes: len as f64 * 8.0,
            })?;
        let row = |a: &[f64], k: usize| Vector3::new(a[3 * k], a[3 * k + 1], a[3 * k + 2]);
        let or_zero = |a: Option<&[f64]>, k| a.map_or_else(Vector3::zeros, |a| row(a, k));
        for k in 0..len / 3 {
            let (v, a) = (or_zero(vel, k), or_zero(acc, k));
            let tau = self.step_at(&row(y, k), &row(pos, k), &v, &a, None)?;
            out.extend_from_slice(tau.as_slice());
        }
        Ok(out)
    }

    /// Tells the observer which force was actually applied over the period that the last `step`
    /// started, when it differs from the one returned (actuator saturation, rate limits):
    /// anti-windup. Call it after `step` and before the next one.
    #[inline]
    pub fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        self.state.tau = lanes(tau);
        self.sync_prediction();
        if self.delay.is_on() {
            self.delay.replace_last(&self.state.tau);
        }
    }

    /// The robot model in use.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// The gains in use.
    pub fn gains(&self) -> &Gains {
        &self.gains
    }
    /// The options in use.
    pub fn options(&self) -> &ControllerOptions {
        &self.options
    }
    /// Per-wheel torque limit known to the controller (N m; infinite: none).
    pub fn torque_limit(&self) -> f64 {
        self.windup.limit()
    }
    /// The braking deceleration per axis that the torque limit allows the conditioning
    /// (m/s², m/s², rad/s²; section 6.2).
    pub fn braking_deceleration(&self) -> Vector3<f64> {
        self.windup.braking()
    }
    /// Declared measurement latency, its whole periods d (0: none; with a latency in seconds
    /// of `(d + f) dt`, `0 <= f < 1`, the d).
    pub fn latency(&self) -> usize {
        self.delay.periods
    }
    /// Declared measurement latency (s): as given in seconds, or the whole periods times dt.
    pub fn latency_time(&self) -> f64 {
        self.options
            .latency_time
            .unwrap_or(self.delay.periods as f64 * self.options.dt)
    }
    /// Declared measurement latency in periods, `d + f` (fractional with a latency in seconds
    /// that is not a whole number of periods).
    pub fn latency_periods(&self) -> f64 {
        self.delay.total()
    }
    /// The pose predicted for now from the delayed estimate (m, m, rad; section 6.1): with a
    /// declared latency, what the law uses; without, the position estimate.
    pub fn predicted_pose(&self) -> Vector3<f64> {
        if self.delay.is_on() {
            axes(&self.delay.q)
        } else {
            self.position_estimate()
        }
    }
    /// Boundary-layer width of the boundary observer (m, m, rad; `docs/model.md`, section
    /// 4.2); zero with the other observers.
    pub fn boundary_width(&self) -> Vector3<f64> {
        self.width
    }
    /// Observer position estimate xh1 (m, m, rad).
    pub fn position_estimate(&self) -> Vector3<f64> {
        axes(&self.state.x1)
    }
    /// Observer velocity estimate xh2 (m/s, m/s, rad/s).
    pub fn velocity_estimate(&self) -> Vector3<f64> {
        axes(&self.state.x2)
    }
    /// Observer innovation of the last step (m, m, rad; 0 inside the implicit sliding band).
    pub fn innovation(&self) -> Vector3<f64> {
        axes(&self.state.e)
    }
    /// Sign term of the last step, the filter input (dimensionless, in [-1, 1]).
    pub fn sign_term(&self) -> Vector3<f64> {
        axes(&self.state.s)
    }
    /// Butterworth state `(z1, z2)` (transposed direct form II).
    pub fn filter_state(&self) -> (Vector3<f64>, Vector3<f64>) {
        (axes(&self.state.z1), axes(&self.state.z2))
    }
    /// Disturbance estimate Gamma_hat of the last step (N, N, N m).
    pub fn disturbance(&self) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.coeffs.mc3[i] * self.state.yf[i])
    }
    /// Butterworth output of the last step (dimensionless).
    pub fn filter_output(&self) -> Vector3<f64> {
        axes(&self.state.yf)
    }
    /// Whether the step runs the kernel's AVX copy (x86-64 CPUs with AVX; same results).
    pub fn uses_simd(&self) -> bool {
        self.simd
    }
    /// Runs the portable copy of the kernel even on a CPU with AVX (for tests and benchmarks:
    /// both copies give bit-identical results).
    pub fn set_portable(&mut self, portable: bool) {
        self.simd = !portable && kernel::simd_available();
    }
    /// Force the observer takes as applied over the current period (N, N, N m): the last `step`'s
    /// output, or what [`Self::set_applied_force`] set.
    pub fn last_force(&self) -> Vector3<f64> {
        axes(&self.state.tau)
    }
}

/// Latency: the observer's sample interval ended L ago, so it takes the force held over it
/// (out of line: the default step does not carry it).
#[inline(never)]
fn delayed_input(state: &mut State, delay: &Delay, c: &Coeffs) {
    state.tau = delay.observer_force();
    state.pred = c.prediction(state);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::AdrcError;

    #[test]
    fn at_rest_on_target_outputs_zero() {
        let mut c =
            Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
        let q = Vector3::new(0.5, -0.5, 0.1);
        c.reset(&q, &Vector3::zeros());
        for _ in 0..10 {
            let tau = c.step(&q, &q, &Vector3::zeros(), &Vector3::zeros());
            assert_eq!(tau, Vector3::zeros());
        }
    }

    #[test]
    fn feedforward_is_m_times_acceleration() {
        let robot = Robot::paper();
        let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
        c.reset(&Vector3::zeros(), &Vector3::zeros());
        let a = Vector3::new(1.0, -2.0, 0.5);
        let tau = c.step(&Vector3::zeros(), &Vector3::zeros(), &Vector3::zeros(), &a);
        assert!((tau - robot.inertia().component_mul(&a)).norm() < 1e-12);
    }

    #[test]
    fn rejects_nyquist_and_non_finite_measurements() {
        let opts = ControllerOptions {
            dt: 0.2,
            ..Default::default()
        };
        assert!(Controller::new(Robot::paper(), Gains::paper(), opts).is_err());
        let mut c =
            Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
        let mut strict = *c.policy();
        strict.strict = true;
        c.set_policy(strict).unwrap();
        let z = Vector3::zeros();
        let err = c
            .step_at(&Vector3::new(f64::NAN, 0.0, 0.0), &z, &z, &z, None)
            .unwrap_err();
        assert!(matches!(err, AdrcError::NonFinite { name: "y", .. }));
    }
}
