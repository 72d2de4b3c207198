//! The full controller step (observer + filter + law, 3 axes) and its scalar floor:
//! `cargo bench -p adrc-core --bench controller`.
//!
//! The three observer forms (explicit, implicit, boundary layer), each in the kernel's AVX copy (where the CPU has AVX) and its portable
//! copy, and a "floor": the same implicit step hand-written on plain `[f64; 3]` arrays in the
//! textbook (unfolded) form of `docs/model.md`; and the baselines, the linear ADRC and the PID.

use std::hint::black_box;

use adrc_core::{
    Control, Controller, ControllerOptions, Gains, LinearAdrc, LinearGains, ObserverKind, Pid,
    PidGains, Robot,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

mod common;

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

fn bench(c: &mut Criterion) {
    let robot = Robot::paper();
    let gains = Gains::paper();
    let ys = common::stream(4096, 0x5eed);
    let target = Vector3::new(-0.2, 0.2, 0.0);
    let z = Vector3::zeros();
    let mut k = 0;
    let mut group = c.benchmark_group("controller_step");
    for kind in [
        ObserverKind::Implicit,
        ObserverKind::Explicit,
        ObserverKind::Boundary,
    ] {
        // The boundary form with a declared 10 µm / 0.1 mrad noise (docs/model.md 4.2).
        let noise = if kind == ObserverKind::Boundary {
            Vector3::new(1e-5, 1e-5, 1e-4)
        } else {
            Vector3::zeros()
        };
        let opts = ControllerOptions {
            observer: kind,
            noise,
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
    // Latency compensation (docs/model.md 6.1): 2, 20 and 64 periods declared.
    for latency in [2, 20, 64] {
        let opts = ControllerOptions {
            latency: Some(latency),
            ..Default::default()
        };
        let mut ctrl = Controller::new(robot, gains, opts).unwrap();
        group.bench_function(format!("implicit_latency_{latency}"), |b| {
            b.iter(|| {
                k = (k + 1) & 4095;
                black_box(ctrl.step(black_box(&ys[k]), &target, &z, &z))
            })
        });
    }
    // A fractional latency, 20.5 periods declared in seconds: the partial period besides.
    let opts = ControllerOptions {
        latency_time: Some(20.5 * common::DT),
        ..Default::default()
    };
    let mut ctrl = Controller::new(robot, gains, opts).unwrap();
    group.bench_function("implicit_latency_20.5", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(ctrl.step(black_box(&ys[k]), &target, &z, &z))
        })
    });
    // Torque limit (docs/model.md 6.2): conditioning and scaling on every step.
    let opts = ControllerOptions {
        torque_limit: 1.5,
        ..Default::default()
    };
    let mut ctrl = Controller::new(robot, gains, opts).unwrap();
    group.bench_function("implicit_torque_limit", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(ctrl.step(black_box(&ys[k]), &target, &z, &z))
        })
    });
    let mut floor = Scalar::new(&robot, &gains, common::DT);
    let ys_arr: Vec<[f64; 3]> = ys.iter().map(|v| (*v).into()).collect();
    let (t, zz) = ([-0.2, 0.2, 0.0], [0.0; 3]);
    group.bench_function("scalar_floor_implicit", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(floor.step(black_box(&ys_arr[k]), &t, &zz, &zz))
        })
    });
    // The baselines behind the same trait (docs/model.md section 11).
    let mut ladrc = LinearAdrc::new(
        &robot,
        LinearGains::new([200.0; 3], [20.0; 3]).unwrap(),
        common::DT,
    )
    .unwrap();
    group.bench_function("linear_adrc", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(Control::step(
                &mut ladrc,
                black_box(&ys[k]),
                &target,
                &z,
                &z,
            ))
        })
    });
    let mut pid = Pid::new(
        &robot,
        PidGains::from_bandwidth([20.0; 3], 10.0).unwrap(),
        common::DT,
    )
    .unwrap();
    group.bench_function("pid", |b| {
        b.iter(|| {
            k = (k + 1) & 4095;
            black_box(Control::step(&mut pid, black_box(&ys[k]), &target, &z, &z))
        })
    });
    group.finish();
}

criterion_group!(controller, bench);
criterion_main!(controller);
