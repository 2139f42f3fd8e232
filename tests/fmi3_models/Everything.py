"""An FMI 3.0 co-simulation model (built with pythonfmu3) using every type and array pythonfmu3
offers, each output a known function of the inputs and parameters, so an importer's Gets and Sets
are checked element by element:

  y = gain * x                      Float64
  v[i] = gain * u[i] + offset[i]    Float64[3] from Float64[3] input and Float64[3] parameter
  s = integral of x dt              Float64, a state (forward Euler over each step)
  m = n + 1                         Int32;  ms[i] = ns[i] * 2   Int32[2]
  big_out = big - 1                 Int64;  count_out = count + 1   UInt64
  not_flag = not flag               Boolean;  flags_out[i] = not flags[i]   Boolean[2]
  label_out = label + "!"           String

The outputs but s are computed when read (getters), so they follow the inputs at once (direct
feedthrough, which ModelStructure's absent dependencies allow); only s changes in a step.
"""
import numpy as np
from pythonfmu3 import (Boolean, Dimension, Fmi3Causality as C, Fmi3Slave, Fmi3Variability as V,
                        Float64, Int32, Int64, String, UInt64)


class Everything(Fmi3Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.description = "every pythonfmu3 type and array, outputs as known functions of the inputs"
        self.time = 0.0
        self.gain = 2.0
        self.offset = np.array([0.5, -1.0, 4.0])
        self.x = 1.0
        self.u = np.array([1.0, 2.0, 3.0])
        self.n = 3
        self.ns = np.array([1, -2], dtype=np.int32)
        self.big = 40
        self.count = 7
        self.flag = False
        self.flags = np.array([True, False])
        self.label = "start"
        self.s = 0.0
        three, two = [Dimension(start="3")], [Dimension(start="2")]
        reg = self.register_variable

        # pythonfmu3 0.3.4's default setter of an array calls np.reshape(v, newshape=...), a keyword
        # numpy 2.4 removed: the array inputs and parameters bring their own setter.
        def whole(name):
            return lambda v: setattr(self, name, np.asarray(v).reshape(np.shape(getattr(self, name))))

        def flat(a):
            return np.asarray(a).flatten().tolist()

        reg(Float64("time", causality=C.independent, variability=V.continuous))
        reg(Float64("gain", causality=C.parameter, variability=V.tunable, start=2.0))
        reg(Float64("offset", causality=C.parameter, variability=V.tunable, dimensions=three,
                    setter=whole("offset")))
        reg(Float64("x", causality=C.input, variability=V.continuous, start=1.0))
        reg(Float64("u", causality=C.input, variability=V.continuous, dimensions=three, setter=whole("u")))
        reg(Int32("n", causality=C.input, variability=V.discrete, start=3))
        reg(Int32("ns", causality=C.input, variability=V.discrete, dimensions=two, setter=whole("ns")))
        reg(Int64("big", causality=C.input, variability=V.discrete, start=40))
        reg(UInt64("count", causality=C.input, variability=V.discrete, start=7))
        reg(Boolean("flag", causality=C.input, variability=V.discrete, start=False))
        reg(Boolean("flags", causality=C.input, variability=V.discrete, dimensions=two, setter=whole("flags")))
        reg(String("label", causality=C.input, variability=V.discrete, start="start"))
        reg(Float64("y", causality=C.output, variability=V.continuous, getter=lambda: self.gain * self.x))
        reg(Float64("v", causality=C.output, variability=V.continuous, dimensions=three,
                    getter=lambda: flat(self.gain * np.asarray(self.u, dtype=float) + np.asarray(self.offset, dtype=float))))
        reg(Float64("s", causality=C.output, variability=V.continuous))
        reg(Int32("m", causality=C.output, variability=V.discrete, getter=lambda: int(self.n) + 1))
        reg(Int32("ms", causality=C.output, variability=V.discrete, dimensions=two,
                  getter=lambda: [int(k) * 2 for k in flat(self.ns)]))
        reg(Int64("big_out", causality=C.output, variability=V.discrete, getter=lambda: int(self.big) - 1))
        reg(UInt64("count_out", causality=C.output, variability=V.discrete, getter=lambda: int(self.count) + 1))
        reg(Boolean("not_flag", causality=C.output, variability=V.discrete, getter=lambda: not bool(self.flag)))
        reg(Boolean("flags_out", causality=C.output, variability=V.discrete, dimensions=two,
                    getter=lambda: [not bool(b) for b in flat(self.flags)]))
        reg(String("label_out", causality=C.output, variability=V.discrete, getter=lambda: str(self.label) + "!"))

    def do_step(self, current_time, step_size):
        self.s += self.x * step_size
        self.time = current_time + step_size
        return True
