"""Full-cycle simulation: against scipy.signal.lsim, the energy audit, determinism, convergence, the metrics."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import scipy.signal

from ehsa.cycles import DrivingCycle, load_cycle
from ehsa.designs import DESIGNS
from ehsa.harvesters import PAPER_DESIGNS, ViscousDamper
from ehsa.loads import RectifierBattery
from ehsa.metrics import WK_PARAMETERS
from ehsa.simulation import StatesNotKeptError, simulate
from ehsa.vehicle import TWIZY_45

DEVICES = dict(DESIGNS, viscous=ViscousDamper(1500.0))  # the five families and the damper they replace


@pytest.fixture(scope="module")
def wltc_slice():
    # the first 120 s of the Medium phase: accelerations, braking, a stop
    return load_cycle("wltc_class3b").slice(589.0, 709.0)


@pytest.mark.parametrize("key", list(DEVICES))
def test_matches_scipy_lsim_on_a_short_record(key):
    cyc = load_cycle("wltc_class3b").slice(600.0, 610.0)
    r = simulate(TWIZY_45, DEVICES[key], cyc, seed=3, sample_rate=500)
    ss = r.model.to_state_space()
    _, y, _ = scipy.signal.lsim(ss, r.inputs, r.time - r.time[0], X0=r.initial_state, interp=True)
    scale = np.abs(y).max(axis=0) + 1e-300
    assert np.max(np.abs(r.outputs - y) / scale) < 1e-9


@pytest.mark.parametrize("key", list(DEVICES))
def test_energy_audit_closes(key, wltc_slice):
    r = simulate(TWIZY_45, DEVICES[key], wltc_slice, seed=1)
    a = r.energy_audit()
    assert a["road_input"] > 0
    assert abs(a["relative_residual"]) < 1e-3
    # the energy balance has the right parts: what an ideal device dissipates is all electrical
    if key in ("ball_screw", "rack_pinion"):
        assert a["mechanical_loss"] == pytest.approx(0.0, abs=1e-9 * a["road_input"])
        assert a["harvested"] / (a["harvested"] + a["copper_loss"]) == pytest.approx(
            DEVICES[key].load_resistance / DEVICES[key].total_resistance, rel=1e-9
        )


def test_energy_audit_with_lossy_transmission(wltc_slice):
    from dataclasses import replace

    lossy = replace(PAPER_DESIGNS["rack_pinion"], efficiency=0.9, gearbox_efficiency=0.95)
    a = simulate(TWIZY_45, lossy, wltc_slice, seed=1).energy_audit()
    assert a["mechanical_loss"] > 0.05 * a["road_input"]
    assert abs(a["relative_residual"]) < 1e-3


def test_mean_powers_table(wltc_slice):
    r = simulate(TWIZY_45, PAPER_DESIGNS["cable_drive"], wltc_slice, seed=2)
    mp = r.mean_powers()
    assert list(mp.index) == ["FL", "FR", "RL", "RR"]
    for col in ("harvested", "copper_loss", "mechanical_loss", "dissipated", "energy_Wh", "Wh_per_km"):
        assert col in mp
    # dissipated = harvested + losses + d/dt(stored), whose mean is small over 120 s
    parts = mp[["harvested", "copper_loss", "mechanical_loss", "cable_loss"]].sum(axis=1)
    np.testing.assert_allclose(mp["dissipated"], parts, rtol=0.02)
    # energy and energy per km are consistent with the distance driven
    km = (r.position[-1] - r.position[0]) / 1000
    np.testing.assert_allclose(mp["Wh_per_km"] * km, mp["energy_Wh"])
    # moving-only mean is larger than the mean over all the time (there is a stop)
    assert (mp["harvested"] > r.mean_powers(moving_only=False)["harvested"]).all()


def test_viscous_damper_dissipates_c_v_squared(wltc_slice):
    r = simulate(TWIZY_45, ViscousDamper(1500.0), wltc_slice, seed=0)
    v = r["strut_velocity_FR"]
    assert r.mean_powers(moving_only=False).loc["FR", "dissipated"] == pytest.approx(1500.0 * np.mean(v**2))
    assert r.mean_powers().loc["FR", "harvested"] == 0.0


def test_same_seed_is_bit_identical_and_seed_matters(wltc_slice):
    h = PAPER_DESIGNS["ball_screw"]
    a = simulate(TWIZY_45, h, wltc_slice, seed=7)
    b = simulate(TWIZY_45, h, wltc_slice, seed=7)
    c = simulate(TWIZY_45, h, wltc_slice, seed=8)
    assert np.array_equal(a.outputs, b.outputs)
    assert not np.array_equal(a.outputs, c.outputs)


def test_stops_stop_the_harvest():
    cyc = DrivingCycle(time=np.array([0.0, 20.0, 25.0, 60.0]), speed=np.array([15.0, 15.0, 0.0, 0.0]), name="stop")
    r = simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], cyc, seed=0, pitch_from_acceleration=False)
    p = r.power_series()["harvested_FL"].to_numpy()
    late = r.time > 50.0  # 25 s after stopping: free vibration has died out (slowest mode ~1 s)
    assert p[late].max() < 1e-6 * p[r.time < 20].mean()


def test_sample_rate_convergence(wltc_slice):
    # the default rate was chosen so that doubling it changes mean powers by < 0.5 %
    h = PAPER_DESIGNS["cable_drive"]
    p1 = simulate(TWIZY_45, h, wltc_slice, seed=4).mean_powers()["harvested"]
    p2 = simulate(TWIZY_45, h, wltc_slice, seed=4, sample_rate=1000.0).mean_powers()["harvested"]
    np.testing.assert_allclose(p1, p2, rtol=5e-3)


def test_paper_convention_runs_and_differs(wltc_slice):
    h = PAPER_DESIGNS["rack_pinion"]
    phys = simulate(TWIZY_45, h, wltc_slice, seed=0)
    pap = simulate(TWIZY_45, h, wltc_slice, seed=0, wheel_input="paper")
    assert pap.meta["wheel_input"] == "paper"
    assert not np.allclose(phys["road_FL"], pap["road_FL"])
    # paper convention: FR is FL delayed by 0.1 s
    k = int(round(0.1 * pap.sample_rate))
    np.testing.assert_allclose(pap["road_FR"][k:], pap["road_FL"][:-k], atol=1e-12)


def test_quarter_car():
    q = TWIZY_45.quarter("FL")
    cyc = load_cycle("wltc_class3b").slice(600.0, 660.0)
    r = simulate(q, PAPER_DESIGNS["ball_screw"], cyc, seed=0)
    assert list(r.mean_powers().index) == ["Q"]
    assert abs(r.energy_audit()["relative_residual"]) < 1e-3


def test_to_pandas_and_replay_inputs(wltc_slice):
    r = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], wltc_slice, seed=5)
    df = r.to_pandas()
    assert df.index.name == "time_s"
    assert {"bounce", "pitch", "roll", "road_RR", "speed"} <= set(df.columns)
    again = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], wltc_slice, road=r.inputs[:, :4])
    np.testing.assert_array_equal(again.outputs, r.outputs)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(sample_rate=0.0), "sample_rate must be positive"),
        (dict(road_class="Z"), "unknown road_class .Z.; valid values are: A, B"),
        (dict(wheel_input="diagonal"), "unknown wheel_input .diagonal."),
        (dict(road=np.zeros((3, 4))), "road must have shape"),
    ],
)
def test_bad_input(kw, match, wltc_slice):
    with pytest.raises(ValueError, match=match):
        simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], wltc_slice, **kw)


# -- the arguments: clear errors naming them, before anything is allocated (issue 11) ----------


def test_a_cycle_name_is_loaded(wltc_slice):
    by_name = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], "WLTC3b", sample_rate=250)
    assert by_name.meta["cycle"] == "wltc_class3b" and by_name.time[-1] == pytest.approx(1800.0)


@pytest.mark.parametrize(
    "kw, error, match",
    [
        (dict(sample_rate="500"), TypeError, r"sample_rate must be a number \(Hz\), got '500' \(str\)"),
        (dict(sample_rate=None), TypeError, "sample_rate must be a number"),
        (dict(sample_rate=True), TypeError, "sample_rate must be a number"),
        (dict(sample_rate=float("nan")), ValueError, "sample_rate must be positive and finite"),
        (dict(pitch_from_acceleration="no"), TypeError, "pitch_from_acceleration must be True or False"),
        (dict(seed=-1), ValueError, "seed must be a non-negative int"),
        (dict(band=(0.01, 2.83)), TypeError, "band must be a RoadBand"),
    ],
    ids=["str-rate", "none-rate", "bool-rate", "nan-rate", "str-pitch", "seed", "band"],
)
def test_argument_types_are_named(kw, error, match, wltc_slice):
    with pytest.raises(error, match=match):
        simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], wltc_slice, **kw)


@pytest.mark.parametrize("cycle, error, match", [
    (12, TypeError, "cycle must be a DrivingCycle or the name of a shipped cycle, got int"),
    ("wltc_class4", ValueError, "unknown cycle name 'wltc_class4'"),
])
def test_a_bad_cycle_is_named(cycle, error, match):
    with pytest.raises(error, match=match):
        simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], cycle)


@pytest.mark.parametrize("wheel_input", ["paper", "physical"])
@pytest.mark.parametrize("rate", [5.0, 10.0, 100.0])
def test_a_rate_that_cannot_resolve_the_road_is_refused_in_both_conventions(rate, wheel_input):
    # Before issue 11 the paper convention returned 6.05 W at 10 Hz and 2.12 W at 5 Hz (71.3 W at 500 Hz).
    with pytest.raises(ValueError, match=r"sample_rate=.* Hz is too low .* at least twice that, 206.4 Hz"):
        simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], load_cycle("wltc_class3b"), sample_rate=rate,
                 wheel_input=wheel_input)


def test_a_cycle_in_km_h_warns_and_is_refused_at_the_default_rate():
    # 130 "m/s": 1485 W in the paper convention before issue 11, without a word
    with pytest.warns(UserWarning, match="did you pass km/h"):
        cycle = DrivingCycle(time=[0.0, 60.0], speed=[130.0, 130.0], name="kmh")
    with pytest.raises(ValueError, match="top speed 130 m/s"):
        simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], cycle, wheel_input="paper")


def test_a_run_that_cannot_fit_in_memory_is_refused_before_allocating(wltc_slice):
    # 1 MHz over the whole cycle: numpy's "Unable to allocate 67.1 GiB" before issue 11
    with pytest.raises(ValueError, match=r"sample_rate=1e\+06 Hz over the 1800 s .* 1,800,000,001 samples: "
                                         r"the simulation would need about .* GB of memory"):
        simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], "wltc_class3b", sample_rate=1e6)


# -- the metric methods against the definitions, in plain numpy --------------------------------

LOSSY = replace(PAPER_DESIGNS["rack_pinion"], efficiency=0.9, gearbox_efficiency=0.95)
LOSSY_CABLE = replace(PAPER_DESIGNS["cable_drive"], efficiency=0.92)
METRIC_CASES = {
    **DEVICES,
    "lossy_rack_pinion": LOSSY,  # m_eq != m_ideal and n k_i / eta != n k_e: mechanical losses
    "lossy_cable": LOSSY_CABLE,
    "mixed": {"FL": PAPER_DESIGNS["cable_drive"], "FR": ViscousDamper(900.0), "RL": LOSSY,
              "RR": PAPER_DESIGNS["ball_screw"]},
}


def _wk(f):
    """W_k(f) (complex) from ISO 2631-1 Annex A's four factors, written out again here."""
    p = WK_PARAMETERS
    s = 2j * np.pi * f
    w = {k: 2 * np.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    h = (s**2 / (s**2 + s * w["f1"] / p["Q1"] + w["f1"] ** 2)
         * w["f2"] ** 2 / (s**2 + s * w["f2"] / p["Q1"] + w["f2"] ** 2)
         * (1 + s / w["f3"]) / (1 + s / (p["Q4"] * w["f4"]) + s**2 / w["f4"] ** 2)
         * (s**2 + s * w["f5"] / p["Q5"] + w["f5"] ** 2) / (s**2 + s * w["f6"] / p["Q6"] + w["f6"] ** 2))
    return h


def _fft_weighted(acc, fs):
    """ISO 2631-1 a_w(t) of a record taken as periodic: the weighting applied on the full DFT (numpy only)."""
    n = acc.size
    f = np.fft.fftfreq(n, d=1.0 / fs)
    wk = _wk(np.abs(f))
    wk = np.where(f < 0, np.conj(wk), wk)  # W(-f) = conj W(f): a real filter
    if n % 2 == 0:
        wk[n // 2] = wk[n // 2].real  # the Nyquist bin of a real record is weighted by Re W
    aw_t = np.fft.ifft(np.fft.fft(acc) * wk)
    assert np.max(np.abs(aw_t.imag)) < 1e-9 * np.max(np.abs(aw_t.real))
    return aw_t.real


def _exact_weighted(r, label="bounce_acceleration"):
    """a_w(t) of the model's continuous acceleration ``label``, exactly: the model followed by the analog W_k.

    ISO 2631-1 Annex A's four factors, each a scipy transfer function turned into a state-space section
    (``scipy.signal.tf2ss``), are put in series behind the output, and the whole continuous system is
    propagated by ``scipy.signal.lsim`` on the run's first-order-hold input (exact for it), the filter at
    rest under the initial acceleration.
    """
    p = WK_PARAMETERS
    w = {k: 2 * np.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    factors = [([1.0, 0.0, 0.0], [1.0, w["f1"] / p["Q1"], w["f1"] ** 2]),
               ([w["f2"] ** 2], [1.0, w["f2"] / p["Q1"], w["f2"] ** 2]),
               ([1.0 / w["f3"], 1.0], [1.0 / w["f4"] ** 2, 1.0 / (p["Q4"] * w["f4"]), 1.0]),
               ([1.0, w["f5"] / p["Q5"], w["f5"] ** 2], [1.0, w["f6"] / p["Q6"], w["f6"] ** 2])]
    m = r.model
    i = m.output_labels.index(label)
    A, B, C, D = m.A, m.B, m.C[i][None], m.D[i][None]
    nx = A.shape[0]
    for num, den in factors:
        a, b, c, d = scipy.signal.tf2ss(num, den)
        n0 = A.shape[0]
        A = np.block([[A, np.zeros((n0, a.shape[0]))], [b @ C, a]])
        B = np.vstack([B, b @ D])
        C, D = np.hstack([d @ C, c]), d @ D
    xf0 = -np.linalg.solve(A[nx:, nx:], A[nx:, :nx] @ r.initial_state + B[nx:] @ r.inputs[0])
    _, y, _ = scipy.signal.lsim((A, B, p["K"] * C, p["K"] * D), r.inputs, r.time - r.time[0],
                                X0=np.concatenate([r.initial_state, xf0]), interp=True)
    return y


def _plain_metrics(r, moving_only=True):
    """mean_powers and ride_metrics from their definitions: every output from y = C x + D u, numpy only.

    The W_k-weighted acceleration is the exact response of the analog weighting to the model's continuous
    body acceleration (:func:`_exact_weighted`).
    """
    m = r.model
    y = r.states @ m.C.T + r.inputs @ m.D.T

    def out(label):
        return y[:, m.output_labels.index(label)]

    mask = r.speed > 1e-3 if moving_only else np.ones(r.time.size, bool)
    dt = 1.0 / r.sample_rate
    km = (r.position[-1] - r.position[0]) / 1000.0
    powers = {}
    for info in m.corner_info:
        c = info.corner
        i, v, f = out(f"current_{c}"), out(f"strut_velocity_{c}"), out(f"device_force_{c}")
        vd, ad = out(f"drive_velocity_{c}"), out(f"drive_acceleration_{c}")
        terms = {
            "harvested": info.load_resistance * i**2,
            "copper_loss": info.internal_resistance * i**2,
            "mechanical_loss": (info.reflected_mass - info.ideal_mass) * ad * vd
            + (info.force_constant - info.emf_constant) * i * vd,
            "cable_loss": info.series_damping * (v - vd) ** 2 if info.has_drive_dof else 0 * v,
            "viscous_loss": info.viscous_damping * v**2,
            "dissipated": f * v,
        }
        row = {k: p[mask].mean() for k, p in terms.items()}
        h = terms["harvested"]
        row["energy_Wh"] = dt * (h.sum() - 0.5 * (h[0] + h[-1])) / 3600.0  # trapezoid, whole run
        row["Wh_per_km"] = row["energy_Wh"] / km
        powers[c] = row
    acc = out("bounce_acceleration")
    aw_t = _exact_weighted(r)
    ride = {"cog_aw": np.sqrt(np.mean(aw_t**2)), "cog_vdv": (np.sum(aw_t**4) * dt) ** 0.25,
            "cog_rms": np.sqrt(np.mean(acc**2)), "cog_peak": np.max(np.abs(acc))}
    # the static tyre load: the car's, and the weight of what each corner's device adds to its wheel and body
    carried = [getattr(d, "added_unsprung_mass", 0.0) + getattr(d, "added_sprung_mass", 0.0) for d in m.devices]
    static = m.vehicle.static_tire_load + 9.80665 * np.array(carried)
    for j, c in enumerate(m.corners):
        ride[f"tire_load_ratio_{c}"] = np.sqrt(np.mean(out(f"tire_force_{c}") ** 2)) / static[j]
    for c in m.corners:
        k = m.output_labels.index(f"strut_displacement_{c}")
        travel = out(f"strut_displacement_{c}") - m.C[k] @ r.initial_state
        ride[f"travel_rms_{c}"] = np.sqrt(np.mean(travel**2))
        ride[f"travel_peak_{c}"] = np.max(np.abs(travel))
    return powers, ride


@pytest.mark.parametrize("key", list(METRIC_CASES))
@pytest.mark.parametrize("moving_only", [True, False])
def test_mean_powers_follow_their_definitions(key, moving_only):
    # 40 s of WLTC class 3b from a stop (585-605 s) to 12.5 m/s: the last sample's power is not
    # negligible, as the trapezoidal energy's end correction must be
    cyc = load_cycle("wltc_class3b").slice(585.0, 625.0)
    r = simulate(TWIZY_45, METRIC_CASES[key], cyc, seed=4, sample_rate=400.0, wheel_input="paper")  # > 2 x the hydraulic mode (155 Hz)
    assert r.moving.any() and not r.moving.all()
    want, _ = _plain_metrics(r, moving_only)
    got = r.mean_powers(moving_only=moving_only)
    assert list(got.columns) == ["harvested", "copper_loss", "mechanical_loss", "cable_loss", "viscous_loss",
                                 "dissipated", "energy_Wh", "Wh_per_km"]
    for c, row in want.items():
        for col, value in row.items():
            assert got.loc[c, col] == pytest.approx(value, rel=1e-11, abs=1e-12 * abs(want[c]["dissipated"])), (c, col)
    if key.startswith("lossy"):
        assert (got["mechanical_loss"] > 0).all()


@pytest.mark.parametrize("key", ["ball_screw", "cable_drive", "viscous", "mixed", "linear_electromagnetic"])
@pytest.mark.parametrize("duration, rate", [(30.0, 200.0), (31.0, 199.0)])  # 6001 and 6170 samples
def test_ride_metrics_follow_their_definitions(key, duration, rate):
    cyc = load_cycle("us06").slice(100.0, 100.0 + duration)
    r = simulate(TWIZY_45, METRIC_CASES[key], cyc, seed=2, sample_rate=rate)
    assert r.time.size == round(duration * rate) + 1
    _, want = _plain_metrics(r)
    got = r.ride_metrics()
    assert set(want) | {"tire_load_ratio_max", "travel_rms_max", "travel_peak_max"} == set(got.index)
    for k, value in want.items():
        # the streaming W_k filter is exact for a cubic Hermite input: its error is the interpolation's,
        # (2 pi f dt)^4 / 720 at frequency f (0.7 % at the cable drive's 48 Hz cable mode at 200 Hz, whose
        # weighted share is small); at the default 500 Hz it is within 1.1e-5 on full cycles
        tol = 5e-4 if k in ("cog_aw", "cog_vdv") else 1e-10
        assert got[k] == pytest.approx(value, rel=tol), k
    # and within 0.5 % of the FFT definition (the record taken as periodic, here from mid-drive to mid-drive)
    fft = _fft_weighted(r["bounce_acceleration"], rate)
    assert got["cog_aw"] == pytest.approx(np.sqrt(np.mean(fft**2)), rel=5e-3)
    assert got["cog_vdv"] == pytest.approx((np.sum(fft**4) / rate) ** 0.25, rel=5e-3)
    assert got["travel_peak_max"] == max(want[f"travel_peak_{c}"] for c in r.corners)
    unweighted = r.ride_metrics(weighted=False)
    assert "cog_aw" not in unweighted and "cog_vdv" not in unweighted
    assert unweighted.to_dict() == got.drop(["cog_aw", "cog_vdv"]).to_dict()


@pytest.mark.parametrize("key", ["rack_pinion", "cable_drive", "hydraulic"])
def test_weighted_metrics_of_a_cycle_from_rest_to_rest_agree_with_the_fft_definition(key):
    # a whole cycle starts and ends at rest, so the causal filter and the FFT's periodic record see one
    # signal: they differ by what the samples miss of the continuous acceleration (a geared device passes
    # the road's content up to Nyquist to the body through its reflected mass)
    cyc = load_cycle("wltc_class3b").slice(0.0, 200.0)
    r = simulate(TWIZY_45, DESIGNS[key], cyc, seed=5)
    got = r.ride_metrics()
    fft = _fft_weighted(r["bounce_acceleration"], r.sample_rate)
    assert got["cog_aw"] == pytest.approx(np.sqrt(np.mean(fft**2)), rel=1e-3)
    assert got["cog_vdv"] == pytest.approx((np.sum(fft**4) / r.sample_rate) ** 0.25, rel=1e-3)
    exact = _exact_weighted(r)
    assert got["cog_aw"] == pytest.approx(np.sqrt(np.mean(exact**2)), rel=2e-5)


def test_seat_metrics_are_those_of_the_body_acceleration_there():
    r = simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], load_cycle("us06").slice(100.0, 130.0), seed=2,
                 sample_rate=200.0)
    x, y = 0.4, 0.25
    a = r["bounce_acceleration"] - x * r["pitch_acceleration"] + y * r["roll_acceleration"]
    got = r.ride_metrics(seat=(x, y))
    assert got["seat_rms"] == pytest.approx(np.sqrt(np.mean(a**2)), rel=1e-12)
    assert got["seat_peak"] == pytest.approx(np.max(np.abs(a)), rel=1e-12)
    seat_exact = _exact_weighted(r, "bounce_acceleration") - x * _exact_weighted(r, "pitch_acceleration") \
        + y * _exact_weighted(r, "roll_acceleration")  # W_k is linear
    assert got["seat_aw"] == pytest.approx(np.sqrt(np.mean(seat_exact**2)), rel=5e-4)
    assert got["seat_aw"] != got["cog_aw"]
    assert {"seat_aw", "seat_vdv"}.isdisjoint(r.ride_metrics(seat=(x, y), weighted=False).index)
    # a seat given to simulate is computed in the run's pass: the same numbers
    given = simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], load_cycle("us06").slice(100.0, 130.0), seed=2,
                     sample_rate=200.0, seats=[(x, y)])
    assert given.ride_metrics(seat=(x, y)).equals(got)


def test_metrics_of_a_quarter_car_follow_their_definitions():
    q = TWIZY_45.quarter("RL")
    r = simulate(q, PAPER_DESIGNS["cable_drive"], load_cycle("wltc_class3b").slice(560.0, 600.0), seed=1,
                 sample_rate=200.0)
    powers, ride = _plain_metrics(r)
    got = r.mean_powers()
    for col, value in powers["Q"].items():
        assert got.loc["Q", col] == pytest.approx(value, rel=1e-11), col
    rm = r.ride_metrics()
    for k, value in ride.items():
        assert rm[k] == pytest.approx(value, rel=5e-4 if k in ("cog_aw", "cog_vdv") else 1e-10), k


# -- streaming runs (keep_states=False) ---------------------------------------------------------------


def _summaries(r, seat=None):
    return r.mean_powers(), r.mean_powers(moving_only=False), r.ride_metrics(seat=seat), r.energy_audit()


@pytest.mark.parametrize("key", list(METRIC_CASES))
@pytest.mark.parametrize("window", [(585.0, 625.0), (600.0, 603.0)])  # the one-pass and the two-pass schemes
@pytest.mark.parametrize("threads", [1, 2])  # the walk on one thread, and as a pipeline of two
def test_a_streaming_run_has_the_summaries_of_the_kept_one_to_the_bit(key, window, threads):
    import numba

    cyc = load_cycle("wltc_class3b").slice(*window)
    kw = dict(seed=4, sample_rate=400.0, wheel_input="paper", seats=[(0.3, -0.2)])  # > 2 x the hydraulic mode
    kept = simulate(TWIZY_45, METRIC_CASES[key], cyc, **kw)
    before = numba.get_num_threads()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        streamed = simulate(TWIZY_45, METRIC_CASES[key], cyc, keep_states=False, **kw)
    finally:
        numba.set_num_threads(before)
    assert kept.states_kept and not streamed.states_kept
    for a, b in zip(_summaries(kept, (0.3, -0.2)), _summaries(streamed, (0.3, -0.2))):
        pd.testing.assert_series_equal(a, b, check_exact=True) if isinstance(a, pd.Series) else \
            pd.testing.assert_frame_equal(a, b, check_exact=True)
    np.testing.assert_array_equal(streamed.final_state, kept.final_state)
    assert streamed.n_samples == kept.time.size and streamed.distance == kept.position[-1] - kept.position[0]


def test_a_streaming_quarter_car_run_equals_the_kept_one():
    q = TWIZY_45.quarter("RR")
    cyc = load_cycle("us06").slice(50.0, 90.0)
    kept, streamed = (simulate(q, PAPER_DESIGNS["cable_drive"], cyc, seed=3, keep_states=k) for k in (True, False))
    for a, b in zip(_summaries(kept), _summaries(streamed)):
        assert a.equals(b)


def test_the_streaming_pass_of_the_full_state_recursion_equals_its_stored_trajectory():
    # the fallback for ill-conditioned modal forms: the same kernels on the full state
    from ehsa import lti
    from ehsa.simulation import _PassSpec, _drive

    cyc = load_cycle("wltc_class3b").slice(590.0, 650.0)
    r = simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], cyc, seed=1, sample_rate=200.0)
    m = r.model
    n = m.A.shape[0]
    disc = lti.discretize_foh(m.A, m.B, np.eye(n), np.zeros((n, m.B.shape[1])), 1.0 / r.sample_rate)
    u = _drive(TWIZY_45, cyc, 200.0, seed=1).u
    x = lti.propagate(disc, u, r.initial_state, method="loop")
    spec = _PassSpec.of(m, r.sample_rate)
    weight = r.moving.astype(float)
    stored = spec.over_states(x, u, weight, 1.0, r.initial_state)
    plan = lti._plan(disc, u, r.initial_state, "loop", lti.DEFAULT_MAX_COND)
    assert not plan.modal and not plan.one_pass
    streamed, final = spec.streaming(plan, weight, 1.0, r.initial_state)
    for k, v in stored.items():
        np.testing.assert_array_equal(np.asarray(streamed[k]), np.asarray(v), err_msg=k)
    np.testing.assert_array_equal(final, lti.propagate(disc, u, r.initial_state, method="loop",
                                                       return_final_state=True)[1])


def test_the_kinematics_of_a_cycle_are_computed_once_read_only_and_as_computed_afresh():
    from ehsa.cycles import uniform_kinematics
    from ehsa.simulation import _KINEMATICS, _KINEMATICS_SIZE, _kinematics

    cyc = load_cycle("us06").slice(100.0, 130.0)
    first = _kinematics(cyc, 250.0)
    again = _kinematics(load_cycle("us06").slice(100.0, 130.0), 250.0)  # an equal cycle, loaded again
    assert all(a is b for a, b in zip(first, again))
    for cached, fresh in zip(first, uniform_kinematics(cyc, 250.0)):
        assert not cached.flags.writeable
        np.testing.assert_array_equal(cached, fresh)
    other = _kinematics(cyc, 200.0)
    assert other[0].size != first[0].size
    for rate in (300.0, 350.0, 400.0):
        _kinematics(cyc, rate)
    assert len(_KINEMATICS) == _KINEMATICS_SIZE  # bounded
    r = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], cyc, seed=2, sample_rate=250.0)
    with pytest.raises(ValueError, match="read-only"):
        r.speed[0] = 1.0


def test_a_streaming_run_keeps_no_time_series_and_says_so():
    cyc = load_cycle("wltc_class3b").slice(589.0, 709.0)
    r = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], cyc, seed=0, keep_states=False, seats=[(0.2, 0.0)])

    def nbytes(obj):
        if isinstance(obj, np.ndarray):
            return obj.nbytes
        if isinstance(obj, dict):
            return sum(nbytes(v) for v in obj.values())
        if isinstance(obj, (tuple, list)):
            return sum(nbytes(v) for v in obj)
        return 0

    assert nbytes(r.__dict__) < 20_000  # summaries only: no array grows with the 60,001 samples
    for access in (lambda: r.states, lambda: r.inputs, lambda: r.time, lambda: r.speed, lambda: r.position,
                   lambda: r.outputs, lambda: r.moving, lambda: r["bounce"], lambda: r.series("current_FL"),
                   lambda: r.power_series(), lambda: r.to_pandas(), lambda: r.body_acceleration_at(0.1, 0.0),
                   lambda: r.ride_metrics(seat=(0.5, 0.0))):
        with pytest.raises(StatesNotKeptError, match="keep_states=False: its states were not kept"):
            access()
    assert "seat_aw" in r.ride_metrics(seat=(0.2, 0.0))
    assert "states not kept" in repr(r)
    with pytest.raises(TypeError, match="keep_states must be True or False"):
        simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], cyc, keep_states="no")
    with pytest.raises(ValueError, match="seat must be an"):
        simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], cyc, seats=[0.2])
    # the nonlinear simulator keeps its states: asking it to stream is an error, not silently ignored
    rectified = replace(PAPER_DESIGNS["ball_screw"], load=RectifierBattery(12.0, 0.7, 1.0))
    with pytest.raises(ValueError, match="keep_states=False streams the LTI path only"):
        simulate(TWIZY_45, rectified, cyc, keep_states=False)


def test_namespace_has_no_module_function_clash():
    # the module is ehsa.simulation; ehsa.simulate is the function, whatever is imported first
    import importlib
    import subprocess
    import sys

    import ehsa
    from ehsa import simulation

    assert ehsa.simulate is simulation.simulate
    assert ehsa.SimulationResult is simulation.SimulationResult
    assert callable(ehsa.simulate)
    code = ("import ehsa.simulation, ehsa; from ehsa.simulation import SimulationResult; "
            "assert callable(ehsa.simulate) and ehsa.simulation.SimulationResult is SimulationResult")
    subprocess.run([sys.executable, "-c", code], check=True)
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("ehsa.simulate")


def _ehsa_imports() -> dict[str, set[str]]:
    """Module -> the ehsa modules it imports (at the top or inside a function), read from the sources."""
    import ast
    from pathlib import Path

    import ehsa

    root = Path(ehsa.__file__).parent
    graph = {}
    for path in sorted(root.glob("*.py")):
        name = path.stem
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1 and node.module:  # from .x import ...
                    deps.add(node.module.split(".")[0])
                elif node.level == 1:  # from . import x
                    deps.update(alias.name for alias in node.names)
                elif node.module and node.module.split(".")[0] == "ehsa" and "." in node.module:
                    deps.add(node.module.split(".")[1])
            elif isinstance(node, ast.Import):
                deps.update(a.name.split(".")[1] for a in node.names if a.name.startswith("ehsa."))
        graph[name] = deps - {name}
    return graph


def test_no_import_cycle_inside_ehsa_and_the_layers_are_in_order():
    import ehsa

    graph = _ehsa_imports()
    graph.pop("__init__")
    state = {}

    def visit(module, path):
        if state.get(module) == "done":
            return
        assert state.get(module) != "open", f"import cycle: {' -> '.join(path + [module])}"
        state[module] = "open"
        for dep in sorted(graph.get(module, ())):
            visit(dep, path + [module])
        state[module] = "done"

    for module in sorted(graph):
        visit(module, [])
    # ehsa._MODULES lists the public modules in layer order: each imports only the ones before it
    order = list(ehsa._MODULES)
    assert set(order) == {m for m in graph if not m.startswith("_")}
    for k, module in enumerate(order):
        later = {d for d in graph[module] if not d.startswith("_")} - set(order[:k])
        assert not later, f"{module} imports {sorted(later)}, which come after it in ehsa._MODULES"


def test_every_public_module_is_in_the_api_reference():
    import re
    from pathlib import Path

    import ehsa

    book = Path(__file__).resolve().parents[1] / "book"
    pages = "".join(p.read_text(encoding="utf-8") for p in sorted((book / "api").glob("*.md")))
    documented = re.findall(r"^\.\. automodule:: ehsa\.(\w+)$", pages, flags=re.M)
    listed = re.findall(r"^   ehsa\.(\w+)$", (book / "api.md").read_text(encoding="utf-8"), flags=re.M)
    assert sorted(documented) == sorted(ehsa._MODULES)
    assert listed == list(ehsa._MODULES)  # the overview in layer order


def test_the_developer_chapter_maps_every_public_module_in_layer_order():
    import re
    from pathlib import Path

    import ehsa

    text = (Path(__file__).resolve().parents[1] / "book" / "developer.md").read_text(encoding="utf-8")
    section = text.split("\n## Package structure\n", 1)[1].split("\n## ", 1)[0]
    mapped = re.findall(r"\{py:mod\}`ehsa\.(\w+)`", section)
    assert mapped == list(ehsa._MODULES)
    # every private kernel module is named beside the module it serves
    kernels = sorted(p.stem for p in (Path(ehsa.__file__).parent).glob("_kernels_*.py"))
    assert sorted(re.findall(r"`(_kernels_\w+)\.py`", section)) == kernels


def test_no_public_name_is_also_a_module():
    import ehsa

    assert not set(ehsa._EXPORTS) & set(ehsa._MODULES)
    for name, module in ehsa._EXPORTS.items():
        assert module in ehsa._MODULES, name


@pytest.mark.parametrize("n", [2, 63, 64, 1000])
def test_pass_weighting_is_the_reference_recursion_to_the_bit(n):
    """The pass's W_k (blocks, forcing along the block, rotations in registers) is ``weighted_series``'s bits."""
    from ehsa._kernels_metrics import weighted_series
    from ehsa._kernels_simulation import LANES, weighted_block
    from ehsa.metrics import discrete_weighting

    fs = 500.0
    rng = np.random.default_rng(3)
    a, rate = rng.standard_normal(n), 50.0 * rng.standard_normal(n)
    dw = discrete_weighting(fs)
    nw = dw.output.size
    st, carry, q, wb, aw = np.zeros(nw), np.zeros(3), np.zeros((4, LANES)), np.zeros((nw, LANES)), np.zeros(LANES)
    out = np.empty(n)
    for k0 in range(0, n, LANES):
        L = min(LANES, n - k0)
        pad = np.zeros(LANES)
        ya, yj = pad.copy(), pad.copy()
        ya[:L], yj[:L] = a[k0 : k0 + L], rate[k0 : k0 + L]
        weighted_block(ya, yj, pad, L, k0, 1.0 / fs, dw.lam_real, dw.sigma, dw.omega, dw.forcing, dw.output,
                       dw.rest, st, carry, q, wb, aw)
        out[k0 : k0 + L] = aw[:L]
    ref = np.empty(n)
    weighted_series(a, (1.0 / fs) * rate, dw.lam_real, dw.sigma, dw.omega, dw.forcing, dw.output, dw.rest, ref)
    assert dw.lam_real.size == 0 and dw.sigma.size == 4  # the pass's fast path (four pole pairs) is the one tested
    np.testing.assert_array_equal(out, ref)
