//! Helpers shared by the integration tests (and the `max_step_study` example).

// Each test binary uses only part of the helpers.
#[allow(dead_code)]
pub mod closed_loop;
