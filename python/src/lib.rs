//! `fmu_master._native`: the Rust co-simulation master (`cosim`) and the campaign runner, called
//! in-process from Python. The Python package `fmu_master` (python/fmu_master/) re-exports it and adds
//! the Dask path (`fmu_master.dask`).
//!
//! Every run releases the GIL (a Dask worker's event loop keeps answering its scheduler meanwhile), and
//! every error reaches Python as an exception of this module with the Rust message (which names the
//! file, unit and key) — never a panic.

use pyo3::prelude::*;

mod campaign;
mod overrides;
mod simulate;

pyo3::create_exception!(
    fmu_master,
    ScenarioError,
    pyo3::exceptions::PyValueError,
    "A scenario (or an override of it) is invalid: the message names the file, the key and the problem."
);
pyo3::create_exception!(
    fmu_master,
    SimulationError,
    pyo3::exceptions::PyRuntimeError,
    "A run could not start (an FMU failed to load or instantiate) or stopped on an FMU error. \
     `results` holds what was recorded up to the failure (a dict like simulate's), or None."
);

pyo3::create_exception!(
    fmu_master,
    CampaignError,
    pyo3::exceptions::PyValueError,
    "A campaign file is invalid, or a campaign could not start or go on (its base scenario or FMUs, its \
     output files): the message names the file and the key. Failed runs are rows, not this error."
);

#[pymodule]
mod _native {
    #[pymodule_export]
    use super::campaign::{sweep, Campaign, Worker};
    #[pymodule_export]
    use super::simulate::simulate;
    #[pymodule_export]
    use super::{CampaignError, ScenarioError, SimulationError};

    #[pymodule_init]
    fn init(m: &pyo3::Bound<'_, pyo3::types::PyModule>) -> pyo3::PyResult<()> {
        use pyo3::types::PyModuleMethods;
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
