#!/usr/bin/python3
"""Measured against fitted for a `railflex identify` output directory (docs/identification.md).

Usage: /usr/bin/python3 scripts/plot_identify.py OUTDIR FIGURE.png

Time-domain fits (fit_timeseries.csv): one panel per channel and measured run, measured and
fitted against time, the residual below. Spectral fits (fit_spectra.csv): one panel per channel
and run, the measured and fitted band values against the band centre with the +-1 sigma band of
the noise model. The title gives the estimates with their standard errors (fit.json).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def title(fit):
    parts = []
    for p in fit["parameters"]:
        parts.append("%s = %.5g ± %.2g" % (p["name"], p["estimate"], p["std_error"]))
    check = fit.get("solver_check", {})
    if check.get("done"):
        parts.append("solver check %.2g σ%s" % (check["max_shift_sigma"],
                                                 " (WARNING)" if check["warning"] else ""))
    return "; ".join(parts)


def plot_time(rows, fit, figure):
    channels = fit["channels"]
    runs = sorted({int(float(r["experiment"])) for r in rows})
    fig, axes = plt.subplots(2 * len(channels), len(runs), squeeze=False, sharex="col",
                             figsize=(6 * len(runs), 3.2 * len(channels)),
                             gridspec_kw={"height_ratios": [3, 1] * len(channels)})
    for j, run in enumerate(runs):
        sel = [r for r in rows if int(float(r["experiment"])) == run]
        t = [float(r["t"]) for r in sel]
        for k, ch in enumerate(channels):
            m = [float(r[ch + "_measured"]) for r in sel]
            y = [float(r[ch + "_fitted"]) for r in sel]
            ax, res = axes[2 * k][j], axes[2 * k + 1][j]
            ax.plot(t, m, ".", ms=2, color="0.4", label="measured")
            ax.plot(t, y, "-", lw=1, color="C3", label="fitted")
            ax.set_ylabel(ch)
            ax.set_title("run %d: %s" % (run, os.path.basename(fit["measured"][run - 1])), fontsize=9)
            ax.legend(fontsize=8)
            res.plot(t, [a - b for a, b in zip(m, y)], "-", lw=0.7, color="0.3")
            res.set_ylabel("residual")
        axes[-1][j].set_xlabel("t [s]")
    fig.suptitle(title(fit), fontsize=9)
    fig.tight_layout()
    fig.savefig(figure, dpi=130)


def plot_spectra(rows, fit, figure):
    channels = fit["channels"]
    runs = sorted({int(r["experiment"]) for r in rows})
    unit = "dB" if fit["residual"] == "third-octave" else "log10 PSD"
    fig, axes = plt.subplots(len(channels), len(runs), squeeze=False,
                             figsize=(6 * len(runs), 3.5 * len(channels)))
    for j, run in enumerate(runs):
        for k, ch in enumerate(channels):
            sel = [r for r in rows if int(r["experiment"]) == run and r["channel"] == ch]
            f = [float(r["f_centre"]) for r in sel]
            m = [float(r["measured"]) for r in sel]
            y = [float(r["fitted"]) for r in sel]
            s = [float(r["sigma"]) for r in sel]
            ax = axes[k][j]
            ax.fill_between(f, [a - b for a, b in zip(m, s)], [a + b for a, b in zip(m, s)],
                            color="0.85", label="measured ± σ")
            ax.plot(f, m, "o-", ms=3, color="0.3", label="measured")
            ax.plot(f, y, "s-", ms=3, color="C3", label="fitted")
            ax.set_xscale("log")
            ax.set_xlabel("f [Hz]")
            ax.set_ylabel("%s, %s" % (ch, unit))
            ax.set_title("run %d: %s" % (run, os.path.basename(fit["measured"][run - 1])), fontsize=9)
            ax.legend(fontsize=8)
    fig.suptitle(title(fit), fontsize=9)
    fig.tight_layout()
    fig.savefig(figure, dpi=130)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, figure = sys.argv[1], sys.argv[2]
    with open(os.path.join(out, "fit.json")) as f:
        fit = json.load(f)
    # "FILE;key=value" measured runs: the file is the part before the first ';'.
    fit["measured"] = [m.split(";")[0] for m in fit["measured"]]
    ts = os.path.join(out, "fit_timeseries.csv")
    sp = os.path.join(out, "fit_spectra.csv")
    if os.path.exists(sp) and fit["residual"] != "time":
        plot_spectra(read_rows(sp), fit, figure)
    elif os.path.exists(ts):
        plot_time(read_rows(ts), fit, figure)
    else:
        sys.exit("%s: no fit_timeseries.csv or fit_spectra.csv (the fitted simulation failed?)" % out)
    print("wrote", figure)


if __name__ == "__main__":
    main()
