//! The FMI 2.0 rules both sides of the interface apply: the two tables of §2.2.7 (Definition of Model
//! Variables: which causality × variability combinations exist, and for each the allowed values of
//! `initial` and its default) and the C-identifier rule of `modelIdentifier` (§2.2.1, §3.3, §4.3.1).
//! The reader's validation and the `fmi2` export layer's table both use this one copy.
use crate::{Causality, Initial, Variability};

/// The `initial` column of FMI 2.0 §2.2.7's second table for one causality × variability cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InitialRule {
    /// The value implied when the attribute is absent; `None` where `initial` must not be given
    /// (causality input or independent, case D).
    pub default: Option<Initial>,
    /// The values the attribute may take (empty: it must be absent).
    pub allowed: &'static [Initial],
}

const A: InitialRule = InitialRule {
    default: Some(Initial::Exact),
    allowed: &[Initial::Exact],
};
const B: InitialRule = InitialRule {
    default: Some(Initial::Calculated),
    allowed: &[Initial::Approx, Initial::Calculated],
};
const C: InitialRule = InitialRule {
    default: Some(Initial::Calculated),
    allowed: &[Initial::Exact, Initial::Approx, Initial::Calculated],
};
const D: InitialRule = InitialRule {
    default: None,
    allowed: &[],
};

/// The `initial` rule for a causality × variability combination, or `None` if FMI 2.0 §2.2.7's first
/// table forbids the combination:
///
/// | variability \ causality | parameter | calculatedParameter | input | output | local | independent |
/// |---|---|---|---|---|---|---|
/// | constant   | –  | –  | –  | A  | A  | – |
/// | fixed      | A  | B  | –  | –  | B  | – |
/// | tunable    | A  | B  | –  | –  | B  | – |
/// | discrete   | –  | –  | D  | C  | C  | – |
/// | continuous | –  | –  | D  | C  | C  | D |
///
/// A: default exact, allowed exact. B: default calculated, allowed approx or calculated.
/// C: default calculated, allowed exact, approx or calculated. D: `initial` must not be given.
/// (The letters are ours; the standard's table uses the same four groups.)
pub fn initial_rule(causality: Causality, variability: Variability) -> Option<InitialRule> {
    use Causality as Ca;
    use Variability as V;
    match (causality, variability) {
        (Ca::Output | Ca::Local, V::Constant) => Some(A),
        (Ca::Parameter, V::Fixed | V::Tunable) => Some(A),
        (Ca::CalculatedParameter | Ca::Local, V::Fixed | V::Tunable) => Some(B),
        (Ca::Output | Ca::Local, V::Discrete | V::Continuous) => Some(C),
        (Ca::Input, V::Discrete | V::Continuous) | (Ca::Independent, V::Continuous) => Some(D),
        _ => None,
    }
}

/// Whether FMI 2.0 §2.2.7 allows the combination at all.
pub fn combination_allowed(causality: Causality, variability: Variability) -> bool {
    initial_rule(causality, variability).is_some()
}

/// The standard's default `initial` for a combination (FMI 2.0 §2.2.7's second table); `None` where
/// the attribute must be absent (inputs, the independent variable) or the combination is forbidden.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    initial_rule(causality, variability).and_then(|rule| rule.default)
}

/// Whether `s` is a C identifier (`[A-Za-z_][A-Za-z0-9_]*`): `modelIdentifier` is the prefix of the
/// C functions and the name of the shared library.
pub fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || c.is_ascii_alphabetic())
        && chars.all(|c| c == '_' || c.is_ascii_alphanumeric())
}

/// Why the standard forbids a combination (its footnotes (a)–(e) to the first table), for messages.
pub fn combination_reason(causality: Causality, variability: Variability) -> &'static str {
    use Causality as Ca;
    use Variability as V;
    match (causality, variability) {
        (Ca::Independent, _) => "the independent variable must be continuous",
        (Ca::Parameter | Ca::CalculatedParameter | Ca::Input, V::Constant) => {
            "parameters and inputs are set from the environment, whereas a constant always has its value"
        }
        (Ca::Parameter | Ca::CalculatedParameter, V::Discrete | V::Continuous) => {
            "a parameter must be fixed or tunable"
        }
        (Ca::Input, V::Fixed | V::Tunable) => "an input that is fixed or tunable is a parameter",
        (Ca::Output, V::Fixed | V::Tunable) => "a fixed or tunable output is a calculatedParameter",
        _ => "not in the standard's table",
    }
}
