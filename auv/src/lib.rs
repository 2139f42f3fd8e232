//! `auv`: the vehicle and its controllers of the paper (../shared/paper, Sections II–IV), in pure Rust.
//!
//! Physics (Section II): [`params`], [`kinematics`], [`dynamics`], [`thrusters`], [`environment`],
//! [`plant`]. Control (Section III): [`mod@reference`], [`allocation`], [`control`]. Scoring (Section IV):
//! [`metrics`]. No FFI here: the FMUs wrap these types.
//!
//! Without the default feature `std` the crate is `no_std` (with `alloc`, for error messages and
//! reports only), so the same source builds the controller for a microcontroller (`pil-firmware/`).
//! Every transcendental function is `libm`'s in both builds, and `sqrt` is `libm::sqrt` (IEEE 754
//! correctly rounded, as the hardware instructions are), so both builds compute the same bits.

#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod allocation;
pub mod angles;
pub mod control;
pub mod dynamics;
pub mod environment;
pub mod kinematics;
pub mod metrics;
pub mod params;
pub mod plant;
pub mod reference;
pub mod thrusters;

/// 6-vectors in Fossen's order: `eta = [x, y, z, phi, theta, psi]`, `nu = [u, v, w, p, q, r]`.
pub type Vector6 = nalgebra::Vector6<f64>;
/// 6×6 matrices (inertia, Coriolis, damping, J).
pub type Matrix6 = nalgebra::Matrix6<f64>;
/// Number of thrusters of the vehicle (BlueROV2 Heavy / Xplorer-mini: eight).
pub const THRUSTERS: usize = 8;
