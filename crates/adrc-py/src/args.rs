//! Typed arguments that pyo3 extracts directly, so that a signature says what it takes:
//! `dt: Real<n::dt>` is a real number named `dt` in error messages. Each type checks the Python
//! type and the shape only, through the readers of [`crate::convert`]; values are the core's to
//! check (the finiteness of [`Real`] and [`Vec3`] is the core's `finite` rule).
//!
//! One convention for a left-out argument: a parameter with a value default shows it in the
//! signature, and `None` is refused there (a type error naming the parameter); a parameter
//! whose default is `None` takes `Option<...>`, and `None` means what its docstring says.

use std::marker::PhantomData;

use pyo3::prelude::*;
use pyo3::PyClass;

use crate::convert::{
    bool_arg, count, per_axis, per_axis_any, real, rows3, rows3_any, scalar, str_arg, type_name,
    vec_n, vec_n_any,
};
use crate::errors::{in_use, type_error};

/// The name of an argument, carried as a type (stable Rust has no `&str` const generics).
pub trait Name {
    /// The parameter's Python name.
    const NAME: &'static str;
}

macro_rules! names {
    ($($n:ident),* $(,)?) => {
        $(
            #[allow(non_camel_case_types)]
            pub struct $n;
            impl Name for $n {
                const NAME: &'static str = stringify!($n);
            }
        )*
    };
}

/// Argument names, one type each.
pub mod n {
    use super::Name;
    #[rustfmt::skip]
    names!(
        acc, acc_ref, amplitude, anti_windup, back_emf_constant, bandwidth, battery_voltage,
        body_twist, braking, breakaway, c1, c2, c3, compensation_fraction, contact, contact_friction,
        controller_bandwidth, coulomb_friction, cutoff, d1, d2, delay, disturbance, dt, dt_max, dt_min,
        efficiency, filter_ratio, first, friction, friction_compensation, friction_error,
        friction_smoothing, full, gains, gear_ratio, goal, gravity, held_scale, imu_bias,
        imu_noise, inertia, innovation_gate, integrator, k, k1, k2, latency, latency_time, mass, mass_error, motor,
        motor_friction, multipliers, no_load_current, no_load_speed, noise, noise_fraction, observer,
        observer_bandwidth, omega, phase, platform_inertia, pos, pos_ref, presliding, q0,
        ratio, rejection, resistance, ripple, robot, roller_damping, roller_resistance, rollers, rolling,
        rolling_resistance, rotor_inertia, seed, sensors, shaping_jerk, shaping_rate,
        slip_velocity, source, stall_current, stall_torque, start, stribeck_velocity, strict,
        substeps, t, tau, theta, threads, time, torque_constant, torque_limit, tracker_noise, trials, u, v, v0,
        value, values, vel, vel_ref, viscous_fraction, viscous_friction, voltage, voltages,
        wheel_inertia, wheel_radius, wheel_rate, wheel_rates, wheel_torques, wn, y, y0,
        yaw_inertia, zeta,
    );
}

/// Declares an argument type: a newtype over the value the reader `$read(obj, name)` returns,
/// with a `const fn of` for signature defaults and the `FromPyObject` that names the argument.
macro_rules! argument {
    ($(#[$doc:meta])* $ty:ident($value:ty) = $read:expr) => {
        $(#[$doc])*
        pub struct $ty<N>(pub $value, PhantomData<N>);

        impl<N> $ty<N> {
            /// A default value for a signature.
            #[allow(dead_code)]
            pub const fn of(x: $value) -> Self {
                Self(x, PhantomData)
            }
        }

        impl<'a, 'py, N: Name> FromPyObject<'a, 'py> for $ty<N> {
            type Error = PyErr;
            fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
                let read: fn(&Bound<'py, PyAny>, &'static str) -> PyResult<$value> = $read;
                read(&obj, N::NAME).map(|x| Self(x, PhantomData))
            }
        }
    };
}

argument!(
    /// A finite real number (Python or numpy int or float; bool, complex, str refused).
    Real(f64) = scalar
);
argument!(
    /// A real number that may be infinite or NaN (limits where `inf` means off); the core checks.
    Limit(f64) = real
);
argument!(
    /// Three finite reals: a 1-D array or a sequence of length 3.
    Vec3([f64; 3]) = vec_n::<3>
);
argument!(
    /// Three reals that may be non-finite (a measurement: the fault policy handles those).
    Vec3Any([f64; 3]) = vec_n_any::<3>
);
argument!(
    /// Four finite reals (one per wheel).
    Vec4([f64; 4]) = vec_n::<4>
);
argument!(
    /// A value per axis: one finite real for every axis, or a sequence of three.
    PerAxis([f64; 3]) = per_axis
);
argument!(
    /// [`PerAxis`] of limits that may be infinite (off).
    PerAxisLimit([f64; 3]) = per_axis_any
);
argument!(
    /// An `(N, 3)` array of finite reals, flat row-major.
    Rows3(Vec<f64>) = |o, name| rows3(o.py(), o, name)
);
argument!(
    /// An `(N, 3)` array of reals that may be non-finite (measurements).
    Rows3Any(Vec<f64>) = |o, name| rows3_any(o.py(), o, name)
);
argument!(
    /// A non-negative integer (Python or numpy int; bool refused).
    Count(u64) = count
);
argument!(
    /// `True` or `False` (numbers refused, to catch swapped arguments).
    Flag(bool) = bool_arg
);
argument!(
    /// A `str` (an option name; the core parses it).
    Text(String) = |o, name| str_arg(o, name, "a str")
);

/// A pyclass that wraps one core value.
pub trait Wraps: PyClass {
    /// The core value.
    type Inner: Clone;
    /// The class name for messages ("a Robot").
    const WHAT: &'static str;
    /// The wrapped value.
    fn inner(&self) -> &Self::Inner;
}

/// The core value inside an instance of one of this module's classes `T`, copied out. A
/// mutable class that is in use by a running call (a `step_batch` in another thread, a
/// `__float__` that pickles it) gives a `RuntimeError`, never a panic.
pub struct Obj<T: Wraps, N>(pub T::Inner, PhantomData<N>);

impl<'a, 'py, T: Wraps, N: Name> FromPyObject<'a, 'py> for Obj<T, N> {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let bound = obj
            .cast::<T>()
            .map_err(|_| type_error(N::NAME, T::WHAT, type_name(&obj)))?;
        let r = bound.try_borrow().map_err(|_| in_use(N::NAME))?;
        Ok(Self(r.inner().clone(), PhantomData))
    }
}

/// `impl Wraps` for pyclasses with an `inner` field.
macro_rules! wraps {
    ($($ty:ty => $inner:ty, $what:literal;)*) => {
        $(
            impl Wraps for $ty {
                type Inner = $inner;
                const WHAT: &'static str = $what;
                fn inner(&self) -> &$inner {
                    &self.inner
                }
            }
        )*
    };
}

wraps! {
    crate::types::PyRobot => adrc_core::Robot, "a Robot";
    crate::types::PyGains => adrc_core::Gains, "a Gains";
    crate::wheeled::PyMotor => adrc_core::Motor, "a Motor";
    crate::wheeled::PyContact => adrc_core::Contact, "a Contact";
    crate::wheeled::PySensors => adrc_core::Sensors, "a Sensors";
    crate::wheeled::PyMultipliers => adrc_core::Multipliers, "a Multipliers";
    crate::wheeled::PyWheeledPlant => adrc_core::WheeledPlant, "a WheeledPlant";
    crate::control::PyController => adrc_core::Controller, "a Controller";
    crate::plant::PyDisturbance => adrc_core::Disturbance, "a Disturbance";
    crate::plant::PyPaperPlant => adrc_core::PaperPlant, "a PaperPlant";
}
