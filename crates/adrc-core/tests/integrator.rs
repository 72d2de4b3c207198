//! The wheeled plant's linearly implicit integrator (ROS2, the default) against the first
//! formulation (RK4 with explicit sub-steps), `docs/plant.md` section 6.

use adrc_core::{
    simulate, Contact, Controller, ControllerOptions, Gains, Motor, Plant, Reference, Robot,
    Sensors, WheeledIntegrator, WheeledPlant, WheeledPlantConfig,
};
use nalgebra::Vector3;

const DT: f64 = 1e-3;

fn with(base: WheeledPlantConfig, integrator: WheeledIntegrator, substeps: usize) -> WheeledPlant {
    let cfg = WheeledPlantConfig {
        integrator,
        substeps,
        ..base
    };
    WheeledPlant::new(&Robot::paper(), cfg, DT).unwrap()
}

/// The defaults with the paper's sensor set (the CLI's): encoders for x and y, IMU for theta.
fn paper_sensors() -> WheeledPlantConfig {
    WheeledPlantConfig {
        sensors: Sensors {
            source: adrc_core::PoseSource::OdometryImu,
            ..Sensors::default()
        },
        ..WheeledPlantConfig::default()
    }
}

fn ideal() -> WheeledPlantConfig {
    WheeledPlantConfig {
        sensors: Sensors::ideal(),
        ..WheeledPlantConfig::default()
    }
}

/// Pose and wheel-rate history of an open-loop run: `input(k, plant)` advances one period.
fn open_loop(
    mut p: WheeledPlant,
    v0: Vector3<f64>,
    n: usize,
    input: &dyn Fn(usize, &mut WheeledPlant),
) -> Vec<[f64; 7]> {
    p.reset(&Vector3::zeros(), &v0);
    (0..n)
        .map(|k| {
            input(k, &mut p);
            let (q, w) = (p.pose(), p.wheel_rates());
            [q[0], q[1], q[2], w[0], w[1], w[2], w[3]]
        })
        .collect()
}

/// Largest |difference| of pose (m, m, rad) and wheel rates (rad/s) over two histories.
fn max_diff(a: &[[f64; 7]], b: &[[f64; 7]]) -> [f64; 2] {
    let mut out = [0.0f64; 2];
    for (x, y) in a.iter().zip(b) {
        for j in 0..7 {
            let k = usize::from(j >= 3);
            out[k] = out[k].max((x[j] - y[j]).abs());
        }
    }
    out
}

/// The cubic rest-to-rest move of the paper's experiment: (0, 0, 0) to (-0.5, 0.5, 0) in 4 s,
/// then held for 3 s.
fn cubic() -> [Vec<f64>; 3] {
    let (n, t_move) = (7001, 4.0);
    let goal = [-0.5, 0.5, 0.0];
    let (mut p, mut v, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let u = (k as f64 * DT / t_move).min(1.0);
        let s = u * u * (3.0 - 2.0 * u);
        let (sd, sdd) = if u < 1.0 {
            (
                6.0 * u * (1.0 - u) / t_move,
                (6.0 - 12.0 * u) / (t_move * t_move),
            )
        } else {
            (0.0, 0.0)
        };
        for g in goal {
            p.push(g * s);
            v.push(g * sd);
            a.push(g * sdd);
        }
    }
    [p, v, a]
}

fn closed_loop(p: &mut WheeledPlant) -> Vec<[f64; 7]> {
    let [pos, vel, acc] = cubic();
    let r = Reference::new(&pos, &vel, &acc).unwrap();
    let c = Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
    let res = simulate(&c, p, &r, None).unwrap();
    res.pose
        .chunks(3)
        .map(|q| [q[0], q[1], q[2], 0.0, 0.0, 0.0, 0.0])
        .collect()
}

fn frictionless() -> Motor {
    Motor {
        coulomb_friction: 0.0,
        viscous_friction: 0.0,
        ..Motor::default()
    }
}

type Scenario = (
    &'static str,
    Box<dyn Fn(WheeledIntegrator, usize) -> Vec<[f64; 7]>>,
);

fn scenarios() -> Vec<Scenario> {
    let push = |tau: Vector3<f64>| {
        move |i, n| {
            open_loop(with(ideal(), i, n), Vector3::zeros(), 500, &|_, p| {
                p.advance(&tau);
            })
        }
    };
    let c_noripple = Contact {
        ripple: 0.0,
        ..Contact::default()
    };
    let coast_cfg = WheeledPlantConfig {
        contact: c_noripple,
        motor: frictionless(),
        ..ideal()
    };
    // Stall torque per volt at the wheel eta G Kt / R; the breakaway force b F_c at the rim.
    let m = frictionless();
    let fc = c_noripple.rolling_resistance * Robot::paper().mass() * c_noripple.gravity / 4.0;
    let volt = |f: f64| {
        f * Robot::paper().wheel_radius() * m.resistance
            / (m.efficiency * m.gear_ratio * m.torque_constant)
    };
    let breakaway = move |ratio: f64| {
        let v = volt(ratio * c_noripple.breakaway * fc);
        move |i, n| {
            open_loop(with(coast_cfg, i, n), Vector3::zeros(), 1500, &|_, p| {
                p.advance_voltages(&[v; 4]);
            })
        }
    };
    vec![
        (
            "push forward 5 N",
            Box::new(push(Vector3::new(5.0, 0.0, 0.0))),
        ),
        (
            "push lateral 5 N",
            Box::new(push(Vector3::new(0.0, 5.0, 0.0))),
        ),
        (
            "push yaw 0.2 N m",
            Box::new(push(Vector3::new(0.0, 0.0, 0.2))),
        ),
        (
            "push diagonal 3, -3 N",
            Box::new(push(Vector3::new(3.0, -3.0, 0.0))),
        ),
        (
            "coast from 0.1 m/s (default)",
            Box::new(|i, n| {
                open_loop(
                    with(ideal(), i, n),
                    Vector3::new(0.1, 0.0, 0.0),
                    500,
                    &|_, p| {
                        p.advance(&Vector3::zeros());
                    },
                )
            }),
        ),
        (
            "coast from 0.05 m/s (frictionless motor)",
            Box::new(move |i, n| {
                open_loop(
                    with(coast_cfg, i, n),
                    Vector3::new(0.05, 0.0, 0.0),
                    1000,
                    &|_, p| {
                        p.advance(&Vector3::zeros());
                    },
                )
            }),
        ),
        ("breakaway 0.8 b F_c", Box::new(breakaway(0.8))),
        ("breakaway 2 b F_c", Box::new(breakaway(2.0))),
        (
            "ripple, 6 V",
            Box::new(|i, n| {
                open_loop(with(ideal(), i, n), Vector3::zeros(), 2000, &|_, p| {
                    p.advance_voltages(&[6.0; 4]);
                })
            }),
        ),
        (
            "slip: step of 60 N along x (2.6 a*)",
            Box::new(|i, n| {
                open_loop(with(ideal(), i, n), Vector3::zeros(), 200, &|_, p| {
                    p.advance(&Vector3::new(60.0, 0.0, 0.0));
                })
            }),
        ),
        (
            "closed loop, cubic, ideal sensors",
            Box::new(|i, n| closed_loop(&mut with(ideal(), i, n))),
        ),
        (
            "closed loop, cubic, default plant",
            Box::new(|i, n| closed_loop(&mut with(paper_sensors(), i, n))),
        ),
    ]
}

/// Prints the convergence study of docs/plant.md section 6: `cargo test --profile dev-opt -p
/// adrc-core --test integrator convergence_study -- --ignored --nocapture`.
#[test]
#[ignore]
fn convergence_study() {
    use WheeledIntegrator::{Rk4, Rosenbrock};
    for (name, run) in scenarios() {
        let truth = run(Rk4, 100);
        let mut line = format!("{name:40}");
        for (i, n) in [
            (Rk4, 200),
            (Rk4, 10),
            (Rosenbrock, 1),
            (Rosenbrock, 2),
            (Rosenbrock, 4),
        ] {
            let d = max_diff(&run(i, n), &truth);
            line += &format!(" | {}{n}: {:.2e} {:.2e}", &i.name()[..3], d[0], d[1]);
        }
        println!("{line}");
    }
}

/// Largest |pose| over a history (m or rad): the travel the tolerance is relative to.
fn travel(a: &[[f64; 7]]) -> f64 {
    a.iter()
        .flat_map(|x| x[..3].iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Against RK4 with 100 sub-steps (the truth: RK4 with 200 agrees with it to 1e-10 m in every
/// scenario), the default (ROS2, one sub-step per period) holds every pose within 0.1 % of the
/// travel plus 1 um (1/80 of an encoder count at the rim, 1/500 of the tracker noise), and two sub-steps bring it at least 40 % closer (order 2: 4 times in theory, 3-5
/// times measured), i.e. it converges to the first formulation. Scenarios: pushes along x, y,
/// yaw and a diagonal, coasting, breakaway below and above, the ripple run, slip beyond the
/// traction limit, and the closed-loop paper move with exact sensors.
#[test]
fn rosenbrock_agrees_with_rk4_and_converges_to_it() {
    use WheeledIntegrator::{Rk4, Rosenbrock};
    for (name, run) in scenarios() {
        if name.ends_with("default plant") {
            continue;
        }
        let truth = run(Rk4, 100);
        let e1 = max_diff(&run(Rosenbrock, 1), &truth)[0];
        let e2 = max_diff(&run(Rosenbrock, 2), &truth)[0];
        let tol = 1e-3 * travel(&truth) + 1e-6;
        assert!(e1 <= tol, "{name}: {e1} > {tol}");
        assert!(e2 < 0.6 * e1, "{name}: {e2} vs {e1}");
    }
}

/// The paper's closed-loop move on the default plant with the paper's sensors (x and y by
/// odometry from 2256-count encoders, theta from the IMU): the
/// two integrators give the same trajectories within three encoder counts at the rim, `3 (2
/// pi / 2256) r` = 0.25 mm (and the same in rad on theta). A difference of the integration
/// that moves a wheel across a count edge changes the odometry by a whole count, which the
/// loop then follows; with exact sensors the difference is below 1e-5 m (previous test).
#[test]
fn closed_loop_paper_move_agrees_within_the_encoder_resolution() {
    use WheeledIntegrator::{Rk4, Rosenbrock};
    let base = paper_sensors();
    let a = closed_loop(&mut with(base, Rk4, WheeledIntegrator::RK4_SUBSTEPS));
    let b = closed_loop(&mut with(base, Rosenbrock, 1));
    let count = std::f64::consts::TAU / f64::from(base.sensors.encoder_counts);
    let tol = 3.0 * count * Robot::paper().wheel_radius();
    let d = max_diff(&a, &b)[0];
    assert!(d <= tol, "{d} > {tol}");
}

/// The physics laws are the integrator's business only through accuracy: both reach the same
/// steady state exactly (a Rosenbrock step leaves a fixed point of the dynamics where it is):
/// the top speed at 12 V.
#[test]
fn both_integrators_reach_the_same_top_speed() {
    use WheeledIntegrator::{Rk4, Rosenbrock};
    let c = WheeledPlantConfig {
        contact: Contact::ideal_rollers(),
        ..ideal()
    };
    let speed = |i, n| {
        let mut p = with(c, i, n);
        for _ in 0..1500 {
            p.advance_voltages(&[12.0; 4]);
        }
        p.velocity()[0]
    };
    let (a, b) = (speed(Rk4, 10), speed(Rosenbrock, 1));
    let top = with(c, Rosenbrock, 1).top_speed();
    assert!(
        (a - top).abs() < 1e-6 * top && (b - top).abs() < 1e-6 * top,
        "{a} {b} {top}"
    );
}

/// Cost of a default wheeled Monte-Carlo trial (the paper's 7 s cubic move, the default
/// randomization of `mecanum_adrc.montecarlo.Randomization`, one thread) for both integrators:
/// `cargo test --release -p adrc-core --test integrator monte_carlo_trial_time -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn monte_carlo_trial_time() {
    use adrc_core::{monte_carlo_randomized, AnyPlant, Move, Randomization};
    let [pos, vel, acc] = cubic();
    let r = Reference::new(&pos, &vel, &acc).unwrap();
    let mv = Move::new([0.0; 3], [-0.5, 0.5, 0.0], [0.5, 0.5, 1.47]).unwrap();
    let rnd = Randomization::new(0.2, 0.2, 0.5, 0.1, [0.0; 3], [1e-5, 1e-5, 1e-4])
        .and_then(|x| x.with_rolling(0.5, 0.5))
        .unwrap();
    let c = Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
    let rk4 = WheeledPlantConfig::rk4();
    for (cfg, trials) in [
        (paper_sensors(), 200),
        (
            WheeledPlantConfig {
                integrator: rk4.integrator,
                substeps: rk4.substeps,
                ..paper_sensors()
            },
            40,
        ),
    ] {
        let p = AnyPlant::Wheeled(WheeledPlant::new(&Robot::paper(), cfg, DT).unwrap());
        let t0 = std::time::Instant::now();
        let m = monte_carlo_randomized(&c, &p, &rnd, 0, trials, 0, Some(1), &r, &mv).unwrap();
        let el = t0.elapsed().as_secs_f64();
        let worst = m.iter().fold(0.0f64, |a, t| a.max(t.max_abs_error[2]));
        println!(
            "{} x {}: {trials} trials, {:.2} ms per trial (1 thread), failed {}, worst |theta err| {worst:.2e}",
            cfg.integrator.name(),
            cfg.substeps,
            1e3 * el / trials as f64,
            m.iter().filter(|t| t.failed).count()
        );
    }
}

/// A fixed workload for instruction counts (`valgrind --tool=callgrind`): `WHEELED_PERIODS`
/// control periods (default 0) of the default plant with `WHEELED_INTEGRATOR` ("rosenbrock" or
/// "rk4") under a constant force.
#[test]
#[ignore]
fn fixed_workload() {
    let n: usize = std::env::var("WHEELED_PERIODS").map_or(0, |s| s.parse().unwrap_or(0));
    let integrator: WheeledIntegrator = std::env::var("WHEELED_INTEGRATOR")
        .map_or(Ok(WheeledIntegrator::Rosenbrock), |s| s.parse())
        .unwrap();
    let mut p = with(
        WheeledPlantConfig::default(),
        integrator,
        integrator.default_substeps(),
    );
    let tau = Vector3::new(0.5, 0.5, 0.0);
    for _ in 0..n {
        std::hint::black_box(p.advance(std::hint::black_box(&tau)));
    }
    assert!(p.pose().iter().all(|x| x.is_finite()));
}
