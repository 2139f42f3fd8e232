//! The list of value references a getter or setter checked last, shared by the FMI 2.0 and FMI 3.0
//! export layers: masters pass the same lists at every communication point, and comparing a list
//! with the last one costs less than checking each reference again.

use crate::state_machine::Phase;
use crate::types::fmi2ValueReference;

/// The value references of the last get or set call whose references all passed the per-reference
/// checks, with the state (`P`: the FMI version's state machine) they were checked in. The variable
/// table is immutable and the state is part of the key, so a match means the same checks would pass
/// again. Only lists of freely settable references (see [`crate::Table::access`]) are kept for sets:
/// their values still get the NaN check every call. Stored inline (no allocation, ever); longer
/// lists are simply checked every time.
#[derive(Debug)]
pub struct CheckedList<P = Phase> {
    vrs: [fmi2ValueReference; CAPACITY],
    len: usize,
    phase: Option<P>,
}

/// The longest list remembered (a paper-loop unit reads at most 38 values per call).
const CAPACITY: usize = 128;

impl<P> Default for CheckedList<P> {
    fn default() -> Self {
        CheckedList {
            vrs: [0; CAPACITY],
            len: 0,
            phase: None,
        }
    }
}

impl<P: Copy + PartialEq> CheckedList<P> {
    /// `vrs` passed the checks in `phase` last time.
    #[inline]
    pub fn matches(&self, vrs: &[fmi2ValueReference], phase: P) -> bool {
        self.phase == Some(phase) && self.vrs[..self.len] == *vrs
    }

    /// Remembers `vrs` as checked in `phase`, or forgets the last list if `vrs` is too long to keep.
    pub fn remember(&mut self, vrs: &[fmi2ValueReference], phase: P) {
        match self.vrs.get_mut(..vrs.len()) {
            Some(slot) => {
                slot.copy_from_slice(vrs);
                self.len = vrs.len();
                self.phase = Some(phase);
            }
            None => self.phase = None,
        }
    }

    /// Forgets the last list: the next call is checked in full.
    pub fn forget(&mut self) {
        self.phase = None;
    }
}

#[cfg(test)]
mod tests {
    use super::CheckedList;
    use crate::state_machine::Phase;

    #[test]
    fn a_list_matches_only_itself_in_the_state_it_was_checked_in() {
        let mut list = CheckedList::default();
        assert!(
            !list.matches(&[], Phase::StepComplete),
            "nothing remembered yet"
        );
        list.remember(&[3, 4, 5], Phase::StepComplete);
        assert!(list.matches(&[3, 4, 5], Phase::StepComplete));
        assert!(!list.matches(&[3, 4], Phase::StepComplete), "a prefix");
        assert!(
            !list.matches(&[3, 4, 5, 6], Phase::StepComplete),
            "a longer list"
        );
        assert!(
            !list.matches(&[3, 5, 4], Phase::StepComplete),
            "another order"
        );
        assert!(
            !list.matches(&[3, 4, 5], Phase::InitializationMode),
            "another state"
        );
        // 129 references (one past the inline capacity of 128) are not kept, and forget the last list.
        let long: Vec<u32> = (0..129).collect();
        list.remember(&long, Phase::StepComplete);
        assert!(!list.matches(&long, Phase::StepComplete));
        assert!(!list.matches(&[3, 4, 5], Phase::StepComplete));
        list.remember(&long[..128], Phase::StepComplete);
        assert!(list.matches(&long[..128], Phase::StepComplete));
        list.forget();
        assert!(!list.matches(&long[..128], Phase::StepComplete));
    }
}
