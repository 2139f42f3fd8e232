//! Writing the `.fmu` (a ZIP archive, deflate): `modelDescription.xml`, one
//! `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` per platform and `documentation/index.html`.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use model_description::ModelDescription;
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

use crate::platform::Platform;

/// Writes the archive to `path` (replacing it) with one binary per platform; fixed timestamps make it
/// reproducible. The modelDescription (and so the GUID) is the same whatever the platforms.
pub fn write_fmu(
    path: &Path,
    md: &ModelDescription,
    binaries: &[(Platform, Vec<u8>)],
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
    let mut entries: Vec<(String, &[u8], u32)> =
        vec![("modelDescription.xml".into(), xml.as_bytes(), 0o644)];
    for (platform, binary) in binaries {
        entries.push((
            format!(
                "binaries/{}/{identifier}.{}",
                platform.directory(),
                platform.extension()
            ),
            binary,
            0o755,
        ));
    }
    entries.push((
        "documentation/index.html".into(),
        documentation.as_bytes(),
        0o644,
    ));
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
