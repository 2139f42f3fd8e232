//! The FMI 3.0 view of a model's variable table: the FMI 2.0 layer's scalar variables grouped into FMI 3.0
//! variables. A family `name[1]` … `name[n]` (or `name[i,j]`, row-major) with consecutive value references
//! and the same type, causality, variability and `initial` becomes one array variable `name` with a
//! `<Dimension>` per index and the first element's value reference; a variable without an index stays a
//! scalar. So one [`fmi2::Definition`] yields both descriptions, and an FMI 3.0 get or set of an array is a
//! get or set of its elements' consecutive value references in the FMI 2.0 table.
//!
//! FMI 3.0 also asks for exactly one independent variable: [`Interface::time`] is added, with the value
//! reference after the model's highest.

use std::ffi::CString;

use fmi2::{BaseType, Causality, Initial, Table, ValueReference, Variability, Variable};

/// The FMI 3.0 type of a variable: the element types of the get/set functions, plus `Enumeration`
/// (read and written with the Int64 functions, FMI 3.0 §2.4.7.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
    Enumeration,
}

impl VariableType {
    /// The element name in modelDescription.xml (`Float64`, …, `Enumeration`).
    pub fn name(self) -> &'static str {
        match self {
            VariableType::Float32 => "Float32",
            VariableType::Float64 => "Float64",
            VariableType::Int8 => "Int8",
            VariableType::UInt8 => "UInt8",
            VariableType::Int16 => "Int16",
            VariableType::UInt16 => "UInt16",
            VariableType::Int32 => "Int32",
            VariableType::UInt32 => "UInt32",
            VariableType::Int64 => "Int64",
            VariableType::UInt64 => "UInt64",
            VariableType::Boolean => "Boolean",
            VariableType::String => "String",
            VariableType::Binary => "Binary",
            VariableType::Clock => "Clock",
            VariableType::Enumeration => "Enumeration",
        }
    }

    /// The type of the functions that access it (`Int64` for `Enumeration`).
    pub fn access(self) -> VariableType {
        match self {
            VariableType::Enumeration => VariableType::Int64,
            other => other,
        }
    }

    /// The FMI 3.0 type of an FMI 2.0 layer variable: Real → Float64, Integer → Int32.
    pub fn of(base: BaseType) -> VariableType {
        match base {
            BaseType::Real => VariableType::Float64,
            BaseType::Integer => VariableType::Int32,
            BaseType::Boolean => VariableType::Boolean,
            BaseType::String => VariableType::String,
            BaseType::Enumeration => VariableType::Enumeration,
        }
    }
}

impl std::fmt::Display for VariableType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One FMI 3.0 variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub name: String,
    /// The value reference of the variable: its first element's in the FMI 2.0 table.
    pub value_reference: ValueReference,
    pub variable_type: VariableType,
    /// `<Dimension start=…>` per index (empty for a scalar); the product is [`Variable3::len`].
    pub dimensions: Vec<u32>,
    /// Where its elements are in [`fmi2::Definition::variables`] (`None` for `time`).
    pub elements: Option<std::ops::Range<usize>>,
    pub causality: Causality,
    pub variability: Variability,
}

impl Variable3 {
    /// The number of values a get or set of the variable moves.
    #[inline]
    pub fn len(&self) -> usize {
        self.dimensions.iter().map(|&d| d as usize).product()
    }

    /// Whether it holds no value (never: arrays have at least one element).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The FMI 2.0 value references of its elements, in serialization (row-major) order.
    #[inline]
    pub fn element_vrs(&self) -> std::ops::Range<ValueReference> {
        self.value_reference..self.value_reference + self.len() as ValueReference
    }

    /// Whether it is an array (has `<Dimension>`s).
    pub fn is_array(&self) -> bool {
        !self.dimensions.is_empty()
    }
}

/// The FMI 3.0 variables of a model, looked up by value reference in O(1), and the instantiation token.
#[derive(Debug)]
pub struct Interface {
    table: Table,
    variables: Vec<Variable3>,
    /// `position[vr]` = index into `variables` + 1 (0: no FMI 3.0 variable has this value reference).
    position: Vec<u32>,
    /// For every FMI 2.0 element value reference: the FMI 3.0 variable holding it and its 0-based index.
    owner: Vec<(u32, u32)>,
    token: String,
    token_c: CString,
}

/// `name[i,j]` → (`name`, [i, j]); a name without a trailing index is a scalar.
fn split_indices(name: &str) -> Option<(&str, Vec<u32>)> {
    let inner = name.strip_suffix(']')?;
    let open = inner.rfind('[')?;
    let indices = inner[open + 1..]
        .split(',')
        .map(|i| i.trim().parse::<u32>().ok().filter(|&i| i >= 1))
        .collect::<Option<Vec<u32>>>()?;
    Some((&name[..open], indices))
}

/// Whether two elements may be parts of one array variable.
fn same_kind(a: &Variable, b: &Variable) -> bool {
    a.base_type == b.base_type
        && a.causality == b.causality
        && a.variability == b.variability
        && a.initial == b.initial
        && a.declared_type == b.declared_type
}

impl Interface {
    /// Groups the table's variables (see the module documentation); the error names a family that does
    /// not form a full array.
    pub fn build(table: Table) -> Result<Interface, String> {
        let vars = &table.definition().variables;
        let time_vr = vars
            .iter()
            .map(|v| v.value_reference)
            .max()
            .map_or(0, |m| m + 1);
        let mut variables = vec![Variable3 {
            name: "time".into(),
            value_reference: time_vr,
            variable_type: VariableType::Float64,
            dimensions: Vec::new(),
            elements: None,
            causality: Causality::Independent,
            variability: Variability::Continuous,
        }];
        let mut i = 0;
        while i < vars.len() {
            let first = &vars[i];
            let (name, dimensions, end) = match split_indices(&first.name) {
                None => (first.name.clone(), Vec::new(), i + 1),
                Some((base, _)) => {
                    let mut end = i;
                    while end < vars.len()
                        && split_indices(&vars[end].name).is_some_and(|(b, _)| b == base)
                    {
                        end += 1;
                    }
                    (base.to_owned(), array_dimensions(&vars[i..end])?, end)
                }
            };
            variables.push(Variable3 {
                name,
                value_reference: first.value_reference,
                variable_type: VariableType::of(first.base_type),
                dimensions,
                elements: Some(i..end),
                causality: first.causality,
                variability: first.variability,
            });
            i = end;
        }
        let mut position = vec![0u32; time_vr as usize + 1];
        let mut owner = vec![(0u32, 0u32); time_vr as usize];
        for (k, v) in variables.iter().enumerate() {
            position[v.value_reference as usize] = k as u32 + 1;
            if v.elements.is_some() {
                for (e, vr) in v.element_vrs().enumerate() {
                    owner[vr as usize] = (k as u32, e as u32);
                }
            }
        }
        let token = instantiation_token(&table, &variables);
        let token_c = CString::new(token.as_str()).map_err(|e| e.to_string())?;
        Ok(Interface {
            table,
            variables,
            position,
            owner,
            token,
            token_c,
        })
    }

    /// The FMI 2.0 table the variables are grouped from (the get/set checks of each element).
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Every FMI 3.0 variable: `time`, then the model's in definition order.
    pub fn variables(&self) -> &[Variable3] {
        &self.variables
    }

    /// The independent variable `time`.
    pub fn time(&self) -> &Variable3 {
        &self.variables[0]
    }

    /// The variable with value reference `vr`, if there is one.
    #[inline]
    pub fn variable(&self, vr: ValueReference) -> Option<&Variable3> {
        match self.position.get(vr as usize) {
            Some(&p) if p > 0 => Some(&self.variables[p as usize - 1]),
            _ => None,
        }
    }

    /// The variable and 0-based element index that hold FMI 2.0 element `vr`.
    pub fn owner(&self, vr: ValueReference) -> Option<(&Variable3, usize)> {
        self.table.slot(vr)?;
        let &(k, e) = self.owner.get(vr as usize)?;
        Some((&self.variables[k as usize], e as usize))
    }

    /// The FMI 2.0 layer variables (elements) of `v`.
    pub fn elements(&self, v: &Variable3) -> &[Variable] {
        match &v.elements {
            Some(r) => &self.table.definition().variables[r.clone()],
            None => &[],
        }
    }

    /// `instantiationToken` of modelDescription.xml, checked by fmi3Instantiate*.
    pub fn token(&self) -> &str {
        &self.token
    }

    pub(crate) fn token_c(&self) -> &std::ffi::CStr {
        &self.token_c
    }

    /// The direct dependencies of element `element` of `v` (0-based) on inputs, as (input variable,
    /// 0-based element) pairs: the element's `depends_on` in the FMI 2.0 table, every input element
    /// when it declares none (the FMI default "depends on all").
    pub fn dependencies(&self, v: &Variable3, element: usize) -> Vec<(&Variable3, usize)> {
        let Some(e) = self.elements(v).get(element) else {
            return Vec::new();
        };
        match &e.depends_on {
            Some(vrs) => vrs.iter().filter_map(|&vr| self.owner(vr)).collect(),
            None => self
                .variables
                .iter()
                .filter(|x| x.causality == Causality::Input)
                .flat_map(|x| (0..x.len()).map(move |i| (x, i)))
                .collect(),
        }
    }
}

/// The dimensions of a family `name[...]`: every index combination of a row-major grid exactly once, in
/// order, with consecutive value references and elements of one kind.
fn array_dimensions(family: &[Variable]) -> Result<Vec<u32>, String> {
    let first = &family[0];
    let indices: Vec<Vec<u32>> = family
        .iter()
        .map(|v| split_indices(&v.name).map(|(_, i)| i).unwrap_or_default())
        .collect();
    let rank = indices[0].len();
    let dimensions: Vec<u32> = (0..rank)
        .map(|d| {
            indices
                .iter()
                .map(|i| i.get(d).copied().unwrap_or(0))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let base = split_indices(&first.name).map_or("", |(b, _)| b);
    let mut expected = vec![1u32; rank];
    for (k, (v, idx)) in family.iter().zip(&indices).enumerate() {
        if *idx != expected {
            return Err(format!(
                "variable '{}': the elements of array '{base}' must run row-major from [{}] without gaps",
                v.name,
                vec!["1"; rank].join(",")
            ));
        }
        if v.value_reference != first.value_reference + k as u32 {
            return Err(format!(
                "variable '{}': the elements of array '{base}' need consecutive value references",
                v.name
            ));
        }
        if !same_kind(first, v) {
            return Err(format!(
                "variable '{}': the elements of array '{base}' differ in type, causality, variability or initial",
                v.name
            ));
        }
        // The next row-major index.
        for d in (0..rank).rev() {
            expected[d] += 1;
            if expected[d] <= dimensions[d] {
                break;
            }
            expected[d] = 1;
        }
    }
    let len: usize = dimensions.iter().map(|&d| d as usize).product();
    if len != family.len() {
        return Err(format!(
            "array '{base}': {} elements do not fill its dimensions {dimensions:?}",
            family.len()
        ));
    }
    Ok(dimensions)
}

/// The instantiationToken: [`model_description::fmi3::instantiation_token`] of this interface's
/// modelDescription, computed from the variables themselves (every instantiation builds an interface, and
/// building the whole modelDescription there would cost more than the rest of it; a test holds the two
/// equal): the FMI 2.0 interface hash over name, value reference, type with its dimensions and an
/// enumeration's items (`Float64[8,3]`, `Enumeration{BSTSMC=1,ABSTSMC=2}`), causality, variability,
/// declared type and unit.
fn instantiation_token(table: &Table, variables: &[Variable3]) -> String {
    let d = table.definition();
    let elements = |v: &Variable3| match &v.elements {
        Some(r) => &d.variables[r.clone()],
        None => &[],
    };
    let typed: Vec<String> = variables
        .iter()
        .map(|v| {
            let mut t = v.variable_type.name().to_owned();
            if v.is_array() {
                let dims: Vec<String> = v.dimensions.iter().map(u32::to_string).collect();
                t.push_str(&format!("[{}]", dims.join(",")));
            }
            let declared = elements(v).first().and_then(|e| e.declared_type.as_deref());
            let items = declared
                .and_then(|name| d.types.iter().find(|t| t.name == name))
                .and_then(|t| match &t.kind {
                    model_description::SimpleTypeKind::Enumeration { items, .. } => Some(items),
                    _ => None,
                });
            if let Some(items) = items {
                let items: Vec<String> = items
                    .iter()
                    .map(|i| format!("{}={}", i.name, i.value))
                    .collect();
                t.push_str(&format!("{{{}}}", items.join(",")));
            }
            t
        })
        .collect();
    model_description::guid_of(
        "3.0",
        &d.model_name,
        variables.iter().zip(&typed).map(|(v, t)| {
            let els = elements(v);
            let unit = els
                .first()
                .and_then(|e| e.unit.as_deref())
                .filter(|u| els.iter().all(|e| e.unit.as_deref() == Some(u)));
            model_description::InterfaceVariable {
                name: &v.name,
                value_reference: v.value_reference,
                base_type: t,
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                declared_type: els.first().and_then(|e| e.declared_type.as_deref()),
                unit,
                items: None,
            }
        }),
    )
}

/// The effective `initial` of a variable (the standard's default when omitted).
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial
        .or_else(|| fmi2::default_initial(v.causality, v.variability))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::{integer, real, real_array, real_matrix, Causality::*, Definition, Variability::*};

    fn interface(d: Definition) -> Result<Interface, String> {
        Interface::build(Table::build(d)?)
    }

    #[test]
    fn families_become_arrays_and_scalars_stay() {
        let d = Definition::new("M")
            .variable(real_array("u", 0, 3, Input, Continuous).start_all(0.0))
            .variable(real_matrix("p", 10, 2, 3, Parameter, Fixed).start_all(1.0))
            .variable(integer("n", 20, Parameter, Fixed).start(2))
            .variable(real("y", 30, Output, Continuous).depends_on(&[1]));
        let i = interface(d).unwrap();
        let names: Vec<(&str, u32, Vec<u32>)> = i
            .variables()
            .iter()
            .map(|v| (v.name.as_str(), v.value_reference, v.dimensions.clone()))
            .collect();
        assert_eq!(
            names,
            [
                ("time", 31, vec![]),
                ("u", 0, vec![3]),
                ("p", 10, vec![2, 3]),
                ("n", 20, vec![]),
                ("y", 30, vec![])
            ]
        );
        assert_eq!(i.variable(10).unwrap().len(), 6);
        assert_eq!(i.variable(10).unwrap().element_vrs(), 10..16);
        assert_eq!(
            i.variable(11),
            None,
            "an element is not an FMI 3.0 variable"
        );
        assert_eq!(i.variable(20).unwrap().variable_type, VariableType::Int32);
        let (p, e) = i.owner(14).unwrap();
        assert_eq!((p.name.as_str(), e), ("p", 4));
        // y depends on u[2]: input u, element index 1.
        let y = i.variable(30).unwrap();
        let deps: Vec<(&str, usize)> = i
            .dependencies(y, 0)
            .into_iter()
            .map(|(v, e)| (v.name.as_str(), e))
            .collect();
        assert_eq!(deps, [("u", 1)]);
        assert!(i.token().starts_with('{') && i.token().len() == 38);
    }

    #[test]
    fn a_family_with_a_gap_or_mixed_kinds_is_refused() {
        let gap = Definition::new("M")
            .variable(real("a[1]", 0, Input, Continuous).start(0.0))
            .variable(real("a[3]", 1, Input, Continuous).start(0.0));
        let e = interface(gap).unwrap_err();
        assert!(e.contains("'a[3]'") && e.contains("row-major"), "{e}");
        let mixed = Definition::new("M")
            .variable(real("a[1]", 0, Input, Continuous).start(0.0))
            .variable(real("a[2]", 1, Parameter, Fixed).start(0.0));
        let e = interface(mixed).unwrap_err();
        assert!(e.contains("differ in type, causality"), "{e}");
    }

    /// The token changes with anything an importer relies on: a dimension, a value reference.
    #[test]
    fn the_token_hashes_the_fmi3_interface() {
        let make = |n: usize, vr: u32| {
            interface(
                Definition::new("M")
                    .variable(real_array("u", vr, n, Input, Continuous).start_all(0.0)),
            )
            .unwrap()
            .token()
            .to_owned()
        };
        assert_eq!(make(3, 0), make(3, 0));
        assert_ne!(make(3, 0), make(4, 0));
        assert_ne!(make(3, 0), make(3, 1));
    }
}
