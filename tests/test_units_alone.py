"""Each FMU alone, against an independent derivation (reference_models.py).

Plant: fmpy.simulate_fmu under a constant pure-surge thruster command must settle at the steady state solved in
Python from design.md §7's vehicle (the balance of rows X, Z and M). Controller: the spiral of the paper (NED),
and the BSTSMC/ABSTSMC command of eqs. (4)-(17) computed in numpy, before and after one communication step.
"""

from __future__ import annotations

import math

import fmpy
import numpy as np
import pytest

import reference_models as ref
from fmu_harness import Unit, indexed

SURGE_STEP = 0.05
SURGE_STOP = 240.0  # pitch is lightly damped (linear 0.07 N m s): ~30 envelope time constants of 8 s
THRUST_PER_THRUSTER = 1.0  # N; keeps u below the Munk-moment pitch instability (~0.5 m/s)


def _simulate_plant(plant, start_values):
    result = fmpy.simulate_fmu(
        str(plant.path),
        start_time=0.0,
        stop_time=SURGE_STOP,
        step_size=SURGE_STEP,
        output_interval=SURGE_STEP,
        start_values=start_values,
        output=indexed("eta", 6) + indexed("nu", 6) + indexed("thrust", 8) + indexed("tau", 6),
    )
    dt = np.diff(result["time"])
    assert np.allclose(dt, SURGE_STEP, rtol=0, atol=1e-9), "fmpy must step at output_interval"
    return result


@pytest.mark.parametrize("case", ["neutral", "default"])
def test_plant_reaches_analytic_steady_surge(plant, case):
    """Pure-surge thrust F_X = 4 c / sqrt(2); T1..T4 sit 0.085 m below the CO, so tau_M = 0.085 F_X.

    neutral: buoyancy set equal to weight, so (Xu + Xuu|u|) u = F_X exactly, w = 0 and
             sin(theta) = 0.085 F_X / (z_g W).
    default: the default vehicle is 2 N buoyant; rows X, Z, M are coupled (and a Munk moment appears), solved
             by Newton's method in reference_models.steady_surge.
    Tolerance 1e-8 (m/s, rad): RK4 has the ODE's equilibrium as its fixed point, and after 240 s the pitch
    oscillation has decayed below it (a Python RK4 of the same ODE is at < 1e-9 by 120 s).
    """
    f = ref.pure_surge_thrusts(THRUST_PER_THRUSTER)
    tau = ref.configuration_matrix() @ f
    assert tau[0] == pytest.approx(4 * THRUST_PER_THRUSTER / math.sqrt(2), rel=1e-15)
    assert np.allclose(tau[[1, 2, 3, 5]], 0, atol=1e-15) and tau[4] == pytest.approx(0.085 * tau[0], rel=1e-12)
    start = {f"thruster_cmd[{i + 1}]": f[i] for i in range(8)}
    vehicle = ref.Vehicle()
    if case == "neutral":
        start["buoyancy"] = ref.WEIGHT
        vehicle = ref.Vehicle(buoyancy=ref.WEIGHT)
    expected = ref.steady_surge(vehicle, tau)
    if case == "neutral":
        # the closed forms, as a check on the solver
        u = (-ref.LINEAR_DAMPING[0] + math.sqrt(ref.LINEAR_DAMPING[0] ** 2 + 4 * ref.QUADRATIC_DAMPING[0] * tau[0])) / (
            2 * ref.QUADRATIC_DAMPING[0])
        assert expected["u"] == pytest.approx(u, rel=1e-14)
        assert expected["w"] == pytest.approx(0.0, abs=1e-14)
        assert math.sin(expected["theta"]) == pytest.approx(0.085 * tau[0] / (0.02 * ref.WEIGHT), rel=1e-12)
    r = _simulate_plant(plant, start)
    end = -1
    assert abs(r["nu[1]"][end] - expected["u"]) < 1e-8, (r["nu[1]"][end], expected)
    assert abs(r["nu[3]"][end] - expected["w"]) < 1e-8, (r["nu[3]"][end], expected)
    assert abs(r["eta[5]"][end] - expected["theta"]) < 1e-8, (r["eta[5]"][end], expected)
    for n in ("nu[2]", "nu[4]", "nu[5]", "nu[6]", "eta[4]"):
        assert abs(r[n][end]) < 1e-8, (n, r[n][end])
    # the thrusters produce what is commanded (inside the limits, no fault) and tau = B f
    for i in range(8):
        assert r[f"thrust[{i + 1}]"][end] == pytest.approx(f[i], abs=1e-12)
    for j in range(6):
        assert r[f"tau[{j + 1}]"][end] == pytest.approx(tau[j], abs=1e-12)
    # the settled body velocity, rotated to NED, is what eta integrates to over the last 10 s
    k = round(10.0 / SURGE_STEP)
    dx = r["eta[1]"][end] - r["eta[1]"][end - k]
    dz = r["eta[3]"][end] - r["eta[3]"][end - k]
    th = expected["theta"]
    assert dx == pytest.approx(10 * (expected["u"] * math.cos(th) + expected["w"] * math.sin(th)), rel=1e-6)
    assert dz == pytest.approx(10 * (-expected["u"] * math.sin(th) + expected["w"] * math.cos(th)), rel=1e-6)


def test_plant_thrust_saturates_at_limits(plant):
    """A command beyond the T200 limits is clamped (design.md §5), not passed through."""
    cmd = [80.0, -80.0, 80.0, -80.0, 10.0, -10.0, 0.0, 0.0]
    r = fmpy.simulate_fmu(str(plant.path), stop_time=0.2, step_size=0.05, output_interval=0.05,
                          start_values={f"thruster_cmd[{i + 1}]": c for i, c in enumerate(cmd)},
                          output=indexed("thrust", 8))
    expected = np.clip(cmd, ref.THRUST_MIN, ref.THRUST_MAX)
    for i in range(8):
        assert r[f"thrust[{i + 1}]"][-1] == pytest.approx(expected[i], abs=1e-12)


# ---------------------------------------------------------------- controller

def _controller_start(controller) -> dict:
    return {v.name: v.start for v in controller.md.modelVariables if v.causality == "parameter"}


def _vector(controller, name):
    return np.array([float(controller.variable(n).start) for n in indexed(name, 6)])


def test_controller_eta_d_is_the_papers_spiral_in_ned(controller):
    """eta_d(t) of the default trajectory against the paper's formula (U_d=4, w_d=+0.06 in NED, r_d=0.2, z0=0.2)."""
    step = 0.01
    r = fmpy.simulate_fmu(str(controller.path), stop_time=40.0, step_size=step, output_interval=step,
                          output=indexed("eta_d", 6))
    spiral = ref.Spiral()
    worst = 0.0
    for k in range(0, len(r), 97):
        t = r["time"][k]
        expected = spiral.eta_d(t)
        got = np.array([r[n][k] for n in indexed("eta_d", 6)])
        worst = max(worst, float(np.max(np.abs(got - expected))))
    assert worst < 1e-12, f"eta_d differs from the spiral by {worst}"
    assert len(r) == round(40.0 / step) + 1


# a generic operating point: every DOF off the reference and moving, nothing saturated
ETA = np.array([0.3, -0.2, 0.5, 0.05, -0.04, 0.3])
NU = np.array([0.2, 0.05, -0.03, 0.01, -0.02, 0.1])


def _reference_command(controller, t, alpha, v_int):
    vehicle = ref.Vehicle()  # the controller's nominal model defaults are design.md §7's (test_interface)
    spiral = ref.Spiral()
    gains = ref.Gains(K1=_vector(controller, "K1"), K2=_vector(controller, "K2"), K3=_vector(controller, "K3"),
                      alpha=alpha)
    out = ref.bstsmc_command(vehicle, gains, ETA, NU, spiral.eta_d(t), spiral.eta_d_dot(t), spiral.eta_d_ddot(t),
                             v_int)
    out["f"] = ref.allocate(out["tau"])
    return out


def _read(unit, name, n):
    return np.array(unit.get_real(indexed(name, n)))


def _assert_command(unit, expected, what):
    tau = _read(unit, "tau_cmd", 6)
    f = _read(unit, "thruster_cmd", 8)
    sigma = _read(unit, "sigma", 6)
    scale = max(1.0, float(np.max(np.abs(expected["tau"]))))
    assert np.max(np.abs(sigma - expected["sigma"])) < 1e-12 * max(1.0, np.max(np.abs(sigma))), (what, sigma,
                                                                                                  expected["sigma"])
    assert np.max(np.abs(tau - expected["tau"])) < 1e-10 * scale, (what, tau, expected["tau"])
    assert np.max(np.abs(f - expected["f"])) < 1e-10 * scale, (what, f, expected["f"])


@pytest.mark.parametrize("law", [1, 2], ids=["BSTSMC", "ABSTSMC"])
def test_controller_command_matches_python_bstsmc(controller, law):
    """The command at t=0 and, after one doStep with the inputs held, at t=h, against eqs. (4)-(16).

    Fresh controller: super-twisting integrator v = 0 and alpha = alpha0. Over the step with sigma held:
    v(h) = -beta h sign(sigma(0)); BSTSMC keeps alpha = alpha0, beta = beta0; ABSTSMC (design.md §6) moves
    alpha by h omega1 sqrt(gamma1/2) sign(|sigma| - mu), never below alpha_min, and beta = 2 eps alpha + lambda
    + 4 eps^2. Tolerance 1e-10 relative to |tau|: the same formulas evaluated in a different order (numpy's
    pinv by SVD, LU solves) agree to a few ulps times the conditioning of M and B.
    """
    h = 0.01
    unit = Unit(controller, f"ctrl_law{law}")
    try:
        unit.slave.setupExperiment(startTime=0.0)
        unit.set({"controller": law})
        unit.slave.enterInitializationMode()
        inputs = dict(zip(indexed("eta", 6) + indexed("nu", 6), list(ETA) + list(NU)))
        unit.set(inputs)
        unit.slave.exitInitializationMode()
        alpha0 = _vector(controller, "alpha0")
        first = _reference_command(controller, 0.0, alpha0, np.zeros(6))
        _assert_command(unit, first, "t=0")
        assert np.all(first["sigma"] != 0)
        assert np.max(np.abs(_read(unit, "alpha", 6) - alpha0)) == 0.0
        unit.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=h)
        unit.set(inputs)  # as a master does at t=h (same values: the inputs are held)
        if law == 1:
            alpha1, beta = alpha0, _vector(controller, "beta0")
        else:
            eps, lam = _vector(controller, "epsilon"), _vector(controller, "lambda")
            g1, w1 = _vector(controller, "gamma1"), _vector(controller, "omega1")
            mu, amin = _vector(controller, "mu"), _vector(controller, "alpha_min")
            alpha1 = np.maximum(amin, alpha0 + h * w1 * np.sqrt(g1 / 2) * np.sign(np.abs(first["sigma"]) - mu))
            beta = 2 * eps * alpha0 + lam + 4 * eps ** 2  # the gain in force over [0, h)
            assert np.max(np.abs(_read(unit, "beta", 6) - (2 * eps * alpha1 + lam + 4 * eps ** 2))) < 1e-15
        assert np.max(np.abs(_read(unit, "alpha", 6) - alpha1)) < 1e-15
        v1 = -beta * h * np.sign(first["sigma"])
        second = _reference_command(controller, h, alpha1, v1)
        _assert_command(unit, second, "t=h")
    finally:
        unit.free()
