"""numba's start-up BLAS probe is kept from importing scipy.linalg (0.22 s of every
process's first kernel call), and numba's own linear algebra still works afterwards."""

from __future__ import annotations

import os
import subprocess
import sys

SCRIPT = """
import sys
import numpy as np
from sinscli.stream.prepare import gyro_samples
v = gyro_samples(np.ones(4), np.zeros(4), np.zeros(4), np.arange(4.0), -1.0, np.zeros(3), True)
assert v.shape == (4, 3) and v[0, 0] == 1.0
print("after first kernel call:", "scipy.linalg" in sys.modules)
import numba

@numba.njit
def dot(a, b):
    return np.dot(a, b)

print("np.dot in a kernel:", dot(np.arange(3.0), np.arange(3.0)))
import scipy.linalg
print("scipy.linalg:", scipy.linalg.det(np.eye(2) * 2))
"""


def test_first_kernel_call_skips_scipy_linalg_and_blas_still_works():
    # the JIT path (the fallback when no ahead-of-time build serves: sinscli.compiled)
    env = {**os.environ, "SINSCLI_KERNELS": "jit"}
    res = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                         timeout=300, env=env)
    assert res.returncode == 0, res.stderr
    assert "after first kernel call: False" in res.stdout
    assert "np.dot in a kernel: 5.0" in res.stdout
    assert "scipy.linalg: 4.0" in res.stdout
