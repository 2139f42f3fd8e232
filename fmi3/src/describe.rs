//! The FMI 3.0 modelDescription of an [`Interface`]: one `<Float64>`, `<Int32>`, `<Enumeration>`, … per FMI
//! 3.0 variable, with `<Dimension>`s for arrays, written by `model_description::fmi3`.
//!
//! FMI 3.0 gives an array one description, one unit and one range, where the FMI 2.0 table has them per
//! element. An attribute all elements share becomes the array's; a unit that differs between elements
//! (η: m, m, m, rad, rad, rad) is left off and listed in the description instead, and element
//! descriptions that differ are joined as "common part, per element: a; b; …". The binary still checks
//! each element against its own `min`/`max`.

use fmi2::{Category, Causality, Initial, Start, Variable};
use model_description::fmi3::{
    Causality as Causality3, CoSimulation, Dimension, DisplayUnit, EnumerationItem, FloatType,
    FloatVariable, IntType, IntVariable, InterfaceType, LogCategory, ModelDescription,
    ModelStructure, TypeDefinition, TypeKind, Unit, Unknown, Variable as Variable3Xml,
    VariableKind, VariableNamingConvention,
};
use model_description::SimpleTypeKind;

use crate::interface::{effective_initial, Interface, Variable3, VariableType};

/// The modelDescription of `iface` (its instantiationToken included).
pub fn model_description(iface: &Interface) -> ModelDescription {
    let d = iface.table().definition();
    let mut log_categories: Vec<LogCategory> = Category::ALL
        .iter()
        .map(|c| LogCategory {
            name: c.name().into(),
            description: Some(c.description().replace("fmi2", "fmi3")),
        })
        .collect();
    log_categories.push(LogCategory {
        name: fmi2::logging::LOG_ALL.into(),
        description: Some("all categories".into()),
    });
    ModelDescription {
        fmi_version: "3.0".into(),
        model_name: d.model_name.clone(),
        instantiation_token: iface.token().to_owned(),
        description: d.description.clone(),
        author: d.author.clone(),
        version: d.version.clone(),
        copyright: d.copyright.clone(),
        license: d.license.clone(),
        generation_tool: Some(format!("auv-fmu fmi3 {}", env!("CARGO_PKG_VERSION"))),
        generation_date_and_time: None,
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            interface: InterfaceType {
                model_identifier: d.model_identifier.clone(),
                needs_execution_tool: false,
                can_be_instantiated_only_once_per_process: false,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivatives: false,
                provides_adjoint_derivatives: false,
                provides_per_element_dependencies: true,
            },
            can_handle_variable_communication_step_size: true,
            fixed_internal_step_size: None,
            max_output_derivative_order: 0,
            recommended_intermediate_input_smoothness: 0,
            provides_intermediate_update: false,
            might_return_early_from_do_step: false,
            can_return_early_after_intermediate_update: false,
            has_event_mode: false,
            provides_evaluate_discrete_states: false,
        }),
        scheduled_execution: None,
        unit_definitions: d.units.iter().map(unit).collect(),
        type_definitions: d.types.iter().map(type_definition).collect(),
        log_categories,
        default_experiment: d.default_experiment.clone(),
        model_variables: iface
            .variables()
            .iter()
            .map(|v| variable(iface, v))
            .collect(),
        model_structure: model_structure(iface),
    }
}

fn unit(u: &model_description::Unit) -> Unit {
    Unit {
        name: u.name.clone(),
        base_unit: u.base_unit.clone(),
        display_units: u
            .display_units
            .iter()
            .map(|du| DisplayUnit {
                name: du.name.clone(),
                factor: du.factor,
                offset: du.offset,
                inverse: false,
            })
            .collect(),
    }
}

fn type_definition(t: &model_description::SimpleType) -> TypeDefinition {
    let kind = match &t.kind {
        SimpleTypeKind::Real {
            quantity,
            unit,
            display_unit,
            relative_quantity,
            min,
            max,
            nominal,
            unbounded,
        } => TypeKind::Float64(FloatType {
            quantity: quantity.clone(),
            unit: unit.clone(),
            display_unit: display_unit.clone(),
            relative_quantity: *relative_quantity,
            unbounded: *unbounded,
            min: *min,
            max: *max,
            nominal: *nominal,
        }),
        SimpleTypeKind::Integer { quantity, min, max } => TypeKind::Int32(IntType {
            quantity: quantity.clone(),
            min: *min,
            max: *max,
        }),
        SimpleTypeKind::Boolean => TypeKind::Boolean,
        SimpleTypeKind::String => TypeKind::String,
        SimpleTypeKind::Enumeration { quantity, items } => TypeKind::Enumeration {
            attributes: IntType {
                quantity: quantity.clone(),
                min: None,
                max: None,
            },
            items: items
                .iter()
                .map(|i| EnumerationItem {
                    name: i.name.clone(),
                    value: i64::from(i.value),
                    description: i.description.clone(),
                })
                .collect(),
        },
    };
    TypeDefinition {
        name: t.name.clone(),
        description: t.description.clone(),
        kind,
    }
}

fn causality(c: Causality) -> Causality3 {
    match c {
        Causality::Parameter => Causality3::Parameter,
        Causality::CalculatedParameter => Causality3::CalculatedParameter,
        Causality::Input => Causality3::Input,
        Causality::Output => Causality3::Output,
        Causality::Local => Causality3::Local,
        Causality::Independent => Causality3::Independent,
    }
}

/// The value all elements share, if they do.
fn common<T: PartialEq + Clone>(
    elements: &[Variable],
    f: impl Fn(&Variable) -> Option<T>,
) -> Option<T> {
    let first = f(elements.first()?)?;
    elements
        .iter()
        .all(|e| f(e).as_ref() == Some(&first))
        .then_some(first)
}

/// One description for the elements' descriptions (see the module documentation).
fn description(elements: &[Variable], units: Option<Vec<&str>>) -> Option<String> {
    let texts: Vec<&str> = elements
        .iter()
        .filter_map(|e| e.description.as_deref())
        .collect();
    let mut text = if texts.is_empty() {
        None
    } else if texts.iter().all(|t| *t == texts[0]) || texts.len() != elements.len() {
        Some(texts[0].to_owned())
    } else {
        let prefix_len = texts[0]
            .char_indices()
            .map(|(i, _)| i)
            .chain([texts[0].len()])
            .take_while(|&i| {
                texts
                    .iter()
                    .all(|t| t.is_char_boundary(i) && t[..i] == texts[0][..i])
            })
            .last()
            .unwrap_or(0);
        // Back to the last word boundary, so that no element's part starts mid-word.
        let cut = texts[0][..prefix_len].rfind(' ').map_or(0, |i| i + 1);
        let common = texts[0][..cut].trim_end_matches([' ', ',', ';', ':']);
        let parts: Vec<&str> = texts.iter().map(|t| t[cut..].trim()).collect();
        Some(if common.is_empty() {
            format!("per element: {}", parts.join("; "))
        } else {
            format!("{common}, per element: {}", parts.join("; "))
        })
    };
    if let Some(units) = units {
        let list = format!("units per element: {}", units.join(", "));
        text = Some(match text {
            Some(t) => format!("{t}; {list}"),
            None => list,
        });
    }
    text
}

fn starts<T>(elements: &[Variable], f: impl Fn(&Start) -> Option<T>) -> Option<Vec<T>> {
    elements
        .iter()
        .map(|e| e.start.as_ref().and_then(&f))
        .collect()
}

fn variable(iface: &Interface, v: &Variable3) -> Variable3Xml {
    let elements = iface.elements(v);
    let unit = common(elements, |e| e.unit.clone());
    let mixed_units = (unit.is_none() && elements.iter().any(|e| e.unit.is_some())).then(|| {
        elements
            .iter()
            .map(|e| e.unit.as_deref().unwrap_or("1"))
            .collect()
    });
    let float = || FloatType {
        quantity: common(elements, |e| e.quantity.clone()),
        unit: unit.clone(),
        display_unit: unit
            .as_ref()
            .and_then(|_| common(elements, |e| e.display_unit.clone())),
        relative_quantity: None,
        unbounded: None,
        min: common(elements, |e| e.min),
        max: common(elements, |e| e.max),
        nominal: common(elements, |e| e.nominal),
    };
    let int = |f: fn(f64) -> Option<i64>| IntType {
        quantity: common(elements, |e| e.quantity.clone()),
        min: common(elements, |e| e.min).and_then(f),
        max: common(elements, |e| e.max).and_then(f),
    };
    let kind = match v.variable_type {
        VariableType::Int32 => VariableKind::Int32(IntVariable {
            attributes: {
                let a = int(|x| Some(x as i64));
                IntType {
                    quantity: a.quantity,
                    min: a.min.map(|x| x as i32),
                    max: a.max.map(|x| x as i32),
                }
            },
            start: starts(elements, |s| match s {
                Start::Integer(i) => Some(*i),
                _ => None,
            }),
        }),
        VariableType::Enumeration => VariableKind::Enumeration(IntVariable {
            attributes: int(|x| Some(x as i64)),
            start: starts(elements, |s| match s {
                Start::Integer(i) => Some(i64::from(*i)),
                _ => None,
            }),
        }),
        VariableType::Boolean => VariableKind::Boolean {
            start: starts(elements, |s| match s {
                Start::Boolean(b) => Some(*b),
                _ => None,
            }),
        },
        VariableType::String => VariableKind::String {
            start: starts(elements, |s| match s {
                Start::String(t) => Some(t.clone()),
                _ => None,
            })
            .unwrap_or_default(),
        },
        // Float64, and `time`.
        _ => VariableKind::Float64(FloatVariable {
            attributes: float(),
            start: starts(elements, |s| match s {
                Start::Real(x) => Some(*x),
                _ => None,
            })
            .filter(|s| !s.is_empty()),
            derivative: None,
            reinit: None,
        }),
    };
    let first = elements.first();
    Variable3Xml {
        name: v.name.clone(),
        value_reference: v.value_reference,
        description: if v.elements.is_none() {
            Some("simulation time".into())
        } else {
            description(elements, mixed_units)
        },
        causality: causality(v.causality),
        variability: Some(v.variability),
        can_handle_multiple_set_per_time_instant: None,
        clocks: None,
        declared_type: first.and_then(|e| e.declared_type.clone()),
        initial: first.and_then(|e| e.initial),
        intermediate_update: None,
        previous: None,
        dimensions: v
            .dimensions
            .iter()
            .map(|&n| Dimension {
                start: Some(u64::from(n)),
                value_reference: None,
            })
            .collect(),
        aliases: Vec::new(),
        kind,
    }
}

/// The FMI 3.0 variables (by value reference, ascending, without duplicates) that hold the FMI 2.0
/// elements `vrs`; `None` if any element declares none (attribute absent: "depends on all").
fn owners(iface: &Interface, lists: impl Iterator<Item = Option<Vec<u32>>>) -> Option<Vec<u32>> {
    let mut deps = Vec::new();
    for list in lists {
        for vr in list? {
            if let Some((owner, _)) = iface.owner(vr) {
                deps.push(owner.value_reference);
            }
        }
    }
    deps.sort_unstable();
    deps.dedup();
    Some(deps)
}

/// Outputs with the inputs they depend on directly; initial unknowns (outputs with initial approx or
/// calculated, calculated parameters) with the knowns they are computed from.
fn model_structure(iface: &Interface) -> ModelStructure {
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for v in iface.variables() {
        let elements = iface.elements(v);
        let Some(first) = elements.first() else {
            continue;
        };
        if v.causality == Causality::Output {
            outputs.push(Unknown {
                value_reference: v.value_reference,
                dependencies: owners(iface, elements.iter().map(|e| e.depends_on.clone())),
                dependencies_kind: None,
            });
        }
        let initial_unknown = (v.causality == Causality::Output
            && matches!(
                effective_initial(first),
                Some(Initial::Approx | Initial::Calculated)
            ))
            || v.causality == Causality::CalculatedParameter;
        if initial_unknown {
            initial_unknowns.push(Unknown {
                value_reference: v.value_reference,
                dependencies: owners(iface, elements.iter().map(|e| e.initial_depends_on.clone())),
                dependencies_kind: None,
            });
        }
    }
    ModelStructure {
        outputs,
        initial_unknowns,
        ..Default::default()
    }
}
