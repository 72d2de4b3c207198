//! Property tests of the core's invariants (proptest; `PROPTEST_CASES` sets the count).

use adrc_core::{
    Biquad, Controller, ControllerOptions, Disturbance, Gains, Kinematics, Observer, ObserverGains,
    ObserverKind, PaperPlant, PaperPlantConfig, Plant, Robot,
};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn robot() -> impl Strategy<Value = Robot> {
    (
        0.5..50.0f64,
        0.01..0.3f64,
        0.0..0.6f64,
        0.01..0.6f64,
        0.01..5.0f64,
        1e-6..1e-2f64,
        0.0..10.0f64,
    )
        .prop_map(|(m, r, d1, d2, ip, iw, mu)| {
            Robot::new(m, r, d1, d2, ip, iw, [mu, 0.7 * mu, 0.1 * mu]).unwrap()
        })
}

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

proptest! {
    #[test]
    fn pseudo_inverse_is_left_inverse(r in robot()) {
        let k = Kinematics::new(&r);
        let p = k.pseudo_inverse() * k.jacobian() / r.wheel_radius();
        prop_assert!((p - Matrix3::identity()).abs().max() < 1e-12);
    }

    #[test]
    fn allocation_round_trip_and_power(r in robot(), f in vec3(100.0), nu in vec3(5.0), th in -7.0..7.0f64) {
        let k = Kinematics::new(&r);
        let tw = k.wheel_torques_world(&f, th);
        let back = adrc_core::body_to_world(&k.body_force(&tw), th);
        prop_assert!((back - f).norm() <= 1e-9 * (1.0 + f.norm()));
        let fb = adrc_core::world_to_body(&f, th);
        let p = tw.dot(&k.wheel_rates(&nu));
        prop_assert!((p - fb.dot(&nu)).abs() <= 1e-9 * (1.0 + fb.norm() * nu.norm()));
    }

    #[test]
    fn butterworth_dc_gain_and_stability(frac in 1e-5..0.9f64, dt in 1e-5..1e-2f64) {
        let wc = frac * std::f64::consts::PI / dt; // every cut-off below Nyquist, none rejected
        let c = Biquad::butterworth(wc, dt).unwrap();
        // Poles inside the unit circle: |a2| < 1 and |a1| < 1 + a2 (Jury).
        prop_assert!(c.a2.abs() < 1.0 && c.a1.abs() < 1.0 + c.a2);
        // DC gain 1: b0 + b1 + b2 = 1 + a1 + a2 up to rounding.
        let (num, den) = (c.b0 + c.b1 + c.b2, 1.0 + c.a1 + c.a2);
        prop_assert!((num - den).abs() < 1e-14 * (1.0 + c.a1.abs() + c.a2.abs()));
    }

    /// The implicit update solves its own equations: the residuals of section 4.1 vanish and the
    /// sign term is an element of Sign(e).
    #[test]
    fn implicit_update_solves_the_inclusion(
        r in robot(), dt in 1e-4..5e-3f64, c1 in 0.0..500.0f64, c2 in 0.0..50.0f64, c3 in 0.0..20.0f64,
        x1 in vec3(1.0), x2 in vec3(1.0), y in vec3(1.0), tau in vec3(50.0),
    ) {
        let gains = ObserverGains::new([c1; 3], [c2; 3], [c3; 3]).unwrap();
        let mut o = Observer::new(&r, gains, dt, ObserverKind::Implicit).unwrap();
        o.reset(&x1, &x2);
        let s = o.update(&y, &tau);
        let (m, mu) = (r.inertia(), r.friction());
        let e = y - o.x1();
        for i in 0..3 {
            prop_assert!(s[i].abs() <= 1.0);
            if e[i] != 0.0 {
                prop_assert_eq!(s[i], e[i].signum());
            }
            let r1 = o.x1()[i] - (x1[i] + dt * (o.x2()[i] + c1 * e[i]));
            let r2 = o.x2()[i]
                - (x2[i] + dt * (-mu[i] / m[i] * o.x2()[i] + tau[i] / m[i] + c2 * e[i] + c3 * s[i]));
            prop_assert!(r1.abs() < 1e-12 && r2.abs() < 1e-10, "{r1} {r2}");
        }
    }

    /// Under any constant disturbance inside the C3 bound the implicit closed loop settles on the
    /// target with the estimate equal to the disturbance.
    #[test]
    fn implicit_loop_rejects_constant_disturbance(r in robot(), f in vec3(1.0)) {
        let m = r.inertia();
        let delta = f.component_mul(&m) * 2.0; // |M^-1 delta| <= 2 < C3 = 2.5
        let opts = ControllerOptions::default();
        let mut c = Controller::new(r, Gains::paper(), opts).unwrap();
        let cfg = PaperPlantConfig { disturbance: Disturbance::Constant(delta), ..Default::default() };
        let mut p = PaperPlant::new(&r, cfg, opts.dt).unwrap();
        let z = Vector3::zeros();
        c.reset(&z, &z);
        p.reset(&z, &z);
        for _ in 0..30_000 {
            let tau = c.step(&p.pose(), &z, &z, &z);
            p.advance(&tau);
        }
        prop_assert!(p.pose().norm() < 1e-6, "{}", p.pose());
        prop_assert!((c.disturbance() - delta).norm() < 1e-6 * (1.0 + delta.norm()));
    }
}
