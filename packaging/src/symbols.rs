//! The dynamic symbols a shared library exports (`nm -D --defined-only`), and the check that an
//! FMU binary exports exactly the FMI 2.0 co-simulation API.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};

/// Names of the defined dynamic symbols of `so`.
pub fn exported_symbols(so: &Path) -> Result<BTreeSet<String>> {
    let out = Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(so)
        .output()
        .context("running nm (binutils) to list the exported symbols")?;
    if !out.status.success() {
        bail!(
            "nm -D {} failed: {}",
            so.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(|name| name.split('@').next().unwrap_or(name).to_owned())
        .collect())
}

/// Errors unless `so` exports exactly [`fmi2::EXPORTED_FUNCTIONS`]; returns their number.
pub fn check_exports(so: &Path) -> Result<usize> {
    let have = exported_symbols(so)?;
    let want: BTreeSet<String> = fmi2::EXPORTED_FUNCTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    let missing: Vec<_> = want.difference(&have).collect();
    let extra: Vec<_> = have.difference(&want).collect();
    if !missing.is_empty() || !extra.is_empty() {
        bail!("{} must export exactly the FMI 2.0 co-simulation functions: missing {missing:?}, extra {extra:?}", so.display());
    }
    Ok(have.len())
}
