//! The robot: its parameters and the rigid-body model of eqs. 6-9 ([`Robot`], [`Uncertainty`]),
//! and the Mecanum kinematics of eqs. 1-2 ([`Kinematics`]).

pub mod kinematics;
pub mod robot;

pub use kinematics::{body_to_world, rotation, world_to_body, Kinematics, WHEEL_NAMES};
pub use robot::{Robot, Uncertainty};
