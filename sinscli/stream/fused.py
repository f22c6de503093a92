"""One compiled pass from a method's raw DCMs to the attitude table's output columns:
:func:`attitude_outputs` computes per update, only as asked, what ``attitude_columns`` /
``error_columns`` (:mod:`sinscli.integrators.attitude_table`) and ``truth_errors`` /
``reference_errors`` (:mod:`sinscli.pipeline.reference`) compute with numpy, to rounding.

Orthonormalisation is the orthogonal polar factor ``U Vᵀ`` of ``C = U S Vᵀ`` (what the SVD
of :func:`sinscli.attitude.orthonormalize` gives), without an SVD: while
``‖XᵀX − I‖_F ≤ 0.1`` Björck & Bowie's (1971) ``X ← X (3I − XᵀX)/2 = X − X E/2``: a
singular value ``1 + δ`` maps to ``1 − 3δ²/2 − δ³/2``, so after the step taken from
``‖E‖_F ≤ 1e-8`` the remaining ``δ ≤ 4e-17`` is below rounding and the loop stops (a
Poisson method's DCM, ``‖E‖ ~ 1e-12 … 1e-6``, takes one or two steps). Farther out,
Newton's polar iteration with Higham's (1986) Frobenius scaling ``X ← (ζX + X⁻ᵀ/ζ)/2``,
``ζ = (‖X⁻¹‖_F/‖X‖_F)^½``, which converges from any nonsingular ``X`` keeping the sign of
``det X``, until the first bound holds. Valid for ``det C > 1e-14 (‖C‖_F/√3)³``: the polar
factor to rounding (times its condition ``~ 1/(σ₂ + σ₃)``). A ``C`` singular to that bound,
with ``det C ≤ 0`` (a reflection, not an attitude) or non-finite gives **NaN** for all that
derives from the orthonormalised DCM (Shepperd's q, yaw, pitch, roll, errors); c00..c22 and
a method's own quaternion are still written.

Quaternions: Shepperd's (1978) largest-diagonal rows, canonical ``q0 ≥ 0``. An angle error
is atan2 of the angles' (sin, cos) pairs, ``atan2(y_a x_b − x_a y_b, x_a x_b + y_a y_b)`` (=
``wrap(a − b)`` to rounding), with an atan2 of its own (within 2 ulp of libm's, 2× faster).
"""

from __future__ import annotations

import numpy as np

from sinscli.integrators.attitude_table import ERR_ANGLE, ERRORS, REF_ERR_ANGLE, REF_ERRORS
from sinscli.stream.fused_kernel import _C, _ERR, _Q, _YAW, COLUMNS, _kernel

__all__ = ["COLUMNS", "attitude_outputs"]


def attitude_outputs(c, conv, want, quat=None, mount=None, truth_q=None, ref_q=None,
                     out=None) -> dict[str, np.ndarray]:
    """The attitude table's columns ``want`` of a method's DCM history, in one pass.

    Parameters
    ----------
    c : array_like, (K, 3, 3)
        The method's raw DCMs of the IMU, body → reference, as computed (a Poisson
        method's are slightly non-orthonormal); made C-contiguous float64 (copied if not).
    conv : str or Convention
        Convention of the Euler–Krylov angles (:func:`sinscli.attitude.get_convention`).
    want : sequence of str
        Names among :data:`COLUMNS`, each once, any order: q0..q3; yaw, pitch, roll;
        c00..c22 (raw elements of the body DCM ``c @ M``); err_yaw, err_pitch, err_roll,
        err_angle (against ``truth_q``); ref_err_* (against ``ref_q``).
    quat : array_like, (K, 4), optional
        The method's own quaternions of the IMU (scalar first): q is then these normalised,
        sign kept (``q ⊗ q_M`` with a mount); else Shepperd's of the orthonormalised body
        DCM, canonical ``q0 ≥ 0``.
    mount : array_like, (3, 3), optional
        Mounting M (a rotation), None the identity: body DCM ``c @ M``, true body DCM
        ``dcm(truth_q) @ M``.
    truth_q, ref_q : array_like, (K, 4), optional
        Truth of the IMU and reference attitude of the body, scalar first, normalised here;
        a NaN (or zero) row (no truth, no fix) gives NaN errors.
    out : ndarray, (len(want), K) float64, C-contiguous, optional
        Buffer to fill (a streaming caller reuses one); allocated when None.

    Returns
    -------
    dict of str to ndarray (K,)
        ``{name: out[row]}`` in ``want`` order, views of ``out``, each contiguous. Angles in
        rad (yaw, roll, angle errors in (−π, π], pitch in [−π/2, π/2], err_angle in [0, π]).

    Raises
    ------
    ValueError
        An unknown, repeated or unobtainable (no truth or reference) column, an unknown
        convention or an array of the wrong shape.

    Notes
    -----
    One loop over the updates computes only what ``want`` needs, no (K, …) temporary but
    ``out``; the kernel releases the GIL (chunks may run in threads, one ``out`` each).
    """
    from sinscli.attitude import get_convention, quat_from_dcm

    sigma = list(get_convention(conv).sequence)
    e = 1.0 if sigma[1] == (sigma[0] + 1) % 3 else -1.0
    if isinstance(want, str):
        raise ValueError(f"want must be a sequence of column names, got the string {want!r}")
    want = list(want)
    row_of = {}
    for row, name in enumerate(want):
        if name not in COLUMNS:
            raise ValueError(f"unknown output column {name!r}; known: {', '.join(COLUMNS)}")
        if name in row_of:
            raise ValueError(f"output column {name!r} is asked for twice")
        for need, given, names in (("truth_q", truth_q, (*ERRORS, ERR_ANGLE)),
                                   ("ref_q", ref_q, (*REF_ERRORS, REF_ERR_ANGLE))):
            if name in names and given is None:
                raise ValueError(f"output column {name!r} needs {need}")
        row_of[name] = row
    # the kernel's relabelled slots: q_a+1 ↔ q(1 + σa), c_ab ↔ c(σa)(σb) (see _kernel)
    names = (*COLUMNS[:_Q + 1], *(f"q{1 + s}" for s in sigma), *COLUMNS[_YAW:_C],
             *(f"c{sa}{sb}" for sa in sigma for sb in sigma), *COLUMNS[_ERR:])
    slot = np.array([row_of.get(name, -1) for name in names], dtype=np.int64)
    c = np.ascontiguousarray(c, dtype=np.float64)
    if c.ndim != 3 or c.shape[1:] != (3, 3):
        raise ValueError(f"c must have shape (K, 3, 3), got {c.shape}")
    k = c.shape[0]
    has_quat, has_t, has_r = quat is not None, truth_q is not None, ref_q is not None
    quat, tq, rq = (np.zeros((1, 4)) if a is None else np.ascontiguousarray(a, dtype=np.float64)
                    for a in (quat, truth_q, ref_q))
    for name, a, given in (("quat", quat, has_quat), ("truth_q", tq, has_t), ("ref_q", rq, has_r)):
        if given and a.shape != (k, 4):
            raise ValueError(f"{name} must have shape ({k}, 4), got {a.shape}")
    m = np.asarray(np.eye(3) if mount is None else mount, dtype=np.float64)
    if m.shape != (3, 3) or not np.all(np.isfinite(m)):
        raise ValueError(f"mount must be a finite (3, 3) array, got shape {m.shape}")
    qm = [float(v) for v in quat_from_dcm(m)]
    qm = (qm[0], *(e * qm[1 + s] for s in sigma))
    if out is None:
        out = np.empty((len(want), k))
    elif not (isinstance(out, np.ndarray) and out.dtype == np.float64 and out.shape ==
              (len(want), k) and out.flags.c_contiguous and out.flags.writeable):
        raise ValueError(f"out must be a writeable C-contiguous float64 array of shape "
                         f"({len(want)}, {k})")
    if k and want:
        perm = tuple(3 * sa + sb for sa in sigma for sb in sigma)
        _kernel(c.reshape(k, 9), perm, tuple(1 + s for s in sigma), e, quat, has_quat,
                tuple(float(v) for v in m[np.ix_(sigma, sigma)].ravel()), qm,
                mount is not None, tq, has_t, rq, has_r, slot, out)
    return {name: out[row] for row, name in enumerate(want)}
