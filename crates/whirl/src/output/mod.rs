//! What a person reads: text tables ([`table`], [`study`]), SVG plots ([`svg`]), JSON ([`json`]) and the one-page
//! HTML report ([`report`]). Results arrive in SI; this is where they are shown in the model's
//! unit system.

pub mod json;
pub mod report;
pub mod study;
pub mod svg;
pub mod table;
