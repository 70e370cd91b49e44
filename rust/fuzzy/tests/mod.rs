//! Unit tests of the engine and the defuzzifiers, one file per module under test.

mod defuzzify;
mod engine;
