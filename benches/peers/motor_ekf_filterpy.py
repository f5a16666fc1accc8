"""filterpy's ExtendedKalmanFilter on the 10-state motor filter of benches/ekf.rs: the
Table 8 machine with one rotor resistance (machdiag's LumpedRotor), states
[phi_s_alpha, phi_s_beta, phi_r_alpha, phi_r_beta, p, theta] augmented with the parameters
R_m1, R_s1, R_r, R_br as constant states, measurements i1, i2, i3 and omega every
1/76.8 kHz. The model is the same equations as crates/induction-motor/src/model.rs (stator
3 x 3 system for the flux rates and the neutral potential, two-axis rotor), written in
NumPy; the propagation as machdiag's Propagation::FrozenJacobian { substeps: 1 }: RK4 on
x and on P' = A P + P A^T + Q with A (complex step, 10 model evaluations) frozen at the
start of the step; the update by filterpy with H by complex step.

Prints the model's right-hand side and outputs at the benchmark's state (pasted into
crates/induction-motor/tests/numpy_peer.rs, which checks them against machdiag's model) and
the time per predict + update step over 2000 steps.

Run: python3 benches/peers/motor_ekf_filterpy.py
"""
import time

import pin_blas  # noqa: F401  (one BLAS thread unless --default-threads; before NumPy)
import numpy as np
import filterpy
from filterpy.kalman import ExtendedKalmanFilter

C1, C2, C3 = np.sqrt(2.0 / 3.0), np.sqrt(1.0 / 6.0), np.sqrt(0.5)
Q_ROWS = np.array([[C1, 0.0], [-C2, C3], [-C2, -C3]])  # rows of T^T
LS, LR, LM = 1.02938, 0.9834, 1.00130
NS, NR = 111.0, 1.0
DELTA = LS * LR - LM * LM
A_, B_, C_ = NS * NS * LR / DELTA, -NS * NR * LM / DELTA, NR * NR * LS / DELTA
INERTIA, POLE_PAIRS = 0.0115, 1.0
PEAK, FREQ = 167.0, 60.0
# LumpedRotor parameters: R_s1..3, R_m1..3, N1..3, R_r, R_br, T_L.
P_NOMINAL = np.array([2.1] * 3 + [0.03539] * 3 + [111.0] * 3 + [0.8663, 0.0085, 0.0])
AUGMENTED = [3, 0, 9, 10]  # R_m1, R_s1, R_r, R_br


def voltages(t):
    a = 2 * np.pi * FREQ * t
    s = 2 * np.pi / 3
    return PEAK * np.array([np.sin(a), np.sin(a - s), np.sin(a + s)])


def evaluate(t, x, p):
    """Derivatives and outputs (i1, i2, i3, omega) of the motor at (t, x, p)."""
    phi_s, phi_r = x[0:2], x[2:4]
    fs = A_ * phi_s + B_ * phi_r
    fr = B_ * phi_s + C_ * phi_r
    v = voltages(t)
    rs, rm, n = p[0:3], p[3:6], p[6:9]
    d = n * n / rs + rm
    e = n / rs
    m = np.zeros((3, 3), dtype=x.dtype)
    m[0:2, 0:2] = (Q_ROWS.T * d) @ Q_ROWS
    m[0:2, 2] = Q_ROWS.T @ e
    m[2, 0:2] = m[0:2, 2]
    m[2, 2] = np.sum(1.0 / rs)
    rhs = np.zeros(3, dtype=x.dtype)
    rhs[0:2] = Q_ROWS.T @ (e * v) - fs
    rhs[2] = np.sum(v / rs)
    sol = np.linalg.solve(m, rhs)
    rate, vn = sol[0:2], sol[2]
    phase_rates = Q_ROWS @ rate
    currents = (v - vn - n * phase_rates) / rs
    speed = x[4] / INERTIA
    omega_e = POLE_PAIRS * speed
    lam = NR * phi_r
    i_r = fr / NR
    rr = p[9]
    lam_rate = -rr * i_r + omega_e * np.array([-lam[1], lam[0]])
    torque = POLE_PAIRS * (lam[1] * i_r[0] - lam[0] * i_r[1])
    dp = torque - p[10] * speed - p[11]
    dx = np.concatenate([rate, lam_rate / NR, [dp, speed]])
    y = np.concatenate([currents, [speed]])
    return dx, y


def split(z):
    p = P_NOMINAL.astype(z.dtype)
    p[AUGMENTED] = z[6:10]
    return z[0:6], p


def f_aug(t, z):
    x, p = split(z)
    dx, _ = evaluate(t, x, p)
    return np.concatenate([dx, np.zeros(4, dtype=z.dtype)])


def h_aug(t, z):
    x, p = split(z)
    return evaluate(t, x, p)[1]


def complex_step(fun, t, z, rows):
    h = 1e-30
    jac = np.zeros((rows, len(z)))
    for j in range(len(z)):
        zc = z.astype(complex)
        zc[j] += 1j * h
        jac[:, j] = fun(t, zc).imag / h
    return jac


def main():
    z = np.array([0.004, -0.002, 0.003, -0.001, 4.2, 0.3, 0.04, 2.0, 0.87, 0.008])
    dx, y = evaluate(0.0, z[0:6], split(z)[1])
    print("rhs at the benchmark state, t = 0:", np.array2string(f_aug(0.0, z), precision=12))
    print("outputs:", np.array2string(y, precision=12))
    dt = 1.0 / 76_800.0
    ekf = ExtendedKalmanFilter(dim_x=10, dim_z=4)
    ekf.x = z.copy()
    ekf.P = np.eye(10) * 1e-2
    ekf.Q = np.eye(10) * 1e-6
    ekf.R = np.eye(4) * 1e-2
    meas = np.array([1.0, -0.5, -0.5, 365.0])
    steps = 2000
    t = 0.0
    start = time.perf_counter()
    for _ in range(steps):
        a = complex_step(f_aug, t, ekf.x, 10)
        x, pm = ekf.x, ekf.P
        q = ekf.Q

        def riccati(pp):
            return a @ pp + pp @ a.T + q

        k1x, k1p = f_aug(t, x), riccati(pm)
        k2x, k2p = f_aug(t + dt / 2, x + dt / 2 * k1x), riccati(pm + dt / 2 * k1p)
        k3x, k3p = f_aug(t + dt / 2, x + dt / 2 * k2x), riccati(pm + dt / 2 * k2p)
        k4x, k4p = f_aug(t + dt, x + dt * k3x), riccati(pm + dt * k3p)
        ekf.x = x + dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        ekf.P = pm + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p)
        t += dt
        tt = t
        ekf.update(
            meas,
            HJacobian=lambda zz: complex_step(lambda s, w: h_aug(s, w), tt, zz, 4),
            Hx=lambda zz: h_aug(tt, zz),
        )
    wall = time.perf_counter() - start
    print(f"filterpy {filterpy.__version__}: {1e6 * wall / steps:.1f} us per predict + update step "
          f"(10 states, 4 measurements, {steps} steps)")


if __name__ == "__main__":
    main()
