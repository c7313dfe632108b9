# %% Sleeper passing, Models I and IV (Zhong et al. 2016, §3.1), from Python.
# Run: PYTHONPATH=build/release/python /usr/bin/python3 examples/python/sleeper_spectra.py [T_END]
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import railflex

t_end = float(sys.argv[1]) if len(sys.argv) > 1 else 0.3  # s (the paper case runs 0.7 s)
out = sys.argv[2] if len(sys.argv) > 2 else "sleeper-spectra.png"


def spectrum(x, rate):
    """Hann-windowed amplitude spectrum of x minus its mean (as `railflex run` computes it)."""
    w = 0.5 * (1 - np.cos(2 * np.pi * np.arange(len(x)) / len(x)))
    a = np.abs(np.fft.rfft(w * (x - x.mean()))) * 2 / w.sum()
    return np.fft.rfftfreq(len(x), 1 / rate), a


# %% Run both models (t_end shortened; the first 0.02 s excluded as the start transient).
spectra = {}
for model in (1, 4):
    case = railflex.load_case(f"cases/paper/sleeper-300-model{model}.toml",
                              set={"run.transient": 0.02})
    r = railflex.run(case, t_end=t_end)
    keep = r.t >= r.t[0] + 0.02
    spectra[model] = spectrum(r.channels["w1l_normal_force"][keep], case.sample_rate)
    f, a = spectra[model]
    band = f > 50
    print(f"Model {model}: strongest line {f[band][np.argmax(a[band])]:.1f} Hz "
          f"(V/0.6 m = {case.speed / 0.6:.1f} Hz), {r.summary['solver']['statistics']['steps']} steps")

# %% Plot the spectra of the first wheel's normal force.
fig, ax = plt.subplots(figsize=(8, 4))
for model, (f, a) in spectra.items():
    ax.semilogy(f, a, label=f"Model {'I' if model == 1 else 'IV'}")
ax.axvline(case.speed / 0.6, color="grey", ls=":", label="V / 0.6 m")
ax.set(xlim=(0, 1000), xlabel="frequency [Hz]", ylabel="amplitude [N]",
       title="w1l normal force, sleeper passing at 300 km/h")
ax.legend()
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}")
