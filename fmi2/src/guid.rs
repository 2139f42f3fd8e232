//! The GUID: a hash of the whole interface, so it is stable between builds and changes whenever
//! anything an importer can see changes (variables, types, units, attributes).
//!
//! Interim implementation until `model_description` provides its own interface hash: FNV-1a
//! (128 bit) over the `Debug` rendering of the modelDescription with an empty GUID. `Debug` of
//! these plain data types is deterministic for a given build of the workspace.

use model_description::ModelDescription;

const FNV_OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
const FNV_PRIME: u128 = 0x0000000001000000000000000000013b;

fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV_OFFSET, |h, b| {
        (h ^ u128::from(*b)).wrapping_mul(FNV_PRIME)
    })
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` derived from the interface (the `guid` field is ignored).
pub fn interface_guid(md: &ModelDescription) -> String {
    let mut md = md.clone();
    md.guid.clear();
    let h = fnv1a_128(format!("{md:?}").as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
