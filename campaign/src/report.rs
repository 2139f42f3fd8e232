//! summary.md and figures.
