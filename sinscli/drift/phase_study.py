"""How well the coning estimator (:mod:`sinscli.drift.coning_estimate`) finds the phase
shift ε, against the window length, the gyro noise and the oscillation frequency.

Exact truth: the thesis coning (:class:`sinscli.motion.ThesisConing`) at a known ε; the
gyro increments get white noise (angle random walk) and pulse quantisation
(:func:`sinscli.drift.compensation.gyro_noise`), each seed its own draw. Run::

    python -m sinscli.drift.phase_study -o runs/thesis/compensation/phase_study.csv

which writes the table (CSV) and prints it as Markdown.
"""

from __future__ import annotations

import numpy as np

#: the study grid (s, Hz, (deg/√h, arcsec))
WINDOWS_S = (0.1, 0.25, 0.5, 1.0, 2.0)
FREQUENCIES_HZ = (1.0, 5.0, 20.0, 60.0)
NOISE = ((0.0, 0.0), (0.003, 2.0), (0.03, 2.0), (0.3, 20.0))


def phase_study(windows_s=WINDOWS_S, frequencies_hz=FREQUENCIES_HZ, noise=NOISE,
                amplitude_deg: float = 1.0, epsilon_deg: float = 90.0, h: float = 0.005,
                seeds: int = 20, seed: int = 0):
    """One row per (window, frequency, noise): the estimator's ε error over ``seeds`` draws.

    Parameters
    ----------
    windows_s : window lengths (s); frequencies_hz : coning frequencies (Hz).
    noise : (angle random walk deg/√h, quantisation arcsec) pairs.
    amplitude_deg, epsilon_deg : θ_m = φ_m and the true ε (deg); h : sample interval (s).
    seeds : draws per cell.

    Returns
    -------
    pandas.DataFrame: window_s, periods, frequency_hz, arw_deg_rth, quantization_arcsec,
    eps_rms_err_deg (RMS of ε̂ − ε), eps_max_err_deg, eps_stated_sigma_deg (median of the
    estimator's σ_ε), detected (share of windows it calls coning), drift_rel_err (RMS of
    the relative error of θ̂φ̂ sin ε̂, the factor the drift prediction scales with).
    """
    import pandas as pd

    from sinscli.drift.coning_estimate import estimate_window
    from sinscli.drift.compensation import gyro_noise
    from sinscli.motion import ThesisConing, gyro_samples

    a, eps = np.radians(amplitude_deg), np.radians(epsilon_deg)
    rows = []
    for f in frequencies_hz:
        motion = ThesisConing(a, a, 2 * np.pi * f, eps)
        for w in windows_s:
            n = int(round(w / h))
            t = np.arange(1, n + 1) * h
            for arw, q in noise:
                errs, sig, det, rel = [], [], [], []
                for s in range(seeds):
                    rng = np.random.default_rng([seed, s, int(f * 1000), int(w * 1000)])
                    t0 = rng.uniform(0, 1.0 / f)            # a random start in the period
                    inc = gyro_samples(motion, h, n, "increment", t0=t0)
                    inc = gyro_noise(inc, h, "increment", arw, q, rng)
                    e = estimate_window(t, inc / h, "increment", h)
                    errs.append(float(np.angle(np.exp(1j * (e.epsilon - eps)))))
                    sig.append(e.epsilon_stderr)
                    det.append(e.coning)
                    true = a * a * np.sin(eps)
                    rel.append((e.theta_m * e.phi_m * np.sin(e.epsilon) - true) / true)
                errs = np.asarray(errs)
                rows.append({"window_s": w, "periods": w * f, "frequency_hz": f,
                             "arw_deg_rth": arw, "quantization_arcsec": q,
                             "eps_rms_err_deg": float(np.degrees(np.sqrt(np.mean(errs ** 2)))),
                             "eps_max_err_deg": float(np.degrees(np.max(np.abs(errs)))),
                             "eps_stated_sigma_deg": float(np.degrees(np.nanmedian(sig))),
                             "detected": float(np.mean(det)),
                             "drift_rel_err": float(np.sqrt(np.mean(np.square(rel))))})
    return pd.DataFrame(rows)


def main(argv=None) -> int:
    import argparse

    p = argparse.ArgumentParser(prog="python -m sinscli.drift.phase_study",
                                description="phase-shift estimation study of the coning "
                                            "compensation")
    p.add_argument("-o", "--output", help="CSV to write", default=None)
    p.add_argument("--seeds", type=int, default=20)
    args = p.parse_args(argv)
    df = phase_study(seeds=args.seeds)
    if args.output:
        from pathlib import Path

        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        df.to_csv(args.output, index=False)
    cols = list(df.columns)
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for row in df.itertuples(index=False):
        print("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row)
              + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
