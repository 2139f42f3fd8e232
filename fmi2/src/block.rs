//! A variable block declared once: the first value reference and the number of elements of a scalar, an
//! array `name[1..n]` or a matrix `name[i,j]` (row-major, consecutive value references). The variable
//! table ([`crate::real_block`]), a model's get/set dispatch ([`crate::block_match!`]) and its FMU-state
//! layout all read the same constant, so no range end is written twice.

// 4 public items of this module have no doc comment yet (issue 33: to be written); the crate's
// `#![warn(missing_docs)]` holds its other modules, and every new one, to them.
#![allow(missing_docs)]

use std::ops::Range;

use crate::variables::ValueReference;

/// How a block's elements are named in modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// One variable `name`.
    Scalar,
    /// `name[1]` … `name[len]`.
    Vector,
    /// `name[i,j]`, `len / columns` rows of `columns`.
    Matrix { columns: u32 },
}

/// Consecutive value references `first .. first + len`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    pub first: ValueReference,
    pub len: u32,
    pub shape: Shape,
}

impl Block {
    /// A scalar variable.
    pub const fn scalar(vr: ValueReference) -> Block {
        Block {
            first: vr,
            len: 1,
            shape: Shape::Scalar,
        }
    }

    /// An array variable `name[1..len]`.
    pub const fn vector(first: ValueReference, len: u32) -> Block {
        Block {
            first,
            len,
            shape: Shape::Vector,
        }
    }

    /// A matrix variable `name[i,j]` of `rows × columns`.
    pub const fn matrix(first: ValueReference, rows: u32, columns: u32) -> Block {
        Block {
            first,
            len: rows * columns,
            shape: Shape::Matrix { columns },
        }
    }

    /// The last value reference of the block.
    pub const fn last(self) -> ValueReference {
        self.first + self.len - 1
    }

    /// The value references of the block.
    pub const fn vrs(self) -> Range<ValueReference> {
        self.first..self.first + self.len
    }

    /// The value reference of element `i` (0-based).
    pub const fn vr(self, i: usize) -> ValueReference {
        self.first + i as ValueReference
    }

    /// The 0-based element `vr` names, if it is in the block.
    #[inline(always)]
    pub const fn index(self, vr: ValueReference) -> Option<usize> {
        let k = vr.wrapping_sub(self.first);
        if k < self.len {
            Some(k as usize)
        } else {
            None
        }
    }

    /// Whether `vr` is in the block.
    #[inline(always)]
    pub const fn contains(self, vr: ValueReference) -> bool {
        self.index(vr).is_some()
    }
}

/// Dispatches a value reference over blocks: the first arm whose block holds `vr` runs with the
/// element's 0-based index bound to its pattern, else the `_` arm. One arm per block, so the
/// range each arm covers is the block's own.
///
/// ```
/// use fmi2::{block_match, Block};
/// const ETA: Block = Block::vector(100, 6);
/// const MASS: Block = Block::scalar(200);
/// let name = |vr| block_match!(vr; ETA => |i| format!("eta[{}]", i + 1), MASS => |_| "mass".to_string(), _ => String::new());
/// assert_eq!(name(105), "eta[6]");
/// assert_eq!(name(200), "mass");
/// assert_eq!(name(106), "");
/// ```
#[macro_export]
macro_rules! block_match {
    ($vr:expr; $($block:expr => |$i:pat_param| $value:expr),+ , _ => $default:expr $(,)?) => {{
        let vr: $crate::ValueReference = $vr;
        $( if let Some($i) = $crate::Block::index($block, vr) { $value } else )+ { $default }
    }};
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_covers_exactly_the_block() {
        let b = Block::vector(100, 6);
        assert_eq!(b.index(99), None);
        assert_eq!(b.index(100), Some(0));
        assert_eq!(b.index(105), Some(5));
        assert_eq!(b.index(106), None);
        assert_eq!(b.last(), 105);
        assert_eq!(b.vrs().collect::<Vec<_>>(), (100..=105).collect::<Vec<_>>());
        let m = Block::matrix(230, 8, 3);
        assert_eq!((m.len, m.last()), (24, 253));
        // Wrapping below `first` must not alias into the block.
        assert_eq!(Block::vector(0, 8).index(u32::MAX), None);
        assert_eq!(Block::scalar(7).index(7), Some(0));
    }
}
