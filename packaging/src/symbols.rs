//! What an FMU binary exports and needs, read from the file itself (ELF, PE or Mach-O, also a
//! universal Mach-O, with the `object` crate: no host tool that knows only the host's format), and the
//! check that it exports exactly the FMI 2.0 co-simulation API.

use std::collections::BTreeSet;
use std::path::Path;

use anyhow::{bail, Context, Result};
use object::read::macho::{FatArch, MachOFatFile32, MachOFatFile64};
use object::{Architecture, FileKind, Object, ObjectSymbol};

/// One architecture's image in a binary: a universal Mach-O holds several.
fn images(data: &[u8]) -> Result<Vec<&[u8]>> {
    Ok(match FileKind::parse(data)? {
        FileKind::MachOFat32 => MachOFatFile32::parse(data)?
            .arches()
            .iter()
            .map(|arch| arch.data(data))
            .collect::<Result<_, _>>()?,
        FileKind::MachOFat64 => MachOFatFile64::parse(data)?
            .arches()
            .iter()
            .map(|arch| arch.data(data))
            .collect::<Result<_, _>>()?,
        _ => vec![data],
    })
}

/// The architectures of the images in `binary` (two for a universal x86_64 + arm64 dylib).
pub fn architectures(binary: &Path) -> Result<Vec<Architecture>> {
    let data = read(binary)?;
    images(&data)?
        .into_iter()
        .map(|image| Ok(object::File::parse(image)?.architecture()))
        .collect()
}

fn read(binary: &Path) -> Result<Vec<u8>> {
    std::fs::read(binary).with_context(|| format!("reading {}", binary.display()))
}

/// The names `binary` exports, per image (Mach-O's leading underscore removed): the ELF dynamic symbol
/// table, the PE export table, the Mach-O export trie.
pub fn exported_symbols(binary: &Path) -> Result<Vec<BTreeSet<String>>> {
    let data = read(binary)?;
    let parse = |image: &[u8]| -> Result<BTreeSet<String>> {
        let file = object::File::parse(image)
            .with_context(|| format!("{} is no ELF, PE or Mach-O file", binary.display()))?;
        let macho = matches!(file.format(), object::BinaryFormat::MachO);
        let mut names = BTreeSet::new();
        if matches!(file.format(), object::BinaryFormat::Elf) {
            // The dynamic symbols that are defined here and visible outside (exports() of an ELF file
            // also lists them; this form keeps the symbol versions out of the names).
            for symbol in file.dynamic_symbols() {
                if symbol.is_definition() && symbol.is_global() {
                    names.insert(symbol.name()?.to_owned());
                }
            }
        } else {
            for export in file.exports()? {
                let export = export?;
                if let object::read::NameOrOrdinal::Name(name) = export.name() {
                    let name = String::from_utf8_lossy(name);
                    let name = if macho {
                        name.strip_prefix('_').unwrap_or(&name).to_owned()
                    } else {
                        name.into_owned()
                    };
                    names.insert(name);
                }
            }
        }
        Ok(names)
    };
    images(&data)?.into_iter().map(parse).collect()
}

/// What a Mach-O dylib linked by zig exports beside the `fmi2*` functions (names without Mach-O's
/// leading underscore): the linker's own `_mh_dylib_header` and `__dso_handle`, compiler-rt's
/// `@available` probes, and the unwinder's personality routine. zig's linker exports every global
/// symbol (it ignores `-exported_symbols_list`); these are the C-level ones that stay global after
/// codegen with hidden visibility. macOS binds symbols by two-level namespace (library and name), so
/// two FMUs exporting them side by side do not interpose each other.
pub const MACHO_RUNTIME_EXPORTS: [&str; 5] = [
    "_mh_dylib_header",
    "__dso_handle",
    "__isOSVersionAtLeast",
    "__isPlatformVersionAtLeast",
    "rust_eh_personality",
];

/// Errors unless every image of `binary` exports exactly [`fmi2::EXPORTED_FUNCTIONS`] (a Mach-O image
/// also at most [`MACHO_RUNTIME_EXPORTS`]); returns their number.
pub fn check_exports(binary: &Path) -> Result<usize> {
    check_exports_of(binary, &[&fmi2::EXPORTED_FUNCTIONS])
}

/// Errors unless every image of `binary` exports exactly the FMI 2.0 co-simulation functions and all of
/// `fmi3Functions.h` ([`fmi3::EXPORTED_FUNCTIONS`]): the library that serves both archives of an FMU.
pub fn check_exports_fmi2_and_fmi3(binary: &Path) -> Result<usize> {
    check_exports_of(
        binary,
        &[&fmi2::EXPORTED_FUNCTIONS, &fmi3::EXPORTED_FUNCTIONS],
    )
}

fn check_exports_of(binary: &Path, apis: &[&[&str]]) -> Result<usize> {
    let want: BTreeSet<String> = apis
        .iter()
        .flat_map(|api| api.iter())
        .map(|s| s.to_string())
        .collect();
    let which = if apis.len() > 1 {
        "FMI 2.0 co-simulation and FMI 3.0"
    } else {
        "FMI 2.0 co-simulation"
    };
    let macho = matches!(
        FileKind::parse(&*read(binary)?)?,
        FileKind::MachO64 | FileKind::MachOFat32 | FileKind::MachOFat64
    );
    for mut have in exported_symbols(binary)? {
        if macho {
            have.retain(|name| !MACHO_RUNTIME_EXPORTS.contains(&name.as_str()));
        }
        let missing: Vec<_> = want.difference(&have).collect();
        let extra: Vec<_> = have.difference(&want).collect();
        if !missing.is_empty() || !extra.is_empty() {
            bail!("{} must export exactly the {which} functions: missing {missing:?}, extra {extra:?}", binary.display());
        }
    }
    Ok(want.len())
}

/// The highest `GLIBC_x.y` symbol version an ELF binary needs (`None` for one that needs none, or for
/// another format): the glibc it loads on is at least this.
pub fn required_glibc(binary: &Path) -> Result<Option<(u32, u32)>> {
    let data = read(binary)?;
    let elf = match object::File::parse(&*data)? {
        object::File::Elf64(elf) => elf,
        _ => return Ok(None),
    };
    let endian = elf.endian();
    let mut highest = None;
    if let Some((mut needs, link)) = elf.elf_section_table().gnu_verneed(endian, &*data)? {
        let strings = elf.elf_section_table().strings(endian, &*data, link)?;
        while let Some((_, mut versions)) = needs.next()? {
            while let Some(version) = versions.next()? {
                let name = version.name(endian, strings)?;
                if let Some(number) = std::str::from_utf8(name)
                    .ok()
                    .and_then(|n| n.strip_prefix("GLIBC_"))
                {
                    let mut parts = number.split('.').map(|p| p.parse::<u32>().unwrap_or(0));
                    let v = (parts.next().unwrap_or(0), parts.next().unwrap_or(0));
                    highest = highest.max(Some(v));
                }
            }
        }
    }
    Ok(highest)
}

/// The newest glibc a linux64 or aarch64-linux FMU may need: 2.17 (CentOS 7, RHEL 7), so that it loads on every
/// maintained Linux (manylinux2014's floor).
pub const GLIBC_CEILING: (u32, u32) = (2, 17);

/// Whether a binary that needs `GLIBC_major.minor` stays within [`GLIBC_CEILING`] (versions compare
/// as numbers, major first: 2.9 < 2.17 < 2.18 < 3.0).
pub fn within_glibc_ceiling(needed: (u32, u32)) -> bool {
    needed <= GLIBC_CEILING
}

/// Errors, naming the file and the version, when `binary` needs a glibc above [`GLIBC_CEILING`];
/// returns what it needs (`None`: no glibc version, or not ELF).
pub fn check_glibc_ceiling(binary: &Path) -> Result<Option<(u32, u32)>> {
    let needed = required_glibc(binary)?;
    if let Some((major, minor)) = needed {
        if !within_glibc_ceiling((major, minor)) {
            let (top_major, top_minor) = GLIBC_CEILING;
            bail!(
                "{} needs GLIBC_{major}.{minor}, above {top_major}.{top_minor}",
                binary.display()
            );
        }
    }
    Ok(needed)
}

/// The thin images of a binary with their architectures: a universal Mach-O's slices (each a complete
/// Mach-O file), or the file itself. FMI 3.0 names a folder per architecture (`x86_64-darwin`,
/// `aarch64-darwin`) where FMI 2.0's `darwin64` holds the universal file.
pub fn thin_images(data: &[u8]) -> Result<Vec<(Architecture, Vec<u8>)>> {
    images(data)?
        .into_iter()
        .map(|image| Ok((object::File::parse(image)?.architecture(), image.to_vec())))
        .collect()
}

/// The install name (`LC_ID_DYLIB`) of each image of a Mach-O dylib: the path a program linked against
/// it records. `@rpath/<file>` is relocatable; the build path the linker writes by default is not.
pub fn install_names(binary: &Path) -> Result<Vec<String>> {
    let data = read(binary)?;
    let mut names = Vec::new();
    for image in images(&data)? {
        let name = match object::File::parse(image)? {
            object::File::MachO64(file) => {
                let endian = file.endian();
                let mut commands = file.macho_load_commands()?;
                let mut found = None;
                while let Some(command) = commands.next()? {
                    if let object::read::macho::LoadCommandVariant::IdDylib(dylib) =
                        command.variant()?
                    {
                        found = Some(command.string(endian, dylib.dylib.name)?);
                    }
                }
                found.with_context(|| format!("{} has no LC_ID_DYLIB", binary.display()))?
            }
            _ => bail!("{} is no 64-bit Mach-O dylib", binary.display()),
        };
        names.push(String::from_utf8_lossy(name).into_owned());
    }
    Ok(names)
}
