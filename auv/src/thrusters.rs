//! Thruster model (design.md §5): tau = B f, B's column i = [d_i; r_i × d_i];
//! f_i = clamp(e_i(t) cmd_i, thrust_min, thrust_max), with e_i the remaining effectiveness of a faulty thruster.
//!
//! Thrusters respond instantly (no motor dynamics): the paper models none, and the T200's time constant
//! (≈ 0.1 s) is not part of its Section II.

use alloc::format;

use nalgebra::SMatrix;

use crate::params::{ParameterError, VehicleParams};
use crate::{Vector6, THRUSTERS};

/// Thruster configuration matrix B (6 × 8): column i = [d_i; r_i × d_i], so tau = B f.
pub fn configuration_matrix(p: &VehicleParams) -> SMatrix<f64, 6, THRUSTERS> {
    let mut b = SMatrix::<f64, 6, THRUSTERS>::zeros();
    for (i, t) in p.thrusters.iter().enumerate() {
        let moment_arm = t.position.cross(&t.direction);
        b.fixed_view_mut::<3, 1>(0, i).copy_from(&t.direction);
        b.fixed_view_mut::<3, 1>(3, i).copy_from(&moment_arm);
    }
    b
}

/// Thrust saturation: the force one thruster can give is limited to [thrust_min, thrust_max]. This clamp is
/// physics (the propeller's limit), not input sanitising.
pub fn saturate(force: f64, thrust_min: f64, thrust_max: f64) -> f64 {
    force.clamp(thrust_min, thrust_max)
}

/// A fault of one thruster from `time` on: its force becomes `effectiveness` × command (0 = dead),
/// saturated as usual. Unknown to the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrusterFault {
    /// Faulty thruster, 1-based as in the paper's tables; 0 = no fault.
    pub thruster: usize,
    /// Time the fault starts (s); the fault is active for t ≥ time.
    pub time: f64,
    /// Remaining effectiveness e in [0, 1] (0 = dead thruster).
    pub effectiveness: f64,
}

impl Default for ThrusterFault {
    /// No fault.
    fn default() -> Self {
        Self::NONE
    }
}

impl ThrusterFault {
    /// No faulty thruster.
    pub const NONE: Self = Self {
        thruster: 0,
        time: 0.0,
        effectiveness: 1.0,
    };

    /// Checks the index (0..=8), a finite time and an effectiveness in [0, 1].
    pub fn validate(&self) -> Result<(), ParameterError> {
        if self.thruster > THRUSTERS {
            return Err(ParameterError(format!(
                "fault_thruster must be 0 (none) or 1..={THRUSTERS}, got {}",
                self.thruster
            )));
        }
        if !self.time.is_finite() {
            return Err(ParameterError(format!(
                "fault_time must be finite, got {}",
                self.time
            )));
        }
        if !(0.0..=1.0).contains(&self.effectiveness) {
            return Err(ParameterError(format!(
                "fault_effectiveness must be in [0, 1], got {}",
                self.effectiveness
            )));
        }
        Ok(())
    }

    /// Whether the fault acts at time t (t ≥ fault_time, and a thruster is named).
    pub fn is_active_at(&self, t: f64) -> bool {
        self.thruster != 0 && t >= self.time
    }

    /// Effectiveness e_i of thruster `index` (0-based) when the fault is or is not active.
    pub fn effectiveness_of(&self, index: usize, active: bool) -> f64 {
        if active && self.thruster == index + 1 {
            self.effectiveness
        } else {
            1.0
        }
    }
}

/// The force each thruster actually produces for the commands `cmd`:
/// f_i = saturate(e_i cmd_i) with the fault applied when `fault_active`.
pub fn produced_thrust(
    p: &VehicleParams,
    cmd: &[f64; THRUSTERS],
    fault: &ThrusterFault,
    fault_active: bool,
) -> [f64; THRUSTERS] {
    core::array::from_fn(|i| {
        saturate(
            fault.effectiveness_of(i, fault_active) * cmd[i],
            p.thrust_min,
            p.thrust_max,
        )
    })
}

/// tau = B f.
pub fn generalized_force(b: &SMatrix<f64, 6, THRUSTERS>, f: &[f64; THRUSTERS]) -> Vector6 {
    b * SMatrix::<f64, THRUSTERS, 1>::from_column_slice(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wu's (2018) published thruster configuration matrix, typed in from OsloMet-OceanLab/BlueROV2
    /// `BlueRov_m_script.m` (variable `tau_k`), rows X Y Z K M N, columns T1..T8. It is printed to three or four
    /// digits (0.707 for 1/√2, 0.06 for 0.085/√2 = 0.0601), hence the 1e-3 tolerance.
    #[rustfmt::skip]
    const WU_TCM: [[f64; 8]; 6] = [
        [ 0.707,   0.707,  -0.707,  -0.707,  0.0,    0.0,    0.0,   0.0  ],
        [-0.707,   0.707,  -0.707,   0.707,  0.0,    0.0,    0.0,   0.0  ],
        [ 0.0,     0.0,     0.0,     0.0,   -1.0,    1.0,    1.0,  -1.0  ],
        [ 0.06,   -0.06,    0.06,   -0.06,  -0.218, -0.218,  0.218, 0.218],
        [ 0.06,    0.06,   -0.06,   -0.06,   0.120, -0.120,  0.120,-0.120],
        [-0.1888,  0.1888,  0.1888, -0.1888, 0.0,    0.0,    0.0,   0.0  ],
    ];

    #[test]
    fn configuration_matrix_equals_wus_published_tcm() {
        let b = configuration_matrix(&VehicleParams::default());
        let mut worst: f64 = 0.0;
        for (row, wu_row) in WU_TCM.iter().enumerate() {
            for (col, wu) in wu_row.iter().enumerate() {
                worst = worst.max((b[(row, col)] - wu).abs());
            }
        }
        println!("TCM: max |B - Wu| = {worst:e} (tolerance 1e-3)");
        assert!(worst < 1e-3, "max |B - Wu| = {worst:e}");
    }

    #[test]
    fn saturation_and_fault() {
        let p = VehicleParams::default();
        let fault = ThrusterFault {
            thruster: 3,
            time: 10.0,
            effectiveness: 0.25,
        };
        let cmd = [100.0, -100.0, 20.0, 20.0, 0.0, 5.0, -5.0, 1.0];
        let healthy = produced_thrust(&p, &cmd, &fault, fault.is_active_at(9.99));
        assert_eq!(healthy, [51.4, -39.9, 20.0, 20.0, 0.0, 5.0, -5.0, 1.0]);
        let faulty = produced_thrust(&p, &cmd, &fault, fault.is_active_at(10.0));
        assert_eq!(faulty, [51.4, -39.9, 5.0, 20.0, 0.0, 5.0, -5.0, 1.0]);
        assert!(ThrusterFault {
            thruster: 9,
            ..fault
        }
        .validate()
        .is_err());
        assert!(ThrusterFault {
            effectiveness: 1.5,
            ..fault
        }
        .validate()
        .is_err());
        assert!(!ThrusterFault::NONE.is_active_at(1e9));
    }
}
