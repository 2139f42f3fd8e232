//! A GUID derived from the FMU's interface, so that the same variable table gives the same GUID on
//! every build and platform, and any change an importer could trip over gives a new one.
use sha2::{Digest, Sha256};

use crate::{EnumerationItem, ModelDescription, SimpleTypeKind};

/// The interface GUID of `md`: SHA-256 of a canonical encoding of the interface, its first 16 bytes
/// formatted as an RFC 9562 version-8 (custom) UUID in braces, lower-case:
/// `{xxxxxxxx-xxxx-8xxx-[89ab]xxx-xxxxxxxxxxxx}`.
///
/// What is hashed (the contract an importer relies on): `fmiVersion`, `modelName`, and for every
/// ScalarVariable in order its name, value reference, base type, causality, variability,
/// `declaredType`, unit (own or from the declared type) and, for enumerations, the items
/// (name and value) of the declared type. Not hashed: descriptions, start values, min/max/nominal,
/// display units, the capability flags and the document's metadata: a start value is a default the
/// importer may override, not a way of addressing the FMU, so editing one (or a description) keeps
/// saved FMU states and connections valid.
///
/// Canonical encoding: each field is written as its UTF-8 byte length in decimal, `:`, then the
/// bytes; fields are concatenated without separators (so no name can imitate a field boundary).
/// The field sequence is `"auv-fmu interface v1"`, fmiVersion, modelName, the number of variables,
/// then per variable name, valueReference, base type (`Real`...), causality, variability,
/// declaredType (empty if none), unit (empty if none), and for an enumeration the number of items
/// followed by each item's name and value. Numbers are decimal.
pub fn interface_guid(md: &ModelDescription) -> String {
    guid_of(
        &md.fmi_version,
        &md.model_name,
        md.model_variables.iter().map(|v| InterfaceVariable {
            name: &v.name,
            value_reference: v.value_reference,
            base_type: v.base_type().as_str(),
            causality: v.causality.as_str(),
            variability: v.variability.as_str(),
            declared_type: v.declared_type(),
            unit: md.unit_of(v),
            items: match &v.kind {
                crate::VariableKind::Enumeration(e) => {
                    Some(match md.simple_type(&e.declared_type).map(|t| &t.kind) {
                        Some(SimpleTypeKind::Enumeration { items, .. }) => items.as_slice(),
                        _ => &[],
                    })
                }
                _ => None,
            },
        }),
    )
}

/// What of one ScalarVariable the interface GUID covers (see [`interface_guid`]): an exporter that
/// holds its interface in another form (the `fmi2` crate's variable table) hashes the same fields
/// without building a whole [`ModelDescription`] first.
#[derive(Debug, Clone, Copy)]
pub struct InterfaceVariable<'a> {
    pub name: &'a str,
    pub value_reference: u32,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub base_type: &'a str,
    pub causality: &'a str,
    pub variability: &'a str,
    pub declared_type: Option<&'a str>,
    /// The unit, the variable's own or its declared type's.
    pub unit: Option<&'a str>,
    /// For an enumeration, its declared type's items (empty when the type is missing).
    pub items: Option<&'a [EnumerationItem]>,
}

/// The interface GUID of a model of this name and these variables, in order: the function behind
/// [`interface_guid`].
pub fn guid_of<'a>(
    fmi_version: &str,
    model_name: &str,
    variables: impl ExactSizeIterator<Item = InterfaceVariable<'a>>,
) -> String {
    let mut enc = Canonical::default();
    enc.field("auv-fmu interface v1");
    enc.field(fmi_version);
    enc.field(model_name);
    enc.field(&variables.len().to_string());
    for v in variables {
        enc.field(v.name);
        enc.field(&v.value_reference.to_string());
        enc.field(v.base_type);
        enc.field(v.causality);
        enc.field(v.variability);
        enc.field(v.declared_type.unwrap_or(""));
        enc.field(v.unit.unwrap_or(""));
        if let Some(items) = v.items {
            enc.field(&items.len().to_string());
            for item in items {
                enc.field(&item.name);
                enc.field(&item.value.to_string());
            }
        }
    }
    let digest = Sha256::digest(&enc.bytes);
    let mut b = [0u8; 16];
    b.copy_from_slice(&digest[..16]);
    b[6] = (b[6] & 0x0f) | 0x80; // version 8: custom
    b[8] = (b[8] & 0x3f) | 0x80; // variant: RFC 9562
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[derive(Default)]
struct Canonical {
    bytes: Vec<u8>,
}

impl Canonical {
    fn field(&mut self, s: &str) {
        self.bytes.extend_from_slice(s.len().to_string().as_bytes());
        self.bytes.push(b':');
        self.bytes.extend_from_slice(s.as_bytes());
    }
}
