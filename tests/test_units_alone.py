"""Each FMU alone, against an independent derivation (reference_models.py).

Plant: fmpy.simulate_fmu under a constant pure-surge thruster command must settle at the steady state solved in
Python from design.md §7's vehicle (the balance of rows X, Z and M). Controller: the spiral of the paper (NED),
and the BSTSMC/ABSTSMC command of eqs. (4)-(17) computed in numpy, before and after one communication step, and
over 500 steps of fmpy.simulate_fmu with the inputs held (the sampled-data recursion of v and alpha, the floor
alpha_min, the thrust clamp).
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


def test_controller_spiral_mapping_rotate_x_is_the_papers_z_up_spiral_rotated(controller):
    """spiral_mapping = rotate_x: the paper's z-up spiral as printed (U_d = 4, w_d = -0.06, r_d = 0.2,
    z_d0 = -0.2), written out here, then rotated 180 deg about x into NED: (x, y, z, psi) -> (x, -y, -z, -psi)."""
    step = 0.01
    r = fmpy.simulate_fmu(str(controller.path), stop_time=40.0, step_size=step, output_interval=step,
                          start_values={"spiral_mapping": 2}, output=indexed("eta_d", 6))
    worst = 0.0
    for k in range(0, len(r), 97):
        t = r["time"][k]
        psi_up = 0.2 * t
        up = np.array([4 * (1 - np.cos(psi_up)), 4 * np.sin(psi_up), -0.2 - 0.06 * t, 0.0, 0.0, psi_up])
        expected = up * np.array([1, -1, -1, 1, -1, -1])
        got = np.array([r[n][k] for n in indexed("eta_d", 6)])
        worst = max(worst, float(np.max(np.abs(got - expected))))
    assert worst < 1e-12, f"eta_d differs from the rotated spiral by {worst}"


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
            alpha1, beta = alpha0, _bstsmc_beta(controller, {})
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


def _bstsmc_beta(controller, overrides: dict) -> np.ndarray:
    """The BSTSMC's beta: beta0 where set (> 0), and where beta0 is 0 (its start value) eq. (17)'s
    2 eps alpha0 + lambda + 4 eps^2 from the controller's own alpha0, epsilon, lambda."""
    p = {}
    for name in ("alpha0", "beta0", "epsilon", "lambda"):
        vec = _vector(controller, name)
        for i in range(6):
            vec[i] = overrides.get(f"{name}[{i + 1}]", vec[i])
        p[name] = vec
    derived = 2 * p["epsilon"] * p["alpha0"] + p["lambda"] + 4 * p["epsilon"] ** 2
    return np.where(p["beta0"] == 0.0, derived, p["beta0"])


def _adaptation_reference(controller, overrides: dict) -> dict:
    """The ABSTSMC adaptation parameters (design.md §6) with the scenario's overrides applied."""
    out = {}
    for name in ("epsilon", "lambda", "gamma1", "omega1", "mu", "alpha_min", "alpha0", "beta0"):
        vec = _vector(controller, name)
        for i in range(6):
            key = f"{name}[{i + 1}]"
            if key in overrides:
                vec[i] = overrides[key]
        out[name] = vec
    return out


# ABSTSMC with a fast adaptation rate (omega1 = 1: 0.2236 /s) and two laws: DOFs 1, 3, 5 with the default
# mu = 0, the paper's eq. (17) (alpha grows while sigma != 0), DOFs 2, 4, 6 with the boundary layer mu = 100 (|sigma| is always inside, so
# alpha falls from alpha0 = 1 and must stop on alpha_min = 0.1 after (1 - 0.1) / 0.2236 = 4.02 s).
MANY_STEPS_STOP = 5.0
MANY_STEPS_H = 0.01
ABSTSMC_OVERRIDES = {**{f"omega1[{i}]": 1.0 for i in range(1, 7)}, **{f"mu[{i}]": 100.0 for i in (2, 4, 6)}}


@pytest.mark.parametrize("law", [1, 2], ids=["BSTSMC", "ABSTSMC"])
def test_controller_held_inputs_over_many_steps_in_simulate_fmu(controller, law):
    """fmpy.simulate_fmu with eta, nu held at a generic point for 500 steps along the spiral.

    The sampled-data convention of design.md §4/§6, derived step by step in Python: the output at t_k is the
    command from (t_k, eta, nu, v_k, alpha_k); then v_{k+1} = v_k - h beta_k sign(sigma_k) and, for the ABSTSMC,
    alpha_{k+1} = max(alpha_min, alpha_k + h omega1 sqrt(gamma1/2) sign(|sigma_k| - mu)),
    beta_k = 2 eps alpha_k + lambda + 4 eps^2. Since eta_d moves and eta does not, sigma, and with it the
    command, changes from step to step; the thrusters saturate later in the run, which the clamp of B^+ tau must
    reproduce. Tolerances as in test_controller_command_matches_python_bstsmc.
    """
    start = {**dict(zip(indexed("eta", 6) + indexed("nu", 6), list(ETA) + list(NU))), "controller": law}
    if law == 2:
        start.update(ABSTSMC_OVERRIDES)
    r = fmpy.simulate_fmu(str(controller.path), stop_time=MANY_STEPS_STOP, step_size=MANY_STEPS_H,
                          output_interval=MANY_STEPS_H, start_values=start,
                          output=indexed("thruster_cmd", 8) + indexed("tau_cmd", 6) + indexed("sigma", 6)
                          + indexed("alpha", 6) + indexed("beta", 6))
    assert len(r) == round(MANY_STEPS_STOP / MANY_STEPS_H) + 1
    p = _adaptation_reference(controller, start)
    alpha, v = p["alpha0"].copy(), np.zeros(6)
    saturated_rows = 0
    for k in range(len(r)):
        t = float(r["time"][k])
        expected = _reference_command(controller, t, alpha, v)
        beta = _bstsmc_beta(controller, start) if law == 1 else (2 * p["epsilon"] * alpha + p["lambda"]
                                                                  + 4 * p["epsilon"] ** 2)
        got = {name: np.array([r[n][k] for n in indexed(name, n_)]) for name, n_ in
               (("tau_cmd", 6), ("thruster_cmd", 8), ("sigma", 6), ("alpha", 6), ("beta", 6))}
        scale = max(1.0, float(np.max(np.abs(expected["tau"]))))
        assert np.max(np.abs(got["sigma"] - expected["sigma"])) < 1e-12 * max(1.0, np.max(np.abs(expected["sigma"]))), (
            t, got["sigma"], expected["sigma"])
        assert np.max(np.abs(got["tau_cmd"] - expected["tau"])) < 1e-10 * scale, (t, got["tau_cmd"], expected["tau"])
        assert np.max(np.abs(got["thruster_cmd"] - expected["f"])) < 1e-10 * scale, (t, got["thruster_cmd"],
                                                                                     expected["f"])
        assert np.max(np.abs(got["alpha"] - alpha)) < 1e-13, (t, got["alpha"], alpha)
        assert np.max(np.abs(got["beta"] - beta)) < 1e-13, (t, got["beta"], beta)
        saturated_rows += bool(np.any(np.isin(expected["f"], (ref.THRUST_MIN, ref.THRUST_MAX))))
        if k + 1 < len(r):
            h = float(r["time"][k + 1]) - t
            sigma = expected["sigma"]
            v = v - h * beta * np.sign(sigma)
            if law == 2:
                rate = p["omega1"] * np.sqrt(p["gamma1"] / 2) * np.sign(np.abs(sigma) - p["mu"])
                alpha = np.maximum(p["alpha_min"], alpha + h * rate)
    assert saturated_rows > 0, "the run was meant to reach the thrust limits"
    if law == 2:
        final = np.array([r[n][-1] for n in indexed("alpha", 6)])
        # inside the boundary layer alpha sat on its floor before the end, exactly (never below it)
        assert np.all(final[[1, 3, 5]] == p["alpha_min"][[1, 3, 5]]), final
        for n in ("alpha[2]", "alpha[4]", "alpha[6]"):
            assert np.min(r[n]) == 0.1 and r[n][round(4.0 / MANY_STEPS_H)] > 0.1, n
