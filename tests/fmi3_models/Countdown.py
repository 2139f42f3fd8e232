"""A self-terminating FMI 3.0 co-simulation model (built with pythonfmu3): `k` counts the steps
taken; once `k` reaches `steps` the step returns terminateSimulation=true, so an importer must end
the run there (after `steps` steps), with that point recorded."""
from pythonfmu3 import Fmi3Causality as C, Fmi3Slave, Fmi3StepResult, Fmi3Variability as V, Float64, Int32


class Countdown(Fmi3Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "terminates the simulation after `steps` steps"
        self.time = 0.0
        self.steps = 4
        self.k = 0
        self.t_seen = 0.0
        reg = self.register_variable
        reg(Float64("time", causality=C.independent, variability=V.continuous))
        reg(Int32("steps", causality=C.parameter, variability=V.fixed, start=4))
        reg(Int32("k", causality=C.output, variability=V.discrete))
        reg(Float64("t_seen", causality=C.output, variability=V.continuous))

    def do_step(self, current_time, step_size):
        self.k += 1
        self.t_seen = current_time + step_size
        return Fmi3StepResult(terminateSimulation=self.k >= self.steps)
