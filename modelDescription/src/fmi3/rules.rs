//! The FMI 3.0 variable rules both sides apply (FMI 3.0 §2.4.7.4): the causality × variability table
//! and its `initial` column are FMI 2.0's (§2.2.7, [`crate::initial_rule`]) with one more column,
//! `structuralParameter`, which follows `parameter` (fixed or tunable, initial exact), and one
//! change: an input's `initial` is no longer forbidden but `exact` (its default and only value; the
//! Reference FMUs write it, fmpy's validation lists it); and the default variability now depends on
//! the type.
use super::{Causality, VariableType};
use crate::{Initial, InitialRule, Variability};

/// The `initial` rule for a causality × variability combination, or `None` if FMI 3.0 forbids it.
pub fn initial_rule(causality: Causality, variability: Variability) -> Option<InitialRule> {
    let rule = crate::initial_rule(fmi2_column(causality), variability)?;
    Some(if causality == Causality::Input {
        InitialRule {
            default: Some(Initial::Exact),
            allowed: &[Initial::Exact],
        }
    } else {
        rule
    })
}

/// The FMI 2.0 column of the table that an FMI 3.0 causality shares.
pub(crate) fn fmi2_column(causality: Causality) -> crate::Causality {
    use crate::Causality as C2;
    match causality {
        Causality::StructuralParameter | Causality::Parameter => C2::Parameter,
        Causality::CalculatedParameter => C2::CalculatedParameter,
        Causality::Input => C2::Input,
        Causality::Output => C2::Output,
        Causality::Local => C2::Local,
        Causality::Independent => C2::Independent,
    }
}

/// The variability implied when the attribute is absent: continuous for Float32/Float64, discrete
/// for every other type (FMI 3.0 §2.4.7.4, variability).
pub fn default_variability(t: VariableType) -> Variability {
    match t {
        VariableType::Float32 | VariableType::Float64 => Variability::Continuous,
        _ => Variability::Discrete,
    }
}
