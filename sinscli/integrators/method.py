"""What a registered integration method is: :class:`Method`, with everything about it,
including the second-order form (:class:`SecondOrderForm`) that the closed-form drift law
of :mod:`sinscli.drift.laws` reads.

Gyro data reach a method as windows v of shape (M, nodes, 3) in rad: increments, or rate
samples multiplied by the sample interval h. The layouts:

- ``increment`` methods consume ``span`` increments per update (T = span·h);
- ``rate`` methods use rate samples at ``nodes`` (units of h, relative to the update
  start) and advance ``span`` samples per update (T = span·h); a node at ``span`` is
  shared with the next update;
- ``analytic`` methods need the rate at fractional nodes, which only an analytic motion
  gives (used for study, e.g. RK4 with the exact rate at the half step).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

#: kinematic equations, and what each keeps as attitude
EQUATIONS = {"poisson": "direction cosine matrix, dC/dt = C[w×]",
             "bortz": "rotation vector per update (Bortz equation), chained as quaternions",
             "quaternion": "quaternion, dq/dt = ½ q⊗w"}
INPUTS = ("increment", "rate", "analytic")
OUTPUTS = ("dcm", "quat", "rotvec")
#: what a method's ``order`` counts: it differs between kinds of method
ORDER_KINDS = {"approximations": "successive approximations n kept by Picard's method",
               "rule order": "order of accuracy of the integration rule",
               "coning order": "power of μ in the coning drift under classical coning"}


@dataclass(frozen=True, kw_only=True)
class SecondOrderForm:
    """A method's transition as a polynomial in its data v_j (rad), to degree 4, the
    input of the closed-form drift laws (:mod:`sinscli.drift.laws`, second order in the
    amplitudes, and :mod:`sinscli.drift.laws_fourth`, fourth order). With V_j = [v_j×]:

        A = I + Σ_j α_j V_j + Σ_ij γ_ij V_i V_j + Σ cubic_ijk V_iV_jV_k + Σ quartic_ijkl V_iV_jV_kV_l

    for a DCM method (output ``dcm``); the same with the pure quaternions ½v_j for the
    letters, a = 1 + …, for a quaternion method (output ``quat``); for a rotation-vector
    method (output ``rotvec``) the rotation vector φ = Σ α_j v_j + ½ Σ γ_ij v_i × v_j +
    (the Lie element of degree 3 and 4: [φ×]'s words ``cubic`` and ``quartic``). Data
    beyond degree 4 do not enter the drift to fourth order in amplitude.

    tau : (p,) node times of the data in units of h from the update start (an increment
        sits at the middle of its interval, j + ½).
    alpha : (p,) first-order weights.
    gamma : (p, p) second-order weights.
    data : "rate" (v = h w at the nodes) or "increment".
    symmetric_defect : True for Poisson DCM methods, whose symmetric second-order part
        accumulates in the DCM; rotations and quaternions have none.
    cubic, quartic : (p, p, p), (p, p, p, p) word weights of degree 3 and 4; None (the
        default) for a transition with no such terms.
    higher : or a function giving (cubic, quartic), called the first time they are needed
        (the Picard words take ~2 ms a method to derive: not at every start-up).
    beyond : word weights of degree 5, 6, … ((p,)·r arrays) of a transition that is not a
        polynomial of degree ≤ 4 (the implicit trapezoidal rule): the drift laws past the
        fourth order in amplitude need them (a term of order 2r needs the words of degree
        < 2r + 1).
    """

    tau: np.ndarray
    alpha: np.ndarray
    gamma: np.ndarray
    data: str
    symmetric_defect: bool
    cubic: np.ndarray | None = None
    quartic: np.ndarray | None = None
    higher: Callable[[], tuple] | None = field(default=None, compare=False, repr=False)
    beyond: tuple = field(default=(), compare=False, repr=False)

    def __post_init__(self):
        for key in ("tau", "alpha", "gamma"):
            object.__setattr__(self, key, np.asarray(getattr(self, key), dtype=float))
        p = len(self.tau)
        if self.alpha.shape != (p,) or self.gamma.shape != (p, p):
            raise ValueError(f"second-order form: tau {self.tau.shape}, alpha "
                             f"{self.alpha.shape} and gamma {self.gamma.shape} do not match")
        if self.higher is None:
            self._set_higher(self.cubic, self.quartic)
        if self.data not in ("rate", "increment"):
            raise ValueError(f"second-order form: data {self.data!r} is not 'rate' or 'increment'")

    def _set_higher(self, cubic, quartic):
        p = len(self.tau)
        for key, r, w in (("cubic", 3, cubic), ("quartic", 4, quartic)):
            w = np.zeros((p,) * r) if w is None else np.asarray(w, dtype=float)
            if w.shape != (p,) * r:
                raise ValueError(f"second-order form: {key} {w.shape} does not match {p} data")
            object.__setattr__(self, key, w)

    def words(self, output: str) -> list[np.ndarray]:
        """The word weights of degree 1..4 (and those of :attr:`beyond`) of the transition
        (``output`` dcm or quat) or of [φ×] (rotvec): the second-order weights written as
        words."""
        if self.higher is not None and self.cubic is None:
            self._set_higher(*self.higher())
        second = 0.5 * (self.gamma - self.gamma.T) if output == "rotvec" else self.gamma
        return [self.alpha, second, self.cubic, self.quartic, *self.beyond]


@dataclass(frozen=True, kw_only=True)
class Method:
    """One integration method of the registry.

    name : registry key, e.g. ``poisson-picard-s3n4``.
    equation : a key of :data:`EQUATIONS`.
    input : a value of :data:`INPUTS`.
    span : gyro samples advanced per update; the update interval is T = span·h.
    nodes : rate nodes (units of h) or increment indices of one update's window.
    order : see ``order_means``.
    order_means : a key of :data:`ORDER_KINDS`, what ``order`` counts for this method
        (Picard's successive approximations, a rule's order of accuracy, or the power of
        μ in a coning algorithm's drift under classical coning).
    output : a value of :data:`OUTPUTS`: the kind of transition ``transition`` returns.
    description : one line for ``sinscli methods``.
    transition : f(v (M, nodes, 3) rad, h s) -> (M, 3, 3) DCM factors, (M, 4)
        quaternions or (M, 3) rotation vectors.
    law : the second-order form for the drift law, or None if none is written out.
    aliases : other names (looked up case-insensitively).
    family : a short group name used to colour and group results.
    run : optional fused (transition + chain) runner f(v, c0, left) -> (M + 1, 3, 3).
    """

    name: str
    equation: str
    input: str
    span: int
    nodes: tuple[float, ...]
    order: int | None
    order_means: str
    output: str
    description: str
    transition: Callable[[np.ndarray, float], np.ndarray] = field(compare=False, repr=False)
    law: SecondOrderForm | None = field(default=None, compare=False, repr=False)
    aliases: tuple[str, ...] = ()
    family: str = ""
    run: Callable | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if self.equation not in EQUATIONS:
            raise ValueError(f"method {self.name!r}: equation {self.equation!r} is not one of "
                             f"{sorted(EQUATIONS)}")
        if self.input not in INPUTS or self.output not in OUTPUTS:
            raise ValueError(f"method {self.name!r}: input {self.input!r} / output "
                             f"{self.output!r} not in {INPUTS} / {OUTPUTS}")
        if self.order_means not in ORDER_KINDS:
            raise ValueError(f"method {self.name!r}: order_means {self.order_means!r} is not "
                             f"one of {sorted(ORDER_KINDS)}")
        if self.span < 1 or not self.nodes:
            raise ValueError(f"method {self.name!r}: span {self.span} and nodes {self.nodes}")
