//! Numerical primitives shared by every layer: the fixed state-size bound, a dot product
//! and the platform-independent trigonometry of [`trig`].

pub mod trig;

/// Largest plant order the simulator supports.
pub const MAX_N: usize = 8;

/// Dot product of two equally long slices.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (p, q) in a.iter().zip(b) {
        s += p * q;
    }
    s
}
