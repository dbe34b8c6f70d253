#!/usr/bin/env python3
"""Figures of a gustmc study, drawn from the /analysis group of gustmc-ensemble HDF5 files.

    plot_gustmc.py FILE [FILE2 ...] --out DIR [--beal-csv OUTPUT_OF_beal_tradeoff]
                   [--figures LIST] [--exceedance-rate ft|hour] [--exceedance-levels sigma|physical]
                   [--check-layout]

Each FILE is written by `gustmc run` and analysed by `gustmc analyze FILE --in-place` (or by `gustmc run`
in-situ), or is a `gustmc discrete-gust` file; the layouts read here are those of
docs/file-format.md (gustmc-ensemble with /analysis, gustmc-discrete-gust). One PNG per figure goes
into DIR (--figures picks some: spectra, histories, sample-hold, beal, psd, exceedance, loads,
discrete-gust; default all):

  fig1_6_spectra.png        von Karman (Beal Fig. 1) and Dryden (Fig. 6) Phi_u, Phi_w: psd_target
                            (the spectrum of the sampled sequence: aliased for the filter methods,
                            zero above the band edge for SoS) of a von Karman and a Dryden file
  fig5_histories.png        the first realization's u and w against x [ft] (Fig. 5)
  fig7_sample_hold.png      spectrum of sample-and-hold white noise, Beal Eqs. 25-26 (Fig. 7):
                            analytic (no file stores the noise), beside a Dryden file's Phi
  fig2_4_beal_tradeoff.png  CPU time ratio and mean |error| / sigma against the tolerance delta
                            (Figs. 2-4), parsed from the output of bench/beal_tradeoff
  psd_<file>.png            Welch PSD estimate vs psd_target, with the 99 % chi-square band around
                            psd_expected (the expectation of the Welch estimate); SoS files (a
                            line spectrum) get no band
  exceedance.png            up-crossing rates N(y), Monte Carlo (95 % CI from the between-record
                            variance of the counts) vs Rice, the sampled-Gaussian rate and, for SoS,
                            gustmc's SoS prediction rate_sos_per_ft; SoS files show their bound A K.
                            Per ft of path or, --exceedance-rate hour, per hour of flight (x V x
                            3600 s/h); levels in sigma or, --exceedance-levels physical, in ft/s
  loads_exceedance.png      every /analysis/loads/<output> of every file (a column per file, a row
                            per output): crossings per hour vs Rice with the PSD-method sigma and
                            N0 (CS-25.341(b)) and with the N0 a record sampled at dt shows (what the
                            Monte-Carlo count estimates), the design level and the limit load
  discrete_gust_<file>.png  CS-25.341(a) tuning: each output's peak response against the gust
                            gradient H (both gust signs), the critical H, and the critical gust's
                            history beside the gust velocity

It also prints the numbers it draws (bins inside the band, Monte Carlo / prediction ratios at 0,
2, 3, 4 sigma, the PSD method vs Monte Carlo for every loads output).

A figure whose data are not in the given files is skipped with a note on stdout. Every figure is
checked before it is saved (layout_problems): each drawn text (titles, axis and tick labels,
legend texts, annotations) must lie inside the canvas and no legend may hide more than 1 % of a
plotted line, marker set or error bar; problems are reported on stderr. Exit status: 0 on
success, 2 for a bad argument or a file that is not an analysed gustmc file, 3 with
--check-layout when a figure has a layout problem.

Needs python3, numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib,
installed by .ci/setup.sh). Draws with the Agg backend (no display).
"""
import argparse
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import h5py  # noqa: E402

GUST_COMPONENTS = ("u", "v", "w", "p", "q", "r")
DPI = 100


class UsageError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# Reading


def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == () and v.dtype.kind in "SO":
        return _text(v[()])
    return v


def attr(obj, name, default=None):
    if name not in obj.attrs:
        return default
    v = _text(obj.attrs[name])
    if isinstance(v, np.ndarray) and v.size == 1:
        v = v.reshape(-1)[0]
    if isinstance(v, np.generic):
        v = v.item()
    return v


class Channel:
    """One /analysis/<component> or /analysis/loads/<output> group, read into memory (small)."""

    def __init__(self, name, group):
        self.name = name
        self.attrs = {k: attr(group, k) for k in group.attrs}
        self.data = {k: np.asarray(group[k][()]) for k in group if isinstance(group[k], h5py.Dataset)}

    def a(self, name, default=float("nan")):
        v = self.attrs.get(name, default)
        return default if v is None else v

    def d(self, name):
        return self.data.get(name)

    @property
    def unit(self):
        return self.attrs.get("unit", "") or ""

    @property
    def sigma(self):
        """What the levels are scaled by: the generator's sigma (SoS: the retained power)."""
        s = self.a("sigma_generated")
        return s if s and np.isfinite(s) and s > 0 else self.a("sigma_hat")


def file_format(path):
    """The root attribute `format` of an HDF5 file (UsageError when it is not HDF5)."""
    try:
        with h5py.File(path, "r") as f:
            return attr(f, "format")
    except OSError as e:
        raise UsageError(f"{path}: cannot be opened as an HDF5 file ({e})")


class DiscreteGustFile:
    """A gustmc-discrete-gust file: the sweep per direction and output, the critical gusts."""

    def __init__(self, path):
        self.path = path
        self.stem = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(path, "r") as f:
            if attr(f, "format_version") != 1:
                raise UsageError(f"{path}: format_version {attr(f, 'format_version')} is not 1, "
                                 f"which this script reads")
            self.root = {k: attr(f, k) for k in f.attrs}
            self.sweep, self.critical = {}, {}
            for d in f["sweep"]:
                g = f["sweep"][d]
                self.sweep[d] = {"gradient_ft": g["gradient_ft"][:], "outputs": {}}
                for o in g:
                    if isinstance(g[o], h5py.Group):
                        self.sweep[d]["outputs"][o] = {k: g[o][k][:] for k in ("peak_pos", "peak_neg")}
                        self.sweep[d]["outputs"][o]["unit"] = attr(g[o], "unit", "")
            for d in f["critical"]:
                for o in f["critical"][d]:
                    c = f["critical"][d][o]
                    self.critical[(d, o)] = {"attrs": {k: attr(c, k) for k in c.attrs},
                                             "t_s": c["t_s"][:], "gust_fps": c["gust_fps"][:],
                                             "y": c[o][:]}


class GustFile:
    def __init__(self, path):
        self.path = path
        self.stem = os.path.splitext(os.path.basename(path))[0]
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise UsageError(f"{path}: cannot be opened as an HDF5 file ({e})")
        with f:
            fmt = attr(f, "format")
            if fmt != "gustmc-ensemble":
                raise UsageError(
                    f"{path}: not a gustmc file (root attribute format = {fmt!r}, expected "
                    f"'gustmc-ensemble')")
            if "analysis" not in f or attr(f["analysis"], "format") != "gustmc-analysis":
                raise UsageError(
                    f"{path}: has no /analysis group; run `gustmc analyze {path} --in-place` first")
            an = f["analysis"]
            if attr(an, "format_version") != 1:
                raise UsageError(f"{path}: /analysis format_version {attr(an, 'format_version')} "
                                 f"is not 1, which this script reads")
            self.root = {k: attr(f, k) for k in f.attrs}
            self.analysis = {k: attr(an, k) for k in an.attrs}
            self.generator = {k: attr(f["generator"], k) for k in f["generator"].attrs} \
                if "generator" in f else {}
            self.channels = {}
            for c in GUST_COMPONENTS:
                if c in an and isinstance(an[c], h5py.Group):
                    self.channels[c] = Channel(c, an[c])
            self.loads = {}
            self.loads_attrs = {}
            if "loads" in an:
                g = an["loads"]
                self.loads_attrs = {k: attr(g, k) for k in g.attrs}
                for k in g:
                    if isinstance(g[k], h5py.Group):
                        self.loads[k] = Channel(k, g[k])
            # The first realization of each stored history, one row only (the datasets are
            # chunked along realizations; output.store = statistics may keep none).
            self.history_rows, self.history_units = {}, {}
            for c in GUST_COMPONENTS:
                ds = f.get(c)
                if isinstance(ds, h5py.Dataset) and ds.ndim == 2 and ds.shape[0] > 0:
                    self.history_rows[c] = np.asarray(ds[0, :], dtype=np.float64)
                    self.history_units[c] = attr(ds, "units", "ft/s")

    # Run description ------------------------------------------------------------------------
    @property
    def model(self):
        return str(self.root.get("turbulence.model", "?"))

    @property
    def is_dryden(self):
        return self.model.startswith("dryden")

    @property
    def method(self):
        return str(self.analysis.get("method") or self.root.get("generator.method", "?"))

    @property
    def is_sos(self):
        return any(ch.attrs.get("sos_terms") for ch in self.channels.values())

    @property
    def dx_ft(self):
        return float(self.analysis.get("dx_ft") or self.root.get("dx_ft"))

    @property
    def airspeed_fps(self):
        return float(self.analysis.get("airspeed_fps") or self.root.get("turbulence.airspeed_fps"))

    @property
    def label(self):
        name = "Dryden" if self.is_dryden else "von Kármán"
        terms = {ch.attrs.get("sos_terms") for ch in self.channels.values()} - {None}
        k = f" K = {terms.pop()}" if len(terms) == 1 else ""
        return f"{name}, {self.method}{k}"

    def describe(self):
        r = self.analysis
        return (f"{self.label}: {r.get('realizations')} realizations × {r.get('samples')} samples, "
                f"Dx = {self.dx_ft:g} ft, V = {self.airspeed_fps:g} ft/s")


# ----------------------------------------------------------------------------------------------
# Small statistics without scipy


def normal_quantile(p):
    """Acklam's rational approximation refined by one Newton step (|error| < 1e-12)."""
    a = [-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
         1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00]
    b = [-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
         6.680131188771972e+01, -1.328068155288572e+01]
    c = [-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
         -2.549671348874240e+00, 4.374664141464968e+00, 2.938163982698783e+00]
    d = [7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
         3.754408661907416e+00]
    lo = 0.02425
    if p < lo:
        q = math.sqrt(-2 * math.log(p))
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / \
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1)
    elif p > 1 - lo:
        q = math.sqrt(-2 * math.log(1 - p))
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / \
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1)
    else:
        q = p - 0.5
        r = q * q
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q / \
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1)
    e = 0.5 * math.erfc(-x / math.sqrt(2)) - p
    return x - e * math.sqrt(2 * math.pi) * math.exp(x * x / 2)


def chi2_ratio_band(dof, level=0.99):
    """[lo, hi] of chi2_dof / dof at `level` by Wilson-Hilferty: chi2_p(k) ~ k (1 - 2/(9k) +
    z_p sqrt(2/(9k)))^3: the lower 0.5 % point is 3 % low at k = 10 and within 0.2 % for k >= 50,
    the upper within 0.3 % for k >= 10 (the Welch dof here are about 2 x segments x realizations,
    hundreds and more; scipy is not a dependency)."""
    dof = np.asarray(dof, dtype=np.float64)
    z = normal_quantile(0.5 + level / 2)
    h = 2.0 / (9.0 * dof)
    lo = (1 - h - z * np.sqrt(h)) ** 3
    hi = (1 - h + z * np.sqrt(h)) ** 3
    return np.maximum(lo, 0.0), hi


# ----------------------------------------------------------------------------------------------
# Figures


# ----------------------------------------------------------------------------------------------
# Layout: every text inside the canvas, no legend over the data


def _drawn_texts(fig):
    """Draws `fig` and returns (renderer, the Text artists actually drawn: titles, axis labels,
    tick labels of the ticks inside the view, legend texts, annotations)."""
    from matplotlib.text import Text
    drawn = []
    original = Text.draw

    def recording(self, renderer):
        if self.get_visible() and self.get_text().strip():
            drawn.append(self)
        return original(self, renderer)

    Text.draw = recording
    try:
        fig.canvas.draw()
    finally:
        Text.draw = original
    return fig.canvas.get_renderer(), drawn


def _data_samples(ax, renderer):
    """(artist, display points) of the data drawn in `ax`: the vertices of markers, lines densified
    to about 2 px, error bars; clipped to the axes (what lies outside it is not drawn). Fills and
    grid lines are left out (a legend may sit on a shaded band)."""
    from matplotlib.collections import LineCollection
    box = ax.bbox
    out = []

    def inside_axes(p):
        return p[(p[:, 0] >= box.x0 - 0.5) & (p[:, 0] <= box.x1 + 0.5) &
                 (p[:, 1] >= box.y0 - 0.5) & (p[:, 1] <= box.y1 + 0.5)]

    def densify(p):
        if len(p) < 2:
            return p
        seg = np.diff(p, axis=0)
        n = np.maximum(1, np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / 2.0)).astype(int)
        n = np.minimum(n, 2000)
        pts = [p[:1]]
        for a, d, k in zip(p[:-1], seg, n):
            pts.append(a + d * (np.arange(1, k + 1)[:, None] / k))
        return np.concatenate(pts)

    for ln in ax.lines:
        if not ln.get_visible() or ln.get_label() == "_nolegend_grid":
            continue
        xy = np.column_stack([np.asarray(ln.get_xdata(orig=False), dtype=float),
                              np.asarray(ln.get_ydata(orig=False), dtype=float)])
        if xy.size == 0:
            continue
        p = ln.get_transform().transform(xy)
        p = p[np.all(np.isfinite(p), axis=1)]
        styled_line = ln.get_linestyle() not in ("None", "none", "", " ") and ln.get_linewidth() > 0
        if styled_line:
            p = densify(p)
        p = inside_axes(p)
        if len(p):
            out.append((ln, p))
    for col in ax.collections:
        if not col.get_visible() or not isinstance(col, LineCollection):
            continue
        segs = [col.get_transform().transform(np.asarray(s_, dtype=float)) for s_ in col.get_segments()
                if len(s_)]
        if segs:
            p = inside_axes(np.concatenate([densify(s_) for s_ in segs]))
            p = p[np.all(np.isfinite(p), axis=1)]
            if len(p):
                out.append((col, p))
    return out


LEGEND_COVER_LIMIT = 0.01  # the largest share of one artist's drawn samples a legend may hide


def layout_problems(fig):
    """What keeps `fig` from print: a text (title, axis or tick label, legend text, annotation)
    not wholly inside the canvas, or a legend that hides more than LEGEND_COVER_LIMIT of the
    samples of any plotted line, marker set or error bar of any axes of the figure. Returns a
    list of sentences, empty when the figure is clean."""
    from matplotlib.legend import Legend
    renderer, texts = _drawn_texts(fig)
    canvas = fig.bbox
    tol = 0.5  # px
    problems = []
    for t in texts:
        b = t.get_window_extent(renderer)
        if b.x0 < canvas.x0 - tol or b.y0 < canvas.y0 - tol or b.x1 > canvas.x1 + tol or \
                b.y1 > canvas.y1 + tol:
            problems.append(f"text {t.get_text()[:60]!r} reaches outside the canvas "
                            f"(x {b.x0:.0f}..{b.x1:.0f} of 0..{canvas.x1:.0f} px, "
                            f"y {b.y0:.0f}..{b.y1:.0f} of 0..{canvas.y1:.0f} px)")
    legends = [a for a in fig.findobj(Legend) if a.get_visible()]
    samples = [s_ for ax in fig.axes for s_ in _data_samples(ax, renderer)]
    for leg in legends:
        b = leg.get_window_extent(renderer)
        for artist, p in samples:
            hit = (p[:, 0] > b.x0) & (p[:, 0] < b.x1) & (p[:, 1] > b.y0) & (p[:, 1] < b.y1)
            n = int(hit.sum())
            if n >= 2 and n > LEGEND_COVER_LIMIT * len(p):
                what = artist.get_label() if not str(artist.get_label()).startswith("_") else \
                    type(artist).__name__
                first = leg.get_texts()[0].get_text()[:40] if leg.get_texts() else ""
                problems.append(f"legend ({first!r} ...) covers {100 * n / len(p):.0f} % of "
                                f"{what[:50]!r}")
    return problems


LAYOUT_FAILURES = []  # the figures of this run with a layout problem


def _wrap(text, width_in, fontsize):
    """`text` wrapped at spaces to lines at most width_in inches wide at fontsize pt (measured
    with the Agg renderer, in the default font); its own line breaks are kept."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties
    renderer = RendererAgg(10, 10, 72)  # 72 dpi: widths in points
    font = FontProperties(size=fontsize)
    limit = width_in * 72.0

    def width(s_):
        return renderer.get_text_width_height_descent(s_, font, ismath=False)[0]

    out = []
    for para in text.split("\n"):
        line = ""
        for word in para.split(" "):
            trial = word if not line else line + " " + word
            if line and width(trial) > limit:
                out.append(line)
                line = word
            else:
                line = trial
        out.append(line)
    return "\n".join(out)


def _figure(width_in, height_in):
    """A figure laid out by matplotlib's constrained layout (labels, titles and legends outside
    the axes get their room)."""
    fig = plt.figure(figsize=(width_in, height_in), layout="constrained")
    fig.get_layout_engine().set(w_pad=0.06, h_pad=0.06, wspace=0.03, hspace=0.03)
    return fig


def _legend_axes(fig, slot, handles, labels, ncol, fontsize=7.5):
    """A legend in its own axes (no frame, no data) at `slot` of a gridspec: beside the data,
    never over it; constrained layout gives it the height it needs."""
    lax = fig.add_subplot(slot)
    lax.set_axis_off()
    lax.legend(handles, labels, loc="upper center", ncol=ncol, fontsize=fontsize, frameon=False,
               borderaxespad=0.0, handlelength=2.6, columnspacing=1.6)
    return lax


def _save(fig, out_dir, name):
    problems = layout_problems(fig)
    for p_ in problems:
        print(f"layout {name}: {p_}", file=sys.stderr)
    if problems:
        LAYOUT_FAILURES.append(name)
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI, facecolor="white")
    plt.close(fig)
    try:  # a 256-colour palette keeps the PNGs small enough to commit (~3x smaller, same look)
        from PIL import Image
        with Image.open(path) as im:
            q = im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
        q.save(path, optimize=True)
    except (ImportError, AttributeError):
        pass  # Pillow missing or too old: keep matplotlib's RGBA PNG
    print(f"wrote {path}" + (f" (layout: {len(problems)} problem(s), see stderr)" if problems else ""))
    return path


def _skip(name, why):
    print(f"skipped {name}: {why}")


def _positive(x, y):
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    k = (x > 0) & np.isfinite(y) & (y > 0)
    return x[k], y[k]


def fig_spectra(files, out_dir):
    name = "fig1_6_spectra.png"
    vk = next((f for f in files if not f.is_dryden and ("u" in f.channels or "w" in f.channels)), None)
    dr = next((f for f in files if f.is_dryden and ("u" in f.channels or "w" in f.channels)), None)
    panels = [(f, t) for f, t in ((vk, "Beal Fig. 1: von Kármán spectra"),
                                  (dr, "Beal Fig. 6: Dryden spectra")) if f is not None]
    if not panels:
        return _skip(name, "no file with /analysis/u or /analysis/w")
    width = 6.4 * len(panels)
    fig = _figure(width, 5.6)
    gs = fig.add_gridspec(2, len(panels), height_ratios=[1, 0.01])
    for j, (f, title) in enumerate(panels):
        ax = fig.add_subplot(gs[0, j])
        handles = []
        for c, style in (("u", "-"), ("w", "--")):
            ch = f.channels.get(c)
            if ch is None or ch.d("psd_target") is None:
                continue
            s2 = ch.a("sigma_spec") ** 2
            om, ph = _positive(ch.d("omega_rad_per_ft"), ch.d("psd_target") / s2)
            L = f.root.get(f"L_{c}_ft")
            # psd_target is the spectrum of the sampled sequence: aliased towards pi/Dx for the
            # filter methods, zero above the band edge for SoS. The inertial-range slope is fitted
            # over the decade ending at a quarter of the band (aliasing there is ~2 % for Dryden).
            band = ch.a("band_rad_per_ft")
            top = 0.25 * (band if np.isfinite(band) and band > 0 else om.max())
            hi = (om >= 0.1 * top) & (om <= top)
            slope = np.polyfit(np.log(om[hi]), np.log(ph[hi]), 1)[0] if hi.sum() > 2 else float("nan")
            handles += ax.loglog(om, ph, style, lw=1.8,
                                 label=f"Φ_{c}/σ_{c}²: σ_{c} = {ch.a('sigma_spec'):.3g} ft/s"
                                       + (f", L_{c} = {L:g} ft" if L else "")
                                       + f"; slope {slope:.2f} over {0.1 * top:.2g}–{top:.2g} rad/ft")
            if np.isfinite(band) and band < 0.98 * np.nanmax(ch.d("omega_rad_per_ft")) and c == "u":
                ax.axvline(band, color="k", lw=0.7, ls=":")
                ax.text(band, 0.97, "SoS band edge\n(Φ = 0 above) ", transform=ax.get_xaxis_transform(),
                        fontsize=7.5, ha="right", va="top")
        h = f.root.get("turbulence.altitude_ft")
        ax.set_title(_wrap(f"{title}\n{f.root.get('turbulence.spec', '')}, h = {h:g} ft "
                           f"(from {os.path.basename(f.path)})", width / len(panels), 9.5), fontsize=9.5)
        ax.set_xlabel("Ω [rad/ft]")
        ax.set_ylabel("Φ(Ω) / σ²  [ft/rad]\n(one-sided, ∫Φ dΩ = σ²)")
        ax.grid(True, which="both", alpha=0.3)
        _legend_axes(fig, gs[1, j], handles, [_wrap(h_.get_label(), width / len(panels) - 0.8, 8)
                                              for h_ in handles], 1, 8)
    if len(panels) == 1:
        missing = "Dryden (Fig. 6)" if dr is None else "von Kármán (Fig. 1)"
        print(f"note {name}: no {missing} file given: drew one panel")
    fig.suptitle(_wrap("Spectra of the sampled sequences: psd_target of /analysis normalised to unit σ as "
                       "in the paper (Ω from 2π/(analysis.welch_segment Dx) to π/Dx); "
                       "filter methods: the aliased spectrum (it rises above the continuous Φ near "
                       "π/Dx); SoS: the retained band, zero above its edge", width - 0.3, 9.5),
                 fontsize=9.5)
    return _save(fig, out_dir, name)


def fig_histories(files, out_dir, length_ft):
    name = "fig5_histories.png"
    have = [f for f in files if any(c in f.history_rows for c in ("u", "w"))]
    if not have:
        return _skip(name, "no file stores /u or /w histories (output.store = statistics with "
                           "output.keep_histories = 0?)")
    comps = [c for c in ("u", "w") if any(c in f.history_rows for f in have)]
    width = 6.4 * len(have)
    fig = _figure(width, 2.5 * len(comps) + 1.2)
    axes = fig.subplots(len(comps), len(have), squeeze=False, sharex="col")
    for j, f in enumerate(have):
        for i, c in enumerate(comps):
            ax = axes[i][j]
            y = f.history_rows.get(c)
            if y is None:
                ax.set_axis_off()
                continue
            n = min(len(y), int(length_ft / f.dx_ft) + 1) if length_ft > 0 else len(y)
            x = np.arange(n) * f.dx_ft
            ax.plot(x, y[:n], lw=0.7)
            sig = f.channels[c].a("sigma_spec") if c in f.channels else float("nan")
            if np.isfinite(sig):
                for s in (sig, -sig):
                    ax.axhline(s, color="k", lw=0.6, ls=":")
            ax.set_ylabel(f"{c}_g [{f.history_units.get(c, 'ft/s')}]")
            ax.grid(True, alpha=0.3)
            if i == 0:
                ax.set_title(_wrap(f"{f.label}\nrealization {f.root.get('first_realization', 0)}, "
                                   f"seed {f.root.get('seed')}; dotted: ±σ (spec)", 6.0, 9.5),
                             fontsize=9.5)
        axes[-1][j].set_xlabel("x [ft]")
    fig.suptitle("Beal Fig. 5: sample u_g and w_g histories", fontsize=10.5)
    return _save(fig, out_dir, name)


def fig_sample_hold(files, out_dir):
    """Beal Eq. 25: a Gaussian sequence held constant over each Dx has R(xi) = s^2 (1 - xi/Dx)
    for xi < Dx (Eqs. 22-23), hence Phi(Omega) = (2 s^2 / (pi Omega^2 Dx)) (1 - cos(Omega Dx));
    Eq. 26 is its small-angle value s^2 Dx / pi. No gustmc generator stores its noise sequence, so
    the curve is analytic; the right panel sets it beside a Dryden file's Phi to show why Eq. 26 is
    enough where the turbulence has its power."""
    name = "fig7_sample_hold.png"

    def phi(om, dx):
        a = np.asarray(om, dtype=np.float64) * dx
        small = a < 1e-4
        safe = np.where(small, 1.0, a)
        return dx / math.pi * np.where(small, 1.0 - a * a / 12, 2 * (1 - np.cos(safe)) / (safe * safe))

    dr = next((f for f in files if f.is_dryden and ("u" in f.channels or "w" in f.channels)), None)
    fig = _figure(12.4, 5.0)
    a1, a2 = fig.subplots(1, 2)
    om = np.linspace(0.0, 2.5, 1001)
    dxs = [10.0] + sorted({f.dx_ft for f in files} - {10.0})
    for dx in dxs:
        lab = f"Eq. 25, Dx = {dx:g} ft" + (" (paper)" if dx == 10.0 else " (these files)")
        a1.plot(om, phi(om, dx), lw=1.8 if dx == 10 else 1.2, ls="-" if dx == 10 else "--", label=lab)
    a1.axhline(10.0 / math.pi, color="k", lw=0.8, ls=":", label="Eq. 26: σ_wn² Dx/π (Dx = 10 ft)")
    a1.set_xlim(0, 2.5)
    a1.set_ylim(bottom=0)
    a1.set_xlabel("Ω [rad/ft]")
    a1.set_ylabel("Φ(Ω)  [(unit)² per rad/ft],  σ_wn = 1")
    a1.set_title("Beal Fig. 7: spectral density of the sample-hold random input\n"
                 "analytic (Eq. 25): no gustmc file stores a noise sequence", fontsize=9.5)
    a1.grid(True, alpha=0.3)
    a1.legend(fontsize=8.5)

    oml = np.logspace(-5, math.log10(2.5), 800)
    ratio = phi(oml, 10.0) / (10.0 / math.pi)
    a2.loglog(oml, np.where(ratio > 1e-7, ratio, np.nan), lw=1.8, label="Eq. 25 / Eq. 26, Dx = 10 ft")
    r05 = float(phi(np.array([0.05]), 10.0)[0] / (10.0 / math.pi))
    a2.plot([0.05], [r05], "o", color="C0")
    a2.annotate(f"Ω = 0.05 rad/ft: Eq. 25 is {100 * (1 - r05):.1f} %\nbelow Eq. 26 (paper: about 2 %)",
                (0.05, r05), (1.2e-5, 0.01), fontsize=8, arrowprops=dict(arrowstyle="->", lw=0.6))
    if dr is not None:
        paper = {"u": 1.3e-4, "w": 3.9e-4}  # Beal p. 135, L = 1750 ft
        for c, ls, col in (("u", "--", "C1"), ("w", "-.", "C2")):
            ch = dr.channels.get(c)
            if ch is None:
                continue
            o_all, p_all = ch.d("omega_rad_per_ft"), ch.d("psd_target")
            o, p = _positive(o_all, p_all)
            p0 = p_all[0] if o_all[0] == 0 and np.isfinite(p_all[0]) else p[0]
            L = dr.root.get(f"L_{c}_ft")
            a2.loglog(o, p / p0, ls, color=col, lw=1.2,
                      label=f"Dryden Φ_{c}(Ω)/Φ_{c}(0), L_{c} = {L:g} ft ({os.path.basename(dr.path)})")
            r = float(np.interp(0.05, o, p)) / p0
            a2.plot([0.05], [r], "s", color=col, ms=5,
                    label=f"Φ_{c}(0.05)/Φ_{c}(0) = {r:.2g} (paper, L = 1750 ft: {paper[c]:.2g})")
        a2.set_title("Eq. 26 holds where the turbulence has its power\n"
                     "(Dryden curves: psd_target of the file)", fontsize=9.5)
    else:
        print(f"note {name}: no Dryden file given: right panel shows the noise spectrum only")
        a2.set_title("ratio of Eq. 25 to its small-angle form Eq. 26", fontsize=9.5)
    a2.set_xlabel("Ω [rad/ft]")
    a2.set_ylabel("relative spectral density")
    a2.set_ylim(1e-7, 3)
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(fontsize=7.5, loc="lower left")
    return _save(fig, out_dir, name)


def parse_beal(path):
    """Rows of the output of bench/beal_tradeoff (Markdown tables after '## component u|w: ...'),
    or of a CSV with columns component,method,delta,time_ratio,err_mean,err_min,err_max (errors in
    percent). Returns {component: [dict(method, delta, time, err, err_min, err_max)]}."""
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.read().splitlines()
    except OSError as e:
        raise UsageError(f"--beal-csv {path}: {e}")
    rows = {}
    comp = None

    def num(s):
        s = s.strip().rstrip("%").strip()
        return float("nan") if s in ("-", "") else float(s)

    markdown = any(l.lstrip().startswith("|") for l in lines)
    for line in lines:
        if markdown:
            m = re.match(r"##\s*component\s+(\w+)", line)
            if m:
                comp = m.group(1)
                continue
            if not line.startswith("|") or comp is None or "---" in line or "method" in line:
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 6:
                continue
            mm = re.match(r"\[\s*([^,]+),\s*([^\]]+)\]", cells[5])
            lo, hi = (num(mm.group(1)), num(mm.group(2))) if mm else (float("nan"),) * 2
            rows.setdefault(comp, []).append(dict(method=cells[0], delta=num(cells[1]),
                                                  time=num(cells[2]), err=num(cells[4]),
                                                  err_min=lo, err_max=hi))
        else:
            if not line.strip() or line.startswith("#") or line.lower().startswith("component"):
                continue
            cells = [c.strip() for c in line.split(",")]
            if len(cells) < 7:
                continue
            rows.setdefault(cells[0], []).append(dict(
                method=cells[1], delta=num(cells[2]), time=num(cells[3]), err=num(cells[4]),
                err_min=num(cells[5]), err_max=num(cells[6])))
    if not rows:
        raise UsageError(f"--beal-csv {path}: no table rows found (expected the output of "
                         f"bench/beal_tradeoff)")
    return rows


def fig_beal(beal_path, out_dir):
    name = "fig2_4_beal_tradeoff.png"
    if not beal_path:
        return _skip(name, "no --beal-csv given (save the output of "
                           "`taskset -c 0 build/<dir>/bench/beal_tradeoff 15 5` and pass it)")
    rows = parse_beal(beal_path)
    fig = _figure(15.5, 5.8)
    gs = fig.add_gridspec(2, 3, height_ratios=[1, 0.01])
    axes = [fig.add_subplot(gs[0, j]) for j in range(3)]
    # The values Beal states in his text (p. 134): break-even at 0.03 rad, savings 39 % at 0.1,
    # 50 % at 0.2, 57 % beyond 0.3 rad; errors 0.032 % at 0.1 and 0.266 % at 0.2 rad.
    paper_t = ([0.03, 0.1, 0.2, 0.3], [1.0, 0.61, 0.50, 0.43])
    paper_e = ([0.1, 0.2], [0.032, 0.266])
    ax = axes[0]
    for k, (c, rs) in enumerate(sorted(rows.items())):
        b = [r for r in rs if r["method"].startswith("beal-small-angle") and "scalar" in r["method"]]
        if b:
            ax.plot([r["delta"] for r in b], [r["time"] for r in b], "o-", color=f"C{k}",
                    label=f"{c}: beal-small-angle, scalar fp64 (gustmc)")
        if k == 0:  # gustmc's other kernels, same normalisation (w's rows are within a few %)
            for r in rs:
                if r["method"].split()[0] in ("rotation", "reinsch", "exact-simd"):
                    ax.axhline(r["time"], color="0.45", lw=0.7, ls="--")
                    ax.text(0.01, r["time"], f"{c}: {r['method']}: {r['time']:.3g}", fontsize=6.5,
                            va="bottom", ha="left", color="0.3", transform=ax.get_yaxis_transform())
    ax.plot(*paper_t, "ks", mfc="none", ms=7, label="Beal 1993, values stated in the text")
    ax.axhline(1.0, color="k", lw=0.6)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("allowable deviation before update δ [rad]")
    ax.set_ylabel("CPU time / exact (scalar, std::sin per term)")
    ax.set_title("Beal Fig. 2: CPU time comparison", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    _legend_axes(fig, gs[1, 0], *ax.get_legend_handles_labels(), 1)
    for j, ax, c, fig_no in ((1, axes[1], "u", 3), (2, axes[2], "w", 4)):
        rs = rows.get(c, [])
        b = [r for r in rs if r["method"].startswith("beal-small-angle") and "scalar" in r["method"]]
        if not b:
            ax.text(0.5, 0.5, f"no rows for {c}", ha="center", transform=ax.transAxes)
            continue
        d = np.array([r["delta"] for r in b])
        e = np.array([r["err"] for r in b])
        lo = np.array([r["err_min"] for r in b])
        hi = np.array([r["err_max"] for r in b])
        ax.fill_between(d, lo, hi, alpha=0.25, label="min … max over seeds")
        ax.plot(d, e, "o-", label=f"{c}: mean over seeds (gustmc)")
        ax.plot(*paper_e, "ks", mfc="none", ms=7, label="Beal 1993, text (u and w)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("allowable deviation before update δ [rad]")
        ax.set_ylabel("mean |y − y_exact| / σ  [%]")
        ax.set_title(f"Beal Fig. {fig_no}: errors in {c} using the approximate method", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        _legend_axes(fig, gs[1, j], *ax.get_legend_handles_labels(), 1)
    fig.suptitle(f"Beal trade-off (K = 99, Dx = 10 ft, 5001 samples), from {os.path.basename(beal_path)}",
                 fontsize=10)
    return _save(fig, out_dir, name)


def fig_psd(f, out_dir):
    """Welch estimate against the spectrum of the sampled sequence, spectrum above and ratio below.

    psd_target is the spectrum of the SAMPLED sequence (aliased for the filter methods, zero above
    the band edge for SoS); psd_expected is the expectation of the Welch estimate itself
    (psd_target seen through the Hann window), so the 99 % chi-square band of psd_dof is drawn
    around psd_expected, as gustmc tests it (psd_bins_inside_99). An SoS record is a line spectrum
    (the same K lines in every segment): psd_expected and psd_bins_inside_99 are NaN and no band
    is drawn; its ratio panel divides by psd_target."""
    name = f"psd_{f.stem}.png"
    chans = [(c, f.channels[c]) for c in GUST_COMPONENTS
             if c in f.channels and f.channels[c].d("psd_hat") is not None]
    chans += [(f"{k} (load)", ch) for k, ch in f.loads.items() if ch.d("psd_hat") is not None]
    if not chans:
        return _skip(name, f"{f.path} has no psd_hat")
    ncol = min(4, len(chans))
    nrow = (len(chans) + ncol - 1) // ncol
    width = max(4.4 * ncol, 13.0)
    free = nrow * ncol - len(chans)  # empty cells of the last row take the legend
    fig = _figure(width, 4.4 * nrow + (1.0 if free else 2.0))
    outer = fig.add_gridspec(nrow + (0 if free else 1), ncol,
                             height_ratios=[1] * nrow + ([] if free else [0.01]))
    summary = []
    any_band = False
    for i, (label, ch) in enumerate(chans):
        inner = outer[i // ncol, i % ncol].subgridspec(2, 1, height_ratios=[2.2, 1])
        ax = fig.add_subplot(inner[0])
        axr = fig.add_subplot(inner[1], sharex=ax)
        om = ch.d("omega_rad_per_ft")
        # bins 1 ... N/2 - 1, as gustmc tests them (the DC and Nyquist bins have half the dof)
        k = np.zeros(om.shape, dtype=bool)
        k[1:-1] = True
        k &= om > 0
        exp_all = ch.d("psd_expected")
        if exp_all is None:  # a file from before psd_expected: no band centre to draw
            exp_all = np.full(om.shape, np.nan)
        om, hat, tgt, dof, ex = (om[k], ch.d("psd_hat")[k], ch.d("psd_target")[k],
                                 ch.d("psd_dof")[k], exp_all[k])
        lo, hi = chi2_ratio_band(dof, 0.99)
        okt = np.isfinite(tgt) & (tgt > 0)
        oke = np.isfinite(ex) & (ex > 0)
        banded = bool(np.any(oke))
        any_band |= banded
        inside = ch.a("psd_bins_inside_99")
        if banded:
            ax.fill_between(om[oke], (ex * lo)[oke], (ex * hi)[oke], color="C1", alpha=0.35, lw=0)
        ax.loglog(om[okt], tgt[okt], color="C1", lw=1.1, label="Φ of the sampled sequence (psd_target)")
        if banded:
            ax.loglog(om[oke], ex[oke], color="C3", lw=0.8, ls="--",
                      label="E[Welch] = Φ through the Hann window (psd_expected)")
        ax.loglog(om, np.where(hat > 0, hat, np.nan), ".", ms=2, color="C0", label="Welch estimate (psd_hat)")
        if np.any(okt):  # a line spectrum's empty bins would stretch the axis over 20 decades
            ax.set_ylim(bottom=max(np.nanmin(np.where(hat > 0, hat, np.nan)), 1e-3 * tgt[okt].min()))
        unit = ch.unit or "unit"
        ax.set_ylabel(f"Φ [({unit})²/(rad/ft)]", fontsize=8.5)
        if np.isfinite(inside):
            title = f"{label}: {100 * inside:.1f} % of bins in the 99 % band"
            summary.append(f"{label} {100 * inside:.1f} %")
        else:
            title = f"{label}: line spectrum, no χ² band" if f.is_sos else f"{label}: no χ² band"
            summary.append(f"{label} no band")
        ax.set_title(_wrap(title, width / ncol - 0.6, 9), fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelbottom=False, labelsize=8)
        if banded:
            ratio = np.where(oke, hat / np.where(oke, ex, 1.0), np.nan)
            axr.fill_between(om[oke], lo[oke], hi[oke], color="C1", alpha=0.35, lw=0)
            axr.axhline(1.0, color="C3", lw=0.8, ls="--")
            # where the window matters: the sampled spectrum relative to the band centre
            axr.semilogx(om[oke & okt], (tgt / np.where(oke, ex, 1.0))[oke & okt], color="C1", lw=0.9)
            axr.semilogx(om, ratio, ".", ms=2, color="C0")
            r_ok = ratio[np.isfinite(ratio)]
            spread = max(np.nanmax(hi[oke]) - 1, 1 - np.nanmin(lo[oke]),
                         np.percentile(np.abs(r_ok - 1), 99.5) if r_ok.size else 0)
            half = min(0.5, max(0.05, 1.3 * spread))
            axr.set_ylim(1 - half, 1 + half)
            axr.set_ylabel("estimate /\npsd_expected", fontsize=8)
        else:
            ratio = np.where(okt, hat / np.where(okt, tgt, 1.0), np.nan)
            axr.axhline(1.0, color="C1", lw=0.8)
            axr.semilogx(om, ratio, ".", ms=2, color="C0")
            axr.set_ylim(*((0.0, 2.0) if f.is_sos else (0.5, 1.5)))
            axr.set_ylabel("estimate /\npsd_target", fontsize=8)
        band = ch.a("band_rad_per_ft")
        if np.isfinite(band) and band < 0.98 * om.max():  # an SoS band edge below Nyquist
            for a_ in (ax, axr):
                a_.axvline(band, color="k", lw=0.7, ls=":")
            ax.text(band, 0.97, "SoS band edge ", transform=ax.get_xaxis_transform(), fontsize=7,
                    va="top", ha="right")
        axr.set_xlabel("Ω [rad/ft]", fontsize=8.5)
        axr.tick_params(labelsize=8)
        axr.grid(True, alpha=0.3)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    entries = [(Line2D([], [], color="C1", lw=1.1), "Φ of the sampled sequence (psd_target)"),
               (Line2D([], [], color="C0", marker=".", ls="none", ms=5), "Welch estimate (psd_hat)")]
    if any_band:
        entries += [(Line2D([], [], color="C3", lw=0.8, ls="--"),
                     "E[Welch] = Φ through the Hann window (psd_expected)"),
                    (Patch(color="C1", alpha=0.35, lw=0), "99 % χ² band (psd_dof) around psd_expected"),
                    (Line2D([], [], color="C1", lw=0.9), "ratio panels: psd_target / psd_expected")]
    if any(t.endswith("no band") for t in summary):
        entries.append((Line2D([], [], color="none"),
                        "no band: a line spectrum (SoS, psd_bins_inside_99 = NaN) or no autocovariance "
                        "in /analysis; the ratio is then to psd_target"))
    if free:
        _legend_axes(fig, outer[nrow - 1, ncol - free:], [e[0] for e in entries],
                     [_wrap(e[1], width * free / ncol - 1.0, 8) for e in entries], 1, 8)
    else:
        _legend_axes(fig, outer[nrow, :], [e[0] for e in entries], [e[1] for e in entries],
                     min(3, len(entries)), 8)
    note = ""
    if f.is_sos:
        K = next(int(ch.a("sos_terms")) for ch in f.channels.values() if ch.attrs.get("sos_terms"))
        mode = str(f.root.get("generator.frequency_mode", "fixed"))
        note = (f"\nSoS with K = {K} {mode} frequencies is a line spectrum (the same K lines in every "
                f"segment): no χ² band applies; the estimate follows Φ only where several lines share "
                f"a bin")
    head = (f"Ensemble-averaged Welch PSD vs the spectrum of the sampled sequence "
            f"({f.root.get('turbulence.spec', '')}), {f.describe()}")
    fig.suptitle(_wrap(head + note, width - 0.3, 9.5), fontsize=9.5)
    print(f"{name}: " + ("no χ² band (SoS line spectrum); " if f.is_sos else
                         "bins inside the 99 % χ² band of psd_expected: ") + ", ".join(summary))
    return _save(fig, out_dir, name)


def _rate_points(ax, ch, color, per, x_scale):
    """Monte-Carlo up-crossing rates of `ch` against level/x_scale with their 95 % interval
    (rate_ci_lo/hi_per_ft: from the between-record variance of the counts, up_count_se, with
    Garwood's Poisson interval as the floor for rare crossings); levels without a crossing show
    their upper bound only."""
    lev = ch.d("level")
    x = lev / x_scale
    up = ch.d("rate_up_per_ft") * per
    lo = ch.d("rate_ci_lo_per_ft") * per
    hi = ch.d("rate_ci_hi_per_ft") * per
    pos = up > 0
    ax.errorbar(x[pos], up[pos], yerr=[up[pos] - lo[pos], hi[pos] - up[pos]], fmt="o", ms=4,
                color=color, capsize=2, lw=0.9)
    if np.any(~pos):
        ax.plot(x[~pos], hi[~pos], "v", color=color, ms=5, mfc="none")
    if ch.d("rate_down_per_ft") is not None:
        dn = ch.d("rate_down_per_ft") * per
        ax.plot(x[dn > 0], dn[dn > 0], "x", ms=4, color=color, alpha=0.55)
    return x


def _ratio_points(ax, x, num, lo, hi, den, color, dx):
    """num/den with the interval [lo, hi]/den where both are positive; returns the ratios."""
    ok = (den > 0) & (num > 0) & np.isfinite(den)
    r = num[ok] / den[ok]
    ax.errorbar(x[ok] + dx, r, yerr=[r - lo[ok] / den[ok], hi[ok] / den[ok] - r], fmt="o", ms=3.5,
                color=color, capsize=2, lw=0.9)
    out = np.full(num.shape, np.nan)
    out[ok] = r
    return out


EXCEEDANCE_TABLE_SIGMAS = (0.0, 2.0, 3.0, 4.0)


def fig_exceedance(files, out_dir, components, per_hour=False, physical=False):
    """Per component: N(y) from the Monte-Carlo counts against Rice, the sampled-Gaussian rate
    (Owen's T with rho1) and, for a K-term SoS, gustmc's own SoS prediction rate_sos_per_ft
    (density of K random-phase sines and E|y'| from the characteristic function); below, Monte
    Carlo / sampled Gaussian (the SoS tail deficit, with the SoS prediction's own ratio
    1 + sos_rate_error), and Monte Carlo / the file's own prediction (SoS: rate_sos_per_ft;
    filter methods: the sampled Gaussian), which is 1 where gustmc predicts its generator.
    per_hour: rates per hour of flight (per ft x V x 3600 s/h) instead of per ft of path;
    physical: levels in the component's unit (y_sigma x sigma) instead of multiples of sigma."""
    from matplotlib.lines import Line2D
    name = "exceedance.png"
    comps = [c for c in components if any(c in f.channels and f.channels[c].d("level") is not None
                                           for f in files)]
    if not comps:
        return _skip(name, f"no level-crossing data (level, rate_up_per_ft) for {','.join(components)}")
    ncol = min(2, len(comps))
    nrow = (len(comps) + ncol - 1) // ncol
    cell_w = 7.6
    fig = _figure(cell_w * ncol, 10.2 * nrow + 1.2)
    outer = fig.add_gridspec(nrow + 1, ncol, height_ratios=[1] * nrow + [0.01])
    any_sos = False
    table = []
    for i, c in enumerate(comps):
        inner = outer[i // ncol, i % ncol].subgridspec(4, 1, height_ratios=[3, 1.15, 1.15, 0.01])
        ax = fig.add_subplot(inner[0])
        axr = fig.add_subplot(inner[1], sharex=ax)
        axo = fig.add_subplot(inner[2], sharex=ax)
        ymin, ymax, file_entries, xmin, xmax = [], [], [], 0.0, 0.0
        nf = sum(1 for f in files if c in f.channels)
        units = set()
        for k, f in enumerate(files):
            ch = f.channels.get(c)
            if ch is None or ch.d("level") is None:
                continue
            color = f"C{k}"
            s = ch.sigma
            per = 3600.0 * f.airspeed_fps if per_hour else 1.0
            xu = s if physical else 1.0  # drawn x per unit of y / sigma
            units.add(ch.unit or "ft/s")
            x = _rate_points(ax, ch, color, per, s / xu)  # y / sigma, times xu
            x = x / xu
            xs = np.linspace(0, x.max(), 200)
            ax.plot(xs * xu, per * ch.a("n0_rice_per_ft") * np.exp(-0.5 * xs ** 2), "-", color=color, lw=1.1)
            up, lo, hi = ch.d("rate_up_per_ft"), ch.d("rate_ci_lo_per_ft"), ch.d("rate_ci_hi_per_ft")
            disc = ch.d("rate_discrete_per_ft")
            sos = ch.d("rate_sos_per_ft")
            if disc is not None:
                ax.plot(x * xu, per * disc, "--", color=color, lw=0.9)
            if sos is not None:
                ax.plot(x * xu, per * np.where(sos > 0, sos, np.nan), ":", color=color, lw=1.7)
            ymin.append(per * np.nanmin(np.where(hi > 0, hi, np.nan)))
            ymax.append(per * np.nanmax(hi))
            xmax = max(xmax, x.max() * xu)
            xmin = min(xmin, -0.15 * xu)
            shift = 0.05 * (k - (nf - 1) / 2) * xu
            r_gauss = r_own = np.full(x.shape, np.nan)
            if disc is not None:
                r_gauss = _ratio_points(axr, x * xu, up, lo, hi, disc, color, shift)
                if ch.d("sos_rate_error") is not None:  # the SoS prediction / the Gaussian one
                    axr.plot(x * xu, 1 + ch.d("sos_rate_error"), ":", color=color, lw=1.7)
                own = sos if sos is not None else disc
                r_own = _ratio_points(axo, x * xu, up, lo, hi, own, color, shift)
            n0 = (f"N0 = {3600 * f.airspeed_fps * ch.a('n0_rice_per_ft'):.4g}/h" if per_hour else
                  f"N0 = {ch.a('n0_rice_per_ft'):.3g}/ft")
            text = (f"{f.label}: {n0} over Ω ≤ {ch.a('band_rad_per_ft'):.3g} rad/ft, "
                    f"ρ1 = {ch.a('rho1'):.5f}, σ = {s:.4g} {ch.unit or 'ft/s'}")
            if ch.attrs.get("sos_terms"):
                any_sos = True
                bound = ch.a("sos_tail_bound") / s
                text += (f"; kurtosis {ch.a('sos_kurtosis'):.4f}, E|y'| = "
                         f"{ch.a('sos_derivative_ratio'):.4f} × Gaussian, A K = {bound:.2f} σ")
                if bound <= 1.25 * x.max():
                    xmax = max(xmax, 1.03 * bound * xu)
                    for a_ in (ax, axr, axo):
                        a_.axvline(bound * xu, color=color, lw=1.0, ls="-.")
                    ax.annotate(f"A K = σ√(2K)\n= {bound:.2f} σ", (bound * xu, 0.5),
                                xycoords=("data", "axes fraction"), xytext=(-4, 0),
                                textcoords="offset points", ha="right", fontsize=7.5, color=color)
            file_entries.append((Line2D([], [], color=color, marker="o", ls="-", ms=4), text))
            for w in str(ch.attrs.get("warnings") or "").splitlines():
                print(f"note exceedance ({os.path.basename(f.path)}): {w}")
            for h in EXCEEDANCE_TABLE_SIGMAS:
                j = int(np.argmin(np.abs(x - h)))
                if abs(x[j] - h) > 0.02:
                    continue
                se_rel = ch.d("up_count_se")[j] / ch.d("up")[j] if ch.d("up_count_se") is not None \
                    and ch.d("up")[j] > 0 else float("nan")
                # per hour of flight: /analysis rate_up_per_hour where the file has it (written
                # since it was added to version 1), else per ft x V x 3600 s/h
                ph = ch.d("rate_up_per_hour")
                n_h = ph[j] if ph is not None else ch.d("rate_up_per_ft")[j] * f.airspeed_fps * 3600.0
                table.append((c, f.label, h, int(ch.d("up")[j]), se_rel, r_gauss[j],
                              r_own[j] if sos is not None else float("nan"),
                              (1 + ch.d("sos_rate_error")[j]) if sos is not None else float("nan"),
                              ch.d("level")[j], ch.unit or "ft/s", n_h))
        ax.set_yscale("log")
        if ymin:
            ax.set_ylim(bottom=0.3 * min(ymin), top=3 * max(ymax))
        pad = 0.02 * (xmax - xmin)
        ax.set_xlim(xmin - pad, xmax + pad)
        ax.tick_params(labelbottom=False)
        axr.tick_params(labelbottom=False)
        for a_, lab, yl in ((axr, "MC / sampled\nGaussian", (0, 2)), (axo, "MC / own\nprediction", (0.5, 1.5))):
            a_.axhline(1.0, color="k", lw=0.7)
            a_.set_ylim(*yl)
            a_.grid(True, alpha=0.3)
            a_.set_ylabel(lab, fontsize=8.5)
        if physical:
            unit = units.pop() if len(units) == 1 else "unit"
            axo.set_xlabel(f"level y [{unit}]  (y / σ × σ, σ: the generator's own, sigma_generated)")
        else:
            axo.set_xlabel(f"level y / σ_{c}  (σ: the generator's own σ, sigma_generated)")
        ax.set_ylabel("up-crossings of +y per hour of flight [1/h]" if per_hour else
                      "up-crossings of +y per ft of path [1/ft]")
        ax.set_title(f"{c}: exceedance N(y), Monte Carlo vs Rice N0 exp(−y²/2σ²)", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        _legend_axes(fig, inner[3], [e[0] for e in file_entries],
                     [_wrap(e[1], cell_w - 1.0, 7.5) for e in file_entries], 1, 7.5)
    styles = [("Monte Carlo up-crossings of +y (95 % CI, between-record variance)",
               dict(marker="o", ls="none", ms=4)),
              ("down-crossings of −y", dict(marker="x", ls="none", ms=4)),
              ("no crossing: 95 % upper bound", dict(marker="v", ls="none", mfc="none", ms=5)),
              ("Rice, N0 from the band-limited Φ", dict(ls="-")),
              ("sampled Gaussian (Owen's T, ρ1)", dict(ls="--"))]
    if any_sos:
        styles += [("SoS prediction: K random-phase sines (rate_sos_per_ft); in the middle panel "
                    "its ratio to the sampled Gaussian, 1 + sos_rate_error", dict(ls=":", lw=1.7))]
    styles += [("lower panel, own prediction: rate_sos_per_ft for SoS, the sampled Gaussian for a "
                "filter", dict(ls="none"))]
    _legend_axes(fig, outer[nrow, :], [Line2D([], [], color="0.3", **kw) for _, kw in styles],
                 [_wrap(t, cell_w * ncol / 2 - 0.8, 7.5) for t, _ in styles], 2, 7.5)
    if table:
        print(f"{name}: component | file | level | up-crossings | se/count | MC/sampled Gaussian | "
              f"MC/SoS prediction | SoS prediction/Gaussian | level y | MC up-crossings per hour")
        for c, lab, h, n, se, rg, ro, rs, y, unit, n_h in table:
            print(f"  {c} | {lab} | {h:g} σ | {n} | {se:.4f} | {rg:.4f} | {ro:.4f} | {rs:.4f} | "
                  f"{y:.4g} {unit} | {n_h:.4g}/h")
    fig.suptitle(_wrap("Level-crossing exceedance curves  ·  " +
                       "; ".join(f"{f.label}: {f.analysis.get('realizations')} × "
                                 f"{float(f.analysis.get('samples')) * f.dx_ft:,.0f} ft" for f in files),
                       cell_w * ncol - 0.3, 9.5), fontsize=9.5)
    return _save(fig, out_dir, name)


def _loads_outputs(f):
    """The loads outputs of `f` with level-crossing data and the PSD method, delta_nz first."""
    return sorted((k for k, ch in f.loads.items() if ch.d("level") is not None and "psd_sigma" in ch.attrs),
                  key=lambda k: (k != "delta_nz", k))


def fig_loads(files, out_dir):
    """Every loads output of every file: Monte-Carlo up-crossings per hour of flight against Rice
    with the PSD method's sigma and N0 (CS-25.341(b)), the design level at the design rate and
    the limit load increment U_sigma A-bar; below, Monte Carlo / the PSD method."""
    name = "loads_exceedance.png"
    have = [(f, _loads_outputs(f)) for f in files]
    have = [(f, outs) for f, outs in have if outs]
    if not have:
        return _skip(name, "no /analysis/loads/<output> with psd_* attributes in the given files")
    outputs = sorted({k for _, outs in have for k in outs}, key=lambda k: (k != "delta_nz", k))
    print(f"{name}: panels " + ", ".join(f"{os.path.basename(f.path)} {k}" for f, outs in have
                                         for k in outs))
    print(f"{name}: PSD method vs Monte Carlo (95 % CI), every loads output")
    for f, outs in have:
        for k in outs:
            ch = f.loads[k]
            print(f"  {os.path.basename(f.path)} {k} [{ch.unit}]: "
                  f"sigma {ch.a('psd_sigma'):.5g} vs {ch.a('mc_sigma'):.5g} "
                  f"[{ch.a('mc_sigma_lo'):.5g}, {ch.a('mc_sigma_hi'):.5g}]; "
                  f"A-bar {ch.a('psd_a_bar'):.5g} vs {ch.a('mc_a_bar'):.5g}; "
                  f"N0 {ch.a('psd_n0_per_s'):.4g}/s (sampled {ch.a('psd_n0_sampled_per_s'):.4g}/s) vs "
                  f"{ch.a('mc_n0_per_s'):.4g} [{ch.a('mc_n0_lo'):.4g}, {ch.a('mc_n0_hi'):.4g}]/s; "
                  f"design level {ch.a('psd_design_level'):.4g} vs {ch.a('mc_design_level'):.4g} "
                  f"[{ch.a('mc_design_lo'):.4g}, {ch.a('mc_design_hi'):.4g}]; "
                  f"U_sigma A-bar {ch.a('psd_limit_increment'):.4g} vs {ch.a('mc_limit_increment'):.4g} "
                  f"[{ch.a('mc_limit_lo'):.4g}, {ch.a('mc_limit_hi'):.4g}]")
    cell_w, cell_h = 7.6, 8.4
    ncol, nrow = len(have), len(outputs)
    fig = _figure(cell_w * ncol, cell_h * nrow + 0.9)
    outer = fig.add_gridspec(nrow, ncol)
    for j, (f, outs) in enumerate(have):
        for i, k in enumerate(outputs):
            if k not in outs:
                na = fig.add_subplot(outer[i, j])
                na.set_axis_off()
                na.text(0.5, 0.5, f"{os.path.basename(f.path)} has no {k}", ha="center",
                        transform=na.transAxes)
                continue
            _loads_cell(fig, outer[i, j], f, k, f.loads[k], cell_w)
    desc = str(have[0][0].loads_attrs.get("description", ""))
    fig.suptitle(_wrap("Load exceedance, Monte Carlo vs the PSD method of CS-25.341(b)\n" + desc,
                       cell_w * ncol - 0.3, 9.5), fontsize=9.5)
    return _save(fig, out_dir, name)


def _loads_cell(fig, slot, f, k, ch, cell_w):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    inner = slot.subgridspec(3, 1, height_ratios=[3, 1.1, 0.01])
    ax = fig.add_subplot(inner[0])
    axr = fig.add_subplot(inner[1], sharex=ax)
    per_h = 3600.0 * f.airspeed_fps  # rates per ft -> per hour of flight
    unit = ch.unit
    _rate_points(ax, ch, "C0", per_h, 1.0)
    s_psd, n0_psd = ch.a("psd_sigma"), ch.a("psd_n0_per_s") * 3600.0
    s_mc, n0_mc = ch.a("mc_sigma"), ch.a("mc_n0_per_s") * 3600.0
    rate = float(f.loads_attrs.get("design_rate_per_hour", 2e-5))
    d_psd, d_mc = ch.a("psd_design_level"), ch.a("mc_design_level")
    lim_psd, lim_mc = ch.a("psd_limit_increment"), ch.a("mc_limit_increment")
    xmax = 1.08 * np.nanmax([d_psd, d_mc, lim_psd, lim_mc, ch.d("level").max()])
    xs = np.linspace(0, xmax, 300)
    h = []
    h += ax.plot(xs, n0_psd * np.exp(-0.5 * (xs / s_psd) ** 2), "-", color="C1", lw=1.5,
                 label=f"PSD method: Rice with σ = {s_psd:.4g} {unit}, N0 = {n0_psd / 3600:.4g}/s "
                       f"(psd_n0_per_s, Ω ≤ {ch.a('psd_omega_max_rad_s'):.3g} rad/s)")
    # arccos(rho1) / (2 pi dt): the zero up-crossing rate of the PSD method's spectrum in a record
    # sampled at dt, which is what counting crossings of the sampled histories estimates
    n0_smp = ch.a("psd_n0_sampled_per_s") * 3600.0
    have_smp = bool(np.isfinite(n0_smp) and n0_smp > 0)
    if have_smp:
        h += ax.plot(xs, n0_smp * np.exp(-0.5 * (xs / s_psd) ** 2), ":", color="C1", lw=1.6,
                     label=f"PSD σ with N0 sampled at dt = {n0_smp / 3600:.4g}/s "
                           f"(psd_n0_sampled_per_s: what the count estimates)")
    h += ax.plot(xs, n0_mc * np.exp(-0.5 * (xs / s_mc) ** 2), "--", color="C0", lw=1.0,
                 label=f"Rice with the Monte-Carlo σ = {s_mc:.4g} {unit}, N0 = {n0_mc / 3600:.4g}/s")
    h.append(Line2D([], [], color="C0", marker="o", ls="none", ms=4,
                    label="Monte Carlo up-crossings, 95 % CI from the between-record variance "
                          "(×: down-crossings, ▽: none, upper bound)"))
    h.append(ax.axhline(rate, color="k", lw=0.7, ls=":", label=f"design rate {rate:g} per hour"))
    h += ax.plot([d_psd], [rate], "D", color="C1", ms=7, label=f"design level, PSD: {d_psd:.4g} {unit}")
    lo, hi = ch.a("mc_design_lo"), ch.a("mc_design_hi")
    ax.errorbar([d_mc], [rate], xerr=[[d_mc - lo], [hi - d_mc]] if np.isfinite(lo + hi) else None,
                fmt="o", color="C0", ms=6, capsize=4)
    h.append(Line2D([], [], color="C0", marker="o", ms=6, ls="none",
                    label=f"design level, MC: {d_mc:.4g} [{lo:.4g}, {hi:.4g}] {unit}"))
    if np.isfinite(lim_psd) and lim_psd > 0:
        h.append(ax.axvline(lim_psd, color="C1", lw=1.2, ls="-.",
                            label=f"limit load increment U_σ Ā, PSD: {lim_psd:.4g} {unit} "
                                  f"(U_σ = {f.loads_attrs.get('u_sigma_fps', float('nan')):.4g} ft/s)"))
        llo, lhi = ch.a("mc_limit_lo"), ch.a("mc_limit_hi")
        ax.axvspan(llo, lhi, color="C0", alpha=0.15)
        h.append(Patch(color="C0", alpha=0.15,
                       label=f"U_σ Ā, MC: {lim_mc:.4g} [{llo:.4g}, {lhi:.4g}] {unit} (95 % CI)"))
    ax.set_yscale("log")
    ax.set_ylim(0.1 * rate, 30 * max(n0_psd, n0_mc))
    ax.set_xlim(0, xmax)
    ax.set_ylabel("up-crossings of +y per hour of flight")
    n0_line = (f"N0: PSD {n0_psd / 3600:.4g}/s, sampled at dt {n0_smp / 3600:.4g}/s, MC "
               f"{n0_mc / 3600:.4g} [{ch.a('mc_n0_lo'):.4g}, {ch.a('mc_n0_hi'):.4g}]/s" if have_smp else "")
    ax.set_title(_wrap(f"{k} [{unit}]: {f.label} ({os.path.basename(f.path)}), "
                       f"{f.analysis.get('realizations')} × "
                       f"{float(f.analysis.get('samples')) * f.dx_ft / f.airspeed_fps:.0f} s\n"
                       f"Ā = {ch.a('psd_a_bar'):.4g} (PSD) vs {ch.a('mc_a_bar'):.4g} "
                       f"[{ch.a('mc_a_bar_lo'):.4g}, {ch.a('mc_a_bar_hi'):.4g}] (MC) {unit} per ft/s"
                       + (f"\n{n0_line}" if n0_line else ""), cell_w - 0.4, 9.5), fontsize=9.5)
    ax.grid(True, which="both", alpha=0.3)
    ax.tick_params(labelbottom=False)
    # Monte Carlo / Rice with the PSD sigma and the sampled N0: 1 where the count estimates what
    # the PSD method predicts for a record sampled at dt; the continuous-N0 curve sits at
    # psd_n0_per_s / psd_n0_sampled_per_s
    lev, up = ch.d("level"), ch.d("rate_up_per_ft") * per_h
    clo, chi = ch.d("rate_ci_lo_per_ft") * per_h, ch.d("rate_ci_hi_per_ft") * per_h
    n0_ref = n0_smp if have_smp else n0_psd
    ref = n0_ref * np.exp(-0.5 * (lev / s_psd) ** 2)
    _ratio_points(axr, lev, up, clo, chi, ref, "C0", 0.0)
    axr.axhline(1.0, color="C1", lw=1.4, ls=":" if have_smp else "-")
    if have_smp:
        axr.axhline(n0_psd / n0_smp, color="C1", lw=1.2, ls="-")
        h.append(Line2D([], [], color="C1", lw=1.2,
                        label=f"lower panel: the continuous-N0 curve, psd_n0_per_s / "
                              f"psd_n0_sampled_per_s = {n0_psd / n0_smp:.4f}"))
    axr.set_ylim(0.5, 1.5)
    axr.grid(True, alpha=0.3)
    axr.set_ylabel("MC / PSD method\n(sampled N0)" if have_smp else "MC / PSD method", fontsize=8.5)
    axr.set_xlabel(f"{k} level y [{unit}]  (incremental, about 1 g flight)")
    _legend_axes(fig, inner[2], h, [_wrap(x.get_label(), cell_w / 2 - 0.7, 7.5) for x in h], 2, 7.5)


# ----------------------------------------------------------------------------------------------


def fig_discrete_gust(g, out_dir):
    """CS-25.341(a): peak response against H per output, and the critical gust's history."""
    name = f"discrete_gust_{g.stem}.png"
    rows = [(d, o) for d in sorted(g.sweep) for o in sorted(g.sweep[d]["outputs"],
                                                               key=lambda k: (k != "delta_nz", k))]
    if not rows:
        return _skip(name, "no sweep in the file")
    fig = _figure(11, 3.3 * len(rows) + 0.5)
    axes = fig.subplots(len(rows), 2, squeeze=False)
    r = g.root
    fig.suptitle(f"Discrete gusts, CS-25.341(a): h = {r.get('altitude_ft', 0):.0f} ft, "
                 f"V = {r.get('airspeed_fps', 0):.0f} ft/s TAS, U_ref = {r.get('u_ref_eas_fps', 0):.4g} "
                 f"ft/s EAS, F_g = {r.get('f_g', 0):.3f}", fontsize=11)
    print(f"{name}: critical gusts (both signs)")
    for row, (d, o) in enumerate(rows):
        s = g.sweep[d]
        H, out = s["gradient_ft"], s["outputs"][o]
        unit = out["unit"]
        ax = axes[row][0]
        ax.plot(H, out["peak_pos"], "o-", ms=3, color="C0", label="positive gust: max")
        ax.plot(H, -np.asarray(out["peak_neg"]), "s--", ms=3, color="C1", label="negative gust: max (= -min of +)")
        c = g.critical.get((d, o))
        if c:
            a = c["attrs"]
            ax.plot([a["gradient_ft"]], [a["increment"]], "k*", ms=10,
                    label=f"critical H = {a['gradient_ft']:.1f} ft, {a['increment']:.4g} {unit}")
            design = (f", design 1 g +/- {a['increment']:.4g}: {a['design_pos']:.4g} / {a['design_neg']:.4g} g"
                      if a.get("load_factor") else "")
            print(f"  {d} {o} [{unit}]: critical H {a['gradient_ft']:.1f} ft, U_ds {a['u_ds_tas_fps']:.4g} ft/s "
                  f"TAS, increment {a['increment']:.5g}{design}")
        ax.set_xlabel("gust gradient H [ft]")
        ax.set_ylabel(f"{o} peak [{unit}]")
        ax.set_title(f"{d} gust: {o}", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax = axes[row][1]
        if c:
            t, y = c["t_s"], np.asarray(c["y"])
            # up to where the response has decayed below 1 % of its peak for good
            big = np.nonzero(np.abs(y) > 0.01 * np.max(np.abs(y)))[0]
            t_end = 1.15 * t[big[-1]] if big.size else t[-1]
            ax.set_xlim(0, min(t_end, t[-1]))
            ax.plot(t, y, color="C0", label=f"{o} [{unit}]")
            ax.set_xlabel("time from the gust's start [s]")
            ax.set_ylabel(f"{o} [{unit}]")
            ax2 = ax.twinx()
            ax2.plot(t, c["gust_fps"], color="C2", lw=0.9, label="gust [ft/s TAS]")
            ax2.set_ylabel("gust velocity [ft/s TAS]", color="C2")
            ax.set_title(f"critical gust, H = {c['attrs']['gradient_ft']:.1f} ft", fontsize=10)
            ax.grid(True, alpha=0.3)
            lines = ax.get_lines() + ax2.get_lines()
            ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper right")
    return _save(fig, out_dir, name)


FIGURES = ("spectra", "histories", "sample-hold", "beal", "psd", "exceedance", "loads",
           "discrete-gust")


def main(argv=None):
    p = argparse.ArgumentParser(
        description="Draw gustmc's figures (Beal 1993 Figs. 1-7, PSD checks, exceedance vs Rice, "
                    "loads vs the PSD method) from analysed gustmc-ensemble HDF5 files.")
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="gustmc-ensemble files with /analysis (give a von Karman and a Dryden file "
                        "together for Figs. 1/6 and the SoS-vs-filter exceedance comparison)")
    p.add_argument("--out", required=True, metavar="DIR", help="directory for the PNGs (created)")
    p.add_argument("--beal-csv", metavar="FILE",
                   help="saved stdout of bench/beal_tradeoff (its Markdown tables) or a CSV "
                        "component,method,delta,time_ratio,err_mean,err_min,err_max [%%]")
    p.add_argument("--history-ft", type=float, default=50000.0,
                   help="length of the Fig. 5 histories [ft] (0: whole record; default 50,000 as "
                        "in the paper)")
    p.add_argument("--exceedance-components", default="u,w", metavar="LIST",
                   help="components of the exceedance figure, comma-separated (default u,w)")
    p.add_argument("--exceedance-rate", choices=("ft", "hour"), default="ft",
                   help="exceedance.png rates per ft of path (default) or per hour of flight "
                        "(per ft x V x 3600 s/h)")
    p.add_argument("--exceedance-levels", choices=("sigma", "physical"), default="sigma",
                   help="exceedance.png levels as multiples of sigma (default) or in the "
                        "component's unit (ft/s, rad/s)")
    p.add_argument("--figures", default="all", metavar="LIST",
                   help="figures to draw, comma-separated, from " + ",".join(FIGURES) +
                        " (default all)")
    p.add_argument("--check-layout", action="store_true",
                   help="exit with status 3 when a figure has a text outside its canvas or a "
                        "legend over its data (without it they are reported on stderr only)")
    p.add_argument("--dpi", type=int, default=100)
    args = p.parse_args(argv)
    global DPI
    DPI = args.dpi
    chosen = set(FIGURES) if args.figures.strip() == "all" else \
        {x.strip() for x in args.figures.split(",") if x.strip()}
    unknown = sorted(chosen - set(FIGURES))
    if unknown or not chosen:
        print(f"plot_gustmc.py: error: --figures {args.figures!r}: unknown {', '.join(unknown) or 'empty'}; "
              f"allowed: all or a list of {', '.join(FIGURES)}", file=sys.stderr)
        return 2
    del LAYOUT_FAILURES[:]
    try:
        gusts = [DiscreteGustFile(p) for p in args.files if file_format(p) == "gustmc-discrete-gust"]
        files = [GustFile(p) for p in args.files if file_format(p) != "gustmc-discrete-gust"]
        os.makedirs(args.out, exist_ok=True)
        if "discrete-gust" in chosen:
            for g in gusts:
                fig_discrete_gust(g, args.out)
        if files:
            for f in files:
                print(f"read {f.path}: {f.describe()}")
            if "spectra" in chosen:
                fig_spectra(files, args.out)
            if "histories" in chosen:
                fig_histories(files, args.out, args.history_ft)
            if "sample-hold" in chosen:
                fig_sample_hold(files, args.out)
            if "beal" in chosen:
                fig_beal(args.beal_csv, args.out)
            if "psd" in chosen:
                for f in files:
                    fig_psd(f, args.out)
            if "exceedance" in chosen:
                fig_exceedance(files, args.out, [c.strip() for c in args.exceedance_components.split(",")
                                                 if c.strip()],
                               per_hour=args.exceedance_rate == "hour",
                               physical=args.exceedance_levels == "physical")
            if "loads" in chosen:
                fig_loads(files, args.out)
    except UsageError as e:
        print(f"plot_gustmc.py: error: {e}", file=sys.stderr)
        return 2
    if LAYOUT_FAILURES:
        print(f"plot_gustmc.py: layout problems in {', '.join(LAYOUT_FAILURES)} (see above)",
              file=sys.stderr)
        if args.check_layout:
            return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
