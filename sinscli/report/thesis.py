"""Everything the report quotes from O. M. Sapegin's thesis: its numbers, its claims, its
names of methods and factors. Items compare their measurements with these values and
say "reproduced" or "not reproduced" from the numbers (:mod:`sinscli.report.compare`);
no item writes a thesis number of its own.
"""

from __future__ import annotations

# --- the report as a whole ------------------------------------------------------------------

REPORT_TITLE = "sinscli report"
#: heading of each item's claim
CLAIM_HEADING = "Thesis claims"
REPORT_INTRO = ("Reproduction of O. M. Sapegin's thesis (strapdown attitude systems, Kyiv "
                "2021): each item shows the thesis's claim next to the value measured here.")

# --- the thesis's methods, as aliases of the integrator registry -------------------------------

#: Panov's two-step method: the thesis gives no formula; bortz-2sample stands in for it
PANOV = "panov-standin"
SAKS3 = "SAKS3h4"
SAKS4 = "SAKS4h4"
#: order N the thesis gives Panov's method, SAKS3h4 and SAKS4h4 (Fig. 5)
THESIS_ORDER = 4

# --- Fig. 4 -----------------------------------------------------------------------------------

#: yaw error of RK4 on the Poisson equation by t = 100 s, read off the blurred Fig. 4 (rad)
FIG4_YAW_ERROR_RAD = (1e-4, 1e-3)
FIG4_AT_S = 100.0

FIG4_CLAIM = ("θ_m = φ_m = 0.1 rad, ω = 1 rad/s, ε = 90°, RK4 on the Poisson equation with "
              "step 0.1 s over 100 s gives a significant coning drift of yaw; the (blurred) "
              "thesis figure shows the yaw error reaching ~1e-4…1e-3 rad by 100 s.")
FIG4B_CLAIM = ("Same motion and step as Fig. 4; here RK4 gets one gyro rate sample per step "
               "(no mid-step rate), a second reading of the thesis's setting, compared with "
               "the thesis's error level.")

# --- Figs. 5 and 6 ----------------------------------------------------------------------------

FIG5_CLAIM = ("Log–log, μ from 1e-3 to 1, θ_m = φ_m = 0.1 rad, ε = 90°: Panov's two-step "
              "method, SAKS3h4 and SAKS4h4 are all 4th order (δ = k μ^N, N = 4); SAKS4h4 "
              "loses accuracy fast once μ > 0.1; SAKS3h4 is close to Panov's method and "
              "even better.")

#: μ band (rad) where "SAKS3h4 is close to Panov's method and even better" is checked
FIG5_MID_MU = (0.01, 0.3)
#: μ (rad) above which SAKS4h4 "loses accuracy fast"
FIG5_SAKS4_MU = 0.1

#: drift ratio two-step / SAKS3h4 ("almost 35 % more accurate"), middle and high μ
THESIS_RATIO = 1.35
#: the μ bands of Fig. 6 (rad): small, middle, high
FIG6_BANDS = ((0.0, 0.01, "small μ ≤ 0.01"), (0.01, 0.3, "middle 0.01 < μ ≤ 0.3"),
              (0.3, float("inf"), "high μ > 0.3"))
#: bands the thesis's claim is about
FIG6_CLAIMED_BANDS = ("middle 0.01 < μ ≤ 0.3", "high μ > 0.3")
FIG6_CLAIM = (f"In the middle and high μ range SAKS3h4 is \"almost 35 % more accurate\" than "
              f"Panov's two-step method, i.e. drift ratio ≈ {THESIS_RATIO}.")

# --- phase study ------------------------------------------------------------------------------

#: where the thesis says |δ| peaks: methods of even order at 90°, odd order at 0° (deg)
PHASE_PEAK_DEG = {"even": (90.0,), "odd": (0.0, 180.0)}
PHASE_CLAIM = ("The maximum drift depends strongly on ε: methods of even order peak at "
               "ε = 90°, methods of odd order at ε = 0°.")

# --- Figs. 7 and 8 ----------------------------------------------------------------------------

#: coefficient g of model (13) for SAKS3h4
THESIS_G_SAKS3H4 = -5.1994e-3
#: "above about 15 Hz the algorithmic drift approaches the accuracy of precision laser gyros"
FIG7_CLAIM_HZ = 15.0
#: ASSUMED accuracy of a precision laser gyro (°/h); the thesis names no number
LASER_GYRO_DEG_H = 1e-3
#: "approaches" read as: within this factor of the laser-gyro accuracy
FIG7_APPROACH_FACTOR = 10.0
FIG7_CLAIM = (f"SAKS3h4, h = 0.005 s (200 Hz), θ_m = φ_m = 1°, ε = 90°, 0–60 Hz: above about "
              f"{FIG7_CLAIM_HZ:g} Hz the algorithmic drift approaches the accuracy of precision "
              f"laser gyros; model (11) no longer fits at high frequency; refined model (13) "
              f"follows the whole range and keeps the sign, with g = {THESIS_G_SAKS3H4:.4e} "
              f"for SAKS3h4.")

# --- all methods, and the closed-form laws -------------------------------------------------

ALL_FITS_CLAIM = ("Model (11)/(12): δ = k μ^N with N the method's order and k a constant, both "
                  "found by fitting simulated drifts over μ. The thesis's Panov method, SAKS3h4 "
                  "and SAKS4h4 are 4th order (N = 4).")
LAW_CLAIM = ("(Not a thesis claim: our closed-form drift laws.) The laws are of second plus "
             "fourth order in the amplitudes and exact in μ; they describe a method only where "
             "the sixth-order amplitude terms are small.")
LAW4_CLAIM = ("(Not a thesis claim: our closed-form drift laws.) The drift's fourth-order "
              "amplitude term, derived for every method from its own definition, carries the "
              "law from small amplitudes to the thesis's 0.1 rad: within 1 % of the "
              "simulation wherever no sixth-order term matters.")

# --- coning-drift compensation (Fig. 9) -------------------------------------------------------

#: "the coning drift reduced by more than an order of magnitude"
FIG9_REDUCTION = 10.0
FIG9_CLAIM = ("SAKS3h4, h = 0.005 s (200 Hz), θ_m = φ_m = 1°, 20 Hz, ε = 90°: estimating the "
              "coning's amplitudes, frequency and phase shift from the system's output and "
              "subtracting the drift of model (13) at every step from the angle about which "
              "the base does not turn reduces the coning drift by more than an order of "
              f"magnitude (> {FIG9_REDUCTION:g}×).")
REDUCTION_CLAIM = ("(Not a thesis figure: the thesis shows one case.) The compensation's "
                   "reduction factor over frequency, amplitude and phase shift, with exact "
                   f"gyros and with RL-28-class gyro errors; the thesis's bar is {FIG9_REDUCTION:g}×.")

# --- chapter 5 (docs/thesis.md §5) -------------------------------------------------------------

#: attitude drift over 100 s on the fixed base, arcsec
CH5_FIXED_BASE_ARCSEC = 13.3
#: the stand's measured rate in the constant-rotation run, °/s, held for 1 s about z
CH5_ROTATION_RATE_DEG_S = 89.967
#: that run: the angle the stand turned and the angle the system showed, °
CH5_ROTATION_DEG = (CH5_ROTATION_RATE_DEG_S * 1.0, 89.966)
#: yaw and roll oscillation amplitudes of the coning run (1°, 2 Hz, ε = 90°), °
CH5_CONING_AMPLITUDES_DEG = (1.0480, 1.0382)
#: the algorithmic drift model (13) predicts for that coning run, rad, which the thesis
#: calls "far below the alignment and gyro errors"
CH5_CONING_DRIFT_RAD = 4.2618e-9

# --- Tables 1 and 2 (calibration) --------------------------------------------------------------

#: the thesis's columns: study factor name -> thesis's name
FACTORS = {"bias_instability": "bias instability",
           "scale_factor_instability": "scale-factor instability",
           "noise": "random noise"}
TOTAL = "total (geometric sum of the three)"
PRINTED_TOTAL = "total as printed in the thesis"
ALL_TOGETHER = "all factors simulated together"
#: the study's case with every factor at once
ALL_CASE = "all"

#: RMS of the method error per factor (in FACTORS order) and printed totals
THESIS_TABLES = {
    "accel": {
        "units": "m/s^2",
        "methods": {"test rotations": (1.4104e-5, 1.3488e-5, 9.7663e-4),
                    "spatial": (1.8804e-5, 2.8420e-5, 12.8182e-4)},
        "totals": {"test rotations": 9.7643e-4, "spatial": 12.8210e-4},
        "reference": "test rotations",
        "factor_note": ("bias instability '50 ppm' (likely 50 µg), scale-factor instability "
                        "146 ppm, noise exponent unreadable."),
    },
    "gyro": {
        "units": "deg/s",
        "methods": {"single-axis": (1.6098e-4, 4.4332e-6, 3.0121e-4),
                    "spatial": (1.0628e-4, 1.4812e-5, 1.9322e-4)},
        "totals": {"single-axis": 3.4155e-4, "spatial": 2.2102e-4},
        "reference": "single-axis",
        "factor_note": "bias instability 0.005 °/h, scale-factor instability 3 ppm, noise "
                       "unreadable.",
    },
}
#: the thesis's percentage for accelerometers, reproduced by |difference| / larger total
THESIS_ACCEL_PERCENT = 23.8

TABLE1_CLAIM = ("AKS-05 accelerometers: the spatial method's total error is 23.8 % larger "
                "than that of the test rotations (totals 12.8210e-4 vs 9.7643e-4 m/s²).")
TABLE2_CLAIM = ("RL-28 ring laser gyros: the spatial method's total error is 35.8 % smaller "
                "than that of the single-axis rotary-stand method (totals 2.2102e-4 vs "
                "3.4155e-4 °/s).")
