//! Shared inputs of the benches: a seeded measurement stream and the paper's setup.

use nalgebra::Vector3;

/// A small xorshift generator: the measurement noise of the benches, seeded.
#[allow(dead_code)] // not every bench uses it
pub fn stream(n: usize, seed: u64) -> Vec<Vector3<f64>> {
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

/// The paper's control period (s).
pub const DT: f64 = 1e-3;
