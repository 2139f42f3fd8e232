//! The XSD lexical forms of FMI 3.0's numeric types, both ways: `xs:float`/`xs:double` for
//! Float32/Float64 (shortest round-trip digits, `INF`, `-INF`, `NaN`) and `xs:byte` ...
//! `xs:unsignedLong` for the integer types (range-checked by the parse).

/// A value type of an FMI 3.0 attribute.
pub(crate) trait XsdNumber: Copy {
    /// The XSD type, for error messages ("an xs:byte").
    const XSD: &'static str;
    fn parse_xsd(s: &str) -> Option<Self>;
    fn format_xsd(self) -> String;
}

macro_rules! integer {
    ($($t:ty => $xsd:literal),+ $(,)?) => {$(
        impl XsdNumber for $t {
            const XSD: &'static str = $xsd;
            fn parse_xsd(s: &str) -> Option<Self> {
                s.trim().parse().ok()
            }
            fn format_xsd(self) -> String {
                self.to_string()
            }
        }
    )+};
}

integer!(
    i8 => "xs:byte",
    u8 => "xs:unsignedByte",
    i16 => "xs:short",
    u16 => "xs:unsignedShort",
    i32 => "xs:int",
    u32 => "xs:unsignedInt",
    i64 => "xs:long",
    u64 => "xs:unsignedLong",
);

macro_rules! float {
    ($($t:ident => $xsd:literal),+ $(,)?) => {$(
        impl XsdNumber for $t {
            const XSD: &'static str = $xsd;
            /// Rust's parser alone would also take "inf", "infinity" and "nan" in any case, which the
            /// XSD does not allow.
            fn parse_xsd(s: &str) -> Option<Self> {
                let s = s.trim();
                match s {
                    "INF" | "+INF" => return Some($t::INFINITY),
                    "-INF" => return Some($t::NEG_INFINITY),
                    "NaN" => return Some($t::NAN),
                    _ => {}
                }
                if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit() || b"+-.eE".contains(&b)) {
                    return None;
                }
                s.parse().ok()
            }
            /// `{:?}` is the shortest digit string that parses back to the same value.
            fn format_xsd(self) -> String {
                if self.is_nan() {
                    "NaN".to_string()
                } else if self == $t::INFINITY {
                    "INF".to_string()
                } else if self == $t::NEG_INFINITY {
                    "-INF".to_string()
                } else {
                    format!("{self:?}")
                }
            }
        }
    )+};
}

float!(f32 => "xs:float", f64 => "xs:double");

/// `xs:hexBinary`: pairs of hex digits, either case.
pub(crate) fn parse_hex(s: &str) -> Option<Vec<u8>> {
    let s = s.trim();
    if !s.len().is_multiple_of(2) || !s.is_ascii() {
        return None;
    }
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).ok())
        .collect()
}

/// `xs:hexBinary` as written: lower-case hex digits.
pub(crate) fn format_hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
