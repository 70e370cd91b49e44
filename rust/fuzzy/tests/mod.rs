//! Unit tests of the engine, the defuzzifiers, the shapes and the rule logic, one file per
//! module under test.

mod defuzzify;
mod engine;
mod logic;
mod shapes;
