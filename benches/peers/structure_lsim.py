"""Peer for rebearing::structure: the rig's housing chain (two masses, Rayleigh damping)
driven by a sampled force through scipy.signal.lsim, which interpolates the input
linearly between samples (first-order hold) and solves the linear system exactly, as
ChainStepper does. Prints the housing acceleration at a few samples for
crates/rebearing/tests/structure.rs.

The chain is built here from its definition (docs/BEARING_MODEL.md), not from the crate:
m1 = 1.5 kg, m2 = 10 kg, natural frequencies 480 and 2100 Hz (k1 the larger root), 3 %
damping in both modes.

    python3 benches/peers/structure_lsim.py
"""

import numpy as np
from scipy import signal

m1, m2 = 1.5, 10.0
w1, w2 = 2 * np.pi * 480.0, 2 * np.pi * 2100.0
s, p = w1 * w1 + w2 * w2, w1 * w1 * w2 * w2
a = 1 / m1 + 1 / m2
k1 = (s + np.sqrt(s * s - 4 * a * m1 * p)) / (2 * a)
k2 = m1 * m2 * p / k1
zeta = 0.03
beta = 2 * (zeta * w2 - zeta * w1) / (w2 * w2 - w1 * w1)
alpha = 2 * zeta * w1 - beta * w1 * w1
M = np.diag([m1, m2])
K = np.array([[k1, -k1], [-k1, k1 + k2]])
C = alpha * M + beta * K
Minv = np.linalg.inv(M)
A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
B = np.array([[0.0], [0.0], [1 / m1], [0.0]])
# Output: the housing's acceleration, row 3 of (A, B).
Cout = A[2:3, :]
Dout = B[2:3, :]
eig = np.linalg.eigvals(A)
print("natural frequencies (Hz):", sorted(set(np.round(np.abs(eig) / (2 * np.pi), 9))))
fs = 76800.0
n = 2000
t = np.arange(n) / fs
force = 50 * np.sin(2 * np.pi * 700 * t) + 20 * np.sin(2 * np.pi * 2300 * t)
_, y, _ = signal.lsim((A, B, Cout, Dout), force, t)
for i in [100, 500, 1000, 1999]:
    print(f"sample {i}: {y[i]:.15e}")
