//! `auv-study`: the AUV study on top of the generic master ([`cosim`]): the paper's Section IV
//! (tables and figures, [`paper`]), the same closed loop calling `auv` directly ([`direct`]), and the
//! benchmark of the FMI path against it ([`mod@bench`]). The master knows nothing of AUVs; this crate does.

pub mod bench;
pub mod campaign;
pub mod direct;
pub mod paper;
