"""The flutter boundary over uncertainty draws and a grid of wing designs, on Dask.

Each task is one flutter boundary (one wing, one parameter set drawn from the fit's
covariance, every root angle); a ``dask.distributed`` cluster runs them (a ``LocalCluster``
by default, or the scheduler at ``--scheduler ADDRESS``), and the 5th, 50th and 95th
percentiles of the onset speed at each root angle and wing are gathered and plotted. The same
sweep runs serially with ``--serial``; both give the same numbers, exactly.

    pip install ./python "dask[distributed]" matplotlib
    python python/examples/dask_sweep.py --draws 40 --plot band.png
"""

import argparse
import pathlib

import numpy as np

import stallfit

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIT = ROOT / "fits" / "naca0012-chen1993-refit.toml"
ANGLES = [float(a) for a in range(1, 16, 2)]


def wing_grid(scales=(0.9, 1.0, 1.1)):
    """The thesis wing with its torsional stiffness scaled: a dict of wing keys each."""
    base = stallfit.wing_parameters()
    grid = []
    for s in scales:
        w = dict(base)
        w["torsional_stiffness_n_rad"] = base["torsional_stiffness_n_rad"] * s
        grid.append((s, w))
    return grid


def onset_speeds(task):
    """One task: the torsion onset speed at every root angle (NaN where there is none)."""
    fit, wing, angles = task
    b = stallfit.flutter_boundary(angles, wing=wing, fit=fit, stability=False)
    # Angles come back through radians: matched to 1e-9 deg.
    found = {round(a, 9): u for a, u in zip(b["root_angle_deg"].tolist(), b["speed_mps"].tolist())}
    return [found.get(round(a, 9), float("nan")) for a in angles]


def tasks(draws, seed):
    fits = stallfit.Fit.from_file(FIT).draws(draws, seed)
    return [(f, w, ANGLES) for _, w in wing_grid() for f in fits]


def band(results, draws):
    """Per wing (rows of `draws` results): percentiles 5, 50, 95 at each angle."""
    import warnings

    r = np.array(results, dtype=float).reshape(-1, draws, len(ANGLES))
    with warnings.catch_warnings():
        # An angle where no draw has an onset has no percentile: NaN, said by the NaN.
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanpercentile(r, [5, 50, 95], axis=1)  # (3, wings, angles)


def sweep_serial(draws=20, seed=1):
    return band([onset_speeds(t) for t in tasks(draws, seed)], draws)


def sweep_dask(client, draws=20, seed=1):
    futures = client.map(onset_speeds, tasks(draws, seed), pure=False)
    return band(client.gather(futures), draws)


def plot(result, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, (scale, _) in enumerate(wing_grid()):
        line = ax.plot(ANGLES, result[1, i], label=f"torsional stiffness x {scale:.1f}")[0]
        ax.fill_between(ANGLES, result[0, i], result[2, i], color=line.get_color(), alpha=0.2)
    ax.set_xlabel("root angle of attack (deg)")
    ax.set_ylabel("flutter onset speed (m/s)")
    ax.set_title("Onset speed: median and 5-95 % band over the fit's uncertainty")
    ax.legend()
    fig.savefig(path, dpi=120, bbox_inches="tight")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scheduler", help="address of a dask scheduler (a LocalCluster if omitted)")
    p.add_argument("--workers", type=int, default=2, help="workers of the LocalCluster")
    p.add_argument("--draws", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--serial", action="store_true", help="run the sweep without Dask")
    p.add_argument("--plot", help="write the band figure here (needs matplotlib)")
    a = p.parse_args()
    if a.serial:
        result = sweep_serial(a.draws, a.seed)
    else:
        from dask.distributed import Client, LocalCluster

        if a.scheduler:
            with Client(a.scheduler) as client:
                result = sweep_dask(client, a.draws, a.seed)
        else:
            with LocalCluster(n_workers=a.workers, threads_per_worker=1) as cluster, Client(
                cluster
            ) as client:
                result = sweep_dask(client, a.draws, a.seed)
    for i, (scale, _) in enumerate(wing_grid()):
        print(f"torsional stiffness x {scale:.1f}: median onset (m/s) by root angle")
        for angle, p5, p50, p95 in zip(ANGLES, result[0, i], result[1, i], result[2, i]):
            print(f"  {angle:5.1f} deg: {p50:6.2f} ({p5:6.2f}-{p95:6.2f})")
    if a.plot:
        plot(result, a.plot)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
