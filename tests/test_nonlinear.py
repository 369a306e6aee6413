"""The nonlinear simulator: the LTI path kept, each element against solve_ivp, the energy audit, the reports."""

from dataclasses import replace

import numpy as np
import pytest
from nonlinear_reference import QuarterReference

from ehsa import lti, nonlinear
from ehsa.clutch import MotionRectifier
from ehsa.cycles import DrivingCycle, load_cycle
from ehsa.designs import DESIGNS
from ehsa.generator import MAXON_218010
from ehsa.harvesters import PAPER_DESIGNS, ViscousDamper
from ehsa.limits import BumpStops, SuspensionLimits
from ehsa.loads import ControlledLoad, RectifierBattery
from ehsa.metrics import RideRecord, ride_metrics, weighted_acceleration
from ehsa.model import assemble
from ehsa.simulation import NonlinearSimulationResult, SimulationResult, simulate
from ehsa.vehicle import TWIZY_45

BS = PAPER_DESIGNS["ball_screw"]
RP = PAPER_DESIGNS["rack_pinion"]
CD = PAPER_DESIGNS["cable_drive"]
QUARTER = TWIZY_45.quarter("FL")
#: one second at 72 km/h, a constant speed
STEADY = DrivingCycle(time=np.array([0.0, 1.0]), speed=np.array([20.0, 20.0]), name="72 km/h")
NO_L = replace(MAXON_218010, inductance=0.0, name="Maxon 218010 without inductance")


@pytest.fixture(scope="module")
def wltc_slice():
    return load_cycle("wltc_class3b").slice(589.0, 649.0)


# -- the LTI path stays -------------------------------------------------------------------------------
def test_linear_models_keep_the_exact_lti_path(wltc_slice):
    r = simulate(TWIZY_45, BS, wltc_slice, seed=2)
    assert type(r) is SimulationResult
    m = assemble(TWIZY_45, BS)
    disc = lti.discretize_foh(m.A, m.B, np.eye(m.n_states), np.zeros(m.B.shape), 1.0 / r.sample_rate)
    xs = lti.propagate(disc, r.inputs, m.equilibrium(r.inputs[0]), return_final_state=True)[0]
    assert np.array_equal(r.states, xs)
    assert not nonlinear.is_nonlinear(BS) and not nonlinear.is_nonlinear(dict.fromkeys(TWIZY_45.corners, BS))
    assert nonlinear.is_nonlinear(BS, SuspensionLimits()) and not nonlinear.is_nonlinear(BS, SuspensionLimits(False))


@pytest.mark.parametrize("vehicle", [TWIZY_45, QUARTER], ids=["full", "quarter"])
@pytest.mark.parametrize("device", [*DESIGNS.values(), ViscousDamper(1500.0)], ids=[*DESIGNS, "viscous"])
def test_reference_of_a_linear_device_is_the_linear_model(vehicle, device):
    lin = assemble(vehicle, device)
    nl = nonlinear.assemble_nonlinear(vehicle, device)
    assert nl.state_labels == lin.state_labels and nl.output_labels == lin.output_labels
    np.testing.assert_allclose(nl.A, lin.A, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(nl.B, lin.B, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(nl.C, lin.C, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(nl.D, lin.D, rtol=1e-12, atol=1e-12)


def inactive_devices():
    """Every nonlinear load, in a form that reduces to a resistor."""
    return {
        "FL": replace(BS, load=RectifierBattery(0.0, 0.0, BS.load_resistance)),
        "FR": replace(RP, load=ControlledLoad("skyhook", RP.load_resistance, RP.load_resistance)),
        "RL": replace(CD, load=RectifierBattery(0.0, 0.0, CD.load_resistance)),
        "RR": replace(BS, load=ControlledLoad("groundhook", 2.5, 2.5)),
    }


def test_with_every_nonlinearity_inactive_the_integrator_is_the_lti_step(wltc_slice):
    devs = inactive_devices()
    far = SuspensionLimits(tyre_lift_off=True, bump_stops=BumpStops(jounce_limit=0.5, rebound_limit=-0.3))
    r = simulate(TWIZY_45, devs, wltc_slice, road_class="B", seed=3, limits=far)
    assert isinstance(r, NonlinearSimulationResult)
    linear = {c: replace(d, load=None, load_resistance=2.5 if c == "RR" else d.load_resistance)
              for c, d in devs.items()}
    ref = simulate(TWIZY_45, linear, wltc_slice, road_class="B", seed=3)
    ours = r.series(*ref.output_labels).T
    assert lti.max_relative_deviation(ours, ref.outputs) < 1e-9
    # nothing lifted off, nothing touched a stop
    lt = r.limit_times()
    assert (lt["lift_off_s"] == 0).all() and (lt["bump_stop_s"] == 0).all() and (lt["rebound_stop_s"] == 0).all()


@pytest.mark.parametrize("name", ["ball_screw", "cable_drive", "ball_screw_without_inductance"])
def test_a_controlled_load_held_at_its_bound_is_that_resistor_exactly(name, wltc_slice):
    device = {"ball_screw": BS, "cable_drive": CD,
              "ball_screw_without_inductance": replace(BS, generator=NO_L)}[name]
    # a controller whose request is always far below what r_max gives: the load sits at r_max throughout,
    # every step on the tables of that resistance, so the run is the resistor's to rounding (the channel
    # held linear instead would not be: R_ref is the geometric mean of the bounds' circuits, far from r_max)
    ctrl = replace(device, load=ControlledLoad("skyhook", 1.0, 40.0, gain=1e-9))
    r = simulate(TWIZY_45, ctrl, wltc_slice, road_class="C", seed=4)
    R = r.series(*(f"load_resistance_{c}" for c in TWIZY_45.corners))
    assert np.all(R == 40.0)
    ref = simulate(TWIZY_45, replace(device, load=None, load_resistance=40.0), wltc_slice, road_class="C", seed=4)
    assert lti.max_relative_deviation(r.series(*ref.output_labels).T, ref.outputs) < 1e-9
    np.testing.assert_allclose(r.mean_powers()["harvested"], ref.mean_powers()["harvested"], rtol=1e-9)
    # and its audit closes as the resistor's does (the same trapezoids of the same samples)
    assert r.energy_audit()["relative_residual"] == pytest.approx(ref.energy_audit()["relative_residual"], abs=1e-8)


def test_zero_threshold_rectifier_harvests_what_its_resistor_does(wltc_slice):
    # the criterion: bus 0, drops 0, series resistance = the resistor it replaces: within 1 %
    for dev in (BS, RP, CD):
        rect = replace(dev, load=RectifierBattery(bus_voltage=0.0, diode_drop=0.0, series_resistance=dev.load_resistance))
        p_rect = simulate(TWIZY_45, rect, wltc_slice, seed=1).mean_powers()["harvested"]
        p_res = simulate(TWIZY_45, dev, wltc_slice, seed=1).mean_powers()["harvested"]
        np.testing.assert_allclose(p_rect, p_res, rtol=1e-9)  # far inside 1 %: the same circuit


# -- each element against solve_ivp ---------------------------------------------------------------------
ELEMENTS = {
    # name: (device, limits, road class, tolerance on mechanical states, on the current, on the energy)
    "rectifier": (replace(BS, load=RectifierBattery(12.0, 0.7, 1.0)), None, "D", 2e-3, 2e-2, 1e-3),
    "rectifier_without_inductance": (replace(BS, generator=NO_L, load=RectifierBattery(12.0, 0.7, 1.0)), None, "D",
                                     2e-3, None, 1e-3),
    "skyhook": (replace(BS, load=ControlledLoad("skyhook", 0.5, 50.0, gain=2000.0)), None, "D", 3e-3, 5e-2, 2e-3),
    "groundhook": (replace(RP, load=ControlledLoad("groundhook", 1.0, 60.0, gain=2000.0)), None, "D", 3e-3, 5e-2,
                   2e-3),
    # on/off: the loads chapter's range, from a shorted to a nearly open generator
    "skyhook_on_off": (replace(BS, load=ControlledLoad("skyhook", 0.0, 1000.0, gain=1500.0)), None, "D", 3e-3, 5e-2,
                       2e-3),
    "hybrid_without_inductance": (replace(BS, generator=NO_L, load=ControlledLoad("hybrid", 0.5, 50.0)), None, "D",
                                  3e-3, None, 2e-3),
    "motion_rectifier": (replace(BS, motion_rectifier=MotionRectifier(drag=1e-4)), None, "D", 5e-3, 2e-2, 2e-3),
    "motion_rectifier_and_battery": (replace(RP, motion_rectifier=True, load=RectifierBattery(12.0, 0.7, 1.0)), None,
                                     "D", 5e-3, 3e-2, 2e-3),
    "tyre_lift_off": (BS, SuspensionLimits(tyre_lift_off=True), "F", 5e-3, 2e-2, 5e-3),
    "bump_stops": (BS, SuspensionLimits(False, BumpStops(0.19, 0.10, stiffness=2e5, damping=500.0)), "E", 1e-2,
                   2e-2, 2e-3),
}


@pytest.fixture(scope="module")
def reference_runs():
    return {}


def run_pair(name, store, sample_rate=500.0):
    dev, lim, rc = ELEMENTS[name][:3]
    key = (name, sample_rate)
    if key not in store:
        r = simulate(QUARTER, dev, STEADY, road_class=rc, seed=2, sample_rate=500.0, limits=lim)
        if ("ref", name) not in store:
            ref = QuarterReference(QUARTER, dev, lim)
            store[("ref", name)] = (ref, ref.solve(r.time, r.inputs[:, 0]), r)
        if sample_rate != 500.0:  # the same road (linear between the 500 Hz samples) on a finer grid
            f = int(sample_rate // 500)
            t = np.arange((r.time.size - 1) * f + 1) / sample_rate
            road = np.interp(t, r.time, r.inputs[:, 0])[:, None]
            r = simulate(QUARTER, dev, STEADY, sample_rate=sample_rate, limits=lim, road=road)
        store[key] = r
    return store[key], store[("ref", name)]


def deviations(r, ref, X, step=1):
    """Largest deviation of each state from the reference, relative to its range; the energy's relative error."""
    z = r.states[::step, : ref.nx]
    devs = {lab: lti.max_relative_deviation(z[:, j], X[:, j]) for j, lab in enumerate(r.model.state_labels[: ref.nx])}
    e = r.energy_audit()["harvested"]
    return devs, e / ref.energy[-1] - 1.0


@pytest.mark.parametrize("name", list(ELEMENTS))
def test_each_element_against_solve_ivp(name, reference_runs):
    tol_mech, tol_i, tol_e = ELEMENTS[name][3:]
    r, (ref, X, _) = run_pair(name, reference_runs)
    devs, e_err = deviations(r, ref, X)
    mech = [d for lab, d in devs.items() if not lab.startswith("current_")]
    assert max(mech) < tol_mech, devs
    if tol_i is not None:
        assert devs["current_Q"] < tol_i, devs
    assert abs(e_err) < tol_e
    assert r.meta["unconverged_steps"] <= 2
    # the element did something, and spent as long in each state as the reference's
    for label, col in (("rectifier_Q", 0), ("motion_rectifier_Q", 1), ("tyre_Q", 2), ("bump_stops_Q", 3)):
        if label in r.model.element_labels:
            ours = np.mean(r.modes[:, r.model.element_labels.index(label)] != 0)
            theirs = np.mean(ref.modes[:, col] != 0)
            assert 0.01 < theirs < 0.995 and ours == pytest.approx(theirs, abs=0.03), label


@pytest.mark.parametrize("name", ["rectifier", "motion_rectifier", "tyre_lift_off"])
def test_the_error_falls_with_the_step(name, reference_runs):
    r5, (ref, X, _) = run_pair(name, reference_runs)
    r2, _ = run_pair(name, reference_runs, sample_rate=2000.0)
    d5, e5 = deviations(r5, ref, X)
    d2, e2 = deviations(r2, ref, X, step=4)
    for lab in ("bounce", "wheel_Q", "d_bounce", "d_wheel_Q"):
        assert d2[lab] < d5[lab] / 4, (lab, d5[lab], d2[lab])  # second order would be / 16


def test_radau_and_lsoda_references_agree(reference_runs):
    r, (ref, X, _) = run_pair("rectifier", reference_runs)
    dev, lim = ELEMENTS["rectifier"][:2]
    radau = QuarterReference(QUARTER, dev, lim, method="Radau")
    n = 151  # 0.3 s: Radau is five times slower here
    Xr = radau.solve(r.time[:n], r.inputs[:n, 0])
    assert lti.max_relative_deviation(Xr, X[:n]) < 1e-6


# -- the energy audit with every element on ----------------------------------------------------------------
def every_element():
    devs = {
        "FL": replace(BS, motion_rectifier=MotionRectifier(drag=5e-5), load=RectifierBattery(12.0, 0.7, 1.0)),
        "FR": replace(RP, motion_rectifier=True, load=ControlledLoad("hybrid", 0.5, 60.0)),
        "RL": replace(CD, load=RectifierBattery(12.0, 0.4, 2.0)),
        "RR": replace(BS, load=ControlledLoad("skyhook", 0.0, 30.0)),
    }
    return devs, SuspensionLimits(True, BumpStops(0.21, 0.08, stiffness=2e5, damping=800.0))


@pytest.mark.parametrize("road_class", ["C", "E"])
def test_energy_audit_closes_with_every_element_on(road_class, wltc_slice):
    devs, lim = every_element()
    r = simulate(TWIZY_45, devs, wltc_slice, road_class=road_class, seed=5, limits=lim)
    a = r.energy_audit()
    assert abs(a["relative_residual"]) < 1e-3, a
    for term in ("harvested", "battery_stored", "copper_loss", "diode_loss", "clutch_loss", "cable_loss"):
        assert a[term] > 0, term
    assert a["battery_stored"] < a["harvested"]
    if road_class == "E":
        assert a["stop_loss"] > 0
        lt = r.limit_times()
        assert (lt["lift_off_s"] > 0).all() and lt["bump_stop_s"].sum() > 0


@pytest.fixture(scope="module")
def near_threshold_runs():
    """Bridges near their threshold (48 V bus, class A road, 86 km/h), conducting in pulses of one or two steps."""
    cyc = load_cycle("wltc_class3b").slice(1180.0, 1240.0)
    dev = replace(BS, load=RectifierBattery(48.0, 0.7, BS.load_resistance))
    return {fs: simulate(TWIZY_45, dev, cyc, road_class="A", seed=0, sample_rate=fs) for fs in (500.0, 1000.0, 2000.0)}


def test_near_threshold_the_audit_residual_and_the_harvest_converge_with_the_step(near_threshold_runs):
    # with a blocked bridge's current held at zero through a step and Simpson's rule over the conducting steps
    # (ehsa.nonlinear's docstring), what is left falls about as the step's square, and the harvest at 500 Hz is
    # within 0.3 % of its 2000 Hz value (it was 1.3 % below without them)
    res = {fs: abs(r.energy_audit()["relative_residual"]) for fs, r in near_threshold_runs.items()}
    assert res[1000.0] < res[500.0] / 3 and res[2000.0] < res[1000.0] / 2 and res[2000.0] < 1e-4
    h = {fs: r.mean_powers()["harvested"].sum() for fs, r in near_threshold_runs.items()}
    assert abs(h[500.0] / h[2000.0] - 1) < 3e-3 and abs(h[1000.0] / h[2000.0] - 1) < 1e-3
    assert 0.05 < near_threshold_runs[500.0].conduction_fraction().mean() < 0.2  # a pulsed bridge indeed


def test_switching_steps_redone_in_sub_steps_close_the_audit_further(near_threshold_runs, monkeypatch):
    # what is left at 500 Hz sits in the steps where a bridge switches: redone in sub-steps, it shrinks
    cyc = load_cycle("wltc_class3b").slice(1180.0, 1240.0)
    dev = replace(BS, load=RectifierBattery(48.0, 0.7, BS.load_resistance))
    monkeypatch.setattr(nonlinear, "SUBSTEPS", 8)
    r = simulate(TWIZY_45, dev, cyc, road_class="A", seed=0)
    assert r.meta["substepped_steps"] == r.meta["switching_steps"] > 0
    before = abs(near_threshold_runs[500.0].energy_audit()["relative_residual"])
    assert abs(r.energy_audit()["relative_residual"]) < before / 3
    assert near_threshold_runs[500.0].meta["substepped_steps"] == 0  # the default: not redone


def test_a_clutch_switching_is_sub_stepped_by_default_and_closes_the_audit(monkeypatch):
    # a motion rectifier's clutch engages and frees a few times per wheel oscillation; redone in sub-steps by
    # default (with SUBSTEPS at 1), those steps leave the audit a fraction of what holding them did
    cyc = load_cycle("wltc_class3b").slice(1180.0, 1240.0)
    dev = replace(RP, motion_rectifier=MotionRectifier(drag=0.0))
    assert nonlinear.SUBSTEPS == 1 and nonlinear.CLUTCH_SUBSTEPS > 1
    r = simulate(TWIZY_45, dev, cyc, road_class="C", seed=0)
    assert r.meta["substepped_steps"] > 0
    monkeypatch.setattr(nonlinear, "CLUTCH_SUBSTEPS", 1)
    held = simulate(TWIZY_45, dev, cyc, road_class="C", seed=0)
    assert held.meta["substepped_steps"] == 0
    res, res_held = (abs(x.energy_audit()["relative_residual"]) for x in (r, held))
    assert res < 5e-4 and res < res_held / 3, (res, res_held)


def test_the_current_moments_are_the_integrals_of_the_propagated_current():
    # the tables behind the controlled loads' exact booking: int (t/h)^k i dt over a step with inputs linear over
    # it, against the same step propagated in 2,000 sub-steps and integrated by Simpson's rule
    rng = np.random.default_rng(7)
    n, p, m, h = 5, 3, 2, 2e-3
    A = rng.normal(size=(n, n)) * 300.0 - 2000.0 * np.eye(n)  # a stiff and a slow part, as a circuit and a body
    BE = rng.normal(size=(n, p)) * 50.0
    Cq = rng.normal(size=(2, n))
    mom = nonlinear._current_moments(A, BE, Cq, h, m)
    x0, w0, w1 = rng.normal(size=n), rng.normal(size=p), rng.normal(size=p)
    z = np.concatenate([x0, w0[:m], w1[:m], w0[m:], w1[m:]])
    K = 2000
    disc = lti.discretize_foh(A, BE, np.eye(n), np.zeros((n, p)), h / K)
    x, xs = x0, [x0]
    for k in range(K):
        wa, wb = w0 + (w1 - w0) * k / K, w0 + (w1 - w0) * (k + 1) / K
        x = disc.Phi @ x + disc.Gamma0 @ wa + disc.Gamma1 @ wb
        xs.append(x)
    t = np.linspace(0.0, h, K + 1)
    cur = np.array(xs) @ Cq.T
    for q in range(2):
        for k in range(4):
            f = (t / h) ** k * cur[:, q]
            simpson = h / K / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())
            assert mom[4 * q + k] @ z == pytest.approx(simpson, rel=1e-9, abs=1e-12 * h * np.abs(cur).max())


@pytest.mark.parametrize("controller", ["skyhook", "groundhook"])
def test_an_on_off_controller_s_audit_closes_with_its_circuit_booked_exactly(controller):
    # the cable drive between a shorted and a nearly open generator, the loads chapter's range: the current gives
    # up L i^2 / 2 within microseconds at each jump, which the samples' trapezoid alone missed (0.22-0.24 % here)
    cyc = load_cycle("wltc_class3b").slice(1180.0, 1220.0)
    dev = replace(PAPER_DESIGNS["cable_drive"], load=ControlledLoad(controller, 0.0, 1000.0, gain=1500.0))
    r = simulate(TWIZY_45, dev, cyc, road_class="C", seed=1)
    assert r.meta["substepped_steps"] > 0  # the steps that reach or leave a bound, redone in CONTROL_SUBSTEPS
    a = r.energy_audit()
    assert abs(a["relative_residual"]) < 1e-3, a
    assert a["copper_loss"] > 0 and a["harvested"] > 0


def test_near_threshold_the_audit_closes_to_a_tenth_of_a_percent_at_500_hz(near_threshold_runs):
    assert abs(near_threshold_runs[500.0].energy_audit()["relative_residual"]) < 1e-3


@pytest.mark.parametrize("technology", list(DESIGNS))
def test_a_battery_on_every_family(technology, wltc_slice):
    dev = DESIGNS[technology]
    r = simulate(TWIZY_45, replace(dev, load=RectifierBattery(12.0, 0.7, dev.load_resistance)), wltc_slice, seed=3)
    a = r.energy_audit()
    assert abs(a["relative_residual"]) < 1e-3, a
    assert 0 < a["battery_stored"] < a["harvested"] and a["diode_loss"] > 0
    assert ((r.conduction_fraction() > 0) & (r.conduction_fraction() < 1)).all()


# -- what each element does ----------------------------------------------------------------------------------------
def test_rectifier_blocks_below_its_threshold(wltc_slice):
    frac = {}
    for bus in (12.0, 48.0):
        dev = replace(BS, load=RectifierBattery(bus, 0.7, 1.0))
        r = simulate(TWIZY_45, dev, wltc_slice, seed=1)
        i = r["current_FL"]
        blocked = r.modes[:, r.model.element_labels.index("rectifier_FL")] == 0
        assert np.all(i[blocked] == 0.0) and np.all(i[~blocked] != 0.0)
        frac[bus] = r.conduction_fraction()["FL"]
        # and it conducts only where the back-EMF exceeds the threshold (up to the winding's lag)
        emf = dev.emf_constant * np.abs(r["strut_velocity_FL"])
        assert np.all(emf[~blocked] > 0.9 * dev.load.threshold)
        mp = r.mean_powers()
        corr = r.meta["quadrature_correction_moving"][nonlinear.POWER_TERMS.index("battery_stored")]
        np.testing.assert_allclose(mp["battery_stored"], bus * np.array(
            [np.sum(np.abs(r[f"current_{c}"])[r.moving]) for c in r.corners]) / r.moving.sum()
            + corr * r.sample_rate / r.moving.sum(), rtol=1e-12)
    assert 0 < frac[48.0] < frac[12.0] < 1


def test_motion_rectifier_turns_the_generator_one_way(wltc_slice):
    dev = replace(RP, motion_rectifier=MotionRectifier())
    r = simulate(TWIZY_45, dev, wltc_slice, seed=1)
    for c in r.corners:
        v, w, i = r[f"strut_velocity_{c}"], r[f"drive_velocity_{c}"], r[f"current_{c}"]
        scale = np.abs(v).max()
        assert np.all(w >= np.abs(v) - 1e-9 * scale)  # the flywheel never turns slower than the input
        assert np.all(i >= -1e-9 * np.abs(i).max())  # so the current never reverses
        engaged = r.modes[:, r.model.element_labels.index(f"motion_rectifier_{c}")] != 0
        np.testing.assert_allclose(w[engaged], np.abs(v[engaged]), atol=1e-9 * scale)
    ef = r.engagement_fraction()
    assert ((ef > 0.1) & (ef < 0.99)).all()
    assert np.isnan(simulate(TWIZY_45, replace(RP, load=RectifierBattery(12.0)), wltc_slice).engagement_fraction()).all()


def test_tyre_lift_off_keeps_the_tyre_load_nonnegative():
    cyc = DrivingCycle(time=np.array([0.0, 10.0]), speed=np.array([25.0, 25.0]), name="90 km/h")
    static = TWIZY_45.static_tire_load
    free = simulate(TWIZY_45, BS, cyc, road_class="F", seed=0)
    assert min(free[f"tire_force_{c}"].min() + static[j] for j, c in enumerate(free.corners)) < 0  # pulls
    r = simulate(TWIZY_45, BS, cyc, road_class="F", seed=0, limits=SuspensionLimits())
    for j, c in enumerate(r.corners):
        assert r[f"tire_force_{c}"].min() + static[j] > -1e-9 * static[j]
    lt = r.limit_times()
    assert (lt["lift_off_s"] > 0).all()
    np.testing.assert_allclose(lt["lift_off_fraction"] * r.time.size / r.sample_rate, lt["lift_off_s"])


def test_bump_stops_push_back_beyond_their_limits():
    cyc = DrivingCycle(time=np.array([0.0, 10.0]), speed=np.array([25.0, 25.0]), name="90 km/h")
    stops = BumpStops(jounce_limit=0.20, rebound_limit=0.09, stiffness=4e5)
    r = simulate(TWIZY_45, BS, cyc, road_class="E", seed=0, limits=SuspensionLimits(False, stops))
    lt = r.limit_times()
    assert lt["bump_stop_s"].sum() > 0 and lt["rebound_stop_s"].sum() > 0
    for j, c in enumerate(r.corners):
        info = r.model.nonlinear_info[j]
        s, f = r[f"strut_displacement_{c}"], r[f"stop_force_{c}"]
        assert np.all(f[s > -info["bump_clearance"]] >= 0) and np.all(f[s < info["rebound_clearance"]] <= 0)
        on = s < -info["bump_clearance"]
        np.testing.assert_allclose(f[on], 4e5 * (s[on] + info["bump_clearance"]), rtol=1e-9, atol=1e-9)
    free = simulate(TWIZY_45, BS, cyc, road_class="E", seed=0)
    assert free.ride_metrics()["travel_peak_max"] > r.ride_metrics()["travel_peak_max"]


def test_controlled_resistance_stays_in_its_range(wltc_slice):
    cl = ControlledLoad("skyhook", 0.5, 40.0, gain=2500.0)
    r = simulate(TWIZY_45, replace(BS, load=cl), wltc_slice, seed=2)
    for c in r.corners:
        R = r[f"load_resistance_{c}"]
        assert R.min() == 0.5 and R.max() == 40.0
        np.testing.assert_allclose(r.power_series()[f"harvested_{c}"], R * r[f"current_{c}"] ** 2)
    # the resistance at a sample is the documented law at that sample
    k = 1234
    v, vw = r["strut_velocity_FL"][k], r["wheel_velocity_FL"][k]
    assert r["load_resistance_FL"][k] == pytest.approx(
        cl.resistance(v, v + vw, vw, BS.force_constant, BS.emf_constant, BS.generator.internal_resistance))


def test_nonlinear_runs_are_deterministic_and_report_mean_powers(wltc_slice):
    devs, lim = every_element()
    a = simulate(TWIZY_45, devs, wltc_slice, seed=7, limits=lim)
    b = simulate(TWIZY_45, devs, wltc_slice, seed=7, limits=lim)
    assert np.array_equal(a.states, b.states) and np.array_equal(a.modes, b.modes)
    mp = a.mean_powers()
    assert list(mp.columns) == list(nonlinear.POWER_TERMS) + ["energy_Wh", "battery_energy_Wh", "Wh_per_km"]
    km = (a.position[-1] - a.position[0]) / 1000
    np.testing.assert_allclose(mp["Wh_per_km"] * km, mp["energy_Wh"])
    assert (mp["battery_energy_Wh"] <= mp["energy_Wh"]).all()
    # ride metrics and exports work as for a linear run
    rm = a.ride_metrics()
    assert rm["cog_aw"] > 0 and np.isfinite(rm["tire_load_ratio_max"])
    assert "load_resistance_FR" in a.to_pandas()


def _plain_summaries(r):
    """The summaries of a nonlinear run by their definitions, in plain numpy on its time series (the oracle)."""
    P = r.power_series()
    w = r.moving
    dt = 1.0 / r.sample_rate
    # the integrals the integrator adds where the samples' trapezoid falls short (ehsa.nonlinear.propagate)
    ca, cm = r.meta["quadrature_correction"], r.meta["quadrature_correction_moving"]
    corr = {f"{t}_{c}": (ca[k, j], cm[k, j]) for k, t in enumerate(nonlinear.POWER_TERMS)
            for j, c in enumerate(r.corners)}
    means = {col: (P[col].to_numpy()[w].sum() + corr[col][1] / dt) / w.sum() for col in P}
    means_all = {col: (P[col].to_numpy().sum() + corr[col][0] / dt) / w.size for col in P}
    energy = {col: np.trapezoid(P[col].to_numpy(), dx=dt) + corr[col][0] for col in P}
    m = r.model
    road = 0.0
    for j, c in enumerate(r.corners):
        f, zu, rj = r[f"tire_force_{c}"], r[f"wheel_velocity_{c}"], r.inputs[:, j]
        rdot = np.diff(rj) / dt
        slope = m.corner_info[j].tire_stiffness * (rdot[None, :] - np.vstack([zu[:-1], zu[1:]]))
        if f"tyre_{c}" in m.element_labels:  # off the road the tyre force is constant: no end correction
            on = r.modes[:, m.element_labels.index(f"tyre_{c}")] == 0
            slope = slope * np.vstack([on[:-1], on[1:]])
        road += np.sum(rdot * (0.5 * dt * (f[1:] + f[:-1]) - dt**2 / 12.0 * (slope[1] - slope[0])))
    veh = m.vehicle
    acc = np.trapezoid(-veh.sprung_mass * veh.cog_height * r["accel_x"] * r["pitch_velocity"], dx=dt)
    corners = r.corners
    record = RideRecord.from_series(  # the W_k weighting by the FFT definition
        r.sample_rate, r["bounce_acceleration"], {c: r[f"tire_force_{c}"] for c in corners},
        dict(zip(corners, m.static_tire_load)),
        {c: r[f"strut_displacement_{c}"] - r.initial_state_strut(j) for j, c in enumerate(corners)},
        seat_acceleration=r.body_acceleration_at(0.3, -0.2))
    return means, means_all, energy, road + acc, ride_metrics(record)


@pytest.mark.parametrize("road_class", ["C", "E"])
def test_the_compiled_summaries_follow_their_definitions(road_class, wltc_slice):
    devs, lim = every_element()
    r = simulate(TWIZY_45, devs, wltc_slice, road_class=road_class, seed=5, limits=lim)
    means, means_all, energy, road_input, ride = _plain_summaries(r)
    for moving_only, want in ((True, means), (False, means_all)):
        mp = r.mean_powers(moving_only)
        for c in r.corners:
            scale = abs(means[f"dissipated_{c}"]) + abs(means[f"harvested_{c}"])
            for t in nonlinear.POWER_TERMS:
                assert mp.loc[c, t] == pytest.approx(want[f"{t}_{c}"], rel=1e-12, abs=1e-13 * scale), (c, t)
    mp = r.mean_powers()
    for c in r.corners:
        assert mp.loc[c, "energy_Wh"] * 3600 == pytest.approx(energy[f"harvested_{c}"], rel=1e-12)
        assert mp.loc[c, "battery_energy_Wh"] * 3600 == pytest.approx(energy[f"battery_stored_{c}"], rel=1e-12,
                                                                       abs=1e-15)
    audit = r.energy_audit()
    assert audit["road_input"] + audit["acceleration_input"] == pytest.approx(road_input, rel=1e-12)
    for t in ("harvested", "copper_loss", "diode_loss", "clutch_loss", "stop_loss"):
        assert audit[t] == pytest.approx(sum(energy[f"{t}_{c}"] for c in r.corners), rel=1e-12, abs=1e-12), t
    got = r.ride_metrics(seat=(0.3, -0.2))
    assert set(got.index) == set(ride) | {"tire_load_ratio_max", "travel_rms_max", "travel_peak_max"}
    for k, value in ride.items():
        # the compiled pass weights the Hermite interpolant causally, the FFT the record taken as periodic
        # (here from mid-drive to mid-drive): the linear path's tolerance for that comparison
        tol = 5e-3 if k.endswith(("_aw", "_vdv")) else 1e-10
        assert got[k] == pytest.approx(value, rel=tol), k
    assert got["cog_aw"] != got["seat_aw"]
    assert r.ride_metrics(weighted=False).to_dict() == r.ride_metrics().drop(["cog_aw", "cog_vdv"]).to_dict()


@pytest.mark.parametrize("load", ["rectifier", "motion_rectifier", "controlled"])
def test_weighted_metrics_of_a_nonlinear_run_from_rest_agree_with_the_fft_definition(load):
    # from rest to rest the causal filter and the FFT's periodic record see one signal, as on the linear path
    dev = {"rectifier": replace(RP, load=RectifierBattery(12.0, 0.7, RP.load_resistance)),
           "motion_rectifier": replace(RP, motion_rectifier=MotionRectifier()),
           "controlled": replace(BS, load=ControlledLoad("hybrid", 0.0, 50.0))}[load]
    r = simulate(TWIZY_45, dev, load_cycle("wltc_class3b").slice(0.0, 200.0), seed=5)
    got = r.ride_metrics()
    aw = weighted_acceleration(r["bounce_acceleration"], r.sample_rate)
    assert got["cog_aw"] == pytest.approx(np.sqrt(np.mean(aw**2)), rel=1e-3)
    assert got["cog_vdv"] == pytest.approx((np.sum(aw**4) / r.sample_rate) ** 0.25, rel=1e-3)


_HISTORY_RUN = """
import hashlib, sys
import numpy as np
from dataclasses import replace
from ehsa import _kernels_nonlinear as kern, _kernels_simulation as ks
from ehsa.cycles import load_cycle
from ehsa.harvesters import PAPER_DESIGNS
from ehsa.loads import ControlledLoad
from ehsa.metrics import discrete_weighting
from ehsa.simulation import simulate
from ehsa.vehicle import TWIZY_45
if sys.argv[1] == "callees-first":  # the kernels' callees compiled on their own first, as tests calling them do
    kern.controlled_resistance(2, 1500.0, 0.5, 0.0, 1000.0, 1.0, 2.0, 0.1, 0.3)
    dw, B = discrete_weighting(500.0), ks.LANES
    nw = dw.output.size
    z = np.zeros(B)
    ks.weighted_block(z + 1.0, z, z, B, 0, 0.002, dw.lam_real, dw.sigma, dw.omega, dw.forcing, dw.output, dw.rest,
                      np.zeros(nw), np.zeros(3), np.zeros((4, B)), np.zeros((nw, B)), np.zeros(B))
dev = replace(PAPER_DESIGNS["cable_drive"], load=ControlledLoad("hybrid", 0.0, 1000.0, gain=1500.0))
r = simulate(TWIZY_45.quarter("FL"), dev, load_cycle("wltc_class3b").slice(580.0, 620.0), seed=0)
h = hashlib.sha256(r.states.tobytes())
for table in (r.mean_powers(), r.ride_metrics(), r.energy_audit()):
    h.update(table.to_numpy().tobytes())
print(h.hexdigest())
"""


def _numba_callees(kernel):
    """Name -> dispatcher of every numba function ``kernel`` calls through its module's globals, recursively."""
    from numba.core.registry import CPUDispatcher

    found = {}

    def visit(fn):
        for name in fn.py_func.__code__.co_names:
            obj = fn.py_func.__globals__.get(name)
            if isinstance(obj, CPUDispatcher) and name not in found:
                found[name] = obj
                visit(obj)

    visit(kernel)
    return found


# Reached through the inline copy of the linear pass's weighted_block, whose own callee it is: compiled on its
# own, not inlined (inlining it would change the linear pass's machine code). The test below covers it.
_NOT_INLINED = {"summary_pass": {"_weighted_states_4"}}


@pytest.mark.parametrize("kernel", ["integrate", "summary_pass"])
def test_the_nonlinear_kernels_inline_their_callees(kernel):
    # what keeps their bits independent of the compile history (ehsa._kernels_nonlinear); a new callee must be
    # inline="always" too
    from ehsa import _kernels_nonlinear as kern

    callees = _numba_callees(getattr(kern, kernel))
    assert callees, f"{kernel} calls no numba function: this test no longer reads its callees"
    assert {n for n, d in callees.items() if d.targetoptions.get("inline") != "always"} == _NOT_INLINED.get(kernel, set())


def test_nonlinear_bits_do_not_depend_on_what_a_process_compiled_before(tmp_path):
    # a hybrid controlled load (the case study's variants table differed by one ulp between two checkouts): the
    # kernels of this checkout's numba cache, against a process that compiles every kernel into an empty cache of
    # its own after compiling the kernels' callees on their own. The first loads what the runs of this checkout
    # load (made by the suite's warm-up, ehsa.warmup, in processes that compile nothing else first; on an empty
    # cache it compiles them so itself): one compile of the kernels, not two, for the same comparison.
    import os
    import subprocess
    import sys

    # side by side: the second spends most of its time compiling, on one core
    procs = [subprocess.Popen([sys.executable, "-c", _HISTORY_RUN, order], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env)
             for order, env in (("plain", dict(os.environ)),
                                ("callees-first", dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))))]
    digests = []
    for p in procs:
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, err
        digests.append(out.strip().splitlines()[-1])
    assert digests[0] == digests[1]


def test_propagate_and_model_refuse_bad_input():
    m = nonlinear.assemble_nonlinear(QUARTER, replace(BS, load=RectifierBattery(12.0)))
    with pytest.raises(ValueError, match=r"u must have shape \(N, 1\)"):
        nonlinear.propagate(m, np.zeros((10, 2)), 0.002)
    u = np.zeros((10, 1))
    u[3] = np.nan
    with pytest.raises(ValueError, match="u must be finite, but row 3"):
        nonlinear.propagate(m, u, 0.002)
    with pytest.raises(ValueError, match="no state-space form"):
        m.to_state_space()
    with pytest.raises(ValueError, match="nothing behind its clutches"):
        nonlinear.assemble_nonlinear(QUARTER, replace(BS, generator=replace(MAXON_218010, inertia=0.0),
                                                      motion_rectifier=True))


def test_the_linear_model_refuses_a_nonlinear_device():
    with pytest.raises(ValueError, match="the device at corner FL is nonlinear"):
        assemble(TWIZY_45, replace(BS, load=RectifierBattery(12.0)))
    with pytest.raises(ValueError, match="the device at corner Q is nonlinear"):
        assemble(QUARTER, replace(RP, motion_rectifier=True))


def test_a_run_continues_from_any_of_its_samples(wltc_slice):
    devs, lim = every_element()
    r = simulate(TWIZY_45, devs, wltc_slice, road_class="E", seed=5, limits=lim)
    k = 12345
    dt = 1.0 / r.sample_rate
    for modes0 in (r.modes[k], None):  # given, or read from the state
        z, modes, _ = nonlinear.propagate(r.model, r.inputs[k:], dt, r.states[k], modes0)
        assert lti.max_relative_deviation(z, r.states[k:]) < 1e-10
        assert np.array_equal(modes, r.modes[k:])


def test_the_sampling_guard_reads_a_nonlinear_model():
    from ehsa.sampling import memory_estimate, minimum_sample_rate

    cyc = load_cycle("wltc_class3b")
    dev = replace(RP, load=RectifierBattery(12.0), motion_rectifier=True)
    assert minimum_sample_rate(TWIZY_45, dev, cyc) > 0
    nl = nonlinear.assemble_nonlinear(TWIZY_45, dev)
    assert memory_estimate(nl, cyc, 500.0) > memory_estimate(assemble(TWIZY_45, RP), cyc, 500.0)
