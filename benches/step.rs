//! Per-step costs of the core: `cargo bench -p adrc-core`.
//!
//! Seeded inputs (a fixed pseudo-random measurement stream), each component on its own, the full
//! controller step in both observer forms, a closed-loop step, and a "floor": the same implicit
//! controller step hand-written on plain `[f64; 3]` arrays in the unfolded form. The controller
//! and closed-loop benches run twice: the AVX copy of the kernel and the portable one.

use std::hint::black_box;

use adrc_core::{
    Butterworth3, Controller, ControllerOptions, Disturbance, Gains, Integrator, Observer,
    ObserverKind, PaperPlant, PaperPlantConfig, Plant, Robot,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

/// A small xorshift generator: the measurement noise of the benches, seeded.
fn stream(n: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = seed;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..n)
        .map(|_| Vector3::new(next(), next(), next()) * 1e-3)
        .collect()
}

/// The implicit controller step on plain arrays, from `docs/model.md` (the floor).
struct Scalar {
    dt: f64,
    m: [f64; 3],
    mu: [f64; 3],
    b: [f64; 3],
    inv_g: [f64; 3],
    inv_a: [f64; 3],
    h: [f64; 3],
    inv_h: [f64; 3],
    m_c3: [f64; 3],
    c2: [f64; 3],
    c3: [f64; 3],
    k1: [f64; 3],
    k2: [f64; 3],
    bq: [[f64; 5]; 3],
    z: [[f64; 2]; 3],
    x1: [f64; 3],
    x2: [f64; 3],
    tau: [f64; 3],
}

impl Scalar {
    fn new(robot: &Robot, gains: &Gains, dt: f64) -> Self {
        let m: [f64; 3] = robot.inertia().into();
        let mu: [f64; 3] = robot.friction().into();
        let (c1, c2, c3) = (gains.observer.c1, gains.observer.c2, gains.observer.c3);
        let g = [0, 1, 2].map(|i| 1.0 + mu[i] / m[i] * dt);
        let bq = [0, 1, 2].map(|i| {
            let c = adrc_core::Biquad::butterworth(gains.cutoff[i], dt).unwrap();
            [c.b0, c.b1, c.b2, c.a1, c.a2]
        });
        Self {
            dt,
            m,
            mu,
            b: m.map(|x| 1.0 / x),
            inv_g: g.map(|x| 1.0 / x),
            inv_a: [0, 1, 2].map(|i| 1.0 / (1.0 + c1[i] * dt + c2[i] * dt * dt / g[i])),
            h: [0, 1, 2].map(|i| c3[i] * dt * dt / g[i]),
            inv_h: [0, 1, 2].map(|i| g[i] / (c3[i] * dt * dt)),
            m_c3: [0, 1, 2].map(|i| m[i] * c3[i]),
            c2: c2.into(),
            c3: c3.into(),
            k1: gains.k1.into(),
            k2: gains.k2.into(),
            bq,
            z: [[0.0; 2]; 3],
            x1: [0.0; 3],
            x2: [0.0; 3],
            tau: [0.0; 3],
        }
    }

    #[inline]
    fn step(&mut self, y: &[f64; 3], p: &[f64; 3], v: &[f64; 3], a: &[f64; 3]) -> [f64; 3] {
        let dt = self.dt;
        for i in 0..3 {
            let bt = self.b[i] * self.tau[i];
            let w = y[i] - self.x1[i] - dt * (self.x2[i] + dt * bt) * self.inv_g[i];
            let h = self.h[i];
            let (e, s) = if h > 0.0 && w.abs() <= h {
                (0.0, w * self.inv_h[i])
            } else {
                let s = if w > 0.0 {
                    1.0
                } else if w < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                ((w - h * s) * self.inv_a[i], s)
            };
            self.x2[i] = (self.x2[i] + dt * (bt + self.c2[i] * e + self.c3[i] * s)) * self.inv_g[i];
            self.x1[i] = y[i] - e;
            let q = &self.bq[i];
            let z = &mut self.z[i];
            let yf = q[0] * s + z[0];
            z[0] = q[1] * s - q[3] * yf + z[1];
            z[1] = q[2] * s - q[4] * yf;
            let u = a[i] - self.k1[i] * (y[i] - p[i]) - self.k2[i] * (self.x2[i] - v[i]);
            self.tau[i] = self.mu[i] * self.x2[i] + self.m[i] * u - self.m_c3[i] * yf;
        }
        self.tau
    }
}

fn benches(c: &mut Criterion) {
    let robot = Robot::paper();
    let gains = Gains::paper();
    let dt = 1e-3;
    let ys = stream(4096, 0x5eed);
    let target = Vector3::new(-0.2, 0.2, 0.0);
    let z = Vector3::zeros();

    let mut group = c.benchmark_group("component");
    let mut f = Butterworth3::new(gains.cutoff.into(), dt).unwrap();
    let mut k = 0;
    group.bench_function("butterworth3_step", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(f.step(black_box(&ys[k])))
        })
    });
    for kind in [ObserverKind::Implicit, ObserverKind::Explicit] {
        let mut o = Observer::new(&robot, gains.observer, dt, kind).unwrap();
        group.bench_function(format!("observer_update_{}", kind.name()), |b| {
            b.iter(|| {
                k = (k + 1) & 4095;
                black_box(o.update(black_box(&ys[k]), black_box(&z)))
            })
        });
    }
    let mut p = PaperPlant::new(&robot, PaperPlantConfig::default(), dt).unwrap();
    // Constant (zero) disturbance: the force is held over the period, the sub-steps are the
    // integrator's linear map.
    group.bench_function("paper_plant_advance_rk4_10", |b| {
        b.iter(|| p.advance(black_box(0), black_box(&Vector3::new(0.1, 0.2, 0.0))))
    });
    group.finish();

    let mut group = c.benchmark_group("controller_step");
    for kind in [ObserverKind::Implicit, ObserverKind::Explicit] {
        let opts = ControllerOptions {
            observer: kind,
            ..Default::default()
        };
        for portable in [false, true] {
            let mut ctrl = Controller::new(robot, gains, opts).unwrap();
            ctrl.set_portable(portable);
            let name = format!("{}{}", kind.name(), if portable { "_portable" } else { "" });
            group.bench_function(name, |b| {
                b.iter(|| {
                    k = (k + 1) & 4095;
                    black_box(ctrl.step(black_box(&ys[k]), &target, &z, &z))
                })
            });
        }
    }
    let mut floor = Scalar::new(&robot, &gains, dt);
    let ys_arr: Vec<[f64; 3]> = ys.iter().map(|v| (*v).into()).collect();
    let (t, zz) = ([-0.2, 0.2, 0.0], [0.0; 3]);
    group.bench_function("scalar_floor_implicit", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(floor.step(black_box(&ys_arr[k]), &t, &zz, &zz))
        })
    });
    group.finish();

    let mut group = c.benchmark_group("closed_loop_step");
    let constant = Disturbance::Constant(Vector3::new(2.0, 0.0, 0.0));
    // A disturbance that changes within the period: evaluated at every sub-step.
    let sine = Disturbance::Sine {
        amplitude: Vector3::new(2.0, 1.0, 0.0),
        omega: Vector3::new(3.0, 5.0, 1.0),
        phase: Vector3::zeros(),
    };
    for (name, integrator, disturbance) in [
        ("euler_10", Integrator::SemiImplicitEuler, &constant),
        ("rk4_10", Integrator::Rk4, &constant),
        ("rk4_10_sine_disturbance", Integrator::Rk4, &sine),
    ] {
        let cfg = PaperPlantConfig {
            integrator,
            disturbance: disturbance.clone(),
            ..Default::default()
        };
        for portable in [false, true] {
            let mut plant = PaperPlant::new(&robot, cfg.clone(), dt).unwrap();
            let mut ctrl = Controller::new(robot, gains, ControllerOptions::default()).unwrap();
            ctrl.set_portable(portable);
            let mut step = 0usize;
            let name = format!("{name}{}", if portable { "_portable" } else { "" });
            group.bench_function(name, |b| {
                b.iter(|| {
                    let tau = ctrl.step(&plant.pose(), &target, &z, &z);
                    plant.advance(step, &tau);
                    step += 1;
                    black_box(tau)
                })
            });
        }
    }
    group.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
