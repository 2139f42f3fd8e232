//! Angle helpers shared by control and metrics (design.md §1: orientation errors are smallest signed angles).

use core::f64::consts::PI;

/// Wraps an angle to the half-open interval (-pi, pi]: the smallest signed angle equivalent to `angle`.
///
/// An angle already in the interval comes back unchanged: exact (shifting by pi and back would round
/// a small error to a multiple of pi's ulp, 4.4e-16 rad, and 1e-20 to 0) and without the `fmod` of
/// `rem_euclid`, which the campaign metrics and the controller call three times a step.
pub fn wrap_to_pi(angle: f64) -> f64 {
    if angle > -PI && angle <= PI {
        return angle;
    }
    // `f64::rem_euclid` written out (it is std-only): `%` is `fmod`, exact in every implementation
    // (glibc's on the desktop, compiler-builtins' on a microcontroller), so both builds agree.
    let r = (angle + PI) % (2.0 * PI);
    let wrapped = if r < 0.0 { r + 2.0 * PI } else { r } - PI;
    // rem_euclid maps onto [-pi, pi); move the lower end to +pi so the interval is (-pi, pi].
    if wrapped <= -PI {
        wrapped + 2.0 * PI
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_into_half_open_interval() {
        // Hand values: 3pi/2 == -pi/2, -3pi/2 == pi/2, pi stays pi, -pi becomes pi, 7pi == pi.
        let cases = [
            (1.5 * PI, -0.5 * PI),
            (-1.5 * PI, 0.5 * PI),
            (PI, PI),
            (-PI, PI),
            (7.0 * PI, PI),
            (0.3, 0.3),
            (-0.3, -0.3),
            (2.0 * PI + 0.1, 0.1),
        ];
        for (input, expected) in cases {
            let got = wrap_to_pi(input);
            assert!(
                (got - expected).abs() < 1e-12,
                "wrap({input}) = {got}, expected {expected}"
            );
            assert!(got > -PI && got <= PI);
        }
    }

    /// Angles within (-pi, pi] are returned bit for bit, however small.
    #[test]
    fn small_angles_are_exact() {
        for angle in [1e-20, -1e-20, 3.3e-9, -2.5, PI, f64::MIN_POSITIVE] {
            assert_eq!(wrap_to_pi(angle).to_bits(), angle.to_bits(), "{angle}");
        }
        assert!(wrap_to_pi(f64::NAN).is_nan());
    }
}
