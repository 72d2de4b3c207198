//! Fuzzing of the core's fallible API with arbitrary `f64` values (`proptest::num::f64::ANY`:
//! NaN, infinities, subnormals, huge and tiny magnitudes, both zeros).
//!
//! Contract: constructors and validators return `Ok` or `Err`, never panic; what they accept
//! yields finite outputs; `Controller::step_at` never panics, leaves the state untouched when it
//! returns an error, and returns a finite force for finite inputs. The `*_physical` properties
//! restrict parameters and inputs to physical ranges, where every output must be finite.
//! `PROPTEST_CASES` sets the number of cases (the default config reads it).

use adrc_core::{
    Butterworth3, Controller, ControllerOptions, Disturbance, FaultPolicy, Gains, Integrator,
    Observer, ObserverGains, ObserverKind, PaperPlant, PaperPlantConfig, Plant, Robot, Uncertainty,
};
use nalgebra::Vector3;
use proptest::num::f64::ANY;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Strategies and helpers

fn any3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(ANY)
}

/// Finite values over the whole range (huge and subnormal included).
fn finite() -> impl Strategy<Value = f64> {
    ANY.prop_filter("finite", |x| x.is_finite())
}

fn finite3() -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(finite()).prop_map(Vector3::from)
}

fn bounded3(mag: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-mag..=mag).prop_map(Vector3::from)
}

/// A measurement: finite, or with NaN / infinite components (a sensor fault).
fn measurement() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![bounded3(10.0), any3().prop_map(Vector3::from)]
}

fn kind() -> impl Strategy<Value = ObserverKind> {
    prop_oneof![Just(ObserverKind::Implicit), Just(ObserverKind::Explicit)]
}

fn integrator() -> impl Strategy<Value = Integrator> {
    prop_oneof![Just(Integrator::Rk4), Just(Integrator::SemiImplicitEuler)]
}

/// Any bit pattern, mostly with the sign cleared: parameters that are often valid, over every
/// magnitude (so that the checks behind a successful construction are exercised).
fn loose() -> impl Strategy<Value = f64> {
    prop_oneof![1 => ANY, 3 => ANY.prop_map(f64::abs)]
}

fn loose3() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(loose())
}

/// Robot::new arguments.
type RobotArgs = (f64, f64, f64, f64, f64, f64, [f64; 3]);

fn robot_args() -> impl Strategy<Value = RobotArgs> {
    (
        loose(),
        loose(),
        loose(),
        loose(),
        loose(),
        loose(),
        loose3(),
    )
}

fn robot_from((m, r, d1, d2, ip, iw, mu): RobotArgs) -> adrc_core::Result<Robot> {
    Robot::new(m, r, d1, d2, ip, iw, mu)
}

type GainArgs = ([f64; 3], [f64; 3], [f64; 3], [f64; 3], [f64; 3], [f64; 3]);

fn gain_args() -> impl Strategy<Value = GainArgs> {
    (loose3(), loose3(), loose3(), loose3(), loose3(), loose3())
}

fn gains_from((c1, c2, c3, wc, k1, k2): GainArgs) -> adrc_core::Result<Gains> {
    Gains::new(c1, c2, c3, wc, k1, k2)
}

/// Log-uniform in `[lo, hi]` (every magnitude equally likely), ends included.
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(lo),
        1 => Just(hi),
        8 => (lo.ln()..hi.ln()).prop_map(move |x| x.exp().clamp(lo, hi)),
    ]
}

/// Robots in physical ranges (always valid).
fn physical_robot() -> impl Strategy<Value = Robot> {
    (
        log_range(1e-2, 1e3),
        log_range(1e-3, 1.0),
        0.0..10.0f64,
        log_range(1e-3, 10.0),
        log_range(1e-4, 1e3),
        log_range(1e-9, 1.0),
        prop::array::uniform3(prop_oneof![Just(0.0), log_range(1e-3, 1e2)]),
    )
        .prop_map(|(m, r, d1, d2, ip, iw, mu)| Robot::new(m, r, d1, d2, ip, iw, mu).unwrap())
}

/// A gain in `[0, hi]` including 0, the end and every magnitude in between (down to the
/// smallest normal and subnormal floats: a positive gain is a valid gain).
fn gain(hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(hi),
        Just(f64::MIN_POSITIVE),
        log_range(1e-6, hi),
        ANY.prop_map(move |x| x.abs().min(hi))
    ]
    .prop_filter("finite", |x| x.is_finite())
}

fn physical_gains() -> impl Strategy<Value = Gains> {
    (
        gain(1e3),
        gain(1e3),
        gain(1e3),
        log_range(1e-2, 3e2),
        gain(1e3),
        gain(1e2),
    )
        .prop_map(|(c1, c2, c3, wc, k1, k2)| {
            Gains::new([c1; 3], [c2; 3], [c3; 3], [wc; 3], [k1; 3], [k2; 3]).unwrap()
        })
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn robot_outputs(r: &Robot) -> Vec<f64> {
    let mut v = vec![
        r.mass(),
        r.wheel_radius(),
        r.d1(),
        r.d2(),
        r.d(),
        r.platform_inertia(),
        r.wheel_inertia(),
    ];
    v.extend(r.friction().iter());
    v.extend(r.inertia().iter());
    v
}

fn gains_outputs(g: &Gains) -> Vec<f64> {
    let o = &g.observer;
    flat(&[o.c1, o.c2, o.c3, g.cutoff, g.k1, g.k2])
}

fn controller_outputs(c: &Controller) -> Vec<f64> {
    flat(&[
        c.position_estimate(),
        c.velocity_estimate(),
        c.sign_term(),
        c.disturbance(),
        c.filter_output(),
        c.last_force(),
    ])
}

fn flat(vs: &[Vector3<f64>]) -> Vec<f64> {
    vs.iter().flat_map(|v| v.iter().copied()).collect()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn butterworth_coefficients(f: &Butterworth3) -> Vec<f64> {
    (0..3)
        .flat_map(|i| {
            let c = f.coefficients(i);
            [c.b0, c.b1, c.b2, c.a1, c.a2]
        })
        .collect()
}

fn disturbance() -> impl Strategy<Value = Disturbance> {
    prop_oneof![
        Just(Disturbance::None),
        any3().prop_map(|v| Disturbance::Constant(v.into())),
        (ANY, any3()).prop_map(|(time, v)| Disturbance::Step {
            time,
            value: v.into()
        }),
        (any3(), any3(), any3()).prop_map(|(a, w, p)| Disturbance::Sine {
            amplitude: a.into(),
            omega: w.into(),
            phase: p.into(),
        }),
        prop::collection::vec(any3().prop_map(Vector3::from), 0..4).prop_map(Disturbance::Samples),
    ]
}

fn default_controller() -> Controller {
    Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap()
}

/// The snapshot of a controller that has run a few steps (non-trivial state).
fn warm_snapshot() -> Vec<f64> {
    let mut c = default_controller();
    let z = Vector3::zeros();
    for k in 0..5 {
        let y = Vector3::new(1e-3 * f64::from(k), -1e-3, 0.0);
        let _ = c.step_at(&y, &Vector3::new(0.1, -0.1, 0.0), &z, &z, None);
    }
    c.to_flat()
}

/// `Ok` steps with finite inputs must return finite forces; an error leaves the state untouched.
fn checked_step(
    c: &mut Controller,
    y: &Vector3<f64>,
    p: &Vector3<f64>,
    v: &Vector3<f64>,
    a: &Vector3<f64>,
    t: Option<f64>,
) -> Result<Option<Vector3<f64>>, TestCaseError> {
    let before = bits(&c.to_flat());
    match c.step_at(y, p, v, a, t) {
        Ok(tau) => {
            let finite_in = [y, p, v, a].iter().all(|x| all_finite(x.as_slice()))
                && t.is_none_or(f64::is_finite);
            if finite_in {
                prop_assert!(
                    all_finite(tau.as_slice()) && all_finite(&controller_outputs(c)),
                    "step_at({y:?}, {p:?}, {v:?}, {a:?}, {t:?}) -> {tau:?}"
                );
            }
            Ok(Some(tau))
        }
        Err(_) => {
            prop_assert_eq!(bits(&c.to_flat()), before, "an error changed the state");
            Ok(None)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Properties

proptest! {
    // The default config reads PROPTEST_CASES; no regression files are written next to the
    // sources (the failing inputs are printed instead).
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    // --- constructors and validators never panic --------------------------------------------

    #[test]
    fn constructors_never_panic(
        ra in robot_args(), ga in gain_args(), dt in ANY, k in kind(), rejection in any::<bool>(),
        wn in any3(), zeta in any3(), wc in any3(), dm in any3(), dmu in any3(),
        d in disturbance(), integ in integrator(), substeps in 0usize..64,
    ) {
        let robot = robot_from(ra);
        let gains = gains_from(ga);
        let _ = Gains::from_bandwidth(wn, zeta);
        let _ = Butterworth3::new(wc, dt);
        let r = robot.clone().unwrap_or_default();
        let g = gains.clone().unwrap_or_default();
        let _ = Controller::new(r, g, ControllerOptions { dt, observer: k, rejection, noise: Vector3::zeros(), latency: None, latency_time: None, torque_limit: f64::INFINITY, braking: None });
        let _ = ObserverGains::new(ga.0, ga.1, ga.2);
        let raw = ObserverGains { c1: ga.0.into(), c2: ga.1.into(), c3: ga.2.into() };
        if let Ok(mut o) = Observer::new(&r, raw, dt, k) {
            let _ = o.update(&Vector3::from(wc), &Vector3::from(dm));
            let _ = o.update_dt(&Vector3::from(dmu), &Vector3::from(wn), dt);
        }
        let unc = Uncertainty::new(&r, dm, dmu);
        let config = PaperPlantConfig {
            uncertainty: unc.unwrap_or_default(),
            disturbance: d,
            integrator: integ,
            substeps,
        };
        if let Ok(mut p) = PaperPlant::new(&r, config, dt) {
            for _ in 0..3 {
                let _ = p.lumped_disturbance(&Vector3::from(wn));
                p.advance(&Vector3::from(zeta));
            }
        }
    }

    #[test]
    fn fault_policy_validate_never_panics(
        strict in any::<bool>(), dt_min in ANY, dt_max in ANY, gate in ANY, dt in ANY, wc in ANY,
    ) {
        let p = FaultPolicy { strict, dt_min, dt_max, innovation_gate: gate };
        let _ = p.validate(dt, wc);
        let _ = FaultPolicy::for_period(dt).validate(dt, wc);
    }

    #[test]
    fn from_flat_never_panics(data in prop_oneof![
        prop::collection::vec(ANY, 0..160),
        // the right length and version, everything else arbitrary
        prop::collection::vec(ANY, warm_snapshot().len()).prop_map(|mut v| {
            v[0] = warm_snapshot()[0];
            v
        }),
    ]) {
        if let Ok(mut c) = Controller::from_flat(&data) {
            let z = Vector3::zeros();
            let _ = c.step_at(&z, &z, &z, &z, None);
        }
    }

    #[test]
    fn step_at_never_panics(
        ra in robot_args(), ga in gain_args(), dt in ANY, k in kind(),
        steps in prop::collection::vec(
            (any3(), any3(), any3(), any3(), proptest::option::of(ANY)), 1..12),
    ) {
        let r = robot_from(ra).unwrap_or_default();
        let g = gains_from(ga).unwrap_or_default();
        let opts = ControllerOptions { dt, observer: k, rejection: true, noise: Vector3::zeros(), latency: None, latency_time: None, torque_limit: f64::INFINITY, braking: None };
        let Ok(mut c) = Controller::new(r, g, opts) else { return Ok(()) };
        for (y, p, v, a, t) in steps {
            let _ = c.step_at(&y.into(), &p.into(), &v.into(), &a.into(), t);
        }
        let b = c.to_flat();
        let _ = Controller::from_flat(&b);
    }

    /// The options of the boundary form, the latency compensation and the torque limit, with
    /// any values: refused or accepted, never a panic; an accepted controller round-trips.
    #[test]
    fn new_options_never_panic(
        noise in any3(), latency in proptest::option::of(0usize..80), limit in ANY, braking in proptest::option::of(any3()),
        boundary in any::<bool>(), latency_time in proptest::option::of(prop_oneof![ANY, 0.0f64..0.07]),
        steps in prop::collection::vec((any3(), any3(), proptest::option::of(ANY)), 1..12),
    ) {
        let opts = ControllerOptions {
            observer: if boundary { ObserverKind::Boundary } else { ObserverKind::Implicit },
            noise: noise.into(),
            latency,
            latency_time,
            torque_limit: limit,
            braking: braking.map(Vector3::from),
            ..ControllerOptions::default()
        };
        let Ok(mut c) = Controller::new(Robot::paper(), Gains::paper(), opts) else { return Ok(()) };
        let z = Vector3::zeros();
        for (y, p, t) in steps {
            let _ = c.step_at(&y.into(), &p.into(), &z, &z, t);
            c.set_applied_force(&c.last_force());
        }
        let flat = c.to_flat();
        let d = Controller::from_flat(&flat);
        prop_assert!(d.is_ok(), "{d:?}");
        prop_assert_eq!(bits(&d.unwrap().to_flat()), bits(&flat));
    }

    // --- what is accepted gives finite outputs ----------------------------------------------

    #[test]
    fn robot_ok_means_finite(ra in robot_args()) {
        if let Ok(r) = robot_from(ra) {
            let out = robot_outputs(&r);
            prop_assert!(all_finite(&out), "Robot::new{ra:?} -> {out:?}");
        }
    }

    #[test]
    fn gains_ok_means_finite(ga in gain_args(), wn in loose3(), zeta in loose3()) {
        if let Ok(g) = gains_from(ga) {
            prop_assert!(all_finite(&gains_outputs(&g)));
        }
        if let Ok(g) = Gains::from_bandwidth(wn, zeta) {
            prop_assert!(all_finite(&gains_outputs(&g)),
                "from_bandwidth({wn:?}, {zeta:?}) -> {g:?}");
        }
    }

    #[test]
    fn butterworth_ok_means_finite(wc in loose3(), dt in loose(), u in bounded3(1e6)) {
        if let Ok(mut f) = Butterworth3::new(wc, dt) {
            let coeffs = butterworth_coefficients(&f);
            prop_assert!(all_finite(&coeffs), "Butterworth3::new({wc:?}, {dt:?}) -> {coeffs:?}");
            let y = f.step(&u);
            prop_assert!(all_finite(y.as_slice()));
        }
    }

    #[test]
    fn uncertainty_ok_means_valid(r in physical_robot(), dm in any3(), dmu in any3()) {
        if let Ok(u) = Uncertainty::new(&r, dm, dmu) {
            let (m, mu) = (r.inertia() + u.dm, r.friction() + u.dmu);
            for i in 0..3 {
                prop_assert!(m[i] > 0.0 && m[i].is_finite() && mu[i] >= 0.0 && mu[i].is_finite(),
                    "M + dM = {m:?}, mu + dmu = {mu:?}");
            }
        }
    }

    #[test]
    fn fault_policy_ok_means_documented_ranges(
        dt_min in ANY, dt_max in ANY, gate in ANY, dt in ANY, wc in ANY,
    ) {
        let p = FaultPolicy { strict: false, dt_min, dt_max, innovation_gate: gate };
        if p.validate(dt, wc).is_ok() {
            // documented: 0 < dt_min <= dt <= dt_max < pi / max(cutoff), gate > 0
            prop_assert!(0.0 < dt_min && dt_min <= dt && dt <= dt_max, "{p:?} dt = {dt}");
            prop_assert!(dt_max < std::f64::consts::PI / wc, "{p:?} cutoff = {wc}");
            prop_assert!(gate > 0.0);
        }
    }

    #[test]
    fn controller_ok_means_finite(
        ra in robot_args(), ga in gain_args(), dt in loose(), k in kind(), y in bounded3(1.0),
    ) {
        let (Ok(r), Ok(g)) = (robot_from(ra), gains_from(ga)) else { return Ok(()) };
        let opts = ControllerOptions { dt, observer: k, rejection: true, noise: Vector3::zeros(), latency: None, latency_time: None, torque_limit: f64::INFINITY, braking: None };
        let Ok(mut c) = Controller::new(r, g, opts)
        else { return Ok(()) };
        prop_assert!(all_finite(&controller_outputs(&c)));
        let z = Vector3::zeros();
        for _ in 0..3 {
            checked_step(&mut c, &y, &z, &z, &z, None)?;
        }
    }

    #[test]
    fn observer_ok_means_finite(
        r in physical_robot(), c in loose3(), dt in loose(), k in kind(), y in bounded3(1.0),
        tau in bounded3(10.0),
    ) {
        let Ok(gains) = ObserverGains::new(c, c, c) else { return Ok(()) };
        let Ok(mut o) = Observer::new(&r, gains, dt, k) else { return Ok(()) };
        for _ in 0..3 {
            let s = o.update(&y, &tau);
            let all = flat(&[s, o.x1(), o.x2()]);
            prop_assert!(all_finite(&all), "Observer gains {c:?}, dt {dt}: {all:?}");
        }
    }

    #[test]
    fn paper_plant_ok_means_finite(
        ra in robot_args(), dm in any3(), dmu in any3(), d in disturbance(), integ in integrator(),
        substeps in 0usize..32, dt in loose(), tau in bounded3(1.0),
    ) {
        let r = robot_from(ra).unwrap_or_default();
        let Ok(u) = Uncertainty::new(&r, dm, dmu) else { return Ok(()) };
        let config =
            PaperPlantConfig { uncertainty: u, disturbance: d, integrator: integ, substeps };
        let Ok(mut p) = PaperPlant::new(&r, config, dt) else { return Ok(()) };
        p.reset(&Vector3::zeros(), &Vector3::zeros());
        for _ in 0..3 {
            let g = p.lumped_disturbance(&tau);
            p.advance(&tau);
            let all = flat(&[g, p.pose(), p.velocity()]);
            prop_assert!(all_finite(&all), "PaperPlant with dt {dt}, {r:?}: {all:?}");
        }
    }

    #[test]
    fn from_flat_ok_round_trips_and_steps_finite(
        edits in prop::collection::vec((0usize..1000, ANY), 0..6),
        len_change in prop_oneof![Just(0i32), -2i32..=2],
    ) {
        let mut data = warm_snapshot();
        let n = data.len();
        for (i, x) in edits {
            data[i % n] = x;
        }
        let new_len = (n as i32 + len_change).max(0) as usize;
        data.resize(new_len, 0.0);
        if let Ok(mut c) = Controller::from_flat(&data) {
            // every value kept (-0.0 flags and counters read as 0.0)
            let back = c.to_flat();
            prop_assert!(back.iter().zip(&data).all(|(a, b)| a == b || (a.is_nan() && b.is_nan())),
                "{back:?} != {data:?}");
            prop_assert!(all_finite(&controller_outputs(&c)));
            let z = Vector3::zeros();
            checked_step(&mut c, &z, &Vector3::new(0.1, 0.0, 0.0), &z, &z, None)?;
        }
    }

    /// Plants in physical ranges stay bounded under bounded forces, or are rejected at
    /// construction when the integration cannot be stable (as `WheeledPlant::new` does). With
    /// friction >= 0 the exact velocity obeys |v(t)| <= |v0| + int |tau| / M dt; a stable
    /// integrator stays within it up to rounding, an unstable one grows without bound.
    #[test]
    fn paper_plant_physical(
        r in physical_robot(), dm in prop::array::uniform3(gain(10.0)),
        dmu in prop::array::uniform3(gain(10.0)), integ in integrator(), substeps in 1usize..20,
        dt in log_range(1e-4, 1e-2), taus in prop::collection::vec(bounded3(1e3), 1..100),
    ) {
        let u = Uncertainty::new(&r, dm, dmu).unwrap();
        let m_true = r.inertia() + u.dm;
        let config = PaperPlantConfig {
            uncertainty: u, disturbance: Disturbance::None, integrator: integ, substeps,
        };
        let Ok(mut p) = PaperPlant::new(&r, config, dt) else { return Ok(()) };
        let v0 = Vector3::new(0.1, -0.1, 0.01);
        p.reset(&Vector3::zeros(), &v0);
        let mut bound = v0.abs();
        for (k, tau) in taus.iter().enumerate() {
            p.advance(tau);
            bound += dt * tau.abs().component_div(&m_true);
            let v = p.velocity();
            prop_assert!(all_finite(p.pose().as_slice()) && all_finite(v.as_slice()),
                "{r:?}, dt {dt}, {substeps} substeps, {integ:?}: {v:?}");
            for i in 0..3 {
                prop_assert!(v[i].abs() <= 1.5 * bound[i] + 1e-12,
                    "{r:?}, dm {dm:?}, dmu {dmu:?}, dt {dt}, {substeps} substeps, {integ:?}: \
                     |v| = {} > bound {} after {} periods", v[i].abs(), bound[i], k + 1);
            }
        }
    }

    // --- step_at on valid controllers -------------------------------------------------------

    /// Arbitrary measurements, references and timestamps: an error leaves the state untouched,
    /// a fault holds the last force, finite inputs give a finite force (whole finite range).
    #[test]
    fn step_at_arbitrary_inputs(
        strict in any::<bool>(), k in kind(),
        steps in prop::collection::vec(
            (measurement(), any3(), any3(), any3(), proptest::option::of(ANY)), 1..16),
    ) {
        let opts = ControllerOptions { observer: k, ..ControllerOptions::default() };
        let mut c = Controller::new(Robot::paper(), Gains::paper(), opts).unwrap();
        let mut policy = *c.policy();
        policy.strict = strict;
        c.set_policy(policy).unwrap();
        for (y, p, v, a, t) in steps {
            let last = c.last_force();
            let tau = checked_step(&mut c, &y, &p.into(), &v.into(), &a.into(), t)?;
            if let Some(tau) = tau {
                if !all_finite(y.as_slice()) {
                    prop_assert_eq!(tau, last, "a sensor fault must hold the last force");
                    prop_assert!(c.status() & adrc_core::status::MEASUREMENT_INVALID != 0);
                }
            }
        }
    }

    /// The brief's invariant on the whole finite range, with the paper's controller.
    #[test]
    fn step_at_finite_inputs_give_finite_outputs(
        steps in prop::collection::vec((finite3(), finite3()), 1..6),
    ) {
        let mut c = default_controller();
        let z = Vector3::zeros();
        for (y, p) in steps {
            checked_step(&mut c, &y, &p, &z, &z, None)?;
        }
    }

    /// Physical parameters and bounded inputs, with timestamps moving forward by jittered,
    /// equal or huge intervals: every output finite.
    #[test]
    fn step_at_physical(
        r in physical_robot(), g in physical_gains(), dt in log_range(1e-4, 1e-2), k in kind(),
        steps in prop::collection::vec(
            (prop_oneof![Just(Vector3::zeros()), bounded3(1e3)], bounded3(1e3), bounded3(1e3),
             bounded3(1e3), 0.0..5.0f64), 1..40),
    ) {
        let opts = ControllerOptions { dt, observer: k, rejection: true, noise: Vector3::zeros(), latency: None, latency_time: None, torque_limit: f64::INFINITY, braking: None };
        let Ok(mut c) = Controller::new(r, g, opts)
        else { return Ok(()) };
        let mut t = 0.0;
        for (y, p, v, a, jump) in steps {
            t += jump * dt + if jump > 4.9 { 1e3 } else { 0.0 };
            checked_step(&mut c, &y, &p, &v, &a, Some(t))?;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Smallest failing inputs found by the properties above, pinned so that every run reports them

#[test]
fn tiny_positive_c3_keeps_the_controller_finite() {
    // C3 dt^2 / g underflows: the implicit observer multiplies 0 by 1/h = inf.
    for c3 in [f64::MIN_POSITIVE, 1e-310] {
        let g = Gains::new(
            [250.0; 3], [15.0; 3], [c3; 3], [20.0; 3], [25.0; 3], [10.0; 3],
        );
        let mut c =
            Controller::new(Robot::paper(), g.unwrap(), ControllerOptions::default()).unwrap();
        let z = Vector3::zeros();
        let tau = c
            .step_at(&z, &Vector3::new(0.1, 0.0, 0.0), &z, &z, None)
            .unwrap();
        assert!(all_finite(tau.as_slice()), "C3 = {c3:e}: tau = {tau:?}");
    }
}

#[test]
fn accepted_robot_parameters_give_a_finite_inertia() {
    let p = Robot::paper();
    for (r, d1) in [(1e-200, p.d1()), (p.wheel_radius(), 1e300)] {
        if let Ok(robot) = Robot::new(p.mass(), r, d1, p.d2(), 0.1, 1e-4, [1.0; 3]) {
            let m = robot.inertia();
            assert!(
                all_finite(m.as_slice()),
                "r = {r:e}, d1 = {d1:e}: M = {m:?}"
            );
        }
    }
}

#[test]
fn accepted_bandwidth_gains_are_finite() {
    if let Ok(g) = Gains::from_bandwidth([1e200; 3], [1.0; 3]) {
        assert!(all_finite(&gains_outputs(&g)), "{g:?}");
    }
}

#[test]
fn accepted_butterworth_has_finite_coefficients() {
    for (wc, dt) in [(5e-324, 1e-3), (1e-300, 1e300)] {
        if let Ok(f) = Butterworth3::new([wc; 3], dt) {
            let c = butterworth_coefficients(&f);
            assert!(all_finite(&c), "cutoff {wc:e}, dt {dt:e}: {c:?}");
        }
    }
}

#[test]
fn accepted_stiff_paper_plant_stays_finite() {
    // mu / M = 1e4 1/s with h = 10 ms: RK4 is unstable, yet the plant is accepted.
    let r = Robot::new(1e-2, 0.03, 0.255, 0.085, 0.157, 1e-9, [100.0; 3]).unwrap();
    let config = PaperPlantConfig {
        substeps: 1,
        ..Default::default()
    };
    if let Ok(mut p) = PaperPlant::new(&r, config, 1e-2) {
        p.reset(&Vector3::zeros(), &Vector3::new(1.0, 0.0, 0.0));
        for _ in 0..100 {
            p.advance(&Vector3::new(1.0, 0.0, 0.0));
        }
        assert!(all_finite(p.pose().as_slice()), "pose {:?}", p.pose());
    }
}

#[test]
fn fault_policy_with_a_nan_period_is_rejected() {
    // dt = NaN: every comparison with dt is false, so validate() says Ok (even with
    // dt_min > dt_max); likewise a NaN cut-off disables the Nyquist check.
    let p = FaultPolicy {
        strict: false,
        dt_min: 0.5,
        dt_max: 1.0,
        innovation_gate: 1.0,
    };
    assert!(
        p.validate(0.75, f64::NAN).is_err(),
        "{p:?} accepted with cutoff = NaN"
    );
    let q = FaultPolicy {
        dt_min: 1.0,
        dt_max: 0.5,
        ..p
    };
    assert!(
        q.validate(f64::NAN, 1.0).is_err(),
        "{q:?} accepted with dt = NaN"
    );
}

#[test]
fn accepted_extreme_parameters_give_finite_forces() {
    let z = Vector3::zeros();
    let y = Vector3::new(1.0, 0.0, 0.0);
    let p = Robot::paper();
    let heavy = Robot::new(1e308, p.wheel_radius(), p.d1(), p.d2(), 0.1, 1e-4, [1.0; 3]);
    let stiff = Gains::new(
        [250.0; 3], [15.0; 3], [2.5; 3], [20.0; 3], [1e308; 3], [10.0; 3],
    );
    // Extreme values are now rejected at construction (magnitude bounds); whatever is
    // accepted must give finite forces.
    let cases = [(heavy, Ok(Gains::paper())), (Ok(p), stiff)];
    for (robot, gains) in cases
        .into_iter()
        .filter_map(|(r, g)| Some((r.ok()?, g.ok()?)))
    {
        let mut c = Controller::new(robot, gains, ControllerOptions::default()).unwrap();
        let tau = c.step_at(&y, &z, &z, &z, None).unwrap();
        assert!(
            all_finite(tau.as_slice()),
            "{robot:?} {gains:?}: tau = {tau:?}"
        );
    }
}
