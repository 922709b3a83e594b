//! Metrics of motion (paper §4.3 and beyond). For now: foot skate.

pub mod skate;
