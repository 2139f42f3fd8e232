//! Writing the `.fmu` (a ZIP archive, deflate): `modelDescription.xml`, one
//! `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` per platform and `documentation/index.html`;
//! the FMI 3.0 archive the same way with FMI 3.0's platform tuples.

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
    let binaries: Vec<(String, &[u8])> = binaries
        .iter()
        .map(|(platform, binary)| {
            (
                format!(
                    "binaries/{}/{identifier}.{}",
                    platform.directory(),
                    platform.extension()
                ),
                binary.as_slice(),
            )
        })
        .collect();
    write_archive(path, &md.to_xml(), &binaries, Some(documentation))
}

/// Writes the FMI 3.0 archive of `md` to `path`: `binaries/<platform tuple>/<modelIdentifier>.<ext>` for
/// each of `binaries` (see [`Platform::fmi3_binaries`]), no `documentation/` (the FMI 2.0 archive's page
/// lists the FMI 2.0 variables; FMI 3.0 makes the folder optional).
pub fn write_fmu3(
    path: &Path,
    md: &model_description::fmi3::ModelDescription,
    binaries: &[(Platform, Vec<u8>)],
) -> Result<()> {
    let identifier = &md
        .co_simulation
        .as_ref()
        .context("the FMI 3.0 modelDescription has no <CoSimulation> element")?
        .interface
        .model_identifier;
    let mut entries = Vec::new();
    for (platform, binary) in binaries {
        for (tuple, image) in platform.fmi3_binaries(binary)? {
            entries.push((
                format!("binaries/{tuple}/{identifier}.{}", platform.extension()),
                image,
            ));
        }
    }
    let entries: Vec<(String, &[u8])> = entries
        .iter()
        .map(|(n, b)| (n.clone(), b.as_slice()))
        .collect();
    write_archive(path, &md.to_xml(), &entries, None)
}

/// The archive itself: `modelDescription.xml`, the binaries (mode 0755), the documentation.
fn write_archive(
    path: &Path,
    xml: &str,
    binaries: &[(String, &[u8])],
    documentation: Option<&str>,
) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("fmu.partial");
    let file = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let mut entries: Vec<(String, &[u8], u32)> =
        vec![("modelDescription.xml".into(), xml.as_bytes(), 0o644)];
    for (name, binary) in binaries {
        entries.push((name.clone(), binary, 0o755));
    }
    if let Some(documentation) = documentation {
        entries.push((
            "documentation/index.html".into(),
            documentation.as_bytes(),
            0o644,
        ));
    }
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
