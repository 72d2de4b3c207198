//! Rolling resistance, breakaway and roller ripple of the wheeled plant (`docs/plant.md`, 3.3
//! and 3.4), and the driver's fractional friction compensation (2.2). Every expected number is
//! computed here from the model's equations.

use std::f64::consts::TAU;

use adrc_core::{
    Contact, Motor, Plant, Robot, Sensors, WheeledIntegrator, WheeledPlant, WheeledPlantConfig,
};
use nalgebra::Vector3;

const DT: f64 = 1e-3;

/// A motor without friction: the wheels are resisted by the contact alone.
fn frictionless() -> Motor {
    Motor {
        coulomb_friction: 0.0,
        viscous_friction: 0.0,
        ..Motor::default()
    }
}

/// The physics tests run on both integrators: the default (ROS2) and the first formulation.
const SCHEMES: [WheeledIntegrator; 2] = [WheeledIntegrator::Rosenbrock, WheeledIntegrator::Rk4];

fn plant_with(scheme: WheeledIntegrator, contact: Contact, motor: Motor) -> WheeledPlant {
    let cfg = WheeledPlantConfig {
        motor,
        contact,
        sensors: Sensors::ideal(),
        integrator: scheme,
        substeps: scheme.default_substeps(),
        ..WheeledPlantConfig::default()
    };
    WheeledPlant::new(&Robot::paper(), cfg, DT).unwrap()
}

/// Normal load per wheel, `m g / 4` (N).
fn load(c: &Contact) -> f64 {
    Robot::paper().mass() * c.gravity / 4.0
}

/// Periods until `|vx| < tol`, at most `max`; the driver asked for zero force.
fn coast(p: &mut WheeledPlant, tol: f64, max: usize) -> Option<usize> {
    (0..max).find(|_| {
        p.advance(&Vector3::zeros());
        p.velocity()[0].abs() < tol
    })
}

/// After a push along x with the driver asking for zero force, the wheel rolling resistance
/// stops the robot in `t = M_eq v0 / (4 R)` with the resistance R between the kinetic F_c and
/// the breakaway b F_c; without it the robot keeps rolling.
#[test]
fn coasting_stops_within_the_rolling_resistance_time() {
    for scheme in SCHEMES {
        coasting_stops_within_the_rolling_resistance_time_on(scheme);
    }
}

fn coasting_stops_within_the_rolling_resistance_time_on(scheme: WheeledIntegrator) {
    let c = Contact {
        ripple: 0.0,
        ..Contact::default()
    };
    let v0 = 0.05;
    let mut p = plant_with(scheme, c, frictionless());
    let m_eq = p.equivalent_model().inertia[0];
    let fc = c.rolling_resistance * load(&c);
    let t_max = m_eq * v0 / (4.0 * fc);
    let t_min = m_eq * v0 / (4.0 * c.breakaway * fc);
    p.reset(&Vector3::zeros(), &Vector3::new(v0, 0.0, 0.0));
    let k = coast(&mut p, 1e-3 * v0, 5000).expect("stops") as f64 * DT;
    // The last 0.1 % of the speed decays through the pre-rolling spring: 20 ms allowed.
    assert!(
        k > 0.95 * t_min && k < t_max + 0.02,
        "{t_min} < {k} < {t_max}"
    );
    // It stays stopped: what moves afterwards is the pre-rolling spring relaxing, by at most
    // the bristle deflection at breakaway, b x_0.
    let x_stop = p.pose()[0];
    for _ in 0..1000 {
        p.advance(&Vector3::zeros());
        assert!((p.pose()[0] - x_stop).abs() < c.breakaway * c.presliding);
    }
    assert!(p.velocity()[0].abs() < 1e-3 * v0, "{}", p.velocity()[0]);

    let mut free = plant_with(scheme, Contact::ideal_rollers(), frictionless());
    free.reset(&Vector3::zeros(), &Vector3::new(v0, 0.0, 0.0));
    assert_eq!(
        coast(&mut free, 0.9 * v0, (2.0 * t_max / DT) as usize),
        None
    );
}

/// The default plant (gear motors with half their friction compensated, rolling resistance)
/// stops from 0.1 m/s within `M_eq v0 / (4 (F_c + (1 - f_c) eta G tau_c / r))` plus the
/// regularization tail: a fraction of a second.
#[test]
fn default_plant_coasts_to_rest_in_a_fraction_of_a_second() {
    for scheme in SCHEMES {
        default_plant_coasts_to_rest_in_a_fraction_of_a_second_on(scheme);
    }
}

fn default_plant_coasts_to_rest_in_a_fraction_of_a_second_on(scheme: WheeledIntegrator) {
    let c = Contact::default();
    let mut p = plant_with(scheme, c, Motor::default());
    let m = Motor::default();
    let r = Robot::paper().wheel_radius();
    let fm = (1.0 - WheeledPlantConfig::DEFAULT_COMPENSATION_FRACTION)
        * m.efficiency
        * m.gear_ratio
        * m.coulomb_friction
        / r;
    let v0 = 0.1;
    let t = p.equivalent_model().inertia[0] * v0 / (4.0 * (c.rolling_resistance * load(&c) + fm));
    p.reset(&Vector3::zeros(), &Vector3::new(v0, 0.0, 0.0));
    let k = coast(&mut p, 1e-3 * v0, 2000).expect("stops") as f64 * DT;
    assert!(t < 0.5 && k < t + 0.05, "{k} s against {t} s");
}

/// Constant stall torque T on the four wheels (x direction). Below the breakaway force
/// `b F_c` the rim creeps the LuGre distance `-(b F_c / sigma) ln(1 - F / (b F_c))`, `F = T / r`,
/// and stops, even above the kinetic F_c; above `b F_c` the robot drives off.
#[test]
fn breakaway_below_creeps_and_stops_above_moves() {
    for scheme in SCHEMES {
        breakaway_below_creeps_and_stops_above_moves_on(scheme);
    }
}

fn breakaway_below_creeps_and_stops_above_moves_on(scheme: WheeledIntegrator) {
    let c = Contact {
        ripple: 0.0,
        ..Contact::default()
    };
    let m = frictionless();
    let r = Robot::paper().wheel_radius();
    let fc = c.rolling_resistance * load(&c);
    let fs = c.breakaway * fc;
    let sigma = fc / c.presliding;
    // Stall torque at the wheel per volt: eta G Kt / R.
    let per_volt = m.efficiency * m.gear_ratio * m.torque_constant / m.resistance;
    for ratio in [0.5, 1.2] {
        let f = ratio * fc;
        let v = f * r / per_volt;
        let mut p = plant_with(scheme, c, m);
        // The creep is overdamped by the motors' back-EMF (the voltage is held): time constant
        // `4 c_emf / r² / (4 sigma (1 - F / (b F_c)))`, about 0.33 s / (1 - F / (b F_c));
        // 2.5 s / (1 - F / (b F_c)) leave e^-7.5.
        let n = (2500.0 / (1.0 - f / fs)) as usize;
        for _ in 0..n {
            p.advance_voltages(&[v; 4]);
        }
        let x = p.pose()[0];
        // Quasi-static creep at the breakaway level (the creep speed stays far below v_s).
        let creep = -(fs / sigma) * (1.0 - f / fs).ln();
        assert!((x - creep).abs() < 0.05 * creep, "{ratio}: {x} vs {creep}");
        assert!(
            p.velocity()[0].abs() < 1e-2 * creep,
            "{ratio}: {} {x} {creep}",
            p.velocity()[0]
        );
        assert!(x < 2e-3, "creeps a fraction of a mm, then stops");
    }
    let v = 2.0 * fs * r / per_volt;
    let mut p = plant_with(scheme, c, m);
    for _ in 0..1000 {
        p.advance_voltages(&[v; 4]);
    }
    // Above breakaway it rolls on at the speed where the kinetic resistance and the motors'
    // back-EMF damping (voltage held) take the force: `v = (F - g(v)) r² / c_emf` with the
    // Stribeck level g (fixed point; the creep speed is below v_s).
    let c_emf = m.emf_damping(1.0);
    let g = |v: f64| fc * (1.0 + (c.breakaway - 1.0) / (1.0 + (v / c.stribeck_velocity).powi(2)));
    let mut speed = 0.0;
    for _ in 0..200 {
        speed = (2.0 * fs - g(speed)) * r * r / c_emf;
    }
    assert!(
        (p.velocity()[0] - speed).abs() < 0.05 * speed,
        "{} vs {speed}",
        p.velocity()[0]
    );
    assert!(
        p.pose()[0] > 0.5 * speed,
        "above breakaway it moves: {}",
        p.pose()[0]
    );
}

/// Amplitude of the DFT of `x` (mean removed) at `f` Hz, sampled every DT.
fn dft(x: &[f64], f: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let a = TAU * f * k as f64 * DT;
        re += (v - mean) * a.cos();
        im += (v - mean) * a.sin();
    }
    (re * re + im * im).sqrt() / x.len() as f64
}

/// At constant voltage straight along x the body speed ripples at `n_r phi' / (2 pi)`, the
/// roller passing frequency; without ripple that line is absent.
#[test]
fn ripple_frequency_is_rollers_times_wheel_rate() {
    for scheme in SCHEMES {
        ripple_frequency_is_rollers_times_wheel_rate_on(scheme);
    }
}

fn ripple_frequency_is_rollers_times_wheel_rate_on(scheme: WheeledIntegrator) {
    let c = Contact {
        rolling_resistance: 0.0,
        roller_resistance: 0.0,
        ..Contact::default()
    };
    let run = |contact: Contact| {
        let mut p = plant_with(scheme, contact, Motor::default());
        for _ in 0..1000 {
            p.advance_voltages(&[6.0; 4]);
        }
        let (mut vx, mut rate) = (Vec::new(), 0.0);
        let n = 2000;
        for _ in 0..n {
            p.advance_voltages(&[6.0; 4]);
            vx.push(p.velocity()[0]);
            rate += p.wheel_rates()[0] / n as f64;
        }
        (vx, rate)
    };
    let (vx, rate) = run(c);
    let f_expected = f64::from(c.rollers) * rate / TAU;
    // Scan 2-100 Hz in steps of 0.05 Hz (the record's resolution is 0.5 Hz).
    let (mut best, mut f_best) = (0.0, 0.0);
    for i in 40..2000 {
        let f = f64::from(i) * 0.05;
        let a = dft(&vx, f);
        if a > best {
            (best, f_best) = (a, f);
        }
    }
    assert!(
        (f_best - f_expected).abs() < 0.5,
        "{f_best} Hz vs {f_expected} Hz"
    );
    // The speed ripple is of the order of a v (the radius ripple times the speed) at most.
    assert!(best < c.ripple * rate * Robot::paper().wheel_radius());
    let (flat, _) = run(Contact::ideal_rollers());
    assert!(dft(&flat, f_expected) < 1e-3 * best);
}

/// The compensated fraction 0 is the compensation switched off, exactly; the default is 0.5.
#[test]
fn compensation_fraction_zero_is_compensation_off() {
    let robot = Robot::paper();
    let mk = |on: bool, frac: f64| {
        let cfg = WheeledPlantConfig {
            friction_compensation: on,
            compensation_fraction: frac,
            ..WheeledPlantConfig::default()
        };
        WheeledPlant::new(&robot, cfg, DT).unwrap()
    };
    let (mut a, mut b) = (mk(false, 0.5), mk(true, 0.0));
    for k in 0..500 {
        let tau = Vector3::new(2.0 * (k as f64 * 0.01).sin(), 1.0, 0.05);
        assert_eq!(a.advance(&tau), b.advance(&tau));
    }
    assert_eq!(a.pose(), b.pose());
    assert_eq!(WheeledPlantConfig::default().compensation_fraction, 0.5);
    let cfg = WheeledPlantConfig {
        compensation_fraction: 1.5,
        ..WheeledPlantConfig::default()
    };
    assert!(WheeledPlant::new(&robot, cfg, DT).is_err());
    let bad = Contact {
        rollers: 0,
        ..Contact::default()
    };
    assert!(bad.validate().is_err());
}

/// The driver with `f_c = 0.5` is, bit for bit, the emulation of `docs/heading-loss.md` section
/// 6 (a nominal motor with half the friction, the true friction restored by a multiplier of 2):
/// scaling by 0.5 and 2 is exact in binary floating point.
#[test]
fn half_compensation_is_the_emulation_of_the_analysis() {
    let robot = Robot::paper();
    let m = Motor::default();
    let ours = WheeledPlantConfig {
        contact: Contact::ideal_rollers(),
        compensation_fraction: 0.5,
        ..WheeledPlantConfig::default()
    };
    let emulated = WheeledPlantConfig {
        motor: Motor {
            coulomb_friction: 0.5 * m.coulomb_friction,
            viscous_friction: 0.5 * m.viscous_friction,
            ..m
        },
        multipliers: adrc_core::Multipliers {
            motor_friction: 2.0,
            ..Default::default()
        },
        compensation_fraction: 1.0,
        ..ours
    };
    let mut a = WheeledPlant::new(&robot, ours, DT).unwrap();
    let mut b = WheeledPlant::new(&robot, emulated, DT).unwrap();
    assert_eq!(a.true_motor(), b.true_motor());
    for k in 0..2000 {
        let t = k as f64 * DT;
        let tau = Vector3::new(
            3.0 * (2.0 * t).sin(),
            -2.0 * (3.0 * t).cos(),
            0.3 * (5.0 * t).sin(),
        );
        assert_eq!(a.advance(&tau), b.advance(&tau), "period {k}");
    }
    assert_eq!(a.pose(), b.pose());
    assert_eq!(a.wheel_rates(), b.wheel_rates());
}
