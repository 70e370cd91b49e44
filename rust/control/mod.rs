//! Linear control building blocks, independent of the plant model: strictly proper SISO
//! state-space blocks ([`lti`]), the design steps for `km`, `P` and `kg` ([`design`]) and
//! the projection operator of the adaptive laws ([`projection`]).

pub mod design;
pub mod lti;
pub mod projection;
