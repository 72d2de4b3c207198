use adrc_core::*;
use nalgebra::Vector3;

fn quintic(n: usize, dt: f64, t_move: f64, goal: [f64; 3]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut p, mut v, mut a) = (vec![], vec![], vec![]);
    for k in 0..n {
        let t = k as f64 * dt;
        let u = (t / t_move).min(1.0);
        let s = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
        let sd = if t < t_move { (30.0 * u * u - 60.0 * u.powi(3) + 30.0 * u.powi(4)) / t_move } else { 0.0 };
        let sdd = if t < t_move { (60.0 * u - 180.0 * u * u + 120.0 * u.powi(3)) / t_move.powi(2) } else { 0.0 };
        for i in 0..3 {
            p.push(goal[i] * s);
            v.push(goal[i] * sd);
            a.push(goal[i] * sdd);
        }
    }
    (p, v, a)
}


fn run_case(label: &str, cfg: WheeledPlantConfig, dt: f64) {
    let robot = Robot::paper();
    let mut wp = WheeledPlant::new(&robot, cfg, dt).unwrap();
    let eq = wp.equivalent_model();
    let m = robot.inertia();
    let n = (3.0 / dt) as usize;
    let (p, v, a) = quintic(n, dt, 2.0, [-0.2, 0.2, 0.0]);
    let r = Reference::new(&p, &v, &a).unwrap();
    let opts = ControllerOptions { rejection: false, dt, ..Default::default() };
    let c = Controller::new(robot, Gains::paper(), opts).unwrap();
    let rw = simulate(&c, &mut wp, &r, None).unwrap();
    let unc = Uncertainty::new(&robot, (eq.inertia - m).into(), (eq.friction - robot.friction()).into()).unwrap();
    let pc = PaperPlantConfig { uncertainty: unc, ..Default::default() };
    let mut pp = PaperPlant::new(&robot, pc, dt).unwrap();
    let rp = simulate(&c, &mut pp, &r, None).unwrap();
    let mut dmax = [0.0f64; 3];
    for k in 0..rw.pose.len() { let i = k % 3; dmax[i] = dmax[i].max((rw.pose[k] - rp.pose[k]).abs()); }
    let smax = rw.wheel_slip.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    println!("{label}: dmax {dmax:?} slip {smax:.2e}");
}

#[test]
fn explore() {
    let base = WheeledPlantConfig {
        sensors: Sensors::ideal(),
        contact: Contact { friction: 10.0, ..Contact::default() },
        substeps: 20,
        ..Default::default()
    };
    run_case("base", base, 1e-3);
    run_case("sub40", WheeledPlantConfig { substeps: 40, ..base }, 1e-3);
    run_case("nocoulomb", WheeledPlantConfig { motor: Motor { coulomb_friction: 0.0, ..Motor::default() }, ..base }, 1e-3);
    run_case("mu40", WheeledPlantConfig { contact: Contact { friction: 40.0, ..Contact::default() }, substeps: 80, ..base }, 1e-3);
    run_case("veps1e-3", WheeledPlantConfig { contact: Contact { friction: 10.0, slip_velocity: 1e-3, ..Contact::default() }, substeps: 200, ..base }, 1e-3);
    run_case("dt0.5ms", WheeledPlantConfig { substeps: 10, ..base }, 5e-4);
    run_case("dt0.25ms", WheeledPlantConfig { substeps: 5, ..base }, 2.5e-4);
    run_case("noroller", WheeledPlantConfig { contact: Contact { friction: 10.0, roller_damping: 0.0, ..Contact::default() }, ..base }, 1e-3);
}
