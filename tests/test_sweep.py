"""Tests of ehsa.sweep: batched simulations, their one-pass metrics, the spectral batch and the sweep tables."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ehsa.cycles import load_cycle
from ehsa.harvesters import PAPER_DESIGNS, ViscousDamper
from ehsa.road import ROAD_CLASSES
from ehsa.simulation import simulate
from ehsa.powers import POWER_COLUMNS, POWER_TERMS
from ehsa.spectral import cycle_mean_powers
from ehsa.sweep import (
    BASELINE,
    POINT_KEYS,
    design_table,
    ProgressBar,
    SweepPoint,
    run_batch,
    spectral_batch,
    summarize,
    sweep_points,
)
from ehsa.vehicle import TWIZY_45

DESIGNS = {**PAPER_DESIGNS, "baseline": ViscousDamper(1500.0)}


@pytest.fixture(scope="module")
def window():
    """80 s of WLTC class 3b across a stop and the Low/Medium boundary (starts and stops included)."""
    return {"w": load_cycle("wltc_class3b").slice(560.0, 640.0)}


@pytest.fixture(scope="module")
def both(window):
    points = sweep_points(["w"], ["C"], [0, 1], ["physical", "paper"])
    fast = run_batch(DESIGNS, TWIZY_45, window, points, sample_rate=250.0)
    full = run_batch(DESIGNS, TWIZY_45, window, points, sample_rate=250.0, metrics="full")
    return fast, full


# -- points --------------------------------------------------------------------------------


def test_sweep_points_is_the_full_factorial_grouped_by_cycle():
    pts = sweep_points(["a", "b"], ["B", "C", "D"], [0, 7], ["physical", "paper"])
    assert len(pts) == 2 * 3 * 2 * 2
    assert len(set(pts)) == len(pts)
    assert [p.cycle for p in pts] == ["a"] * 12 + ["b"] * 12
    assert pts[0] == SweepPoint("a", "B", 0, "physical") and pts[1] == SweepPoint("a", "B", 7, "physical")


@pytest.mark.parametrize(
    "kwargs, named",
    [
        (dict(cycle="", road_class="C", seed=0, wheel_input="paper"), "cycle"),
        (dict(cycle="x", road_class="Z", seed=0, wheel_input="paper"), "road_class"),
        (dict(cycle="x", road_class="C", seed=-1, wheel_input="paper"), "seed"),
        (dict(cycle="x", road_class="C", seed=1.5, wheel_input="paper"), "seed"),
        (dict(cycle="x", road_class="C", seed=True, wheel_input="paper"), "seed"),
        (dict(cycle="x", road_class="C", seed=0, wheel_input="delayed"), "wheel_input"),
    ],
)
def test_bad_point_names_the_field(kwargs, named):
    with pytest.raises(ValueError, match=named):
        SweepPoint(**kwargs)


@pytest.mark.parametrize(
    "args, named",
    [
        (([], ["C"], [0], ["paper"]), "cycles"),
        ((["a"], ["C", "C"], [0], ["paper"]), "road_classes"),
        ((["a"], ["C"], [0, 0], ["paper"]), "seeds"),
        ((["a"], ["C"], [0], []), "wheel_inputs"),
    ],
)
def test_sweep_points_refuses_empty_or_repeated_values(args, named):
    with pytest.raises(ValueError, match=named):
        sweep_points(*args)


# -- the batch -----------------------------------------------------------------------------


def test_tables_are_tidy(both):
    fast, _ = both
    n_points, n_designs = 4, len(DESIGNS)
    assert len(fast.ride) == n_points * n_designs
    assert len(fast.per_corner) == n_points * n_designs * 4
    assert list(fast.per_corner.columns[:6]) == [*POINT_KEYS, "design", "corner"]
    assert set(POWER_COLUMNS) <= set(fast.per_corner.columns)
    assert not fast.per_corner.duplicated([*POINT_KEYS, "design", "corner"]).any()
    assert fast.meta["simulations"] == n_points * n_designs
    totals = fast.totals()
    assert len(totals) == n_points * n_designs
    one = fast.per_corner[(fast.per_corner["design"] == "rack_pinion") & (fast.per_corner["seed"] == 1)
                          & (fast.per_corner["wheel_input"] == "paper")]
    row = totals[(totals["design"] == "rack_pinion") & (totals["seed"] == 1) & (totals["wheel_input"] == "paper")]
    assert row["harvested"].item() == pytest.approx(one["harvested"].sum(), rel=1e-14)


def test_sweep_metrics_are_the_simulation_results_own(both):
    """"sweep" leaves out the VDV and the energy audit and rates cog_aw of a point's designs together: the
    shared columns must equal those of SimulationResult.mean_powers/ride_metrics ("full")."""
    fast, full = both
    keys = [*POINT_KEYS, "design", "corner"]
    a = fast.per_corner.set_index(keys)[list(POWER_COLUMNS)]
    b = full.per_corner.set_index(keys)[list(POWER_COLUMNS)]
    np.testing.assert_array_equal(a.to_numpy(), b.loc[a.index].to_numpy())
    shared = [c for c in fast.ride.columns if c in full.ride.columns and c not in (*POINT_KEYS, "design")]
    assert {"cog_aw", "tire_load_ratio_max", "travel_rms_max", "travel_peak_FL"} <= set(shared)
    others = [c for c in shared if c != "cog_aw"]
    np.testing.assert_array_equal(fast.ride[others].to_numpy(float), full.ride[others].to_numpy(float))
    np.testing.assert_allclose(fast.ride["cog_aw"], full.ride["cog_aw"], rtol=1e-12)
    assert {"cog_vdv", "energy_audit_relative_residual"} <= set(full.ride.columns) - set(fast.ride.columns)
    assert np.all(np.abs(full.ride["energy_audit_relative_residual"]) < 1e-3)


def test_harvesters_harvest_and_the_baseline_does_not(both):
    fast, _ = both
    t = fast.totals().set_index("design")
    assert (t.loc["baseline", "harvested"] == 0).all()
    for d in PAPER_DESIGNS:
        assert (t.loc[d, "harvested"] > 0).all()
        # the load takes only part of what the device dissipates (R_e / (R_i + R_e) at most)
        assert (t.loc[d, "harvested"] < t.loc[d, "dissipated"]).all()


def test_a_point_road_is_shared_by_all_designs_and_equals_its_seed(window):
    point = SweepPoint("w", "B", 3, "paper")
    calls = []
    ref = simulate(TWIZY_45, DESIGNS["baseline"], window["w"], road_class="B", seed=3, sample_rate=250.0,
                   wheel_input="paper")

    def roads(p):
        calls.append(p)
        return ref.inputs[:, :4]

    given = run_batch(DESIGNS, TWIZY_45, window, [point], sample_rate=250.0, roads=roads)
    generated = run_batch(DESIGNS, TWIZY_45, window, [point], sample_rate=250.0)
    assert calls == [point]
    pd.testing.assert_frame_equal(given.per_corner, generated.per_corner, check_exact=True)


def test_same_inputs_give_bit_identical_tables(window, both):
    fast, _ = both
    again = run_batch(DESIGNS, TWIZY_45, window, sweep_points(["w"], ["C"], [0, 1], ["physical", "paper"]),
                      sample_rate=250.0)
    pd.testing.assert_frame_equal(again.per_corner, fast.per_corner, check_exact=True)
    pd.testing.assert_frame_equal(again.ride, fast.ride, check_exact=True)


def test_without_the_pitch_moment_class_scales_powers_by_gd_and_leaves_ratios_unchanged(window):
    """Linear model driven by the road alone, same seed: class E's road is class C's times 4, its powers 16 times."""
    points = sweep_points(["w"], ["C", "E"], [2], ["physical", "paper"])
    res = run_batch(DESIGNS, TWIZY_45, window, points, sample_rate=250.0, pitch_from_acceleration=False)
    tab = summarize(res.per_corner, res.ride)["runs"].set_index(["design", "wheel_input", "road_class"])
    factor = ROAD_CLASSES["E"].gd_n0 / ROAD_CLASSES["C"].gd_n0
    assert factor == pytest.approx(16.0)
    for d in PAPER_DESIGNS:
        for w in ("physical", "paper"):
            c, e = tab.loc[(d, w, "C")], tab.loc[(d, w, "E")]
            assert e["harvested_W"] == pytest.approx(factor * c["harvested_W"], rel=1e-9)
            assert e["cog_aw_ratio"] == pytest.approx(c["cog_aw_ratio"], rel=1e-9)
            assert e["tire_load_ratio_max_ratio"] == pytest.approx(c["tire_load_ratio_max_ratio"], rel=1e-9)


def test_the_pitch_moment_adds_a_road_independent_harvest(window):
    """With the cycle's accelerations the harvest is g*R + sqrt(g)*X + A for road intensity g: a smoother
    road loses less than the G_d ratio, and the exact quadratic in sqrt(g) fits three classes' results."""
    points = sweep_points(["w"], ["A", "C", "E"], [2], ["paper"])
    res = run_batch({"rp": PAPER_DESIGNS["rack_pinion"]}, TWIZY_45, window, points, sample_rate=250.0)
    p = res.totals().set_index("road_class")["harvested"]
    g = {k: ROAD_CLASSES[k].gd_n0 / ROAD_CLASSES["C"].gd_n0 for k in "ACE"}
    assert p["A"] > p["C"] * g["A"]
    smooth = simulate(TWIZY_45, PAPER_DESIGNS["rack_pinion"], window["w"], sample_rate=250.0,
                      road=np.zeros((res.ride["samples"].iloc[0], 4)))
    a = smooth.total_mean_power()["harvested"]
    assert a > 0
    x = np.array([[g[k], np.sqrt(g[k]), 1.0] for k in "ACE"])
    coef = np.linalg.solve(x, p.loc[list("ACE")].to_numpy())
    assert coef[2] == pytest.approx(a, rel=1e-6)


@pytest.mark.parametrize(
    "change, named",
    [
        (dict(designs={}), "designs"),
        (dict(points=[]), "points"),
        (dict(points=[SweepPoint("nedc", "C", 0, "paper")]), "nedc"),
        (dict(points=[("w", "C", 0, "paper")]), "SweepPoint"),
        (dict(metrics="quick"), "metrics"),
        (dict(seat=(0.2, 0.3)), "seat"),
        (dict(sample_rate=0.0), "sample_rate"),
    ],
)
def test_run_batch_refuses_bad_input(window, change, named):
    kw = dict(designs=DESIGNS, vehicle=TWIZY_45, cycles=window, points=[SweepPoint("w", "C", 0, "paper")])
    kw.update(change)
    with pytest.raises(ValueError, match=named):
        run_batch(**kw)


def test_names_of_one_device_share_one_simulation_and_get_its_results(window, both):
    """A variant equal to another design (e.g. snapped to the configured value) is simulated once per point."""
    from dataclasses import replace

    twin = replace(PAPER_DESIGNS["rack_pinion"])  # an equal device, another object
    other = replace(PAPER_DESIGNS["rack_pinion"], load_resistance=6.2)
    designs = {**DESIGNS, "rp_twin": twin, "rp_other": other}
    assert twin == DESIGNS["rack_pinion"] and twin is not DESIGNS["rack_pinion"]
    points = sweep_points(["w"], ["C"], [0, 1], ["physical", "paper"])
    seen = []
    res = run_batch(designs, TWIZY_45, window, points, sample_rate=250.0,
                    progress=lambda done, total, msg: seen.append(msg))
    assert res.meta["simulations"] == 4 * len(designs)
    assert res.meta["simulated"] == 4 * (len(designs) - 1)
    assert res.meta["twins"] == {"rp_twin": "rack_pinion"}
    assert sum("not simulated again" in m for m in seen) == 4
    fast, _ = both
    keys = [*POINT_KEYS, "corner"]
    for table, key in ((res.per_corner, keys), (res.ride, list(POINT_KEYS))):
        mine = table[table["design"] == "rp_twin"].drop(columns="design").set_index(key)
        orig = table[table["design"] == "rack_pinion"].drop(columns="design").set_index(key)
        pd.testing.assert_frame_equal(mine, orig, check_exact=True)
    # the twin's results are those of its own simulation: the batch without it gives the same numbers
    ref = fast.per_corner[fast.per_corner["design"] == "rack_pinion"].reset_index(drop=True)
    got = res.per_corner[res.per_corner["design"] == "rp_twin"].reset_index(drop=True)
    np.testing.assert_array_equal(got[list(POWER_COLUMNS)].to_numpy(), ref[list(POWER_COLUMNS)].to_numpy())
    ref_aw = fast.ride.loc[fast.ride["design"] == "rack_pinion", "cog_aw"].to_numpy()
    np.testing.assert_allclose(res.ride.loc[res.ride["design"] == "rp_twin", "cog_aw"], ref_aw, rtol=1e-12)
    t = res.totals().set_index(["design", "seed", "wheel_input"])["harvested"]
    assert (t.loc["rp_other"] != t.loc["rack_pinion"]).all()


@pytest.mark.parametrize("metrics", ["sweep", "full"])
@pytest.mark.parametrize("pitch", [True, False])
def test_classes_superposed_from_two_propagations_equal_their_own_simulations(window, metrics, pitch):
    # the classes of one seed are one road scaled by powers of two: every class's runs from the responses to
    # the road alone and to the accelerations alone, equal to each class simulated alone to rounding
    points = sweep_points(["w"], ["A", "C", "E"], [3], ["physical", "paper"])
    designs = {"cable_drive": PAPER_DESIGNS["cable_drive"], "rp": PAPER_DESIGNS["rack_pinion"],
               "rp_twin": PAPER_DESIGNS["rack_pinion"], "baseline": ViscousDamper(1500.0)}
    kw = dict(sample_rate=250.0, metrics=metrics, pitch_from_acceleration=pitch,
              seat=(0.3, 0.1) if metrics == "full" else None)
    alone = run_batch(designs, TWIZY_45, window, points, **kw)
    superposed = run_batch(designs, TWIZY_45, window, points, superpose_classes=True, **kw)
    for got, want in ((superposed.per_corner, alone.per_corner), (superposed.ride, alone.ride)):
        assert list(got.columns) == list(want.columns)
        text = [c for c in want.columns if not pd.api.types.is_numeric_dtype(want[c]) or c == "seed"]
        pd.testing.assert_frame_equal(got[text], want[text])  # the same rows in the same order
        for c in (c for c in want.columns if c not in text and c != "energy_audit_relative_residual"):
            b = want[c].to_numpy(float)
            np.testing.assert_allclose(got[c].to_numpy(float), b, rtol=1e-12, atol=1e-13 * np.abs(b).max(), err_msg=c)
    if metrics == "full":  # the audit's residual is a small difference of large energies
        np.testing.assert_allclose(superposed.ride["energy_audit_relative_residual"],
                                   alone.ride["energy_audit_relative_residual"], rtol=1e-6, atol=1e-12)


@pytest.mark.parametrize("pitch", [True, False])
def test_the_roads_of_a_batch_share_each_designs_response_to_the_accelerations_to_the_bit(window, pitch):
    # superposed, the seeds and conventions of one cycle run together: each design's response to the cycle's
    # accelerations (the same on every road) is computed once and read back; each group run on its own
    # computes it afresh
    import ehsa.sampling

    designs = {"cable_drive": PAPER_DESIGNS["cable_drive"], "baseline": ViscousDamper(1500.0)}
    points = sweep_points(["w"], ["B", "D"], [0, 1, 2], ["physical", "paper"])
    kw = dict(sample_rate=250.0, pitch_from_acceleration=pitch, superpose_classes=True)
    together = run_batch(designs, TWIZY_45, window, points, **kw)
    assert ehsa.sampling._GROUPS_AT_ONCE < 6  # so the six groups make two batches
    for conv in ("physical", "paper"):
        for seed in (0, 1, 2):
            alone = run_batch(designs, TWIZY_45, window, sweep_points(["w"], ["B", "D"], [seed], [conv]), **kw)
            for got, want in ((together.per_corner, alone.per_corner), (together.ride, alone.ride)):
                sel = got[(got["seed"] == seed) & (got["wheel_input"] == conv)].reset_index(drop=True)
                pd.testing.assert_frame_equal(sel, want.reset_index(drop=True), check_exact=True)


def test_superposed_classes_need_generated_roads(window):
    with pytest.raises(ValueError, match="superpose_classes scales each point's generated road"):
        run_batch(DESIGNS, TWIZY_45, window, sweep_points(["w"], ["C"], [0], ["paper"]), superpose_classes=True,
                  roads=lambda point: None)


def test_design_table_names_technology_variant_and_the_shared_devices():
    from dataclasses import replace

    designs = {**DESIGNS, "rack_pinion_snapped": replace(PAPER_DESIGNS["rack_pinion"]),
               "rack_pinion_sized": replace(PAPER_DESIGNS["rack_pinion"], load_resistance=6.2)}
    table = design_table(designs, {"rack_pinion_snapped": "snapped", "rack_pinion_sized": "sized"})
    assert list(table.columns) == ["design", "technology", "variant", "device_of"]
    t = table.set_index("design")
    assert list(t.index) == list(designs)
    assert t.loc[BASELINE, "technology"] == "viscous" and t.loc[BASELINE, "variant"] == "config"
    assert t.loc["rack_pinion_snapped", "device_of"] == "rack_pinion"
    assert t.loc["rack_pinion_sized", "device_of"] == "rack_pinion_sized"
    assert (t.loc[["ball_screw", "rack_pinion_sized"], "technology"] == ["ball_screw", "rack_pinion"]).all()
    with pytest.raises(ValueError, match=r"variants names design\(s\) \['nope'\]"):
        design_table(designs, {"nope": "sized"})


def test_spectral_batch_estimates_one_device_once(monkeypatch):
    import ehsa.spectral

    cycle = load_cycle("us06").slice(100.0, 160.0)
    calls = []
    real = ehsa.spectral.cycle_mean_powers

    def counting(*args, **kwargs):
        calls.append(args[1])
        return real(*args, **kwargs)

    monkeypatch.setattr(ehsa.spectral, "cycle_mean_powers", counting)
    from dataclasses import replace

    designs = {"cd": PAPER_DESIGNS["cable_drive"], "cd_snapped": replace(PAPER_DESIGNS["cable_drive"]),
               "bs": PAPER_DESIGNS["ball_screw"]}
    tab = spectral_batch(designs, TWIZY_45, {"u": cycle}, ["C"], ["paper"], n_speeds=5, n_freq=300)
    assert len(calls) == 2
    a = tab[tab["design"] == "cd"][list(POWER_TERMS)].to_numpy()
    b = tab[tab["design"] == "cd_snapped"][list(POWER_TERMS)].to_numpy()
    np.testing.assert_array_equal(a, b)


def test_progress_is_reported_after_every_simulation(window):
    seen = []
    run_batch({"bs": PAPER_DESIGNS["ball_screw"]}, TWIZY_45, window, sweep_points(["w"], ["C"], [0, 1], ["paper"]),
              sample_rate=250.0, progress=lambda done, total, msg: seen.append((done, total, msg)))
    assert [(d, t) for d, t, _ in seen] == [(1, 2), (2, 2)]
    assert "seed 1 bs" in seen[-1][2]


# -- spectral --------------------------------------------------------------------------------


def test_spectral_batch_scales_exactly_to_each_class():
    cycle = load_cycle("us06").slice(100.0, 200.0)
    designs = {"cd": PAPER_DESIGNS["cable_drive"]}
    tab = spectral_batch(designs, TWIZY_45, {"u": cycle}, ["B", "D"], ["physical", "paper"], n_speeds=6, n_freq=400)
    assert len(tab) == 2 * 2 * 4
    for w in ("physical", "paper"):
        direct = cycle_mean_powers(TWIZY_45, designs["cd"], cycle, road_class="D", wheel_input=w, n_speeds=6,
                                   n_freq=400)
        ours = tab[(tab["road_class"] == "D") & (tab["wheel_input"] == w)].set_index("corner")
        np.testing.assert_allclose(ours[list(POWER_TERMS)].to_numpy(), direct[list(POWER_TERMS)].to_numpy(),
                                   rtol=1e-12)


def test_spectral_batch_refuses_bad_input():
    cyc = {"u": load_cycle("us06")}
    with pytest.raises(ValueError, match="designs"):
        spectral_batch({}, TWIZY_45, cyc, ["C"], ["paper"])
    with pytest.raises(ValueError, match="road_class"):
        spectral_batch(PAPER_DESIGNS, TWIZY_45, cyc, ["Q"], ["paper"])
    with pytest.raises(ValueError, match="wheel_input"):
        spectral_batch(PAPER_DESIGNS, TWIZY_45, cyc, ["C"], ["delayed"])


# -- the sweep's tables -----------------------------------------------------------------------


def _tables():
    """Hand-made results of two conditions, two seeds, designs a, b and the baseline."""
    per_corner, ride = [], []
    # harvested power per (condition, seed, design): in condition 1 a leads, in condition 2 b leads on seed 1 only
    harvest = {("x", 0): {"a": 10.0, "b": 5.0}, ("x", 1): {"a": 12.0, "b": 6.0},
               ("y", 0): {"a": 4.0, "b": 3.0}, ("y", 1): {"a": 4.0, "b": 9.0}}
    aw = {"a": 1.10, "b": 1.30, "baseline": 1.00}
    for (cycle, seed), h in harvest.items():
        for design in ("a", "b", "baseline"):
            total = h.get(design, 0.0)
            for corner in ("FL", "FR", "RL", "RR"):
                per_corner.append(dict(cycle=cycle, road_class="C", wheel_input="paper", seed=seed, design=design,
                                       corner=corner, harvested=total / 4, dissipated=total / 2,
                                       energy_Wh=total / 40, Wh_per_km=total / 400))
            ride.append(dict(cycle=cycle, road_class="C", wheel_input="paper", seed=seed, design=design,
                             cog_aw=aw[design] * (1 + seed), tire_load_ratio_max=0.1, travel_rms_max=0.01))
    return pd.DataFrame(per_corner), pd.DataFrame(ride)


def test_summary_means_spreads_and_paired_ratios():
    per_corner, ride = _tables()
    out = summarize(per_corner, ride)
    s = out["summary"].set_index(["design", "cycle"])
    assert s.loc[("a", "x"), "harvested_W_mean"] == pytest.approx(11.0)
    assert s.loc[("a", "x"), "harvested_W_std"] == pytest.approx(np.std([10.0, 12.0], ddof=1))
    assert s.loc[("a", "x"), "n_seeds"] == 2
    assert s.loc[("a", "x"), "harvest_fraction"] == pytest.approx(0.5)
    # paired by seed: the road doubles cog_aw for seed 1 in every design, the ratio stays
    assert s.loc[("b", "y"), "cog_aw_ratio_mean"] == pytest.approx(1.30)
    assert s.loc[("b", "y"), "cog_aw_ratio_std"] == pytest.approx(0.0, abs=1e-12)
    assert s.loc[("baseline", "x"), "cog_aw_ratio_mean"] == pytest.approx(1.0)


def test_summary_tables_carry_technology_and_variant_with_a_design_table():
    per_corner, ride = _tables()
    designs = pd.DataFrame({"design": ["a", "b", "baseline"], "technology": ["ball_screw", "ball_screw", "viscous"],
                            "variant": ["config", "sized", "config"], "device_of": ["a", "b", "baseline"]})
    out = summarize(per_corner, ride, design_info=designs)
    for name in ("runs", "summary"):
        cols = list(out[name].columns)
        assert cols[cols.index("design") + 1 : cols.index("design") + 3] == ["technology", "variant"], name
    s = out["summary"].set_index("design")
    assert s.loc["b", "variant"].tolist() == ["sized", "sized"] and (s.loc["baseline", "technology"] == "viscous").all()
    pd.testing.assert_frame_equal(out["designs"], designs)
    plain = summarize(per_corner, ride)["summary"]
    pd.testing.assert_frame_equal(out["summary"].drop(columns=["technology", "variant"]), plain)
    with pytest.raises(ValueError, match=r"no row for design\(s\) \['baseline'\]"):
        summarize(per_corner, ride, design_info=designs.iloc[:2])


def test_rankings_and_where_they_change():
    per_corner, ride = _tables()
    r = summarize(per_corner, ride, reference={"cycle": "x"})["rankings"].set_index("cycle")
    assert r.loc["x", "ranking"] == "a > b"
    assert r.loc["y", "ranking"] == "b > a"  # means 4.0 vs 6.0
    assert r.loc["x", "seeds_same_ranking"] == 1.0
    assert r.loc["y", "seeds_same_ranking"] == 0.5
    assert bool(r.loc["x", "same_as_reference"]) and not bool(r.loc["y", "same_as_reference"])
    assert summarize(per_corner, ride, reference={"cycle": "y"})["rankings"]["same_as_reference"].tolist() == [
        False, True]


def test_agreement_with_the_spectral_estimate():
    per_corner, ride = _tables()
    spectral = per_corner.drop(columns="seed").drop_duplicates(["cycle", "design", "corner"]).copy()
    spectral["harvested"] = 11.0 / 4  # design a on x: time mean 11, std sqrt(2), 2 seeds
    out = summarize(per_corner, ride, spectral)["agreement"].set_index(["design", "cycle"])
    row = out.loc[("a", "x")]
    assert row["time_over_spectral"] == pytest.approx(1.0)
    assert row["z"] == pytest.approx(0.0)
    row = out.loc[("a", "y")]  # time mean 4, spread 0: any difference is infinitely many standard errors
    assert row["time_over_spectral"] == pytest.approx(4.0 / 11.0)
    row = out.loc[("b", "x")]  # mean 5.5, std sqrt(0.5), se 0.5
    assert row["stderr_W"] == pytest.approx(0.5)
    assert row["z"] == pytest.approx((5.5 - 11.0) / 0.5)


@pytest.mark.parametrize(
    "kw, named",
    [
        (dict(baseline="viscous"), "viscous"),
        (dict(ranked=["a", "c"]), "c"),
        (dict(reference={"seed": 0}), "seed"),
        (dict(reference={"cycle": "z"}), "z"),
    ],
)
def test_summarize_refuses_bad_arguments(kw, named):
    per_corner, ride = _tables()
    with pytest.raises(ValueError, match=named):
        summarize(per_corner, ride, **kw)


def test_summarize_needs_a_spectral_estimate_for_every_condition():
    per_corner, ride = _tables()
    spectral = per_corner[per_corner["cycle"] == "x"].drop(columns="seed")
    with pytest.raises(ValueError, match="spectral has no estimate"):
        summarize(per_corner, ride, spectral)


# -- progress bar --------------------------------------------------------------------------------


def test_progress_bar_line():
    now = iter([100.0, 104.0])
    lines = []
    bar = ProgressBar(write=lines.append, width=10, clock=lambda: next(now))
    bar(2, 4, "ball_screw seed 1")
    assert lines == ["[#####.....] 2/4  50% 0.50/s ETA 0:00:04 | ball_screw seed 1"]


@pytest.mark.parametrize("done, total", [(5, 4), (-1, 4), (0, 0)])
def test_progress_bar_refuses_impossible_counts(done, total):
    with pytest.raises(ValueError, match="done"):
        ProgressBar(write=lambda line: None).format(done, total)
