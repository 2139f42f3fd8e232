"""fmu_master: the auv-fmu FMI 2.0 co-simulation master in-process from Python.

    import fmu_master
    result = fmu_master.simulate("scenarios/paper-abstsmc.toml", {"plant.current_speed": 0.2}, stop_time=20.0)
    result["time"], result["plant.eta[1]"]          # numpy float64 arrays, as in results.csv

The master is the Rust crate `cosim` (the same code as the `fmu-master` command), called through PyO3: no
subprocess, no CSV in between, the GIL released while a run steps.

    report = fmu_master.run_campaign("scenarios/campaigns/robustness.toml", "results/robustness")   # all cores
    report = fmu_master.run_campaign(..., client=distributed.Client(...))                           # on Dask

writes the same runs.csv as `fmu-master sweep` (see fmu_master.campaign).
"""

from fmu_master._native import Campaign, CampaignError, ScenarioError, SimulationError, __version__, simulate
from fmu_master.campaign import CampaignReport, run_campaign

__all__ = ["Campaign", "CampaignError", "CampaignReport", "ScenarioError", "SimulationError", "__version__",
           "run_campaign", "simulate"]
