"""filterpy's ExtendedKalmanFilter on the pendulum data of the ekf_pendulum_benchmark
example (run 0: t, true theta, true omega, measured theta), with the same model, noise,
initial estimate and discretisation as machdiag's `Propagation::Rk4 { substeps: 4 }`:
the state and the covariance integrated together by RK4, 4 substeps per 0.01 s, the
Jacobian A(x) = [[0, 1], [-9.81 cos x0, 0]] evaluated at every stage,
dP/dt = A P + P A^T + Q_c with Q_c = [[0, 0], [0, q]]; filterpy does the update
(Joseph form, as ours). Prints RMSE, mean NEES and NIS, and the time per predict+update
step.

OpenBLAS is pinned to one thread (as machdiag's filter runs on one); pass
--default-threads to leave the library's default (on 2x2 matrices, extra threads only
cost: see docs/PERFORMANCE.md).

Run: cargo run --release --example ekf_pendulum_benchmark -- --out target/figures
     python3 benches/peers/pendulum_filterpy.py target/figures/pendulum_run0.csv
(needs `pip install numpy filterpy`)
"""
import sys
import time

import pin_blas  # noqa: F401  (before NumPy)

import numpy as np
import filterpy
from filterpy.kalman import ExtendedKalmanFilter

args = sys.argv[1:]
data = np.loadtxt(args[0] if args else "target/figures/pendulum_run0.csv", delimiter=",", skiprows=1)
dt, q, sigma, substeps = 0.01, 0.01, 0.05, 4
Qc = np.array([[0.0, 0.0], [0.0, q]])


def joint(x, P):
    """d/dt of the state and the covariance."""
    A = np.array([[0.0, 1.0], [-9.81 * np.cos(x[0]), 0.0]])
    AP = A @ P
    return np.array([x[1], -9.81 * np.sin(x[0])]), AP + AP.T + Qc


def rk4(x, P, h, n):
    for _ in range(n):
        k1x, k1P = joint(x, P)
        k2x, k2P = joint(x + 0.5 * h * k1x, P + 0.5 * h * k1P)
        k3x, k3P = joint(x + 0.5 * h * k2x, P + 0.5 * h * k2P)
        k4x, k4P = joint(x + h * k3x, P + h * k3P)
        x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        P = P + h / 6 * (k1P + 2 * k2P + 2 * k3P + k4P)
    return x, P


ekf = ExtendedKalmanFilter(dim_x=2, dim_z=1)
ekf.x = np.array([1.0, 0.0])
ekf.P = np.eye(2) * 1e-6
ekf.R = np.array([[sigma * sigma]])
H = np.array([[1.0, 0.0]])
se = np.zeros(2)
nees = 0.0
nis = 0.0
start = time.perf_counter()
for t, th, om, y in data:
    ekf.x, ekf.P = rk4(ekf.x, ekf.P, dt / substeps, substeps)
    ekf.update(np.array([y]), HJacobian=lambda x: H, Hx=lambda x: np.array([x[0]]))
    e = np.array([th, om]) - ekf.x
    se += e * e
    nees += e @ np.linalg.solve(ekf.P, e)
    nis += float(ekf.y @ np.linalg.solve(ekf.S, ekf.y))
wall = time.perf_counter() - start
n = len(data)
threads = pin_blas.describe()
print(f"filterpy {filterpy.__version__}, numpy {np.__version__} ({threads}): RMSE theta {np.sqrt(se[0] / n):.5f}, "
      f"omega {np.sqrt(se[1] / n):.5f}, mean NEES {nees / n:.4f}, mean NIS {nis / n:.4f}, "
      f"{1e6 * wall / n:.1f} us per step")
