//! The suites, one file each: each owns its options, its planning, its driver and its result
//! type.

pub mod conformance;
pub mod effects;
pub mod stability;
pub mod check;
pub mod bench;
