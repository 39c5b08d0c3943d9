"""Refit the ONERA model to the traced McAlister et al. (1982) frames and predict the stall
flutter boundary of the thesis wing with it, from Python.

    python python/examples/mcalister_refit.py [FRAMES_DIR]

FRAMES_DIR defaults to ../shared/data/mcalister1982 beside the checkout (frames.csv gives each
frame's motion). With matplotlib installed it also draws the measured and fitted loops and the
boundary to mcalister_refit.png.
"""

import csv
import pathlib
import sys

import numpy as np

import stallfit

ROOT = pathlib.Path(__file__).resolve().parents[2]
frames_dir = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT.parent / "shared" / "data" / "mcalister1982"
if not (frames_dir / "frames.csv").exists():
    sys.exit(f"no McAlister frames in {frames_dir} (give the folder as the first argument)")

# 1. Harmonics of each dynamic frame's C_L and C_M loops, referenced to the pitch phase.
frames = [r for r in csv.DictReader(open(frames_dir / "frames.csv")) if float(r["k"]) > 0.05]
columns = ["case", "coefficient", "alpha0_deg", "alphav_deg", "k", "c0", "s1", "c1", "s2", "c2"]
cases = {c: [] for c in columns}
loops = {}
for r in frames:
    for coefficient in ("cl", "cm"):
        data = stallfit.read_loop(frames_dir / f"frame_{r['frame']}_{coefficient}_phase.csv")
        h = stallfit.harmonics(phase_deg=data["phase_deg"], values={coefficient: data[coefficient]})
        loops[(r["frame"], coefficient)] = data
        for name, value in zip(["c0", "s1", "c1", "s2", "c2"], h[coefficient]):
            cases[name].append(float(value))
        cases["case"].append(r["frame"])
        cases["coefficient"].append(coefficient)
        for name in ("alpha0_deg", "alphav_deg", "k"):
            cases[name].append(float(r[name]))

# 2. The refit, with its verdict and residuals.
fit = stallfit.Fit.refit(cases, name="mcalister-refit")
for coefficient, (verdict, reasons) in fit.verdict.items():
    before, after = fit.residuals[coefficient]
    print(f"{coefficient}: rms {before:.4f} -> {after:.4f}; {verdict}" + (f" ({'; '.join(reasons)})" if reasons else ""))
print("lift:", {k: round(v, 3) for k, v in fit.parameters["cl"].items()})

# 3. The flutter boundary with the refit beside the published set.
angles = np.arange(0.0, 16.0, 1.0)
ours = stallfit.flutter_boundary(angles, fit=fit)
published = stallfit.flutter_boundary(angles)
for a, u in zip(ours["root_angle_deg"], ours["speed_mps"]):
    print(f"root angle {a:4.1f} deg: onset {u:6.2f} m/s")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
    sys.exit(0)

fig, axes = plt.subplots(1, 3, figsize=(14, 4))
for r in frames:
    data = loops[(r["frame"], "cl")]
    alpha = float(r["alpha0_deg"]) + float(r["alphav_deg"]) * np.sin(np.radians(data["phase_deg"]))
    axes[0].plot(alpha, data["cl"], ".", ms=3, label=f"frame {r['frame']} (k {r['k']})")
    h = stallfit.model(float(r["alpha0_deg"]), float(r["alphav_deg"]), float(r["k"]), fit=fit)["cl"]
    p = np.radians(np.linspace(-90, 270, 181))
    a = float(r["alpha0_deg"]) + float(r["alphav_deg"]) * np.sin(p)
    axes[0].plot(a, h[0] + h[1] * np.sin(p) + h[2] * np.cos(p) + h[3] * np.sin(2 * p) + h[4] * np.cos(2 * p), "-")
axes[0].set(xlabel="alpha (deg)", ylabel="C_L", title="measured (dots) and refitted loops")
axes[0].legend(fontsize=7)
axes[1].plot(ours["root_angle_deg"], ours["speed_mps"], "o-", label="refit")
axes[1].plot(published["root_angle_deg"], published["speed_mps"], "s--", label="Table 5 set")
axes[1].set(xlabel="root angle (deg)", ylabel="onset speed (m/s)", title="flutter boundary (1 deg)")
axes[1].legend()
axes[2].plot(ours["root_angle_deg"], ours["frequency_hz"], "o-", label="refit")
axes[2].plot(published["root_angle_deg"], published["frequency_hz"], "s--", label="Table 5 set")
axes[2].set(xlabel="root angle (deg)", ylabel="frequency (Hz)")
fig.tight_layout()
fig.savefig("mcalister_refit.png", dpi=120)
print("wrote mcalister_refit.png")
