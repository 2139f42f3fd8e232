"""Independent Python derivations the FMUs are checked against.

Written from the paper (eqs. 4-16 and the spiral of Section IV), Fossen's Handbook (2021) and design.md §5-§7
only; none of it is taken from the Rust crates. Numbers are design.md §7's default vehicle (BlueROV2 Heavy, Wu 2018).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# ---------------------------------------------------------------- default vehicle (design.md §7)
MASS = 11.5
WEIGHT = 112.8
BUOYANCY = 114.8
R_G = np.array([0.0, 0.0, 0.02])
R_B = np.zeros(3)
INERTIA = np.array([0.16, 0.16, 0.16])
ADDED_MASS = np.array([5.5, 12.7, 14.57, 0.12, 0.12, 0.12])
LINEAR_DAMPING = np.array([4.03, 6.22, 5.18, 0.07, 0.07, 0.07])
QUADRATIC_DAMPING = np.array([18.18, 21.66, 36.99, 1.55, 1.55, 1.55])
_S2 = 1.0 / math.sqrt(2.0)
THRUSTER_POSITION = np.array([
    [0.156, 0.111, 0.085],
    [0.156, -0.111, 0.085],
    [-0.156, 0.111, 0.085],
    [-0.156, -0.111, 0.085],
    [0.12, 0.218, 0.0],
    [0.12, -0.218, 0.0],
    [-0.12, 0.218, 0.0],
    [-0.12, -0.218, 0.0],
])
THRUSTER_DIRECTION = np.array([
    [_S2, -_S2, 0.0],
    [_S2, _S2, 0.0],
    [-_S2, -_S2, 0.0],
    [-_S2, _S2, 0.0],
    [0.0, 0.0, -1.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
])
THRUST_MAX = 51.4
THRUST_MIN = -39.9


@dataclass
class Vehicle:
    mass: float = MASS
    weight: float = WEIGHT
    buoyancy: float = BUOYANCY
    r_g: np.ndarray = field(default_factory=lambda: R_G.copy())
    r_b: np.ndarray = field(default_factory=lambda: R_B.copy())
    inertia: np.ndarray = field(default_factory=lambda: INERTIA.copy())
    added_mass: np.ndarray = field(default_factory=lambda: ADDED_MASS.copy())
    linear_damping: np.ndarray = field(default_factory=lambda: LINEAR_DAMPING.copy())
    quadratic_damping: np.ndarray = field(default_factory=lambda: QUADRATIC_DAMPING.copy())


def skew(a) -> np.ndarray:
    """S(a) with S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]], dtype=np.result_type(a, float))


def configuration_matrix(position=THRUSTER_POSITION, direction=THRUSTER_DIRECTION) -> np.ndarray:
    """B (6x8), column i = [d_i; r_i x d_i] (design.md §5)."""
    return np.array([np.concatenate([d, np.cross(r, d)]) for r, d in zip(position, direction)]).T


def rigid_body_mass(v: Vehicle) -> np.ndarray:
    s = skew(v.r_g)
    m = np.zeros((6, 6))
    m[:3, :3] = v.mass * np.eye(3)
    m[:3, 3:] = -v.mass * s
    m[3:, :3] = v.mass * s
    m[3:, 3:] = np.diag(v.inertia) - v.mass * s @ s
    return m


def coriolis(m: np.ndarray, nu) -> np.ndarray:
    """Fossen (2021) Thm 3.2 / m2c: C(nu) from a 6x6 mass matrix."""
    m = 0.5 * (m + m.T)
    nu1, nu2 = nu[:3], nu[3:]
    a = m[:3, :3] @ nu1 + m[:3, 3:] @ nu2
    b = m[3:, :3] @ nu1 + m[3:, 3:] @ nu2
    c = np.zeros((6, 6), dtype=np.result_type(nu, float))
    c[:3, 3:] = -skew(a)
    c[3:, :3] = -skew(a)
    c[3:, 3:] = -skew(b)
    return c


def damping(v: Vehicle, nu_r) -> np.ndarray:
    return np.diag(v.linear_damping + v.quadratic_damping * np.abs(nu_r))


def restoring(v: Vehicle, eta) -> np.ndarray:
    """Fossen's gvect(W, B, theta, phi, r_bg, r_bb)."""
    phi, theta = eta[3], eta[4]
    w, b = v.weight, v.buoyancy
    xg, yg, zg = v.r_g
    xb, yb, zb = v.r_b
    sth, cth, sph, cph = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    return np.array([
        (w - b) * sth,
        -(w - b) * cth * sph,
        -(w - b) * cth * cph,
        -(yg * w - yb * b) * cth * cph + (zg * w - zb * b) * cth * sph,
        (zg * w - zb * b) * sth + (xg * w - xb * b) * cth * cph,
        -(xg * w - xb * b) * cth * sph - (yg * w - yb * b) * sth,
    ])


def jacobian(eta) -> np.ndarray:
    """J(eta) = diag(R_b^n(Theta), T(Theta)), zyx Euler angles (works on complex arguments too)."""
    phi, theta, psi = eta[3], eta[4], eta[5]
    cp, sp = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cs, ss = np.cos(psi), np.sin(psi)
    r = np.array([
        [cs * ct, -ss * cp + cs * st * sp, ss * sp + cs * cp * st],
        [ss * ct, cs * cp + sp * st * ss, -cs * sp + st * ss * cp],
        [-st, ct * sp, ct * cp],
    ])
    t = np.array([
        [1.0, sp * st / ct, cp * st / ct],
        [0.0, cp, -sp],
        [0.0, sp / ct, cp / ct],
    ])
    j = np.zeros((6, 6), dtype=r.dtype)
    j[:3, :3] = r
    j[3:, 3:] = t
    return j


def jacobian_rate(eta, eta_dot) -> np.ndarray:
    """dJ/dt along eta_dot by the complex-step derivative (exact to rounding, no finite-difference error)."""
    h = 1e-30
    return np.imag(jacobian(np.asarray(eta, dtype=complex) + 1j * h * np.asarray(eta_dot))) / h


def wrap_to_pi(a: float) -> float:
    """Smallest signed angle, in (-pi, pi]."""
    w = math.remainder(a, 2 * math.pi)
    return math.pi if w == -math.pi else w


# ---------------------------------------------------------------- plant: pure-surge steady state
def pure_surge_thrusts(c: float) -> np.ndarray:
    """Horizontal thrusters T1..T4 at +c, +c, -c, -c (T3/T4 point aft), verticals off: a pure X force."""
    return np.array([c, c, -c, -c, 0.0, 0.0, 0.0, 0.0])


def steady_surge(v: Vehicle, tau: np.ndarray) -> dict:
    """Steady straight-line motion under a constant tau with tau_Y = tau_K = tau_N = 0 and no current.

    With v = p = q = r = 0 and phi = 0 the remaining balance (M nu_dot = 0) is, by rows X, Z, M:
      X: (Xu + Xuu |u|) u + (W - B) sin(theta)             = tau_X
      Z: (Zw + Zww |w|) w - (W - B) cos(theta)             = tau_Z
      M: -(Z_wdot - X_udot) u w + (z_g W - z_b B) sin(theta) + (x_g W - x_b B) cos(theta) = tau_M
    (C_RB(nu) nu vanishes for nu2 = 0; C_A(nu) nu leaves only the Munk moment in row M.)
    Solved by Newton's method; with W = B it reduces to Xu u + Xuu u|u| = tau_X and w = 0.
    """
    wb = v.weight - v.buoyancy
    xa, za = v.added_mass[0], v.added_mass[2]
    mg = v.r_g[2] * v.weight - v.r_b[2] * v.buoyancy
    mx = v.r_g[0] * v.weight - v.r_b[0] * v.buoyancy

    def residual(x):
        u, w, th = x
        return np.array([
            (v.linear_damping[0] + v.quadratic_damping[0] * abs(u)) * u + wb * math.sin(th) - tau[0],
            (v.linear_damping[2] + v.quadratic_damping[2] * abs(w)) * w - wb * math.cos(th) - tau[2],
            -(za - xa) * u * w + mg * math.sin(th) + mx * math.cos(th) - tau[4],
        ])

    x = np.array([0.5, 0.0, 0.0])
    for _ in range(100):
        f = residual(x)
        jac = np.empty((3, 3))
        for k in range(3):
            dx = np.zeros(3)
            dx[k] = 1e-7
            jac[:, k] = (residual(x + dx) - residual(x - dx)) / 2e-7
        step = np.linalg.solve(jac, -f)
        x = x + step
        if np.max(np.abs(step)) < 1e-15:
            break
    assert np.max(np.abs(residual(x))) < 1e-12, residual(x)
    return {"u": x[0], "w": x[1], "theta": x[2]}


# ---------------------------------------------------------------- reference trajectory (paper Section IV, NED)
@dataclass
class Spiral:
    """x_d = x0 + U_d (1 - cos psi_d), y_d = y0 + U_d sin psi_d, z_d = z0 + w_d t, psi_d = psi0 + r_d t."""

    U_d: float = 4.0
    w_d: float = 0.06
    r_d: float = 0.2
    eta_d0: tuple = (0.0, 0.0, 0.2, 0.0, 0.0, 0.0)

    def eta_d(self, t: float) -> np.ndarray:
        x0, y0, z0, phi0, theta0, psi0 = self.eta_d0
        psi = psi0 + self.r_d * t
        return np.array([x0 + self.U_d * (1 - math.cos(psi)), y0 + self.U_d * math.sin(psi), z0 + self.w_d * t,
                         phi0, theta0, psi])

    def eta_d_dot(self, t: float) -> np.ndarray:
        psi = self.eta_d0[5] + self.r_d * t
        return np.array([self.U_d * math.sin(psi) * self.r_d, self.U_d * math.cos(psi) * self.r_d, self.w_d,
                         0.0, 0.0, self.r_d])

    def eta_d_ddot(self, t: float) -> np.ndarray:
        psi = self.eta_d0[5] + self.r_d * t
        r2 = self.r_d ** 2
        return np.array([self.U_d * math.cos(psi) * r2, -self.U_d * math.sin(psi) * r2, 0.0, 0.0, 0.0, 0.0])


# ---------------------------------------------------------------- controller: BSTSMC command, eqs. (4)-(16)
@dataclass
class Gains:
    K1: np.ndarray
    K2: np.ndarray
    K3: np.ndarray
    alpha: np.ndarray  # super-twisting gain in use (alpha0 for BSTSMC, the adapted one for ABSTSMC)


def bstsmc_command(v: Vehicle, gains: Gains, eta, nu, eta_d, eta_d_dot, eta_d_ddot, v_int) -> dict:
    """tau = u_nc + u_sc (eqs. 4, 15, 16) for known eta, nu, reference and super-twisting integrator v.

    The controller does not know the current (nu_c = 0 in a(x)) nor the disturbance (d is not used).
    """
    eta = np.asarray(eta, float)
    nu = np.asarray(nu, float)
    j = jacobian(eta)
    eta_dot = j @ nu
    z1 = eta - eta_d
    for k in (3, 4, 5):
        z1[k] = wrap_to_pi(z1[k])
    alpha_virtual = -gains.K1 * z1 + eta_d_dot  # (7)
    z2 = eta_dot - alpha_virtual  # (8)
    sigma = gains.K2 * z1 + z2  # (10)
    alpha_virtual_dot = -gains.K1 * (eta_dot - eta_d_dot) + eta_d_ddot
    m = rigid_body_mass(v) + np.diag(v.added_mass)
    c = coriolis(rigid_body_mass(v), nu) + coriolis(np.diag(v.added_mass), nu)
    n_body = c @ nu + damping(v, nu) @ nu + restoring(v, eta)
    j_dot = jacobian_rate(eta, eta_dot)
    # a(x) = M_eta^-1 [-C_eta eta_dot - D_eta eta_dot - g]  with M_eta = M J^-1, C_eta = C J^-1 - M_eta Jdot J^-1
    a = j_dot @ nu - j @ np.linalg.solve(m, n_body)
    m_eta = m @ np.linalg.inv(j)  # b(x)^-1
    u_nc = m_eta @ (-gains.K3 * sigma - z2 / gains.K2 - gains.K2 * z1 - a + alpha_virtual_dot)  # (15)
    u_sc = m_eta @ (-gains.alpha * np.sqrt(np.abs(sigma)) * np.sign(sigma) + v_int)  # (16)
    return {"tau": u_nc + u_sc, "sigma": sigma, "z1": z1, "z2": z2}


def allocate(tau, thrust_min=THRUST_MIN, thrust_max=THRUST_MAX, b=None) -> np.ndarray:
    """f = clamp(B^+ tau) (design.md §6)."""
    b = configuration_matrix() if b is None else b
    return np.clip(np.linalg.pinv(b) @ tau, thrust_min, thrust_max)
