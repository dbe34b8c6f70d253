#!/usr/bin/env python3
"""A loads study in a page: von Karman gusts at 5,000 ft (MIL-F-8785C, moderate turbulence),
generated into NumPy, counted for exceedances against Rice, and run through the example airplane
(a rigid 747 in plunge and pitch) for the PSD method of CS-25.341(b) beside Monte Carlo.

    python3 loads_study.py [--realizations 64] [--out DIR]

It checks its own answer and exits non-zero when it is wrong: the histories of Plan.generate are
the rows of the file gustmc.run writes, the up-crossings counted here in NumPy are the engine's
count, and at levels 0 ... 3 sigma they lie within the engine's 95 % interval (between-record
variance of the counts, Sidak-widened over the four levels) of gustmc's prediction for a K-term
sum of sinusoids (rate_sos; a K-term SoS is not Gaussian, so Rice is drawn beside it).
"""
import argparse
import math
import os
import sys

import numpy as np

import gustmc


def up_crossings(x, y):
    """Up-crossings of level y per record: x[n] < y <= x[n + 1] (rows are records)."""
    return np.count_nonzero((x[:, :-1] < y) & (x[:, 1:] >= y), axis=1)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--realizations", type=int, default=64)
    ap.add_argument("--out", default=".", help="folder for loads_study.h5 and the figure")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)

    # The plan, built once: the same keys and defaults as `gustmc run` (docs/options.md).
    job = dict(model="von-karman", altitude_ft=5000, airspeed_fps=500, probability=1e-3,
               method="sos-reinsch", dx_ft=4, length_ft=1e5, components="uw", seed=7,
               realizations=a.realizations)
    plan = gustmc.Plan(**job)
    h = plan.generate()                      # {"u", "w"}: float32 [realization, sample], ft/s
    w = h["w"]
    sigma = plan.target_sigma("w")
    V = plan.parameters["airspeed_fps"]
    print("gust w: %d x %d samples, sigma-hat %.3f ft/s against the spec's %.3f ft/s" %
          (w.shape[0], w.shape[1], float(w.std()), sigma))

    # The whole job through the engine: histories, the example 747's loads and /analysis.
    path = os.path.join(a.out, "loads_study.h5")
    r = gustmc.run(output=path, force=True, **job)
    ch = r["analysis"]["channels"]["w"]
    import h5py
    with h5py.File(path, "r") as f:
        same = np.array_equal(f["w"][...].view(np.uint32), w.view(np.uint32))
    print("Plan.generate equals the file's rows bit for bit: %s" % same)

    # Exceedance: up-crossings per ft counted here, against the engine's predictions.
    levels = ch["level"]
    records, intervals = w.shape[0], w.shape[1] - 1
    ok = same
    z = 2.9913  # Sidak: 1 - (1 - 0.01)^(1/4) two-sided over 4 levels, against the 95 % band (1.96)
    print("  y/sigma   N(y) counted [1/h]   SoS prediction [1/h]   Rice [1/h]")
    for i, y in enumerate(levels):
        counts = up_crossings(w, y)
        rate_per_ft = counts.sum() / (records * intervals * plan.dx_ft)
        k = y / sigma
        ok &= math.isclose(rate_per_ft, ch["rate_up_per_ft"][i], rel_tol=1e-12, abs_tol=1e-300)
        if k <= 3.0 + 1e-9:
            half = (ch["rate_ci_hi_per_ft"][i] - ch["rate_ci_lo_per_ft"][i]) / 2 * z / 1.96
            ok &= abs(rate_per_ft - ch["rate_sos_per_ft"][i]) <= half
        print("  %7.1f   %18.4g   %20.4g   %10.4g" % (k, rate_per_ft * V * 3600,
              ch["rate_sos_per_hour"][i], ch["rate_rice_per_hour"][i]))

    # The loads table: A-bar, N0 and the design load by the PSD method and by Monte Carlo.
    for load in r["analysis"]["loads"]:
        print("  %s: A-bar PSD %.4g, MC %.4g [%.4g, %.4g] %s per ft/s; N0 PSD %.3g, MC %.3g /s" %
              (load["output"], load["psd_a_bar"], load["mc_a_bar"], load["mc_a_bar_lo"],
               load["mc_a_bar_hi"], load["unit"], load["psd_n0_per_s"], load["mc_n0_per_s"]))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no figure")
    else:
        fig, ax = plt.subplots(figsize=(6, 4))
        x = levels / sigma
        lo = ch["rate_ci_lo_per_hour"]
        hi = ch["rate_ci_hi_per_hour"]
        mc = ch["rate_up_per_hour"]
        ax.errorbar(x, mc, yerr=[mc - lo, hi - mc], fmt="o", label="Monte Carlo (95 % CI)")
        ax.semilogy(x, ch["rate_rice_per_hour"], "-", label="Rice")
        ax.semilogy(x, ch["rate_sos_per_hour"], "--", label="gustmc's SoS prediction")
        ax.set_xlabel("level y / sigma_w")
        ax.set_ylabel("up-crossings N(y) [1/h]")
        ax.set_title("w at 5,000 ft, moderate turbulence, {} records of {:,.0f} ft".format(
            records, plan.samples * plan.dx_ft))
        ax.legend()
        fig.tight_layout()
        png = os.path.join(a.out, "loads_study_exceedance.png")
        fig.savefig(png, dpi=100)
        print("figure: %s" % png)
    print("loads_study: %s" % ("OK" if ok else "WRONG"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
