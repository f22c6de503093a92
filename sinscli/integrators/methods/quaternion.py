"""Methods for the quaternion equation dq/dt = ½ q ⊗ w (thesis eq. (10)); transitions
a_k with q_{k+1} = q_k ⊗ a_k."""

from __future__ import annotations

import numpy as np

from sinscli.integrators import polynomial as poly
from sinscli.integrators.method import Method
from sinscli.integrators.methods.poisson import PICARD_ORDER, RULE_ORDER, rk4_form
from sinscli.integrators.picard import fit_form, increment_nodes, picard_transition
from sinscli.integrators.registry import register


def _pure(v):
    return np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)


def _rk4_quat(v0, vm, v1):
    """Classical RK4 for dq/dx = ½ q ⊗ W(x) over x ∈ [0, 1] (W in rad per unit x)."""
    from sinscli.attitude import quat_multiply

    one = np.zeros(v0.shape[:-1] + (4,))
    one[..., 0] = 1.0
    k1 = 0.5 * _pure(v0)
    k2 = quat_multiply(one + 0.5 * k1, 0.5 * _pure(vm))
    k3 = quat_multiply(one + 0.5 * k2, 0.5 * _pure(vm))
    k4 = quat_multiply(one + k3, 0.5 * _pure(v1))
    return one + (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


# the same linear RK4 recursion as the DCM's, so the same second-order form, without a
# symmetric defect (a quaternion's norm error does not enter the attitude read from it)
register(Method(
    name="quat-rk4", equation="quaternion", input="rate", span=2, nodes=(0, 1, 2), order=4,
    order_means=RULE_ORDER, output="quat",
    description="Runge–Kutta 4 on dq/dt = ½ q⊗w over T = 2h, samples at t, t+h, t+2h.",
    transition=lambda v, h: _rk4_quat(2.0 * v[:, 0], 2.0 * v[:, 1], 2.0 * v[:, 2]),
    law=rk4_form(2.0, (0, 1, 2), False), family="quaternion"))
for s in range(1, 5):
    fit = poly.increment_fit(s)
    register(Method(
        name=f"quat-picard-s{s}n4", equation="quaternion", input="increment", span=s,
        nodes=tuple(range(s)), order=4, order_means=PICARD_ORDER, output="quat",
        description=f"Picard, quaternion equation: {s} increment(s)/update, degree-{s - 1} "
                    "rate polynomial, 4 approximations.",
        transition=picard_transition("quat_picard", fit, 4),
        law=fit_form(fit, 4, increment_nodes(s), "increment", False), family="quaternion"))
