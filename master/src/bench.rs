//! `fmu-master bench` (being written).
use std::path::Path;

pub fn run(_scenarios: &Path, _runs: usize) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
