"""Peer check of the induction-motor model: a free acceleration of gym-electric-motor's
default squirrel-cage induction motor, simulated with gym-electric-motor's own motor
equations (SquirrelCageInductionMotor.electrical_ode and .torque, its abc <-> alpha-beta
transforms t_23 / t_32) integrated by SciPy's DOP853 at rtol = atol = 1e-11.

Supply: balanced, positive sequence, 325.27 V peak per phase (230 V rms), 50 Hz, from
rest; mechanics: J = j_rotor, no friction, no load. Prints the phase-a current and the
mechanical speed at a few instants; crates/induction-motor/tests/gem_peer.rs pastes them
and checks the Rust model configured with the same machine (N_s = N_r = 1, R_m = 0).

Run: pip install gym-electric-motor; python3 benches/peers/motor_gem_startup.py
"""
import pin_blas  # noqa: F401  (one BLAS thread unless --default-threads; before NumPy)
import numpy as np
import scipy
from scipy.integrate import solve_ivp
import gym_electric_motor as gem
from gym_electric_motor.physical_systems.electric_motors import SquirrelCageInductionMotor

motor = SquirrelCageInductionMotor()
mp = motor.motor_parameter
J = mp["j_rotor"]
V, F = 230.0 * np.sqrt(2.0), 50.0


def supply(t):
    a = 2 * np.pi * F * t
    return np.array([V * np.sin(a), V * np.sin(a - 2 * np.pi / 3), V * np.sin(a + 2 * np.pi / 3)])


def rhs(t, y):
    state, omega = y[:5], y[5]
    u_ab = motor.t_23(supply(t))
    d = motor.electrical_ode(state, u_ab, omega)
    return np.concatenate([d, [motor.torque(state) / J]])


times = [0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5]
sol = solve_ivp(rhs, (0.0, 0.5), np.zeros(6), method="DOP853", rtol=1e-11, atol=1e-11,
                t_eval=times)
print("gym-electric-motor", getattr(gem, "__version__", "3.0.3"), "scipy", scipy.__version__,
      "status", sol.status)
print("motor parameters", mp)
for t, y in zip(sol.t, sol.y.T):
    i_abc = motor.t_32(y[:2])
    print(f"t = {t:5.3f} s: i_a = {i_abc[0]!r} A, omega = {y[5]!r} rad/s, torque = {motor.torque(y[:5])!r} N m")

# Timing: one simulated second of the same free acceleration with RK45 at rtol 1e-8,
# atol 1e-10 (benches/motor.rs times the Rust model on the same machine and tolerances).
import time
t0 = time.perf_counter()
run = solve_ivp(rhs, (0.0, 1.0), np.zeros(6), method="RK45", rtol=1e-8, atol=1e-10)
wall = time.perf_counter() - t0
print(f"timing: RK45 rtol 1e-8, 1 s simulated: {run.t.size - 1} steps, {run.nfev} rhs evaluations, {wall:.3f} s wall")
