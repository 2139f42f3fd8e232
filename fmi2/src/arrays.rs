//! Copying a whole fmi2GetReal/fmi2SetReal call between the C arrays and a model's array variables
//! (`eta[1]` … `eta[6]` with consecutive value references, kept as one `[f64; 6]`): one slice copy per
//! run of consecutive references instead of one call per value. For [`crate::Model::get_reals`] and
//! [`crate::Model::set_reals`].

use crate::variables::ValueReference;

/// `array` from the element of `vr` on, for an array variable whose first element has `first`
/// (a block for [`gather`]).
#[inline]
pub fn from_element(array: &[f64], first: ValueReference, vr: ValueReference) -> Option<&[f64]> {
    array.get(vr.checked_sub(first)? as usize..)
}

/// [`from_element`] for [`scatter`].
#[inline]
pub fn from_element_mut(
    array: &mut [f64],
    first: ValueReference,
    vr: ValueReference,
) -> Option<&mut [f64]> {
    array.get_mut(vr.checked_sub(first)? as usize..)
}

/// For models whose Reals must be finite: `Err((i, reason))` for the first value that is NaN or
/// infinite, so that [`scatter`] runs only when every value can be set.
#[inline]
pub fn check_finite(values: &[f64]) -> Result<(), (usize, String)> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err((
            i,
            format!("value {} is not finite; nothing was set", values[i]),
        )),
    }
}

/// Copies along a run: `to[k] = from[k]` while `vrs[k]` continues `vrs[0]` consecutively, for at most
/// `to.len().min(from.len())` elements; returns how many were copied (at least 1). One pass that finds
/// the run and copies it (arrays of 6–8 values: cheaper than a memcpy call after a separate scan).
#[inline]
fn copy_run(vrs: &[ValueReference], to: &mut [f64], from: &[f64]) -> usize {
    let first = vrs[0];
    let n = to.len().min(from.len()).min(vrs.len());
    let mut k = 0;
    while k < n && vrs[k] == first.wrapping_add(k as ValueReference) {
        to[k] = from[k];
        k += 1;
    }
    k
}

/// Fills `values[i]` with the value of `vrs[i]`. `block(vr)` is the array variable holding `vr`, from
/// `vr` to its end (`None` for a scalar); `one(vr)` reads a single value where there is no block.
#[inline]
pub fn gather<'a>(
    vrs: &[ValueReference],
    values: &mut [f64],
    block: impl Fn(ValueReference) -> Option<&'a [f64]>,
    one: impl Fn(ValueReference) -> f64,
) {
    let n = vrs.len().min(values.len());
    let mut i = 0;
    while i < n {
        let vr = vrs[i];
        match block(vr) {
            Some(source) if !source.is_empty() => {
                i += copy_run(&vrs[i..n], &mut values[i..n], source);
            }
            _ => {
                values[i] = one(vr);
                i += 1;
            }
        }
    }
}

/// Stores `values[i]` into the variable `vrs[i]`: `block(model, vr)` is the array variable holding
/// `vr`, from `vr` to its end (`None` for a scalar); `one(model, vr, value)` stores a single value where
/// there is no block. The values are not checked here: the caller validates them all first.
#[inline]
pub fn scatter<M: ?Sized>(
    model: &mut M,
    vrs: &[ValueReference],
    values: &[f64],
    block: impl Fn(&mut M, ValueReference) -> Option<&mut [f64]>,
    one: impl Fn(&mut M, ValueReference, f64) -> Result<(), String>,
) -> Result<(), (usize, String)> {
    let n = vrs.len().min(values.len());
    let mut i = 0;
    while i < n {
        let vr = vrs[i];
        match block(model, vr) {
            Some(target) if !target.is_empty() => {
                i += copy_run(&vrs[i..n], target, &values[i..n]);
            }
            _ => {
                one(model, vr, values[i]).map_err(|e| (i, e))?;
                i += 1;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model of two arrays (vr 0..3 and 10..12) and a scalar (vr 5), read both ways.
    struct Arrays {
        a: [f64; 3],
        b: [f64; 2],
        s: f64,
    }

    fn block(m: &Arrays, vr: u32) -> Option<&[f64]> {
        match vr {
            0..=2 => Some(&m.a[vr as usize..]),
            10..=11 => Some(&m.b[(vr - 10) as usize..]),
            _ => None,
        }
    }

    fn block_mut(m: &mut Arrays, vr: u32) -> Option<&mut [f64]> {
        match vr {
            0..=2 => Some(&mut m.a[vr as usize..]),
            10..=11 => Some(&mut m.b[(vr - 10) as usize..]),
            _ => None,
        }
    }

    fn one(m: &Arrays, vr: u32) -> f64 {
        match vr {
            5 => m.s,
            _ => block(m, vr).unwrap()[0],
        }
    }

    fn set_one(m: &mut Arrays, vr: u32, x: f64) -> Result<(), String> {
        match vr {
            5 => m.s = x,
            0..=2 | 10..=11 => block_mut(m, vr).unwrap()[0] = x,
            _ => return Err(format!("no variable {vr}")),
        }
        Ok(())
    }

    fn model() -> Arrays {
        Arrays {
            a: [1.0, 2.0, 3.0],
            b: [10.0, 11.0],
            s: 5.0,
        }
    }

    /// Orders that cross array ends, repeat, skip and reverse give what one-by-one reads give.
    #[test]
    fn gather_equals_one_by_one_reads() {
        let m = model();
        let orders: [&[u32]; 7] = [
            &[0, 1, 2],
            &[1, 2, 10, 11],
            &[2, 2, 5, 0],
            &[0, 1, 2, 10, 11, 5],
            &[11, 10, 2, 1, 0],
            &[5],
            &[],
        ];
        for vrs in orders {
            let mut got = vec![f64::NAN; vrs.len()];
            gather(vrs, &mut got, |vr| block(&m, vr), |vr| one(&m, vr));
            let expected: Vec<f64> = vrs.iter().map(|&vr| one(&m, vr)).collect();
            assert_eq!(got, expected, "vrs {vrs:?}");
        }
    }

    /// A run that goes past the end of `a` (vr 2 then 3, not in `a`) must not read past it.
    #[test]
    fn a_run_stops_at_the_end_of_its_array() {
        let m = model();
        let mut got = [0.0; 3];
        // vr 2 is a's last element; 3 continues the numbering but is no variable of `a`.
        gather(&[1, 2, 10], &mut got, |vr| block(&m, vr), |vr| one(&m, vr));
        assert_eq!(got, [2.0, 3.0, 10.0]);
    }

    #[test]
    fn scatter_equals_one_by_one_writes() {
        let vrs = [2, 10, 11, 5, 0, 1];
        let values = [-3.0, -10.0, -11.0, -5.0, -1.0, -2.0];
        let mut fast = model();
        scatter(&mut fast, &vrs, &values, block_mut, set_one).unwrap();
        let mut slow = model();
        for (&vr, &x) in vrs.iter().zip(&values) {
            set_one(&mut slow, vr, x).unwrap();
        }
        assert_eq!((fast.a, fast.b, fast.s), (slow.a, slow.b, slow.s));
        assert_eq!(
            (fast.a, fast.b, fast.s),
            ([-1.0, -2.0, -3.0], [-10.0, -11.0], -5.0)
        );
    }

    #[test]
    fn scatter_reports_the_position_of_a_refused_scalar() {
        let mut m = model();
        let err = scatter(&mut m, &[0, 1, 7], &[0.5, 0.5, 0.5], block_mut, set_one).unwrap_err();
        assert_eq!(err.0, 2);
        assert!(err.1.contains("no variable 7"), "{}", err.1);
    }
}
