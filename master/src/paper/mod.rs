//! `fmu-master paper`: the paper's Section IV (being written).
use std::path::Path;

pub fn run(_scenarios: &Path, _out: &Path) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
