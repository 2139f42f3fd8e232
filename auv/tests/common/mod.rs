//! Helpers shared by the integration tests (and the `max_step_study` example).
pub mod closed_loop;
