#!/usr/bin/python3
"""The numbers of docs/paper-reproduction.md from the paper sweeps' merged results.

    /usr/bin/python3 scripts/paper_tables.py out/sweeps

reads <dir>/<sweep>/sweep.csv, sweep.json and spectra/<channel>.csv of the sweeps in
cases/sweeps/paper-*.toml (those present) and prints the page's tables as Markdown.
Line amplitudes: the largest spectrum value within +-2 % of the frequency (the spectra are
Hann-windowed amplitude spectra on the sweep's grid, docs/sweep.md "Spectra").
"""
import csv
import json
import os
import sys


def read_sweep(root, name):
    d = os.path.join(root, name)
    if not os.path.isfile(os.path.join(d, "sweep.csv")):
        return None
    with open(os.path.join(d, "sweep.json")) as f:
        meta = json.load(f)
    stats = {}
    with open(os.path.join(d, "sweep.csv")) as f:
        for row in csv.DictReader(f):
            if row["status"] == "ok":
                stats[(int(row["point"]), row["channel"])] = row
    spectra = {}
    sd = os.path.join(d, "spectra")
    for fn in os.listdir(sd) if os.path.isdir(sd) else []:
        with open(os.path.join(sd, fn)) as f:
            r = csv.reader(f)
            head = next(r)
            first = head.index("status") + 1
            freqs = [float(x) for x in head[first:]]
            for row in r:
                if row[first - 1] == "ok":
                    spectra[(int(row[0]), fn[:-4])] = [float(x) if x else 0.0 for x in row[first:]]
            spectra[("grid", fn[:-4])] = freqs
    return {"meta": meta, "stats": stats, "spectra": spectra}


def axes(sweep, point):
    return sweep["meta"]["points"][point]["axes"]


def points(sweep, **want):
    out = []
    for p in sweep["meta"]["points"]:
        if all(str(p["axes"].get(k)) == str(v) for k, v in want.items()):
            out.append(p["index"])
    return out


def line(sweep, point, channel, f0, rel=0.02):
    grid = sweep["spectra"].get(("grid", channel))
    amp = sweep["spectra"].get((point, channel))
    if grid is None or amp is None:
        return float("nan")
    vals = [a for f, a in zip(grid, amp) if abs(f - f0) <= rel * f0]
    return max(vals) if vals else float("nan")


def stat(sweep, point, channel, key):
    r = sweep["stats"].get((point, channel))
    return float(r[key]) if r else float("nan")


def markers(sweep, point):
    return sweep["meta"]["points"][point]["markers"]


def table(head, rows):
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()


def fmt(x, digits=3):
    return "–" if x != x else f"{x:.{digits}g}"


def sleeper(s):
    print("### Sleeper passing at 300 km/h, Models I–IV (Figs. 6, 7)\n")
    models = ["I", "II", "III", "IV"]
    ps = {m: points(s, model=m)[0] for m in models if points(s, model=m)}
    rows = []
    for ch in ["w1l_vertical_force", "w1l_lateral_force"]:
        for key in ["max", "min", "half_range", "dynamic_rms"]:
            rows.append([f"`{ch}` {key} [N]"] + [fmt(stat(s, ps[m], ch, key), 6) for m in ps])
    table(["quantity"] + list(ps), rows)
    p0 = ps["I"]
    fs = markers(s, p0)["speed"] / markers(s, p0)["sleeper_spacing"]
    rows = []
    for ch in ["w1l_vertical_force", "w1l_lateral_force"]:
        for k in [1, 2, 3]:
            rows.append([f"`{ch}` at {k} f_s = {k * fs:.1f} Hz"] +
                        [fmt(line(s, ps[m], ch, k * fs)) for m in ps])
        fr = markers(s, ps["IV"])["frequencies"]
        for name in ["fb1", "fb2", "fb3", "fu1", "fu2"]:
            if name in fr:
                rows.append([f"`{ch}` near {name} = {fr[name]:.1f} Hz"] +
                            [fmt(line(s, ps[m], ch, fr[name])) for m in ps])
    print("Line amplitudes [N] (Hann-windowed spectrum, largest value within ±2 %):\n")
    table(["line"] + list(ps), rows)


def psd(s):
    print("### Random irregularity at 300 km/h, Models I and IV (Figs. 10, 11)\n")
    rows = []
    for rails in ["both", "left"]:
        p1 = points(s, model="I", rails=rails)
        p4 = points(s, model="IV", rails=rails)
        if not p1 or not p4:
            continue
        fr = markers(s, p4[0])["frequencies"]
        fs = markers(s, p4[0])["speed"] / markers(s, p4[0])["sleeper_spacing"]
        for ch in ["w1l_lateral_force", "w1r_lateral_force", "w1l_vertical_force"]:
            for name, f0 in [("f_s", fs)] + [(n, fr[n]) for n in ["fb1", "fb2", "fb3", "fu1", "fu2"]
                                             if n in fr]:
                a1, a4 = line(s, p1[0], ch, f0), line(s, p4[0], ch, f0)
                rows.append([rails, f"`{ch}`", f"{name} = {f0:.1f} Hz", fmt(a1), fmt(a4),
                             fmt(a4 / a1 if a1 > 0 else float("nan"), 2)])
    table(["rails", "channel", "line", "Model I [N]", "Model IV [N]", "IV / I"], rows)


def speeds(s, title):
    print(f"### {title}\n")
    models = [m for m in ["I", "II", "IV"] if points(s, model=m)]
    labels = sorted({str(p["axes"]["speed"]) for p in s["meta"]["points"]},
                    key=lambda v: float(v))
    for ch in sorted({c for (_, c) in s["stats"]}):
        rows = []
        for v in labels:
            row = [f"{float(v) * 3.6:.0f}"]  # run.speed [m/s] -> km/h
            for key in ["max", "half_range"]:
                for m in models:
                    p = points(s, model=m, speed=v)
                    row.append(fmt(stat(s, p[0], ch, key) if p else float("nan"), 5))
            rows.append(row)
        print(f"`{ch}` (max, then half the peak-to-peak, N):\n")
        table(["km/h"] + [f"max {m}" for m in models] + [f"½ p-p {m}" for m in models], rows)


def passing_lines(s, title):
    """The line at the irregularity's passing frequency V / lambda per speed and model."""
    models = [m for m in ["I", "II", "IV"] if points(s, model=m)]
    labels = sorted({str(p["axes"]["speed"]) for p in s["meta"]["points"]},
                    key=lambda v: float(v))
    channels = sorted({c for (k, c) in s["spectra"] if k != "grid"})
    for ch in channels:
        rows = []
        for v in labels:
            row = [f"{float(v) * 3.6:.0f}"]
            amps = {}
            for m in models:
                p = points(s, model=m, speed=v)
                if not p:
                    row.append("–")
                    continue
                mk = markers(s, p[0])
                f0 = mk["speed"] / mk["wavelengths"][0]
                amps[m] = line(s, p[0], ch, f0, rel=0.01)
                row.append(fmt(amps[m]))
            row.insert(1, f"{float(v) / markers(s, points(s, speed=v)[0])['wavelengths'][0]:.0f}")
            row.append(fmt(amps["IV"] / amps["I"], 2) if "IV" in amps and amps.get("I") else "–")
            rows.append(row)
        print(f"`{ch}`, the line at V/λ [N] ({title}):\n")
        table(["km/h", "V/λ [Hz]"] + models + ["IV / I"], rows)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "out/sweeps"
    s = read_sweep(root, "paper-fig06-07-sleeper")
    if s:
        sleeper(s)
    s = read_sweep(root, "paper-fig10-11-psd")
    if s:
        psd(s)
    for name, title in [("paper-fig12-14-irr1", "IRR-I on both rails (Figs. 12, 14)"),
                        ("paper-fig12-14-irr1-left", "IRR-I on the left rail (Figs. 12, 14)"),
                        ("paper-fig13-15-irr2", "IRR-II on both rails (Figs. 13, 15)"),
                        ("paper-fig13-15-irr2-left", "IRR-II on the left rail (Figs. 13, 15)")]:
        s = read_sweep(root, name)
        if s:
            speeds(s, title)
            passing_lines(s, title)


if __name__ == "__main__":
    main()
