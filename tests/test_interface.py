"""fmpy's validation and the documented interface (design.md §4, default values §7)."""

from __future__ import annotations

import contextlib
import io
import math

import fmpy
import pytest
from fmpy.validation import validate_fmu

from fmu_harness import indexed

# base-unit exponents (kg, m, s, rad) a variable's unit must have: dimensions, not spellings
LENGTH = dict(m=1)
ANGLE = dict(rad=1)
SPEED = dict(m=1, s=-1)
ANGULAR_SPEED = dict(rad=1, s=-1)
FORCE = dict(kg=1, m=1, s=-2)
MOMENT = dict(kg=1, m=2, s=-2)
POSE = [LENGTH] * 3 + [ANGLE] * 3
TWIST = [SPEED] * 3 + [ANGULAR_SPEED] * 3
WRENCH = [FORCE] * 3 + [MOMENT] * 3

PLANT_PARAMETERS = (
    ["mass", "weight", "buoyancy", "thrust_max", "thrust_min", "fault_thruster", "fault_time",
     "fault_effectiveness", "current_speed", "current_direction", "max_step"]
    + indexed("r_g", 3) + indexed("r_b", 3) + indexed("inertia", 3) + indexed("added_mass", 6)
    + indexed("linear_damping", 6) + indexed("quadratic_damping", 6)
    + [f"thruster_position[{i},{j}]" for i in range(1, 9) for j in range(1, 4)]
    + [f"thruster_direction[{i},{j}]" for i in range(1, 9) for j in range(1, 4)]
    + indexed("disturbance_bias", 6) + indexed("disturbance_amplitude", 6) + indexed("disturbance_frequency", 6)
    + indexed("eta0", 6) + indexed("nu0", 6)
)
CONTROLLER_GAINS = ["K1", "K2", "K3", "alpha0", "beta0", "epsilon", "lambda", "gamma1", "omega1", "mu", "alpha_min"]
CONTROLLER_PARAMETERS = (
    ["controller", "trajectory", "spiral_mapping", "U_d", "w_d", "r_d"] + indexed("eta_d0", 6)
    + [n for g in CONTROLLER_GAINS for n in indexed(g, 6)]
    # the nominal vehicle model, under the plant's names
    + ["mass", "weight", "buoyancy"] + indexed("r_g", 3) + indexed("r_b", 3) + indexed("inertia", 3)
    + indexed("added_mass", 6) + indexed("linear_damping", 6) + indexed("quadratic_damping", 6)
)

# design.md §7, written out here (not read from the code)
VEHICLE_DEFAULTS = {
    "mass": 11.5, "weight": 112.8, "buoyancy": 114.8,
    **dict(zip(indexed("r_g", 3), (0.0, 0.0, 0.02))), **dict(zip(indexed("r_b", 3), (0.0, 0.0, 0.0))),
    **dict(zip(indexed("inertia", 3), (0.16, 0.16, 0.16))),
    **dict(zip(indexed("added_mass", 6), (5.5, 12.7, 14.57, 0.12, 0.12, 0.12))),
    **dict(zip(indexed("linear_damping", 6), (4.03, 6.22, 5.18, 0.07, 0.07, 0.07))),
    **dict(zip(indexed("quadratic_damping", 6), (18.18, 21.66, 36.99, 1.55, 1.55, 1.55))),
}
S2 = 1 / math.sqrt(2)
THRUSTER_DEFAULTS = {
    "thrust_max": 51.4, "thrust_min": -39.9, "fault_thruster": 0,
    "current_speed": 0.0, **{n: 0.0 for n in indexed("eta0", 6) + indexed("nu0", 6)},
    **{n: 0.0 for n in indexed("disturbance_bias", 6) + indexed("disturbance_amplitude", 6)},
}
POSITIONS = [(0.156, 0.111, 0.085), (0.156, -0.111, 0.085), (-0.156, 0.111, 0.085), (-0.156, -0.111, 0.085),
             (0.12, 0.218, 0.0), (0.12, -0.218, 0.0), (-0.12, 0.218, 0.0), (-0.12, -0.218, 0.0)]
DIRECTIONS = [(S2, -S2, 0.0), (S2, S2, 0.0), (-S2, -S2, 0.0), (-S2, S2, 0.0),
              (0.0, 0.0, -1.0), (0.0, 0.0, 1.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)]
TRAJECTORY_DEFAULTS = {"trajectory": 1, "U_d": 4.0, "w_d": 0.06, "r_d": 0.2,
                       **dict(zip(indexed("eta_d0", 6), (0.0, 0.0, 0.2, 0.0, 0.0, 0.0)))}


def _unit_of(md, var):
    return var.unit if var.unit is not None else (var.declaredType.unit if var.declaredType else None)


def _dimension(md, var) -> dict:
    name = _unit_of(md, var)
    assert name is not None, f"{var.name} has no unit"
    units = {u.name: u for u in md.unitDefinitions}
    assert name in units, f"{var.name}: unit {name!r} is not in UnitDefinitions"
    base = units[name].baseUnit
    assert base is not None, f"unit {name!r} has no BaseUnit"
    assert base.factor == 1.0 and base.offset == 0.0, f"unit {name!r} is not SI"
    return {k: getattr(base, k) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad") if getattr(base, k)}


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_fmpy_validate_reports_no_problems(fmu_paths, name):
    problems = validate_fmu(str(fmu_paths[name]))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_fmpy_dump_lists_the_interface(fmu_paths, archives, name):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        fmpy.dump(str(fmu_paths[name]))
    text = out.getvalue()
    assert "2.0" in text and "Co-Simulation" in text, text
    for var in archives[name].names("input") + archives[name].names("output"):
        assert var in text, f"fmpy dump does not list {var}"


@pytest.mark.parametrize("name", ["AuvPlant", "AuvController"])
def test_capabilities_and_log_categories(archives, name):
    md = archives[name].md
    assert md.fmiVersion == "2.0"
    assert md.modelExchange is None, "design.md: co-simulation only"
    cs = md.coSimulation
    assert cs is not None and cs.modelIdentifier == name
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    categories = {c.name for c in md.logCategories}
    assert {"logStatusError", "logStatusWarning", "logAll"} <= categories, categories
    assert md.guid and md.guid.strip("{}"), "GUID missing"
    assert md.variableNamingConvention == "structured"


def test_deg_display_unit(archives):
    md = archives["AuvPlant"].md
    unit = {u.name: u for u in md.unitDefinitions}[_unit_of(md, archives["AuvPlant"].variable("eta[4]"))]
    deg = [d for d in unit.displayUnits if d.name == "deg"]
    assert deg, "rad has no displayUnit deg"
    assert deg[0].factor == pytest.approx(180 / math.pi, rel=1e-12)


def test_plant_interface(plant):
    md = plant.md
    inputs, outputs = plant.names("input"), plant.names("output")
    assert inputs == indexed("thruster_cmd", 8)
    assert set(outputs) == set(indexed("eta", 6) + indexed("nu", 6) + indexed("thrust", 8) + indexed("tau", 6))
    for n in inputs:
        v = plant.variable(n)
        assert v.type == "Real" and v.variability == "continuous" and v.start is not None
        assert _dimension(md, v) == FORCE
    for group, dims in (("eta", POSE), ("nu", TWIST), ("tau", WRENCH), ("thrust", [FORCE] * 8)):
        for n, dim in zip(indexed(group, len(dims)), dims):
            assert _dimension(md, plant.variable(n)) == dim, n
    params = set(plant.names("parameter"))
    missing = [p for p in PLANT_PARAMETERS if p not in params]
    assert not missing, f"plant parameters missing: {missing}"
    assert plant.variable("fault_thruster").type in ("Integer", "Enumeration")
    assert _dimension(md, plant.variable("current_direction")) == ANGLE
    assert _dimension(md, plant.variable("disturbance_frequency[1]")) == dict(s=-1)
    assert _dimension(md, plant.variable("max_step")) == dict(s=1)


def test_plant_defaults_are_design_vehicle(plant):
    for name, expected in {**VEHICLE_DEFAULTS, **THRUSTER_DEFAULTS}.items():
        v = plant.variable(name)
        assert float(v.start) == pytest.approx(expected, abs=1e-15), name
    for i, (pos, d) in enumerate(zip(POSITIONS, DIRECTIONS), start=1):
        for j in range(3):
            assert float(plant.variable(f"thruster_position[{i},{j + 1}]").start) == pytest.approx(pos[j], abs=1e-15)
            assert float(plant.variable(f"thruster_direction[{i},{j + 1}]").start) == pytest.approx(d[j], abs=1e-15)


def test_controller_interface(controller):
    md = controller.md
    inputs, outputs = controller.names("input"), controller.names("output")
    assert inputs == indexed("eta", 6) + indexed("nu", 6)
    expected_outputs = indexed("thruster_cmd", 8) + indexed("eta_d", 6) + indexed("tau_cmd", 6) + [
        n for g in ("sigma", "alpha", "beta") for n in indexed(g, 6)]
    assert set(outputs) == set(expected_outputs)
    for n, dim in zip(inputs, POSE + TWIST):
        assert _dimension(md, controller.variable(n)) == dim, n
    for n in indexed("thruster_cmd", 8):
        assert _dimension(md, controller.variable(n)) == FORCE
    for n, dim in zip(indexed("eta_d", 6), POSE):
        assert _dimension(md, controller.variable(n)) == dim
    for n, dim in zip(indexed("tau_cmd", 6), WRENCH):
        assert _dimension(md, controller.variable(n)) == dim
    params = set(controller.names("parameter"))
    missing = [p for p in CONTROLLER_PARAMETERS if p not in params]
    assert not missing, f"controller parameters missing: {missing}"


@pytest.mark.parametrize("var,items", [("controller", {1: "BSTSMC", 2: "ABSTSMC"}),
                                       ("trajectory", {1: "spiral", 2: "hold"}),
                                       ("spiral_mapping", {1: "reflect_z", 2: "rotate_x"})])
def test_controller_enumerations(controller, var, items):
    v = controller.variable(var)
    assert v.type == "Enumeration", f"{var} is {v.type}, expected an enumeration"
    t = v.declaredType
    assert t is not None and t in controller.md.typeDefinitions
    got = {int(i.value): i.name for i in t.items}
    assert set(got) == set(items), got
    for value, word in items.items():
        assert word.lower() in got[value].lower(), f"{var}={value} is {got[value]!r}, expected {word}"


def test_controller_defaults(controller):
    for name, expected in {**VEHICLE_DEFAULTS, **TRAJECTORY_DEFAULTS}.items():
        assert float(controller.variable(name).start) == pytest.approx(expected, abs=1e-15), name
    assert int(controller.variable("controller").start) in (1, 2)


def test_model_structure_dependencies(plant, controller):
    """Controller commands feed through from every eta/nu input; plant outputs depend on its state only."""
    c_inputs = {controller.variable(n).name for n in controller.names("input")}
    c_outputs = {u.variable.name: u for u in controller.md.outputs}
    assert set(c_outputs) == set(controller.names("output")), "ModelStructure/Outputs must list every output"
    for n in indexed("thruster_cmd", 8) + indexed("tau_cmd", 6) + indexed("sigma", 6):
        deps = c_outputs[n].dependencies
        assert deps is not None, f"{n}: dependencies not given"
        assert {d.name for d in deps} == c_inputs, f"{n} depends on {[d.name for d in deps]}"
    for n in indexed("eta_d", 6):
        deps = c_outputs[n].dependencies
        assert deps is not None and {d.name for d in deps} == set(), f"eta_d depends on time only: {n}"
    p_outputs = {u.variable.name: u for u in plant.md.outputs}
    assert set(p_outputs) == set(plant.names("output"))
    for n, u in p_outputs.items():
        assert u.dependencies is not None and list(u.dependencies) == [], f"plant {n} must not feed through"
