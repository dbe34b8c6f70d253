#!/usr/bin/env python3
"""Checks plot_gustmc.layout_problems, the check every figure of examples/plot_gustmc.py passes
before it is saved: it must pass a clean figure and fail a figure whose title, axis label or tick
labels are clipped by the canvas and one whose legend sits on the data.

    plot_gustmc_layout_test.py   (exit 0: all cases behave; 1: a case did not)
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_gustmc as pg  # noqa: E402  (sets the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

failures = []


def expect(case, fig, want):
    """want: substrings that must each appear in some problem; [] for a clean figure."""
    problems = pg.layout_problems(fig)
    plt.close(fig)
    if not want and problems:
        failures.append(f"{case}: a clean figure was reported: {problems}")
    for w in want:
        if not any(w in p for p in problems):
            failures.append(f"{case}: no problem mentions {w!r}; got {problems}")
    print(f"{case}: {len(problems)} problem(s)" + "".join(f"\n    {p}" for p in problems))


x = np.linspace(0.0, 10.0, 200)

# Clean: constrained layout, short title, legend in an empty corner.
fig = pg._figure(5.0, 3.5)
ax = fig.subplots()
ax.plot(x, np.exp(-x), label="exp(-x)")
ax.set_title("a title that fits")
ax.set_xlabel("x [ft]")
ax.set_ylabel("y [ft/s]")
ax.legend(loc="upper right")
expect("clean figure", fig, [])

# Clean: the legend in its own axes beside the data (what the figures with long legends use).
fig = pg._figure(5.0, 4.0)
gs = fig.add_gridspec(2, 1, height_ratios=[1, 0.01])
ax = fig.add_subplot(gs[0])
h = ax.plot(x, np.sin(x), label="a long legend entry that would cover the sine if it were inside")
pg._legend_axes(fig, gs[1], h, [h[0].get_label()], 1)
expect("legend axes", fig, [])

# Clipped: a title wider than the canvas (the single-file spectra figure before wrapping), and a
# y label and tick labels pushed off the left edge (the loads ratio panel with a fixed margin).
fig = plt.figure(figsize=(4.0, 3.0))
ax = fig.add_subplot()
fig.subplots_adjust(left=0.02, right=0.98, top=0.85, bottom=0.15)
ax.plot(x, x ** 2)
ax.set_title("Spectra of the sampled sequences: psd_target of /analysis normalised to unit sigma")
ax.set_ylabel("MC / PSD method\n(sampled N0)")
ax.set_xlabel("level y [g]")
expect("clipped figure", fig, ["'Spectra of the sampled", "'MC / PSD method", "reaches outside the canvas"])

# Clipped at the bottom: the x label below the canvas (the PSD figure's last row before).
fig = plt.figure(figsize=(4.0, 3.0))
ax = fig.add_subplot()
fig.subplots_adjust(left=0.2, bottom=0.02)
ax.plot(x, x)
ax.set_xlabel("Ω [rad/ft]")
expect("clipped x label", fig, ["'Ω [rad/ft]'"])

# A legend over the data: a big legend in the middle of a curve that crosses the axes.
fig = pg._figure(5.0, 3.5)
ax = fig.subplots()
ax.plot(x, x, label="the diagonal, which the legend hides")
ax.plot(x[::10], 10 - x[::10], "o", label="markers")
ax.legend(loc="center", fontsize=12, borderpad=2)
expect("legend over data", fig, ["covers", "the diagonal", "'markers'"])

# A legend that hides error bars (errorbar's LineCollection) is reported too.
fig = pg._figure(5.0, 3.5)
ax = fig.subplots()
ax.errorbar(x[::20], 5 + 0 * x[::20], yerr=4, fmt="none", label="bars")
ax.set_ylim(0, 10)
ax.legend(["a legend entry that is long enough to cover some of the error bars"], loc="center")
expect("legend over error bars", fig, ["covers"])

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("layout check: clean figures pass; clipped text and legends over data are reported")
