//! Looking up an FMU's variables by name, including structured-name families (`eta[1]`…`eta[6]`,
//! `thruster_position[1,1]`…`[8,3]`, FMI 2.0 §2.2.9 "structured" naming) addressed by their base name.

// 7 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::collections::HashMap;

use model_description::{ModelDescription, ScalarVariable};

/// Name → variable index tables of one model description (built once, at validation).
pub struct VariableTable<'a> {
    pub model: &'a ModelDescription,
    by_name: HashMap<&'a str, usize>,
    /// Base name → members as (indices, variable index), sorted by indices.
    families: HashMap<&'a str, Vec<(Vec<u32>, usize)>>,
}

/// `base[i,j,…]` → (`base`, [i, j, …]); `None` for a name that is not an array element.
pub fn split_indexed_name(name: &str) -> Option<(&str, Vec<u32>)> {
    let inner = name.strip_suffix(']')?;
    let open = inner.rfind('[')?;
    let (base, list) = (&inner[..open], &inner[open + 1..]);
    if base.is_empty() {
        return None;
    }
    let indices: Option<Vec<u32>> = list
        .split(',')
        .map(|part| part.trim().parse().ok())
        .collect();
    Some((base, indices?))
}

/// What a `unit.variable` reference names: one variable, or a family of them in index order.
#[derive(Debug, Clone, PartialEq)]
pub enum Selection {
    Scalar(usize),
    Family {
        base: String,
        members: Vec<(Vec<u32>, usize)>,
    },
}

impl Selection {
    /// The variable indices, in order.
    pub fn indices(&self) -> Vec<usize> {
        match self {
            Selection::Scalar(index) => vec![*index],
            Selection::Family { members, .. } => members.iter().map(|(_, index)| *index).collect(),
        }
    }
}

impl<'a> VariableTable<'a> {
    pub fn new(model: &'a ModelDescription) -> Self {
        let mut by_name = HashMap::with_capacity(model.model_variables.len());
        let mut families: HashMap<&str, Vec<(Vec<u32>, usize)>> = HashMap::new();
        for (index, variable) in model.model_variables.iter().enumerate() {
            by_name.insert(variable.name.as_str(), index);
            if let Some((base, indices)) = split_indexed_name(&variable.name) {
                families.entry(base).or_default().push((indices, index));
            }
        }
        for members in families.values_mut() {
            members.sort();
        }
        VariableTable {
            model,
            by_name,
            families,
        }
    }

    pub fn variable(&self, index: usize) -> &'a ScalarVariable {
        &self.model.model_variables[index]
    }

    /// An exact name first, then a family base name.
    pub fn select(&self, name: &str) -> Option<Selection> {
        if let Some(&index) = self.by_name.get(name) {
            return Some(Selection::Scalar(index));
        }
        self.families.get(name).map(|members| Selection::Family {
            base: name.to_owned(),
            members: members.clone(),
        })
    }

    /// The variable index of an exact name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Up to three variable names that start like `name` (for "did you mean" in errors).
    pub fn similar(&self, name: &str) -> Vec<String> {
        let stem: String = name.chars().take(3).collect::<String>().to_lowercase();
        let mut names: Vec<String> = self
            .families
            .keys()
            .map(|s| s.to_string())
            .chain(
                self.by_name
                    .keys()
                    .filter(|n| split_indexed_name(n).is_none())
                    .map(|s| s.to_string()),
            )
            .filter(|candidate| !stem.is_empty() && candidate.to_lowercase().starts_with(&stem))
            .collect();
        names.sort();
        names.truncate(3);
        names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexed_names_split() {
        assert_eq!(split_indexed_name("eta[3]"), Some(("eta", vec![3])));
        assert_eq!(
            split_indexed_name("thruster_position[8,3]"),
            Some(("thruster_position", vec![8, 3]))
        );
        assert_eq!(split_indexed_name("a.b[2]"), Some(("a.b", vec![2])));
        assert_eq!(split_indexed_name("eta"), None);
        assert_eq!(split_indexed_name("[3]"), None);
        assert_eq!(split_indexed_name("x[a]"), None);
    }
}
