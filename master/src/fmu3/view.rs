//! The FMI 3.0 ↔ scenario seam: an FMI 3.0 description shown to the scenario core as the FMI 2.0
//! interface it validates and schedules every unit by (as [`crate::interface`] does for remote
//! units), with the array ↔ element mapping in this one place.
//!
//! Every scalar element of an FMI 3.0 variable becomes one FMI 2.0 ScalarVariable: a scalar keeps its
//! name, an array `eta` of shape `[6]` becomes `eta[1]` … `eta[6]`, a matrix `A` of shape `[2,3]`
//! `A[1,1]` … `A[2,3]` in row-major order: FMI 3.0's own element naming (§2.4.7.3), and the family
//! names the scenario already connects whole (`plant.eta -> controller.eta`) or by element
//! (`plant.eta[3]`), records and sets from TOML arrays. Each element gets a view value reference (its
//! position in [`View::elements`]), which the FMI 3.0 unit ([`super::unit`]) maps back to the
//! variable's own value reference and the element's offset; Gets and Sets go to the FMU whole.
//!
//! Types: Float32/Float64 are Real; every integer type is Integer (the scenario exchanges 32-bit
//! integers; a value outside that range is an error when it occurs, not a silent wrap); an
//! Enumeration stays an Enumeration of its type (so a scenario may set it by item name), items whose
//! value does not fit 32 bits left out; Boolean and String are themselves. Binary and Clock variables have no FMI 2.0 form: they are
//! not in the view (not connectable from a scenario), and [`View::not_exchanged`] lists them.

use std::collections::HashMap;

use model_description::fmi3::{self, VariableKind as K, VariableType};
use model_description::{
    Causality, CoSimulation, DisplayUnit, EnumerationAttributes, EnumerationItem,
    IntegerAttributes, ModelDescription, ModelStructure, RealAttributes, ScalarVariable,
    SimpleType, SimpleTypeKind, Unit, Unknown, VariableKind, VariableNamingConvention,
};

/// One scalar element of an FMI 3.0 variable, at a view value reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    /// The FMI 3.0 variable's value reference.
    pub vr: u32,
    /// The variable's position among the view's variables (0-based, in description order without
    /// Binary and Clock): the index of the unit's per-variable value stores.
    pub variable: usize,
    /// The element's offset in the variable's values (row-major; 0 for a scalar).
    pub offset: usize,
    /// The variable's element count (1 for a scalar).
    pub count: usize,
    /// The FMI 3.0 type of the variable.
    pub variable_type: VariableType,
}

/// The FMI 2.0-shaped interface of an FMI 3.0 FMU and the element table behind it.
#[derive(Debug, Clone)]
pub struct View {
    /// The FMI 2.0-shaped description: one ScalarVariable per array element.
    pub model_description: ModelDescription,
    /// Indexed by view value reference (= the ScalarVariable's position).
    pub elements: Vec<Element>,
    /// `name (Type)` of the variables the view leaves out (Binary, Clock).
    pub not_exchanged: Vec<String>,
}

/// `name[i,j,…]` (1-based) of flat element `offset` of an array of `shape`, row-major.
pub fn element_name(name: &str, shape: &[u64], offset: usize) -> String {
    if shape.is_empty() {
        return name.to_owned();
    }
    let mut rest = offset as u64;
    let mut indices = vec![0u64; shape.len()];
    for (k, &n) in shape.iter().enumerate().rev() {
        indices[k] = rest % n + 1;
        rest /= n;
    }
    let list: Vec<String> = indices.iter().map(u64::to_string).collect();
    format!("{name}[{}]", list.join(","))
}

impl View {
    /// The view of `md`, which has passed [`fmi3::ModelDescription::validate`] without errors (so
    /// every shape resolves).
    pub fn new(md: &fmi3::ModelDescription) -> Result<View, String> {
        let mut variables = Vec::new();
        let mut elements = Vec::new();
        let mut not_exchanged = Vec::new();
        let mut exchanged = 0;
        // FMI 3.0 value reference -> the view indices (1-based) of its elements.
        let mut indices: HashMap<u32, Vec<u32>> = HashMap::new();
        for v in &md.model_variables {
            let t = v.variable_type();
            if matches!(t, VariableType::Binary | VariableType::Clock) {
                not_exchanged.push(format!("{} ({t})", v.name));
                continue;
            }
            let shape = md.shape(v).map_err(|e| e.to_string())?;
            let count = usize::try_from(shape.iter().product::<u64>())
                .map_err(|_| format!("variable '{}': the array is too large", v.name))?;
            let causality = match v.causality {
                fmi3::Causality::StructuralParameter | fmi3::Causality::Parameter => {
                    Causality::Parameter
                }
                fmi3::Causality::CalculatedParameter => Causality::CalculatedParameter,
                fmi3::Causality::Input => Causality::Input,
                fmi3::Causality::Output => Causality::Output,
                fmi3::Causality::Local => Causality::Local,
                fmi3::Causality::Independent => Causality::Independent,
            };
            for offset in 0..count {
                indices
                    .entry(v.value_reference)
                    .or_default()
                    .push(variables.len() as u32 + 1);
                let kind = element_kind(md, v, offset);
                elements.push(Element {
                    vr: v.value_reference,
                    variable: exchanged,
                    offset,
                    count,
                    variable_type: t,
                });
                variables.push(ScalarVariable {
                    name: element_name(&v.name, &shape, offset),
                    value_reference: elements.len() as u32 - 1,
                    description: v.description.clone(),
                    causality,
                    variability: v.effective_variability(),
                    // FMI 3.0 gives inputs initial="exact", which FMI 2.0 forbids (it implies it).
                    initial: v.initial.filter(|_| causality != Causality::Input),
                    can_handle_multiple_set_per_time_instant: None,
                    kind,
                });
            }
            exchanged += 1;
        }
        let dependencies = |u: &fmi3::Unknown| {
            u.dependencies.as_ref().map(|deps| {
                let mut list: Vec<u32> = deps
                    .iter()
                    .filter_map(|d| indices.get(d))
                    .flatten()
                    .copied()
                    .collect();
                list.sort_unstable();
                list.dedup();
                list
            })
        };
        let mut outputs = Vec::new();
        for u in &md.model_structure.outputs {
            for &index in indices.get(&u.value_reference).into_iter().flatten() {
                outputs.push(Unknown {
                    index,
                    dependencies: dependencies(u),
                    dependencies_kind: None,
                });
            }
        }
        outputs.sort_by_key(|u| u.index);
        let co_simulation = md.co_simulation.as_ref().map(|cs| CoSimulation {
            model_identifier: cs.interface.model_identifier.clone(),
            can_handle_variable_communication_step_size: cs
                .can_handle_variable_communication_step_size,
            can_get_and_set_fmu_state: cs.interface.can_get_and_set_fmu_state,
            can_serialize_fmu_state: cs.interface.can_serialize_fmu_state,
            ..Default::default()
        });
        let model_description = ModelDescription {
            fmi_version: md.fmi_version.clone(),
            model_name: md.model_name.clone(),
            guid: md.instantiation_token.clone(),
            description: md.description.clone(),
            author: md.author.clone(),
            version: md.version.clone(),
            copyright: md.copyright.clone(),
            license: md.license.clone(),
            generation_tool: md.generation_tool.clone(),
            generation_date_and_time: md.generation_date_and_time.clone(),
            variable_naming_convention: VariableNamingConvention::Structured,
            number_of_event_indicators: None,
            model_exchange: None,
            co_simulation,
            unit_definitions: md
                .unit_definitions
                .iter()
                .map(|u| Unit {
                    name: u.name.clone(),
                    base_unit: u.base_unit.clone(),
                    // An inverse display unit (FMI 3.0 only) has no FMI 2.0 form.
                    display_units: u
                        .display_units
                        .iter()
                        .filter(|d| !d.inverse)
                        .map(|d| DisplayUnit {
                            name: d.name.clone(),
                            factor: d.factor,
                            offset: d.offset,
                        })
                        .collect(),
                })
                .collect(),
            type_definitions: md
                .type_definitions
                .iter()
                .filter_map(|t| match &t.kind {
                    fmi3::TypeKind::Enumeration { attributes, items } => Some(SimpleType {
                        name: t.name.clone(),
                        description: t.description.clone(),
                        kind: SimpleTypeKind::Enumeration {
                            quantity: attributes.quantity.clone(),
                            items: items
                                .iter()
                                .filter_map(|i| {
                                    Some(EnumerationItem {
                                        name: i.name.clone(),
                                        value: i32::try_from(i.value).ok()?,
                                        description: i.description.clone(),
                                    })
                                })
                                .collect(),
                        },
                    }),
                    _ => None,
                })
                .collect(),
            log_categories: md.log_categories.clone(),
            default_experiment: md.default_experiment.clone(),
            model_variables: variables,
            model_structure: ModelStructure {
                outputs,
                derivatives: Vec::new(),
                initial_unknowns: Vec::new(),
            },
        };
        Ok(View {
            model_description,
            elements,
            not_exchanged,
        })
    }
}

/// The FMI 2.0 type element of element `offset` of `v`: its start value (if given) and, for floats,
/// unit, display unit, min, max and nominal.
fn element_kind(md: &fmi3::ModelDescription, v: &fmi3::Variable, offset: usize) -> VariableKind {
    fn nth<T: Copy>(start: &Option<Vec<T>>, offset: usize) -> Option<T> {
        start.as_ref().and_then(|s| s.get(offset).copied())
    }
    macro_rules! real {
        ($f:expr) => {
            VariableKind::Real(RealAttributes {
                quantity: $f.attributes.quantity.clone(),
                unit: md.unit_of(v).map(str::to_owned),
                display_unit: $f.attributes.display_unit.clone(),
                min: $f.attributes.min.map(f64::from),
                max: $f.attributes.max.map(f64::from),
                nominal: $f.attributes.nominal.map(f64::from),
                start: nth(&$f.start, offset).map(f64::from),
                ..Default::default()
            })
        };
    }
    macro_rules! integer {
        ($i:expr) => {
            VariableKind::Integer(IntegerAttributes {
                quantity: $i.attributes.quantity.clone(),
                min: $i.attributes.min.and_then(|x| i32::try_from(x).ok()),
                max: $i.attributes.max.and_then(|x| i32::try_from(x).ok()),
                start: nth(&$i.start, offset).and_then(|x| i32::try_from(x).ok()),
                ..Default::default()
            })
        };
    }
    match &v.kind {
        K::Float32(f) => real!(f),
        K::Float64(f) => real!(f),
        K::Int8(i) => integer!(i),
        K::UInt8(i) => integer!(i),
        K::Int16(i) => integer!(i),
        K::UInt16(i) => integer!(i),
        K::Int32(i) => integer!(i),
        K::UInt32(i) => integer!(i),
        K::Int64(i) => integer!(i),
        K::UInt64(i) => integer!(i),
        K::Enumeration(i) => VariableKind::Enumeration(EnumerationAttributes {
            declared_type: v.declared_type.clone().unwrap_or_default(),
            quantity: i.attributes.quantity.clone(),
            min: i.attributes.min.and_then(|x| i32::try_from(x).ok()),
            max: i.attributes.max.and_then(|x| i32::try_from(x).ok()),
            start: nth(&i.start, offset).and_then(|x| i32::try_from(x).ok()),
        }),
        K::Boolean { start } => VariableKind::Boolean {
            declared_type: None,
            start: nth(start, offset),
        },
        K::String { start } => VariableKind::String {
            declared_type: None,
            start: start.get(offset).cloned(),
        },
        K::Binary { .. } | K::Clock(_) => unreachable!("not in the view"),
    }
}

#[cfg(test)]
mod tests {
    use super::element_name;

    #[test]
    fn element_names_are_row_major_and_one_based() {
        assert_eq!(element_name("x", &[], 0), "x");
        assert_eq!(element_name("eta", &[6], 2), "eta[3]");
        let names: Vec<String> = (0..6).map(|k| element_name("A", &[2, 3], k)).collect();
        assert_eq!(
            names,
            ["A[1,1]", "A[1,2]", "A[1,3]", "A[2,1]", "A[2,2]", "A[2,3]"]
        );
        assert_eq!(element_name("T", &[2, 2, 2], 5), "T[2,1,2]");
    }
}
