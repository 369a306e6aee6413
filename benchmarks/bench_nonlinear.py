"""Speed of the nonlinear simulator against the LTI path and scipy.integrate.solve_ivp (run by hand).

The case of issue 15: the Twizy (Table 1) with a rectifier charging a 12 V
battery at every corner (diode drop 0.7 V, the series resistance of the
battery branch equal to the design's load resistor), each design of Tables
4–6, on WLTC class 3b, class C road, physical wheel inputs, at the default
sample rate. In one run of this script it times

* ``ehsa.simulate`` end to end with the rectifier loads (model assembly, road
  generation, discretization, the compiled nonlinear integrator) — median of
  ``--runs`` runs, target: at most 1 s;
* the same run with the design's resistor (the exact LTI path), for the
  ratio;
* the compiled integrator alone (``ehsa.nonlinear.propagate``), its CPU time;
* ``ehsa.simulate`` with each controlled load of the book's chapter "Real
  loads and control" (``ehsa.load_study.load_variants``: skyhook,
  groundhook, hybrid; 0–1000 Ω, 1500 N·s/m) in place of the rectifiers —
  median of ``--control-runs`` runs — and its active-set iterations per
  step (the sub-steps' included);
* ``scipy.integrate.solve_ivp`` (LSODA, rtol 1e-9, every switch of every
  bridge located as an event) on a slice of the same run (``--slice``
  seconds from ``--start``, started from our state there), scaled linearly
  to the full record, and the largest deviation of our states from it on the
  slice (relative to each state's range; mechanical states and currents
  apart) and of the energy delivered to the batteries.

The solve_ivp reference here integrates our model's reference matrices (the
7-DOF car with its four rectifiers): it checks the integrator, not the
assembly, which ``tests/test_nonlinear.py`` checks against quarter-car
equations written by hand. It prints a table of medians and ratios. Numba
compiles on the first call; that call is excluded. Usage::

    python benchmarks/bench_nonlinear.py [--runs 7] [--slice 2] [--start 1200] [--designs ball_screw,rack_pinion,cable_drive]
                                         [--controllers skyhook,groundhook,hybrid] [--control-runs 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from dataclasses import replace

import numpy as np
import pandas as pd
import scipy
import scipy.integrate

from ehsa import nonlinear
from ehsa.cycles import load_cycle
from ehsa.harvesters import PAPER_DESIGNS
from ehsa.load_study import load_variants
from ehsa.lti import max_relative_deviation
from ehsa.loads import RectifierBattery
from ehsa.simulation import DEFAULT_SAMPLE_RATE, simulate
from ehsa.vehicle import TWIZY_45

BUS_VOLTAGE = 12.0
DIODE_DROP = 0.7


def rectified(design):
    return replace(design, load=RectifierBattery(BUS_VOLTAGE, DIODE_DROP, design.load_resistance))


def timed(fn, runs):
    """Median and all wall times of ``runs`` calls of ``fn`` after one warm-up call, and the last result."""
    out = fn()
    times, cpu = [], []
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(times), statistics.median(cpu), out


def solve_ivp_rectifiers(model, u, dt, z0, n):
    """Integrate ``model`` (rectifier loads only) over the ``n`` samples of ``u`` from ``z0`` with solve_ivp.

    Per corner the bridge is blocked (the current held at 0) or conducting
    (``L di/dt`` gets ``-sgn V0``); each switch is an event: a conducting
    current reaching 0, a blocked bridge's back-EMF reaching ``±V0``. The
    road is linear between samples, so the integration runs interval by
    interval. Returns the states at the samples and the energy delivered to
    the batteries (integrated with them).
    """
    A, B = model.A, model.B
    nx = A.shape[0]
    rect = [(nli["current_index"], nli["load"]) for nli in model.nonlinear_info]
    ii = np.array([c for c, _ in rect])
    V0 = np.array([ld["threshold"] for _, ld in rect])
    Vb = np.array([ld["bus_voltage"] for _, ld in rect])
    Rs = np.array([ld["load_resistance"] for _, ld in rect])
    L = np.array([ld["inductance"] for _, ld in rect])
    # back-EMF rows (the generator's drive velocity times k_e): the current rows of A carry k_e/L on them
    emf_rows = []
    for (c, ld) in rect:
        row = A[c].copy() * ld["inductance"]
        row[c] = 0.0
        emf_rows.append(row)
    emf_rows = np.array(emf_rows)
    x = np.concatenate([z0[:nx], [0.0]])
    mode = np.sign(x[ii]).astype(int)  # a bridge conducts where its current flows
    out = np.empty((n, nx + 1))
    out[0] = x
    for k in range(n - 1):
        du = (u[k + 1] - u[k]) / dt
        t0, t1 = k * dt, (k + 1) * dt
        tt = t0
        while tt < t1:
            Am = A.copy()
            for j, m in enumerate(mode):
                if m == 0:
                    Am[ii[j]] = 0.0
            Jm = np.zeros((nx + 1, nx + 1))
            Jm[:nx, :nx] = Am
            off = np.zeros(nx)
            for j, m in enumerate(mode):
                if m != 0:
                    off[ii[j]] = -m * V0[j] / L[j]

            def f(t, y, Am=Am, off=off, uk=u[k], du=du, t0=t0):
                d = np.empty(nx + 1)
                d[:nx] = Am @ y[:nx] + B @ (uk + (t - t0) * du) + off
                i = np.abs(y[ii])
                d[nx] = np.sum((Vb + Rs * i) * i)
                return d

            events = []
            for j, m in enumerate(mode):
                if m == 0:
                    for sgn in (1, -1):
                        def ev(t, y, j=j, sgn=sgn):
                            return emf_rows[j] @ y[:nx] - sgn * V0[j]
                        ev.terminal, ev.direction = True, sgn
                        events.append((ev, j, sgn))
                else:
                    def ev(t, y, j=j):
                        return y[ii[j]]
                    ev.terminal, ev.direction = True, -m
                    events.append((ev, j, 0))
            sol = scipy.integrate.solve_ivp(f, (tt, t1), x, method="LSODA", rtol=1e-9, atol=1e-12,
                                            jac=lambda *a, J=Jm: J, events=[e for e, _, _ in events])
            x = sol.y[:, -1].copy()
            tt = t1
            if sol.status == 1:
                hit = [q for q, te in enumerate(sol.t_events) if te.size]
                q = min(hit, key=lambda q: sol.t_events[q][0])
                tt = float(sol.t_events[q][0])
                x = sol.y_events[q][0].copy()
                _, j, sgn = events[q]
                mode[j] = sgn
                if sgn == 0:
                    x[ii[j]] = 0.0
        out[k + 1] = x
    return out[:, :nx], out[:, nx]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=7, help="timed runs per measurement (after a warm-up run)")
    ap.add_argument("--slice", type=float, default=2.0, help="seconds of the run integrated by solve_ivp")
    ap.add_argument("--start", type=float, default=1200.0, help="where the slice starts, s into the cycle (86 km/h)")
    ap.add_argument("--designs", default="ball_screw,rack_pinion,cable_drive")
    ap.add_argument("--controllers", default="skyhook,groundhook,hybrid",
                    help="controlled loads to time in place of the rectifiers ('' for none)")
    ap.add_argument("--control-runs", type=int, default=3, help="timed runs per controlled load")
    args = ap.parse_args(argv)
    cyc = load_cycle("wltc_class3b")
    fs = DEFAULT_SAMPLE_RATE
    print(f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} at the start")
    print(f"WLTC class 3b ({cyc.duration:.0f} s), class C road, {fs:.0f} Hz: "
          f"{int(cyc.duration * fs) + 1} samples; {BUS_VOLTAGE:g} V battery, {DIODE_DROP:g} V diodes")
    rows = []
    for key in args.designs.split(","):
        design = PAPER_DESIGNS[key]
        dev = rectified(design)
        t_nl, c_nl, r = timed(lambda: simulate(TWIZY_45, dev, cyc), args.runs)
        t_lti, c_lti, r_lti = timed(lambda: simulate(TWIZY_45, design, cyc), args.runs)
        model, u, dt = r.model, r.inputs, 1.0 / r.sample_rate
        t_k, c_k, _ = timed(lambda: nonlinear.propagate(model, u, dt), args.runs)

        def summaries():  # every summary of the run, from a result that has computed none
            r._cache.clear()
            return r.mean_powers(), r.ride_metrics(), r.energy_audit()

        def definitions():  # the power terms as time series (numpy, the definitions the pass sums)
            r._cache.clear()
            return r.power_series()

        t_s, c_s, _ = timed(summaries, args.runs)
        t_d, c_d, _ = timed(definitions, args.runs)
        n = int(round(args.slice * fs)) + 1
        k0 = int(round(args.start * fs))
        t0 = time.perf_counter()
        X, energy = solve_ivp_rectifiers(model, u[k0 : k0 + n], dt, r.states[k0], n)
        t_ivp = (time.perf_counter() - t0) * (u.shape[0] - 1) / (n - 1)
        ours = r.states[k0 : k0 + n, : model.n_states]
        cur = [k for k, lab in enumerate(model.state_labels[: model.n_states]) if lab.startswith("current_")]
        mech = [k for k in range(model.n_states) if k not in cur]
        dev_x = max_relative_deviation(ours[:, mech], X[:, mech])
        dev_i = max_relative_deviation(ours[:, cur], X[:, cur])
        p = r.power_series()[[f"harvested_{c}" for c in r.corners]].to_numpy()[k0 : k0 + n].sum(axis=1)
        mine = float(p @ np.r_[0.5, np.ones(n - 2), 0.5] * dt)
        mp = r.mean_powers()
        rows.append({
            "design": key,
            "simulate, rectifiers (s)": t_nl,
            "simulate, rectifiers, CPU (s)": c_nl,
            "simulate, resistors (LTI) (s)": t_lti,
            "simulate, resistors (LTI), CPU (s)": c_lti,
            "ratio rectifiers / LTI": t_nl / t_lti,
            "integrator alone (s)": t_k,
            "integrator alone, CPU (s)": c_k,
            "summaries (mean powers, ride, audit), CPU (s)": c_s,
            "ratio summaries / integrator (CPU)": c_s / c_k,
            "power series alone (numpy), CPU (s)": c_d,
            "solve_ivp, scaled (s)": t_ivp,
            "ratio solve_ivp / simulate": t_ivp / t_nl,
            f"max deviation, mechanical states, {args.slice:g} s from {args.start:g} s": dev_x,
            "max deviation, currents": dev_i,
            "energy to the batteries, rel. error": mine / energy[-1] - 1.0,
            "harvested, rectifiers (W)": float(mp["harvested"].sum()),
            "harvested, resistors (W)": float(r_lti.mean_powers()["harvested"].sum()),
            "conduction fraction": float(r.conduction_fraction().mean()),
        })
        controllers = [c for c in args.controllers.split(",") if c]
        variants = load_variants(design, controllers=controllers)
        for c in controllers:
            t_c, _, r_c = timed(lambda: simulate(TWIZY_45, variants[c], cyc), args.control_runs)
            rows[-1][f"simulate, {c} (s)"] = t_c
            rows[-1][f"{c}: active-set iterations per step"] = r_c.meta["active_set_iterations"] / (u.shape[0] - 1)
    table = pd.DataFrame(rows).set_index("design").T
    with pd.option_context("display.float_format", "{:.4g}".format, "display.width", 200,
                           "display.max_columns", None):
        print(table)
    print(f"load average {os.getloadavg()[0]:.1f} at the end; medians of {args.runs} runs, wall time unless noted "
          "(CPU: this process's, both threads of the LTI path's propagation; the nonlinear integrator runs on one)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
