//! Studies built on the sweep and the refinement: the design charts ([`chart`]: sweeps per
//! chart, every cell refined) and the dissertation regenerated ([`reproduce`]: the study,
//! sweeps along curves, verified items, the chapters' figures).

pub mod chart;
pub mod reproduce;
