//! Runs N periods of one per-step path, for instruction counts under callgrind, which do not
//! depend on the machine's load (`scripts/instructions.sh`, docs/benchmarks.md):
//! `step_count <path> <N>`; paths: ctrl_implicit, ctrl_explicit (the controller step on a
//! measurement stream), ctrl_latency_<d> (the implicit step with a declared latency of d
//! periods; a fractional d, e.g. 20.5, is declared in seconds), closed_rk4, closed_euler (controller + paper plant), paper_rk4, paper_euler (the
//! plant alone).
use std::hint::black_box;

use adrc_core::Plant;
use adrc_core::{
    Controller, ControllerOptions, Disturbance, Gains, Integrator, ObserverKind, PaperPlant,
    PaperPlantConfig, Robot,
};
use nalgebra::Vector3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map(String::as_str).unwrap_or("ctrl_implicit");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let robot = Robot::paper();
    let target = Vector3::new(-0.2, 0.2, 0.0);
    let z = Vector3::zeros();
    let observer = if path == "ctrl_explicit" {
        ObserverKind::Explicit
    } else {
        ObserverKind::Implicit
    };
    let periods: f64 = path
        .strip_prefix("ctrl_latency_")
        .map_or(0.0, |d| d.parse().expect("ctrl_latency_<periods>"));
    let (latency, latency_time) = if periods.fract() == 0.0 {
        (Some(periods as usize), None)
    } else {
        (None, Some(periods * 1e-3))
    };
    let opts = ControllerOptions {
        observer,
        latency,
        latency_time,
        ..Default::default()
    };
    let mut c = Controller::new(robot, Gains::paper(), opts).expect("controller");
    let integrator = if path.ends_with("euler") {
        Integrator::SemiImplicitEuler
    } else {
        Integrator::Rk4
    };
    let cfg = PaperPlantConfig {
        integrator,
        disturbance: Disturbance::Constant(Vector3::new(2.0, 0.0, 0.0)),
        ..Default::default()
    };
    let mut p = PaperPlant::new(&robot, cfg, 1e-3).expect("plant");
    let mut sum = 0.0;
    match path {
        p if p == "ctrl_implicit" || p == "ctrl_explicit" || p.starts_with("ctrl_latency_") => {
            for k in 0..n {
                let y = Vector3::new(1e-6 * (k % 17) as f64, -0.5e-6 * (k % 13) as f64, 0.0);
                sum += black_box(c.step(black_box(&y), &target, &z, &z))[0];
            }
        }
        "closed_rk4" | "closed_euler" => {
            for _k in 0..n {
                let tau = c.step(&p.pose(), &target, &z, &z);
                sum += p.advance(&tau)[0];
            }
        }
        _ => {
            let tau = Vector3::new(1.0, -0.5, 0.1);
            for _k in 0..n {
                sum += p.advance(black_box(&tau))[0];
            }
        }
    }
    println!("{sum}");
}
