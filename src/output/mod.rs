//! What a person reads: text tables ([`table`], [`study`]) and SVG plots ([`svg`]). Results
//! arrive in SI; this is where they are shown in the model's unit system.

pub mod study;
pub mod svg;
pub mod table;
