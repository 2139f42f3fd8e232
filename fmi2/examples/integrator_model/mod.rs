//! `Integrator`: the export layer's own test model (not part of the AUV).
//!
//! angle' = s · gain · rate, with s = +1 (`direction` = forward) or −1 (reverse), the input `rate`
//! held over each communication step, so one step is exact: angle += s·gain·rate·h. It has one
//! variable of every FMI base type and causality the AUV FMUs use, so it exercises the whole layer:
//! an input, two outputs (one with direct feedthrough), fixed and tunable parameters, Integer,
//! Boolean, String and Enumeration variables, and a unit with displayUnit deg.
//!
//! `fault` injects failures for the layer's tests: 1 = every step is discarded (fmi2Discard),
//! 2 = every step fails (fmi2Error), 3 = every step panics, 4 = fmi2Reset fails (fmi2Fatal).

use fmi2::serialize::{StateReader, StateWriter};
use fmi2::{
    boolean, enumeration, enumeration_type, integer, real, string, unit, unit_with_display,
    BaseUnit, Causality::*, Definition, Environment, Logger, Model, StepError, Variability::*,
};

pub const RATE: u32 = 0;
pub const ANGLE: u32 = 1;
pub const GAIN: u32 = 2;
pub const ANGLE0: u32 = 3;
pub const RATE_OUT: u32 = 4;
pub const FAULT: u32 = 5;
pub const FROZEN: u32 = 6;
pub const LABEL: u32 = 7;
pub const DIRECTION: u32 = 8;
pub const STEPS: u32 = 9;

/// |gain·rate| above which a step logs a warning (and returns fmi2Warning).
pub const RATE_WARNING: f64 = 100.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Integrator {
    pub rate: f64,
    pub angle: f64,
    pub gain: f64,
    pub angle0: f64,
    pub fault: i32,
    pub frozen: bool,
    pub label: String,
    pub direction: i32,
    pub steps: i32,
}

impl Integrator {
    fn sign(&self) -> f64 {
        if self.direction == 2 {
            -1.0
        } else {
            1.0
        }
    }
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            rate: 0.0,
            angle: 0.0,
            gain: 1.0,
            angle0: 0.0,
            fault: 0,
            frozen: false,
            label: "integrator".into(),
            direction: 1,
            steps: 0,
        }
    }
}

impl Model for Integrator {
    type State = Integrator;

    fn definition() -> Definition {
        let rad = BaseUnit {
            rad: 1,
            ..Default::default()
        };
        Definition::new("Integrator")
            .description("Test model of the fmi2 export layer: angle' = gain * rate")
            .author("auv-fmu")
            .version("1.0")
            .license("MIT OR Apache-2.0")
            .unit(unit_with_display("rad", rad.clone(), "deg", 180.0 / std::f64::consts::PI, 0.0))
            .unit(unit("rad/s", BaseUnit { rad: 1, s: -1, ..Default::default() }))
            .simple_type(enumeration_type(
                "Direction",
                "sign of the integration",
                &[("forward", 1, "angle' = gain rate"), ("reverse", 2, "angle' = -gain rate")],
            ))
            .default_experiment(0.0, 10.0, 0.01)
            .variable(real("rate", RATE, Input, Continuous).start(0.0).unit("rad/s").description("angular rate input"))
            .variable(
                real("angle", ANGLE, Output, Continuous)
                    .unit("rad")
                    .display_unit("deg")
                    .depends_on(&[])
                    .description("integrated angle"),
            )
            .variable(
                real("gain", GAIN, Parameter, Fixed)
                    .start(1.0)
                    .min(-100.0)
                    .max(100.0)
                    .description("gain applied to the rate"),
            )
            .variable(
                real("angle0", ANGLE0, Parameter, Fixed)
                    .start(0.0)
                    .unit("rad")
                    .display_unit("deg")
                    .description("initial angle"),
            )
            .variable(
                real("rate_out", RATE_OUT, Output, Continuous)
                    .unit("rad/s")
                    .depends_on(&[RATE])
                    .description("angle' (direct feedthrough of rate)"),
            )
            .variable(
                integer("fault", FAULT, Parameter, Tunable)
                    .start(0)
                    .min(0.0)
                    .max(4.0)
                    .description("failure injection: 0 none, 1 discard, 2 error, 3 panic in doStep, 4 reset fails"),
            )
            .variable(boolean("frozen", FROZEN, Parameter, Tunable).start(false).description("hold the angle"))
            .variable(string("label", LABEL, Parameter, Tunable).start("integrator").description("free text"))
            .variable(
                enumeration("direction", DIRECTION, "Direction", Parameter, Fixed)
                    .start(1)
                    .description("integration direction"),
            )
            .variable(integer("steps", STEPS, Output, Discrete).depends_on(&[]).description("steps taken"))
    }

    fn instantiate(_env: &Environment) -> Result<Self, String> {
        Ok(Integrator::default())
    }

    fn get_real(&self, vr: u32) -> f64 {
        match vr {
            RATE => self.rate,
            ANGLE => self.angle,
            GAIN => self.gain,
            ANGLE0 => self.angle0,
            _ => self.sign() * self.gain * self.rate,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            RATE => self.rate = value,
            GAIN => self.gain = value,
            ANGLE0 => {
                // Only settable before initialization ends: the angle starts there.
                self.angle0 = value;
                self.angle = value;
            }
            _ => return Err(format!("vr {vr} is not settable")),
        }
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        match vr {
            FAULT => Ok(self.fault),
            DIRECTION => Ok(self.direction),
            STEPS => Ok(self.steps),
            _ => Err(format!("vr {vr} is not an Integer")),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        match vr {
            FAULT => self.fault = value,
            DIRECTION => self.direction = value,
            _ => return Err(format!("vr {vr} is not settable")),
        }
        Ok(())
    }

    fn get_boolean(&self, _vr: u32) -> Result<bool, String> {
        Ok(self.frozen)
    }

    fn set_boolean(&mut self, _vr: u32, value: bool) -> Result<(), String> {
        self.frozen = value;
        Ok(())
    }

    fn get_string(&self, _vr: u32) -> Result<String, String> {
        Ok(self.label.clone())
    }

    fn set_string(&mut self, _vr: u32, value: &str) -> Result<(), String> {
        self.label = value.to_owned();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), StepError> {
        match self.fault {
            1 => {
                return Err(StepError::Discard(format!(
                    "fault 1: step at t={t} discarded"
                )))
            }
            2 => return Err(StepError::Error(format!("fault 2: step at t={t} failed"))),
            3 => panic!("fault 3: panic in doStep at t={t}"),
            _ => {}
        }
        let rate = self.sign() * self.gain * self.rate;
        if rate.abs() > RATE_WARNING {
            log.warning(&format!(
                "|gain*rate| = {} exceeds {RATE_WARNING} rad/s",
                rate.abs()
            ));
        }
        if !self.frozen {
            self.angle += rate * h;
        }
        self.steps += 1;
        Ok(())
    }

    fn reset(&mut self, env: &Environment) -> Result<(), String> {
        if self.fault == 4 {
            return Err("fault 4: reset refused".into());
        }
        *self = Self::instantiate(env)?;
        Ok(())
    }

    fn snapshot(&self) -> Integrator {
        self.clone()
    }

    fn restore(&mut self, state: &Integrator) {
        self.clone_from(state);
    }

    fn serialize_state(s: &Integrator, out: &mut Vec<u8>) {
        let mut w = StateWriter::append_to(out);
        w.f64s(&[s.rate, s.angle, s.gain, s.angle0]);
        w.i32(s.fault);
        w.bool(s.frozen);
        w.str(&s.label);
        w.i32(s.direction);
        w.i32(s.steps);
    }

    fn deserialize_state(bytes: &[u8]) -> Result<Integrator, String> {
        let mut r = StateReader::new(bytes);
        let s = Integrator {
            rate: r.f64()?,
            angle: r.f64()?,
            gain: r.f64()?,
            angle0: r.f64()?,
            fault: r.i32()?,
            frozen: r.bool()?,
            label: r.str()?,
            direction: r.i32()?,
            steps: r.i32()?,
        };
        r.finish()?;
        if !(0..=4).contains(&s.fault) || !(1..=2).contains(&s.direction) {
            return Err(format!(
                "invalid fault {} or direction {}",
                s.fault, s.direction
            ));
        }
        Ok(s)
    }
}
