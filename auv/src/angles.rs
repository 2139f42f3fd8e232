//! Angle helpers shared by control and metrics (design.md §1: orientation errors are smallest signed angles).

use std::f64::consts::PI;

/// Wraps an angle to the half-open interval (-pi, pi]: the smallest signed angle equivalent to `angle`.
pub fn wrap_to_pi(angle: f64) -> f64 {
    let wrapped = (angle + PI).rem_euclid(2.0 * PI) - PI;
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
}
