//! The order of value propagation at a communication point, derived from the units' ModelStructure.
//!
//! An output that depends on an input (FMI 2.0 §2.2.8 `<Outputs>` dependencies: direct feedthrough)
//! can only be read after that input is set; an output that depends on no input (a plant's state) can
//! be read at once. [`plan`] reads every needed variable as soon as its inputs are set, batching per
//! unit, so that the paper's loop becomes: get plant outputs, set controller inputs, get controller
//! outputs, set plant inputs — one call each. If no batch can be formed, the wait-for graph has a cycle:
//! an algebraic loop through feedthrough, reported with the variables on it.

use std::collections::{HashMap, HashSet};

use model_description::{Causality, ModelDescription};

use crate::scenario::{Connection, Port, ValueKind};

/// What a variable's value at a communication point depends on, among the unit's inputs.
#[derive(Debug, Clone, PartialEq)]
pub enum Reads {
    /// Nothing set at this point (a state-only output, a parameter, an unconnected input).
    Nothing,
    /// These inputs (variable indices).
    Inputs(Vec<usize>),
    /// Every input of the unit (no dependency information, or a local variable).
    AllInputs,
}

/// Reads of variable `index` from the model description: outputs from `<ModelStructure><Outputs>`
/// (absent `dependencies` = all inputs, as the standard says; an output missing from the list also
/// counts as depending on all); parameters, constants and inputs on nothing; anything else on all inputs.
pub fn reads(model: &ModelDescription, index: usize) -> Reads {
    let variable = &model.model_variables[index];
    match variable.causality {
        Causality::Output => match model
            .model_structure
            .outputs
            .iter()
            .find(|u| u.index as usize == index + 1)
        {
            Some(unknown) => match &unknown.dependencies {
                None => Reads::AllInputs,
                Some(dependencies) => Reads::Inputs(
                    dependencies
                        .iter()
                        .map(|d| *d as usize - 1)
                        .filter(|&d| {
                            model
                                .model_variables
                                .get(d)
                                .is_some_and(|v| v.causality == Causality::Input)
                        })
                        .collect(),
                ),
            },
            None => Reads::AllInputs,
        },
        Causality::Parameter | Causality::CalculatedParameter | Causality::Input => Reads::Nothing,
        Causality::Local | Causality::Independent => Reads::AllInputs,
    }
}

/// One step of propagation.
#[derive(Debug, Clone, PartialEq)]
pub enum Transfer {
    /// `fmi2Get<kind>(unit, vrs)` into `slots[first_slot ..][.. vrs.len()]`.
    Get {
        unit: usize,
        kind: ValueKind,
        vrs: Vec<u32>,
        first_slot: usize,
    },
    /// `fmi2Set<kind>(unit, vrs)` from the listed slots.
    Set {
        unit: usize,
        kind: ValueKind,
        vrs: Vec<u32>,
        slots: Vec<usize>,
    },
}

/// The propagation order and where every recorded value is found.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub transfers: Vec<Transfer>,
    /// Number of value slots (one per variable read).
    pub slots: usize,
    /// The slot of every recorded port, in record order.
    pub record_slots: Vec<usize>,
}

/// An algebraic loop: the variables on it in data-flow order, the first repeated at the end.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("algebraic loop through direct feedthrough: {} (`->` a connection, `=>` an output depending on an input in ModelStructure)", describe(.0))]
pub struct AlgebraicLoop(pub Vec<(String, bool)>);

fn describe(cycle: &[(String, bool)]) -> String {
    let mut text = String::new();
    for (i, (label, is_output)) in cycle.iter().enumerate() {
        if i > 0 {
            text.push_str(if *is_output { " => " } else { " -> " });
        }
        text.push_str(label);
    }
    text
}

/// Plans propagation for `connections` and `record` over `units` units; `reads(unit, variable)` gives
/// each variable's dependencies (see [`reads`]).
pub fn plan(
    units: usize,
    connections: &[Connection],
    record: &[Port],
    reads: impl Fn(usize, usize) -> Reads,
) -> Result<Schedule, AlgebraicLoop> {
    type Key = (usize, usize);
    let source_of: HashMap<Key, &Port> = connections
        .iter()
        .map(|c| ((c.to.unit, c.to.variable), &c.from))
        .collect();
    let mut connected_inputs: Vec<Vec<usize>> = vec![Vec::new(); units];
    for c in connections {
        connected_inputs[c.to.unit].push(c.to.variable);
    }

    // Variables to read: connection sources, and recorded variables that are not connected inputs
    // (those are recorded from their source's slot).
    let mut wanted: Vec<Port> = Vec::new();
    let mut seen: HashSet<Key> = HashSet::new();
    for port in connections.iter().map(|c| &c.from).chain(
        record
            .iter()
            .filter(|p| !source_of.contains_key(&(p.unit, p.variable))),
    ) {
        if seen.insert((port.unit, port.variable)) {
            wanted.push(port.clone());
        }
    }
    // Each wanted variable's connected inputs it waits for.
    let waits: HashMap<Key, Vec<usize>> = wanted
        .iter()
        .map(|p| {
            let connected = &connected_inputs[p.unit];
            let list = match reads(p.unit, p.variable) {
                Reads::Nothing => Vec::new(),
                Reads::Inputs(inputs) => inputs
                    .into_iter()
                    .filter(|i| connected.contains(i))
                    .collect(),
                Reads::AllInputs => connected.clone(),
            };
            ((p.unit, p.variable), list)
        })
        .collect();

    let mut slot_of: HashMap<Key, usize> = HashMap::new();
    let mut set_inputs: HashSet<Key> = HashSet::new();
    let mut pending: Vec<Port> = wanted;
    let mut transfers = Vec::new();
    let mut slots = 0;
    while !pending.is_empty() {
        // Gets: everything whose inputs are all set, batched per unit and kind, in unit order.
        let (ready, blocked): (Vec<Port>, Vec<Port>) = pending.into_iter().partition(|p| {
            waits[&(p.unit, p.variable)]
                .iter()
                .all(|i| set_inputs.contains(&(p.unit, *i)))
        });
        pending = blocked;
        if ready.is_empty() {
            return Err(find_loop(&pending, &waits, &source_of, connections));
        }
        for unit in 0..units {
            for kind in [ValueKind::Real, ValueKind::Integer, ValueKind::Boolean] {
                let batch: Vec<&Port> = ready
                    .iter()
                    .filter(|p| p.unit == unit && p.kind == kind)
                    .collect();
                if batch.is_empty() {
                    continue;
                }
                let first_slot = slots;
                for port in &batch {
                    slot_of.insert((port.unit, port.variable), slots);
                    slots += 1;
                }
                transfers.push(Transfer::Get {
                    unit,
                    kind,
                    vrs: batch.iter().map(|p| p.value_reference).collect(),
                    first_slot,
                });
            }
        }
        // Sets: every input whose source is now read, batched per unit and kind.
        for unit in 0..units {
            for kind in [ValueKind::Real, ValueKind::Integer, ValueKind::Boolean] {
                let batch: Vec<&Connection> = connections
                    .iter()
                    .filter(|c| {
                        c.to.unit == unit
                            && c.to.kind == kind
                            && !set_inputs.contains(&(c.to.unit, c.to.variable))
                            && slot_of.contains_key(&(c.from.unit, c.from.variable))
                    })
                    .collect();
                if batch.is_empty() {
                    continue;
                }
                for c in &batch {
                    set_inputs.insert((c.to.unit, c.to.variable));
                }
                transfers.push(Transfer::Set {
                    unit,
                    kind,
                    vrs: batch.iter().map(|c| c.to.value_reference).collect(),
                    slots: batch
                        .iter()
                        .map(|c| slot_of[&(c.from.unit, c.from.variable)])
                        .collect(),
                });
            }
        }
    }
    let record_slots = record
        .iter()
        .map(|p| {
            let key = (p.unit, p.variable);
            match source_of.get(&key) {
                Some(source) => slot_of[&(source.unit, source.variable)],
                None => slot_of[&key],
            }
        })
        .collect();
    Ok(Schedule {
        transfers,
        slots,
        record_slots,
    })
}

/// Finds a cycle in the wait-for graph of the blocked variables (output waits for input, input waits
/// for its source) and returns it in data-flow order.
fn find_loop(
    pending: &[Port],
    waits: &HashMap<(usize, usize), Vec<usize>>,
    source_of: &HashMap<(usize, usize), &Port>,
    connections: &[Connection],
) -> AlgebraicLoop {
    type Key = (usize, usize);
    let label: HashMap<Key, String> = connections
        .iter()
        .flat_map(|c| {
            [
                ((c.from.unit, c.from.variable), c.from.label.clone()),
                ((c.to.unit, c.to.variable), c.to.label.clone()),
            ]
        })
        .chain(
            pending
                .iter()
                .map(|p| ((p.unit, p.variable), p.label.clone())),
        )
        .collect();
    let blocked: HashSet<Key> = pending.iter().map(|p| (p.unit, p.variable)).collect();
    // Node = (key, is_output). Successors in the wait-for graph.
    let successors = |node: (Key, bool)| -> Vec<(Key, bool)> {
        let (key, is_output) = node;
        if is_output {
            waits
                .get(&key)
                .map(|inputs| inputs.iter().map(|i| ((key.0, *i), false)).collect())
                .unwrap_or_default()
        } else {
            source_of
                .get(&key)
                .filter(|s| blocked.contains(&(s.unit, s.variable)))
                .map(|s| vec![((s.unit, s.variable), true)])
                .unwrap_or_default()
        }
    };
    // Iterative DFS with an explicit path; the graph is finite and every blocked output waits on
    // something blocked, so a cycle is reached.
    let start = ((pending[0].unit, pending[0].variable), true);
    let mut path = vec![start];
    let mut on_path: HashMap<(Key, bool), usize> = HashMap::from([(start, 0)]);
    let mut visited: HashSet<(Key, bool)> = HashSet::from([start]);
    let mut stack: Vec<Vec<(Key, bool)>> = vec![successors(start)];
    while let Some(next) = stack.last_mut() {
        match next.pop() {
            Some(node) => {
                if let Some(&at) = on_path.get(&node) {
                    let mut cycle: Vec<(String, bool)> = path[at..]
                        .iter()
                        .map(|(key, is_output)| {
                            (label.get(key).cloned().unwrap_or_default(), *is_output)
                        })
                        .collect();
                    cycle.push(cycle[0].clone());
                    cycle.reverse();
                    return AlgebraicLoop(cycle);
                }
                if visited.insert(node) {
                    on_path.insert(node, path.len());
                    path.push(node);
                    stack.push(successors(node));
                }
            }
            None => {
                stack.pop();
                if let Some(node) = path.pop() {
                    on_path.remove(&node);
                }
            }
        }
    }
    AlgebraicLoop(pending.iter().map(|p| (p.label.clone(), true)).collect())
}
