//! The complete state of a [`Controller`] as a flat `f64` array: snapshot, restore, pickling.
//!
//! Every `f64` of the state is stored exactly, so a restored controller continues bit-identically.

use nalgebra::Vector3;

use super::controller::Controller;
use super::faults::FaultPolicy;
use super::gains::{ControllerOptions, Gains};
use super::kernel::{lanes, Lanes};
use super::latency::{Sums, MAX_LATENCY, SLOTS};
use super::observer::ObserverKind;
use crate::error::{AdrcError, Result};
use crate::model::Robot;

/// Version of the layout; bumped whenever it changes.
pub const SNAPSHOT_VERSION: f64 = 7.0;
/// Number of values in a snapshot.
pub const SNAPSHOT_LEN: usize = 1 + 9 + 18 + 3 + 4 + 15 + 6 + 9 + 5 + 12 + TAIL;
/// The values appended since version 3: the declared noise (3, version 4); the latency, the
/// ring of sent forces oldest first and the last prediction (1 + 3 SLOTS + 6, version 5); the
/// torque limit and the declared braking deceleration (1 + 3, version 6; infinite and NaN when
/// off); the latency in seconds (NaN when given in periods), the window sums of the sent forces
/// and their shadow (3 sums of 3 each), and the shadow's count (1 + 18 + 1, version 7).
const TAIL: usize = 3 + 1 + 3 * SLOTS + 6 + 4 + 20;
/// Offset of the torque limit from the start of the tail.
const LIMIT_AT: usize = 4 + 3 * SLOTS + 6;

fn push(out: &mut Vec<f64>, v: &Vector3<f64>) {
    out.extend_from_slice(v.as_slice());
}

fn push_lanes(out: &mut Vec<f64>, v: &Lanes) {
    out.extend_from_slice(&v[..3]);
}

struct Reader<'a> {
    data: &'a [f64],
    at: usize,
}

impl Reader<'_> {
    fn one(&mut self) -> f64 {
        let x = self.data[self.at];
        self.at += 1;
        x
    }
    fn three(&mut self) -> [f64; 3] {
        [self.one(), self.one(), self.one()]
    }
    fn v3(&mut self) -> Vector3<f64> {
        self.three().into()
    }
}

fn flag(name: &'static str, x: f64) -> Result<bool> {
    match x {
        0.0 => Ok(false),
        1.0 => Ok(true),
        _ => Err(AdrcError::OutOfRange {
            name,
            expected: "0 or 1".into(),
            value: x,
        }),
    }
}

impl Controller {
    /// The full state: parameters, options, policy, observer, filter and bookkeeping.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(SNAPSHOT_LEN);
        let r = &self.robot;
        out.push(SNAPSHOT_VERSION);
        out.extend_from_slice(&[
            r.mass(),
            r.wheel_radius(),
            r.d1(),
            r.d2(),
            r.platform_inertia(),
            r.wheel_inertia(),
        ]);
        push(&mut out, &r.friction());
        let g = &self.gains;
        for v in [
            &g.observer.c1,
            &g.observer.c2,
            &g.observer.c3,
            &g.cutoff,
            &g.k1,
            &g.k2,
        ] {
            push(&mut out, v);
        }
        let kind = match self.options.observer {
            ObserverKind::Explicit => 0.0,
            ObserverKind::Implicit => 1.0,
            ObserverKind::Boundary => 2.0,
        };
        out.extend_from_slice(&[
            self.options.dt,
            kind,
            f64::from(u8::from(self.options.rejection)),
        ]);
        let p = &self.policy;
        out.extend_from_slice(&[
            f64::from(u8::from(p.strict)),
            p.dt_min,
            p.dt_max,
            p.innovation_gate,
        ]);
        let st = &self.state;
        for v in [
            &st.x1, &st.x2, &st.e, &st.s, &st.pred, &st.z1, &st.z2, &st.tau,
        ] {
            push_lanes(&mut out, v);
        }
        // Gamma_hat = M C3 yf is derived; stored for readers, checked on restore.
        push(&mut out, &self.disturbance());
        push_lanes(&mut out, &st.yf);
        out.extend_from_slice(&[
            self.t_last,
            self.pending,
            f64::from(self.status),
            f64::from(self.held),
            self.fault_count as f64,
        ]);
        let (rate, jerk) = self.shaper.limits();
        let (f, r) = self.shaper.state();
        for v in [&rate, &jerk, &f, &r] {
            push(&mut out, v);
        }
        // Version 4: the options added since, at the end (the earlier offsets are unchanged).
        push(&mut out, &self.options.noise);
        out.push(self.options.latency.unwrap_or(0) as f64);
        for row in self.delay.rows() {
            push(&mut out, &row);
        }
        push_lanes(&mut out, &self.delay.q);
        push_lanes(&mut out, &self.delay.v);
        out.push(self.windup.limit());
        push(
            &mut out,
            &self.windup.declared().unwrap_or(Vector3::repeat(f64::NAN)),
        );
        out.push(self.options.latency_time.unwrap_or(f64::NAN));
        let d = &self.delay;
        for v in [&d.sums.p, &d.sums.b, &d.sums.a1] {
            push_lanes(&mut out, v);
        }
        for v in [&d.shadow.p, &d.shadow.b, &d.shadow.a1] {
            push_lanes(&mut out, v);
        }
        out.push(d.count as f64);
        out
    }

    /// A controller from [`Self::to_flat`]'s output, validated like a new one.
    ///
    /// # Errors
    /// Wrong length or version, or any invalid parameter.
    pub fn from_flat(data: &[f64]) -> Result<Self> {
        if data.len() != SNAPSHOT_LEN {
            return Err(AdrcError::Shape {
                name: "state",
                expected: format!("{SNAPSHOT_LEN} values"),
                got: format!("{} values", data.len()),
            });
        }
        if data[0] != SNAPSHOT_VERSION {
            return Err(AdrcError::OutOfRange {
                name: "state version",
                expected: format!("{SNAPSHOT_VERSION}"),
                value: data[0],
            });
        }
        let mut rd = Reader { data, at: 1 };
        let (m, r, d1, d2, ip, iw) = (rd.one(), rd.one(), rd.one(), rd.one(), rd.one(), rd.one());
        let robot = Robot::new(m, r, d1, d2, ip, iw, rd.three())?;
        let (c1, c2, c3) = (rd.three(), rd.three(), rd.three());
        let (cutoff, k1, k2) = (rd.three(), rd.three(), rd.three());
        let gains = Gains::new(c1, c2, c3, cutoff, k1, k2)?;
        let dt = rd.one();
        let observer = match rd.one() {
            0.0 => ObserverKind::Explicit,
            1.0 => ObserverKind::Implicit,
            2.0 => ObserverKind::Boundary,
            x => {
                return Err(AdrcError::OutOfRange {
                    name: "observer",
                    expected: "0 (explicit), 1 (implicit) or 2 (boundary)".into(),
                    value: x,
                })
            }
        };
        let rejection = flag("rejection", rd.one())?;
        let tail = SNAPSHOT_LEN - TAIL;
        let noise = Vector3::new(data[tail], data[tail + 1], data[tail + 2]);
        let periods = data[tail + 3];
        if !(periods.fract() == 0.0 && (0.0..=MAX_LATENCY as f64).contains(&periods)) {
            return Err(AdrcError::OutOfRange {
                name: "latency",
                expected: format!("a whole number of periods in [0, {MAX_LATENCY}]"),
                value: periods,
            });
        }
        let lim = tail + LIMIT_AT;
        let seconds = data[lim + 4];
        let mut c = Controller::new(
            robot,
            gains,
            ControllerOptions {
                dt,
                observer,
                rejection,
                noise,
                // One declaration, as it was made: seconds, or whole periods (0: none).
                latency: (seconds.is_nan() && periods > 0.0).then_some(periods as usize),
                latency_time: (!seconds.is_nan()).then_some(seconds),
                torque_limit: data[lim],
                braking: {
                    let b = Vector3::new(data[lim + 1], data[lim + 2], data[lim + 3]);
                    if b.iter().all(|x| x.is_nan()) {
                        None
                    } else {
                        Some(b)
                    }
                },
            },
        )?;
        let policy = FaultPolicy {
            strict: flag("strict", rd.one())?,
            dt_min: rd.one(),
            dt_max: rd.one(),
            innovation_gate: rd.one(),
        };
        c.set_policy(policy)?;
        let obs = [rd.v3(), rd.v3(), rd.v3(), rd.v3(), rd.v3()];
        let (z1, z2) = (rd.v3(), rd.v3());
        let (tau_prev, gamma_hat, filter_output) = (rd.v3(), rd.v3(), rd.v3());
        let (t_last, pending, status, held, faults) =
            (rd.one(), rd.one(), rd.one(), rd.one(), rd.one());
        let (rate, jerk) = (rd.three(), rd.three());
        c.set_shaping(rate, jerk)?;
        let (shaped, shaped_rate) = (rd.v3(), rd.v3());
        let state_ok = obs
            .iter()
            .chain([
                &z1,
                &z2,
                &tau_prev,
                &gamma_hat,
                &filter_output,
                &shaped,
                &shaped_rate,
            ])
            // Every finite state round-trips: a running controller reaches only finite ones
            // (a non-finite output is held and flagged DIVERGED, see `faults::status`), and a
            // restored state that later overflows is caught the same way.
            .all(|v| v.iter().all(|x| x.is_finite()))
            && !t_last.is_infinite()
            && pending.is_finite()
            && pending >= 0.0;
        let counts_ok = [status, held, faults]
            .iter()
            .all(|x| x.is_finite() && *x >= 0.0 && x.fract() == 0.0 && *x < 2f64.powi(53));
        if !state_ok || !counts_ok || status > f64::from(u32::MAX) || held > f64::from(u32::MAX) {
            return Err(AdrcError::OutOfRange {
                name: "state",
                expected: "finite state values and non-negative whole counters".into(),
                value: f64::NAN,
            });
        }
        let [x1, x2, e, s, pred] = obs;
        c.state.x1 = lanes(&x1);
        c.state.x2 = lanes(&x2);
        c.state.e = lanes(&e);
        c.state.s = lanes(&s);
        c.state.pred = lanes(&pred);
        c.state.z1 = lanes(&z1);
        c.state.z2 = lanes(&z2);
        c.state.tau = lanes(&tau_prev);
        c.state.yf = lanes(&filter_output);
        if c.disturbance() != gamma_hat {
            return Err(AdrcError::OutOfRange {
                name: "state",
                expected: "a disturbance estimate equal to M C3 times the filter output".into(),
                value: (c.disturbance() - gamma_hat).amax(),
            });
        }
        c.t_last = t_last;
        c.pending = pending;
        c.status = status as u32;
        c.held = held as u32;
        c.fault_count = faults as u64;
        c.shaper.set_state(shaped, shaped_rate);
        let mut rd = Reader { data, at: tail + 4 };
        let rows: [Vector3<f64>; SLOTS] = std::array::from_fn(|_| rd.v3());
        let (q, v) = (rd.v3(), rd.v3());
        let mut rd = Reader { data, at: lim + 5 };
        let mut sums = || {
            let (p, b, a1) = (rd.v3(), rd.v3(), rd.v3());
            Sums {
                p: lanes(&p),
                b: lanes(&b),
                a1: lanes(&a1),
            }
        };
        let (window, shadow) = (sums(), sums());
        c.delay.restore(&rows, window, shadow, data[lim + 23])?;
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        if !(finite(&q) && finite(&v)) {
            return Err(AdrcError::OutOfRange {
                name: "state",
                expected: "a finite prediction".into(),
                value: f64::NAN,
            });
        }
        (c.delay.q, c.delay.v) = (lanes(&q), lanes(&v));
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_continues_bit_identically() {
        let boundary = ControllerOptions {
            observer: ObserverKind::Boundary,
            noise: Vector3::new(1e-5, 2e-5, 1e-4),
            ..Default::default()
        };
        let delayed = ControllerOptions {
            latency: Some(7),
            torque_limit: 1.5,
            braking: Some(Vector3::new(2.0, 2.0, 20.0)),
            ..boundary
        };
        let fractional = ControllerOptions {
            latency_time: Some(4.3e-3),
            ..ControllerOptions::default()
        };
        for opts in [ControllerOptions::default(), boundary, delayed, fractional] {
            round_trip(opts);
        }
    }

    #[test]
    fn window_sums_round_trip_after_the_forces_vanish() {
        // Large forces, then exactly zero ones for less than d steps: the running sums still
        // carry the rounding of the forces that left; the snapshot keeps them as they are.
        let opts = ControllerOptions {
            latency: Some(40),
            ..Default::default()
        };
        let mut a = Controller::new(Robot::paper(), Gains::paper(), opts).unwrap();
        let z = Vector3::zeros();
        for k in 0..200 {
            let y = Vector3::new(0.3 * (k as f64).sin(), -0.2, 0.05);
            a.step(&y, &z, &z, &z);
            a.set_applied_force(&Vector3::new(1e4 * (k as f64).cos(), 3e3, -7e2));
        }
        for _ in 0..30 {
            a.step(&z, &z, &z, &z);
            a.set_applied_force(&z);
        }
        let b = Controller::from_flat(&a.to_flat()).unwrap();
        let bits = |c: &Controller| c.to_flat().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b));
    }

    fn round_trip(opts: ControllerOptions) {
        let mut a = Controller::new(Robot::paper(), Gains::paper(), opts).unwrap();
        let z = Vector3::zeros();
        for k in 0..500 {
            let y = Vector3::new(1e-4 * k as f64, -2e-4 * k as f64, 1e-5);
            a.step(&y, &Vector3::new(0.1, -0.1, 0.0), &z, &z);
        }
        let flat = a.to_flat();
        assert_eq!(flat.len(), SNAPSHOT_LEN);
        let mut b = Controller::from_flat(&flat).unwrap();
        let bits = |c: &Controller| c.to_flat().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b)); // t_last is NaN: compare bit patterns
        for _ in 0..100 {
            let y = Vector3::new(0.05, -0.05, 0.0);
            assert_eq!(a.step(&y, &z, &z, &z), b.step(&y, &z, &z, &z));
        }
        assert!(Controller::from_flat(&flat[1..]).is_err());
        let mut bad = flat.clone();
        bad[1] = -1.0;
        assert!(Controller::from_flat(&bad).is_err());
        if a.latency() > 0 {
            // The window sums: finite, and a whole shadow count below d.
            for (at, x) in [(SNAPSHOT_LEN - 19, f64::NAN), (SNAPSHOT_LEN - 1, 0.5)] {
                let mut bad = flat.clone();
                bad[at] = x;
                let e = Controller::from_flat(&bad).unwrap_err().to_string();
                assert!(e.contains("latency compensation"), "{e}");
            }
        }
    }
}
