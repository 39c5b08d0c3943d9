"""The Python bindings against the same published numbers as the Rust tests."""

import math
import pathlib

import numpy as np
import pytest

import stallfit

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_table7_case1_from_the_published_set():
    # Thesis Table 7, case 1 (alpha0 9.8, alphav 9.9, k 0.104): the analytical C_L harmonics
    # printed from the Table 5 parameters, C0 0.632, S1 0.688, C1 0.316, S2 0.121, C2 0.012
    # (the Rust tests' tolerance, 0.0025).
    h = stallfit.model(alpha0_deg=9.8, alphav_deg=9.9, k=0.104)
    thesis = [0.632, 0.688, 0.316, 0.121, 0.012]
    assert h["cl"].shape == (5,)
    assert np.all(np.abs(h["cl"] - thesis) < 0.0025), h["cl"]
    # The same through a fit file read from disk.
    fit = stallfit.Fit.from_file(ROOT / "fits" / "chen1993-table5.toml")
    assert np.allclose(stallfit.model(9.8, 9.9, 0.104, fit=fit)["cl"], h["cl"], atol=1e-12)


def test_table1_pade_row():
    # Thesis Table 1, Pade row with the docs/ERRATA.md reading: 21.44 m/s, 13.55 Hz (printed
    # 13.56), k 0.278, divergence 20.82 (printed 20.83); tolerance 0.05.
    t = stallfit.flutter_linear()
    i = t["method"].index("pade")
    assert abs(t["flutter_speed_mps"][i] - 21.44) < 0.05
    assert abs(t["flutter_frequency_hz"][i] - 13.55) < 0.05
    assert abs(t["k"][i] - 0.278) < 0.001
    assert abs(t["divergence_speed_mps"][i] - 20.82) < 0.05
    # The printed values ride along for the thesis wing.
    assert t["table1_flutter_speed_mps"][i] == pytest.approx(21.44)


def test_boundary_at_zero_root_angle_is_the_hbm_row():
    # At root angle 0 the 1-deg cycle stays below stall: Table 1's HBM row, 21.70 m/s and
    # 12.95 Hz (tolerance 0.05), as the Rust test of the onset asserts.
    b = stallfit.flutter_boundary([0.0], amplitude_deg=1.0)
    assert b["branch"] == ["torsion"]
    assert abs(b["speed_mps"][0] - 21.70) < 0.05
    assert abs(b["frequency_hz"][0] - 12.95) < 0.05


def test_a_numpy_loop_round_trips_through_harmonics():
    # A loop built from known harmonics on a uniform and on an uneven phase grid: the
    # extraction returns them (exact for the FFT and least-squares paths alike, 1e-10).
    known = np.array([0.6, 0.7, 0.3, 0.12, -0.02])

    def series(phase_deg):
        p = np.radians(phase_deg)
        return known[0] + known[1] * np.sin(p) + known[2] * np.cos(p) + known[3] * np.sin(2 * p) + known[4] * np.cos(2 * p)

    uniform = np.arange(3 * 64) * 360.0 / 64
    rng = np.random.default_rng(3)
    uneven = np.sort(rng.uniform(0, 3 * 360.0, 300))
    for phase in (uniform, uneven):
        alpha = 9.8 + 9.9 * np.sin(np.radians(phase))
        h = stallfit.harmonics(phase_deg=phase, values={"cl": series(phase)}, alpha_deg=alpha)
        assert np.allclose(h["cl"], known, atol=1e-10), h["cl"]


def test_the_model_loop_gives_back_its_own_harmonics():
    # model -> a sampled loop -> harmonics: the two-harmonic model series comes back.
    h = stallfit.model(14.7, 14.0, 0.104)["cl"]
    phase = np.arange(2 * 48) * 7.5
    p = np.radians(phase)
    loop = h[0] + h[1] * np.sin(p) + h[2] * np.cos(p) + h[3] * np.sin(2 * p) + h[4] * np.cos(2 * p)
    back = stallfit.harmonics(phase_deg=phase, values=loop)["value"]
    assert np.allclose(back, h, atol=1e-10)


def test_refit_of_the_bundled_loops_recovers_the_published_set():
    # The bundled loops are synthesized from the published set (data/synthetic/make.sh);
    # refitting their harmonics recovers its stall angle (10 deg) within 0.5 deg.
    files = sorted((ROOT / "data" / "synthetic").glob("table6_case*.csv"))
    ks = {"1": 0.104, "2": 0.151, "3": 0.253, "4": 0.104, "5": 0.153, "6": 0.104}
    rows = {c: [] for c in ["case", "coefficient", "alpha0_deg", "alphav_deg", "k", "c0", "s1", "c1", "s2", "c2"]}
    for f in files:
        case = f.stem[-1]
        t = stallfit.harmonics_of_files([f], k=ks[case])
        for i, coefficient in enumerate(t["coefficient"]):
            rows["case"].append(case)
            rows["coefficient"].append(coefficient)
            rows["k"].append(ks[case])
            for c in ["alpha0_deg", "alphav_deg", "c0", "s1", "c1", "s2", "c2"]:
                rows[c].append(float(t[c][i]))
    fit = stallfit.Fit.refit(rows)
    assert abs(fit.parameters["cl"]["alpha1_deg"] - 10.0) < 0.5
    assert set(fit.verdict) == {"cl", "cm"}
    before, after = fit.residuals["cl"]
    assert after <= before + 1e-12
    assert math.isfinite(fit.standard_errors["cl"]["alpha1"])


def test_errors_carry_the_command_line_message():
    with pytest.raises(stallfit.StallfitError, match="angles must lie within"):
        stallfit.model(95.0, 5.0, 0.1)
    with pytest.raises(stallfit.StallfitError, match="missing.toml"):
        stallfit.Fit.from_file("missing.toml")


def test_tables_are_dicts_of_columns():
    t = stallfit.lco_branch(10.0, max_amplitude_deg=4.0)
    n = len(t["speed_mps"])
    assert n >= 2
    assert all(len(v) == n for v in t.values())
    assert t["speed_mps"].dtype == np.float64


def test_simulate_settles_on_the_harmonic_balance_cycle():
    # The time domain checks the harmonic balance (README: 1 % in amplitude at 5-15 deg root
    # angle): at 10 deg root angle, at the speed of the branch's 9-deg cycle, the wing started
    # at rest settles at that amplitude (2 %) and frequency (0.5 %).
    b = stallfit.lco_branch(10.0, max_amplitude_deg=12.0)
    i = int(np.argmin(np.abs(b["amplitude_deg"] - 9.0)))
    r = stallfit.simulate(10.0, float(b["speed_mps"][i]), history=True)
    assert r["settled"] == ["settled"]
    assert abs(r["amplitude_deg"][0] / b["amplitude_deg"][i] - 1) < 0.02
    assert abs(r["frequency_hz"][0] / b["frequency_hz"][i] - 1) < 0.005
    h = r["history"]
    assert len(h["time_s"]) == len(h["alpha_deg"]) > 100


def test_the_1_deg_boundary_follows_the_chapter_4_trends():
    # Chapter 4 / Figure 12, as the Rust test asserts: along the 1-deg boundary from 1 to 15 deg
    # root angle the speed falls and the frequency rises toward the 24.6 Hz torsion frequency
    # (Table 4: omega_alpha = 154.6 rad/s); every point a torsion cycle of 1 deg amplitude.
    angles = list(range(1, 16, 2))
    b = stallfit.flutter_boundary(angles, amplitude_deg=1.0)
    assert np.allclose(b["root_angle_deg"], angles, atol=1e-9)
    assert all(k == "torsion" for k in b["branch"])
    assert np.all(np.diff(b["speed_mps"]) < 0)
    assert np.all(np.diff(b["frequency_hz"]) > 0)
    assert 20.0 < b["frequency_hz"][-1] < 24.7


def test_cycles_carry_their_stability():
    # README "Which limit cycles are real": at root angle 10 deg the 8-deg cycle is stable (the
    # time domain settles back onto it), at 1 deg every cycle is unstable; the stability
    # columns are booleans and numbers, and stability=False leaves them empty.
    b = stallfit.lco_branch(10.0, max_amplitude_deg=8.0)
    i = int(np.argmin(np.abs(b["amplitude_deg"] - 8.0)))
    assert b["stable"][i] is True
    assert b["floquet_max_abs"][i] < 1.0
    assert abs(b["orbit_amplitude_deg"][i] / 8.0 - 1) < 0.01
    one = stallfit.lco_branch(1.0, max_amplitude_deg=6.0)
    assert not any(one["stable"])
    assert all(s == "unstable" for s in one["stability"])
    quiet = stallfit.lco_branch(1.0, max_amplitude_deg=2.0, stability=False)
    assert all(s is None for s in quiet["stable"])
