//! The small trait every fixed-step integrator here advances.

/// An autonomous-in-form ODE `ẏ = F(t, y)` of dimension `dim()`; `y` and `dy` may be longer
/// than `dim()` (fixed-size buffers), only the first `dim()` entries are used.
pub trait System {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Writes `F(t, y)` into `dy[..dim]`.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
}
