//! The order of value propagation at a communication point, derived from the units' ModelStructure.
//!
//! An output that depends on an input (FMI 2.0 §2.2.8 `<Outputs>` dependencies: direct feedthrough)
//! can only be read after that input is set; an output that depends on no input (a plant's state) can
//! be read at once. [`plan`] reads every needed variable as soon as its inputs are set, batching per
//! unit, so that the paper's loop becomes: get plant outputs, set controller inputs, get controller
//! outputs, set plant inputs — one call each. If no batch can be formed, the wait-for graph has a cycle:
//! an algebraic loop through feedthrough, reported with the variables on it.

// 9 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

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
///
/// Connection sources are read as soon as the inputs they depend on are set (rounds of Gets, then the
/// Sets they allow). A variable that is only recorded joins an existing Get of its unit that comes
/// after its inputs are set (the latest one), so recording costs no extra call where it can be helped;
/// otherwise it is read in one final Get per unit.
pub fn plan(
    units: usize,
    connections: &[Connection],
    record: &[Port],
    reads: impl Fn(usize, usize) -> Reads,
) -> Result<Schedule, AlgebraicLoop> {
    type Key = (usize, usize);
    const KINDS: [ValueKind; 3] = [ValueKind::Real, ValueKind::Integer, ValueKind::Boolean];
    let source_of: HashMap<Key, &Port> = connections
        .iter()
        .map(|c| ((c.to.unit, c.to.variable), &c.from))
        .collect();
    let mut connected_inputs: Vec<Vec<usize>> = vec![Vec::new(); units];
    for c in connections {
        connected_inputs[c.to.unit].push(c.to.variable);
    }
    let waits_of = |p: &Port| -> Vec<usize> {
        let connected = &connected_inputs[p.unit];
        match reads(p.unit, p.variable) {
            Reads::Nothing => Vec::new(),
            Reads::Inputs(inputs) => inputs
                .into_iter()
                .filter(|i| connected.contains(i))
                .collect(),
            Reads::AllInputs => connected.clone(),
        }
    };

    // Connection sources, each once.
    let mut sources: Vec<Port> = Vec::new();
    let mut seen: HashSet<Key> = HashSet::new();
    for port in connections.iter().map(|c| &c.from) {
        if seen.insert((port.unit, port.variable)) {
            sources.push(port.clone());
        }
    }
    let waits: HashMap<Key, Vec<usize>> = sources
        .iter()
        .map(|p| ((p.unit, p.variable), waits_of(p)))
        .collect();

    enum Op<'c> {
        Get {
            unit: usize,
            kind: ValueKind,
            ports: Vec<Port>,
        },
        Set {
            unit: usize,
            kind: ValueKind,
            connections: Vec<&'c Connection>,
        },
    }
    let mut ops: Vec<Op> = Vec::new();
    // For every set input, the index of the op that set it.
    let mut set_at: HashMap<Key, usize> = HashMap::new();
    let mut read: HashSet<Key> = HashSet::new();
    let mut pending = sources;
    while !pending.is_empty() {
        let (ready, blocked): (Vec<Port>, Vec<Port>) = pending.into_iter().partition(|p| {
            waits[&(p.unit, p.variable)]
                .iter()
                .all(|i| set_at.contains_key(&(p.unit, *i)))
        });
        pending = blocked;
        if ready.is_empty() {
            return Err(find_loop(&pending, &waits, &source_of, connections));
        }
        for unit in 0..units {
            for kind in KINDS {
                let ports: Vec<Port> = ready
                    .iter()
                    .filter(|p| p.unit == unit && p.kind == kind)
                    .cloned()
                    .collect();
                if !ports.is_empty() {
                    read.extend(ports.iter().map(|p| (p.unit, p.variable)));
                    ops.push(Op::Get { unit, kind, ports });
                }
            }
        }
        for unit in 0..units {
            for kind in KINDS {
                let batch: Vec<&Connection> = connections
                    .iter()
                    .filter(|c| {
                        c.to.unit == unit
                            && c.to.kind == kind
                            && !set_at.contains_key(&(c.to.unit, c.to.variable))
                            && read.contains(&(c.from.unit, c.from.variable))
                    })
                    .collect();
                if !batch.is_empty() {
                    for c in &batch {
                        set_at.insert((c.to.unit, c.to.variable), ops.len());
                    }
                    ops.push(Op::Set {
                        unit,
                        kind,
                        connections: batch,
                    });
                }
            }
        }
    }

    // Recorded variables that are neither read above nor connected inputs (those come from their
    // source's slot): into the latest Get of their unit and kind after their inputs are set, else a
    // final Get.
    let mut finals: Vec<(usize, ValueKind, Vec<Port>)> = Vec::new();
    for port in record {
        let key = (port.unit, port.variable);
        if read.contains(&key) || source_of.contains_key(&key) {
            continue;
        }
        read.insert(key);
        let waits = waits_of(port);
        let latest_input = waits
            .iter()
            .filter_map(|i| set_at.get(&(port.unit, *i)))
            .max()
            .copied();
        let host = ops.iter().rposition(|op| {
            matches!(op, Op::Get { unit, kind, .. } if *unit == port.unit && *kind == port.kind)
        });
        match host {
            Some(at) if latest_input.is_none_or(|set| set < at) => {
                if let Op::Get { ports, .. } = &mut ops[at] {
                    ports.push(port.clone());
                }
            }
            _ => match finals
                .iter_mut()
                .find(|(u, k, _)| *u == port.unit && *k == port.kind)
            {
                Some((_, _, ports)) => ports.push(port.clone()),
                None => finals.push((port.unit, port.kind, vec![port.clone()])),
            },
        }
    }
    ops.extend(
        finals
            .into_iter()
            .map(|(unit, kind, ports)| Op::Get { unit, kind, ports }),
    );

    // Slots in op order: every Get writes a contiguous run.
    let mut slot_of: HashMap<Key, usize> = HashMap::new();
    let mut slots = 0;
    let mut transfers = Vec::with_capacity(ops.len());
    for op in &ops {
        match op {
            Op::Get { unit, kind, ports } => {
                let first_slot = slots;
                for p in ports {
                    slot_of.insert((p.unit, p.variable), slots);
                    slots += 1;
                }
                transfers.push(Transfer::Get {
                    unit: *unit,
                    kind: *kind,
                    vrs: ports.iter().map(|p| p.value_reference).collect(),
                    first_slot,
                });
            }
            Op::Set {
                unit,
                kind,
                connections,
            } => transfers.push(Transfer::Set {
                unit: *unit,
                kind: *kind,
                vrs: connections.iter().map(|c| c.to.value_reference).collect(),
                slots: connections
                    .iter()
                    .map(|c| slot_of[&(c.from.unit, c.from.variable)])
                    .collect(),
            }),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn port(unit: usize, variable: usize, label: &str) -> Port {
        Port {
            unit,
            variable,
            value_reference: variable as u32 * 10,
            kind: ValueKind::Real,
            label: label.into(),
        }
    }

    /// The paper's loop: plant (unit 0) outputs eta (var 0), nu (1), thrust (2, depends on input cmd, 3);
    /// controller (unit 1) inputs eta (0), nu (1), output cmd (2) with feedthrough from both, eta_d (3)
    /// with none. Expected: Get plant [eta, nu], Set controller, Get controller [cmd, eta_d], Set plant,
    /// Get plant [thrust] (it reads the command set just before).
    #[test]
    fn the_paper_loop_is_one_call_per_batch_in_dependency_order() {
        let connections = vec![
            Connection {
                from: port(0, 0, "plant.eta"),
                to: port(1, 0, "controller.eta"),
            },
            Connection {
                from: port(0, 1, "plant.nu"),
                to: port(1, 1, "controller.nu"),
            },
            Connection {
                from: port(1, 2, "controller.cmd"),
                to: port(0, 3, "plant.cmd"),
            },
        ];
        let record = vec![
            port(0, 0, "plant.eta"),
            port(1, 3, "controller.eta_d"),
            port(0, 2, "plant.thrust"),
            port(1, 0, "controller.eta"),
        ];
        let reads = |unit: usize, variable: usize| match (unit, variable) {
            (0, 2) => Reads::Inputs(vec![3]),
            (1, 2) => Reads::Inputs(vec![0, 1]),
            _ => Reads::Nothing,
        };
        let schedule = plan(2, &connections, &record, reads).unwrap();
        assert_eq!(
            schedule.transfers,
            vec![
                Transfer::Get {
                    unit: 0,
                    kind: ValueKind::Real,
                    vrs: vec![0, 10],
                    first_slot: 0
                },
                Transfer::Set {
                    unit: 1,
                    kind: ValueKind::Real,
                    vrs: vec![0, 10],
                    slots: vec![0, 1]
                },
                Transfer::Get {
                    unit: 1,
                    kind: ValueKind::Real,
                    vrs: vec![20, 30],
                    first_slot: 2
                },
                Transfer::Set {
                    unit: 0,
                    kind: ValueKind::Real,
                    vrs: vec![30],
                    slots: vec![2]
                },
                Transfer::Get {
                    unit: 0,
                    kind: ValueKind::Real,
                    vrs: vec![20],
                    first_slot: 4
                },
            ]
        );
        // plant.eta from slot 0, eta_d 3 (read with the command), thrust 4, and the connected input
        // controller.eta from its source's slot.
        assert_eq!(schedule.record_slots, vec![0, 3, 4, 0]);
        assert_eq!(schedule.slots, 5);
    }

    #[test]
    fn absent_dependencies_mean_all_inputs() {
        // Two units, each output depending on all inputs, wired in a ring: a loop.
        let connections = vec![
            Connection {
                from: port(0, 1, "a.y"),
                to: port(1, 0, "b.u"),
            },
            Connection {
                from: port(1, 1, "b.y"),
                to: port(0, 0, "a.u"),
            },
        ];
        let error = plan(2, &connections, &[], |_, v| {
            if v == 1 {
                Reads::AllInputs
            } else {
                Reads::Nothing
            }
        })
        .unwrap_err();
        let text = error.to_string();
        assert!(
            text.contains("a.y -> b.u => b.y -> a.u => a.y")
                || text.contains("b.y -> a.u => a.y -> b.u => b.y"),
            "{text}"
        );
        // The same ring with b's output depending on nothing is fine: b first, then a.
        let schedule = plan(2, &connections, &[], |u, v| {
            if u == 0 && v == 1 {
                Reads::AllInputs
            } else {
                Reads::Nothing
            }
        })
        .unwrap();
        assert!(matches!(
            schedule.transfers[0],
            Transfer::Get { unit: 1, .. }
        ));
    }
}
