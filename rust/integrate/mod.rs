//! The integration layer: the closed-loop right-hand side ([`closed_loop`]) and the
//! integrators that advance it, classical RK4 ([`rk4`], the reference) and the multirate
//! scheme ([`multirate`]), over the small [`System`] trait; [`delay`] holds the plant's input
//! delay line.

pub mod closed_loop;
pub mod delay;
pub mod multirate;
pub mod rk4;
pub mod stiffness;
pub mod system;

pub use rk4::Rk4;
pub use system::System;
