#!/usr/bin/python3
"""Work-precision diagram from a `railflex compare` compare.csv.

Usage: /usr/bin/python3 scripts/plot_compare.py DIR/compare.csv [out.png] [--title TEXT]
           [--error error_rms|error_rms_dynamic|error_rms_abs] [--targets 1e-2,1e-4]

Log-log error (default error_rms, the relative RMS error of the channel) against
cpu_s, one line per solver, each point labelled with its setting (a setting within a
stored reference's error bar, below_reference_error = 1, drawn hollow); unstable/failed
settings are listed in the legend (they have no error). --targets draws those error
levels and prints, for each, the cheapest measured run of every solver that reaches it
(a markdown table on stdout).
"""
import csv
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    title = None
    opts = {}
    for key in ("--title", "--error", "--targets"):
        if key in argv:
            opts[key] = argv[argv.index(key) + 1]
            args = [a for a in args if a != opts[key]]
    title = opts.get("--title")
    column = opts.get("--error", "error_rms")
    targets = [float(x) for x in opts["--targets"].split(",")] if "--targets" in opts else []
    if not args:
        sys.exit(__doc__)
    src = args[0]
    out = args[1] if len(args) > 1 else src.rsplit(".", 1)[0] + ".png"
    runs = OrderedDict()
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            runs.setdefault(row["solver"], []).append(row)
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    markers = "os^vD<>ph*"
    for i, (solver, rows) in enumerate(runs.items()):
        ok = [r for r in rows if r["status"] == "ok" and r.get(column)]
        bad = [r for r in rows if r["status"] != "ok"]
        x = [max(float(r["cpu_s"]), 1e-6) for r in ok]
        y = [max(float(r[column]), 1e-16) for r in ok]
        label = solver
        if bad:
            label += " (%d %s)" % (len(bad), "/".join(sorted({r["status"] for r in bad})))
        line, = ax.loglog(x, y, marker=markers[i % len(markers)], label=label)
        for r, xi, yi in zip(ok, x, y):
            if r.get("below_reference_error") == "1":  # within the reference's error bar
                ax.plot([xi], [yi], marker=markers[i % len(markers)], ms=9, mfc="white",
                        mec=line.get_color())
        for r, xi, yi in zip(ok, x, y):
            ax.annotate(r["setting"], (xi, yi), fontsize=6, color=line.get_color(),
                        xytext=(3, 3), textcoords="offset points")
    for tgt in targets:
        ax.axhline(tgt, color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("CPU time [s]")
    ax.set_ylabel({"error_rms": "RMS error / RMS of the channel (static part included)",
                   "error_rms_abs": "RMS error [channel unit]"}.get(
                       column, "RMS error / RMS of the channel's dynamic part"))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "work-precision: " + src)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print("wrote", out)
    for tgt in targets:
        print("\nerror %s <= %g: cheapest measured run per solver\n" % (column, tgt))
        print("| solver | setting | cpu_s | %s |\n|---|---|---|---|" % column)
        best = []
        for solver, rows in runs.items():
            good = [r for r in rows if r["status"] == "ok" and r.get(column)
                    and float(r[column]) <= tgt]
            if good:
                r = min(good, key=lambda r: float(r["cpu_s"]))
                best.append((float(r["cpu_s"]), solver, r["setting"], float(r[column])))
            else:
                best.append((float("inf"), solver, "-", float("nan")))
        for cpu, solver, setting, err in sorted(best):
            print("| %s | %s | %s | %s |" % (solver, setting,
                  "not reached" if cpu == float("inf") else "%.3f" % cpu,
                  "" if err != err else "%.2e" % err))


if __name__ == "__main__":
    main(sys.argv)
