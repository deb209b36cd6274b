//! Analyses of an assembled [`crate::assembly::System`]: damped modes at one speed
//! ([`modes`]), the Campbell diagram with mode tracking ([`campbell`]), the threshold speed of
//! instability ([`threshold`]), the undamped critical-speed map ([`critical_map`]) and free-free
//! modes ([`free_free`]), limit cycles of friction interfaces ([`limit_cycle`]) and their describing functions ([`friction`]), the threshold the unbalance response's slip sets ([`disturbance`]), a mode's damping from a measured free decay ([`decay`]) and a single-degree-of-freedom fit to a measured frequency response ([`frf`]), the speed, 1X response and sub-synchronous whirl of a measured run-up ([`runup`]); [`sweep`] runs speeds in parallel. Each returns a result struct in SI
//! (speeds in rpm, frequencies in Hz and cpm) that [`crate::output`] shows in the model's units.

pub mod bearing;
pub mod campbell;
pub mod critical_map;
pub mod decay;
pub mod deflection;
pub mod disturbance;
pub mod free_free;
pub mod frf;
pub mod friction;
pub mod harmonic_balance;
pub mod level1;
pub mod limit_cycle;
pub mod modes;
pub mod response;
pub mod runup;
pub mod simulate;
pub mod spectrum;
pub mod sweep;
pub mod threshold;
