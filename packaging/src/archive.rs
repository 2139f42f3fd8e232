//! Writing the `.fmu` (a ZIP archive, deflate): `modelDescription.xml`,
//! `binaries/linux64/<modelIdentifier>.so` and `documentation/index.html`.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use model_description::ModelDescription;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// The platform folder of `binaries/` for this build (FMI 2.0 §2.3).
pub const PLATFORM: &str = "linux64";

/// Writes the archive to `path` (replacing it); fixed timestamps make it reproducible.
pub fn write_fmu(
    path: &Path,
    md: &ModelDescription,
    binary: &[u8],
    documentation: &str,
) -> Result<()> {
    let identifier = &md
        .co_simulation
        .as_ref()
        .context("the modelDescription has no <CoSimulation> element")?
        .model_identifier;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("fmu.partial");
    let file = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let xml = md.to_xml();
    let entries: [(String, &[u8], u32); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
        (
            format!("binaries/{PLATFORM}/{identifier}.so"),
            binary,
            0o755,
        ),
        (
            "documentation/index.html".into(),
            documentation.as_bytes(),
            0o644,
        ),
    ];
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .with_context(|| format!("adding {name}"))?;
        zip.write_all(bytes)
            .with_context(|| format!("writing {name}"))?;
    }
    zip.finish().context("finishing the archive")?;
    std::fs::rename(&tmp, path)
        .with_context(|| format!("moving the archive to {}", path.display()))?;
    Ok(())
}
