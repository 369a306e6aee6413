"""Speed of ehsa.simulate against scipy.signal.lsim and friends (run by hand).

The case of the issue: the Twizy (Table 1) with the rack-pinion design of
Table 5 on WLTC class 3b, class C road, physical wheel inputs, at the default
sample rate. In one run of this script it times

* ``ehsa.simulate`` end to end (model assembly, road generation,
  discretization, propagation) — median of ``--runs`` runs;
* ``scipy.signal.lsim`` on the *same* exported state-space model, input and
  initial state (``SimulationResult.model.to_state_space()``,
  ``result.inputs``, ``result.initial_state``), and the largest deviation of
  its outputs from ours relative to each output's range (target: < 1e-9);
* ``control.forced_response`` (python-control) and ``scipy.integrate.solve_ivp``
  (LSODA) on a slice, scaled linearly to the full record (their cost grows
  linearly with the record), for context;
* the spectral estimate per design: constant-speed mean powers
  (``SpectralModel``, target < 10 ms) and the cycle average (target: at most
  3 times the constant-speed estimate);
* the memory floor — writing one fresh 900,001 × 18 float64 array, what
  storing the states costs at the least — and, side by side with it, a run
  end to end with its metrics (``simulate`` + ``mean_powers`` +
  ``ride_metrics``), states kept and streaming (``keep_states=False``);
  target: at most 5 times the floor;
* a user's list of five runs: the "results kept" loop (every result kept in
  a list) against the "freed" loop (each result dropped before the next run),
  per run; target: kept within 1.5 times freed (streaming runs; the
  states-kept loop is printed for context);
* the peak resident memory of one full-cycle run, streaming and states kept,
  each in a fresh process after a short warm-up run; target: streaming at
  least 100 MB below.

It ends with the table of the targets, each ratio and whether it is met.

It prints a table of medians and ratios, and the user and kernel CPU time of
the ``simulate`` runs: in a virtual machine first-touch page faults are slow
(≈ 0.1–0.25 ms per MB here), and every call page-faults its ≈ 190 MB of
fresh result arrays and its temporaries. Usage::

    python benchmarks/bench_simulate.py [--runs 9] [--lsim-runs 3] [--slice 20] [--keep-freed-memory]
                                        [--no-references]

``--no-references`` leaves out ``lsim``, python-control and LSODA (a minute
of the run) and times only ``ehsa``'s side and the targets.

``--keep-freed-memory`` re-runs the script with glibc told to keep freed
memory for reuse (``MALLOC_MMAP_THRESHOLD_`` and ``MALLOC_TRIM_THRESHOLD_``
at 1 GB), for every implementation alike: it shows what the page faults
cost; it is an environment setting, not what a default run gets.

Numba compiles on the first call; that call is excluded (reported separately).
"""



from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import scipy
import scipy.integrate
import scipy.signal

from ehsa.cycles import load_cycle
from ehsa.harvesters import PAPER_DESIGNS
from ehsa.lti import max_relative_deviation
from ehsa.model import assemble
from ehsa.simulation import DEFAULT_SAMPLE_RATE, simulate
from ehsa.spectral import SpectralModel, cycle_mean_powers
from ehsa.vehicle import TWIZY_45

try:
    import control
except ImportError:  # pragma: no cover
    control = None


def _median_time(fn, runs):
    times, out = [], None
    for _ in range(runs):
        out = None  # free the previous run's result before the clock starts, for every implementation
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


_MALLOC_KEEP = {"MALLOC_MMAP_THRESHOLD_": "1000000000", "MALLOC_TRIM_THRESHOLD_": "1000000000"}


def _cpu_times():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime, r.ru_stime


def _references(args, res, med, rows, design, cycle, n_samples, malloc_note, load0, user_ms, sys_ms):
    """lsim, python-control and LSODA on the same model, input and initial state, and their table."""
    ss = res.model.to_state_space()
    t_rel = res.time - res.time[0]
    lmed, lbest, lout = _median_time(
        lambda: scipy.signal.lsim(ss, res.inputs, t_rel, X0=res.initial_state, interp=True), args.lsim_runs)
    y_lsim = lout[1]
    dev = max_relative_deviation(res.outputs, y_lsim)
    rows.append(dict(implementation="scipy.signal.lsim (same model, input, x0)", runs=args.lsim_runs,
                     median_s=lmed, min_s=lbest, max_rel_dev_vs_lsim=0.0, note="FOH (interp=True)"))
    rows[0]["max_rel_dev_vs_lsim"] = dev

    # the context solvers run on a slice in the Medium phase (the cycle starts at rest),
    # from our state at its start
    k0 = int(round(600.0 * res.sample_rate))
    k = int(round(args.slice * res.sample_rate)) + 1
    sl = slice(k0, k0 + k)
    x_start = res.states[k0]
    y_ref = res.outputs[sl]
    t_sl = t_rel[:k]
    scale = (n_samples - 1) / (k - 1)
    if control is not None:
        sysc = control.ss(ss.A, ss.B, ss.C, ss.D)
        cmed, cbest, cout = _median_time(
            lambda: control.forced_response(sysc, t_sl, res.inputs[sl].T, X0=x_start), 3)
        cdev = max_relative_deviation(np.atleast_2d(cout.outputs).T, y_ref)
        rows.append(dict(implementation="control.forced_response", runs=3, median_s=cmed * scale,
                         min_s=cbest * scale, max_rel_dev_vs_lsim=cdev,
                         note=f"timed on {args.slice:g} s, scaled x{scale:.0f}"))

    A, B = ss.A, ss.B
    u_slice = res.inputs[sl]

    def rhs(t, x):
        j = min(int(t * res.sample_rate), k - 2)
        w = t * res.sample_rate - j
        return A @ x + B @ ((1 - w) * u_slice[j] + w * u_slice[j + 1])

    def ivp():
        return scipy.integrate.solve_ivp(rhs, (0.0, t_sl[-1]), x_start, method="LSODA",
                                         t_eval=t_sl, rtol=1e-10, atol=1e-13)

    imed, ibest, iout = _median_time(ivp, 1)
    y_ivp = (ss.C @ iout.y).T + u_slice @ ss.D.T
    idev = max_relative_deviation(y_ivp, y_ref)
    rows.append(dict(implementation="scipy.integrate.solve_ivp (LSODA)", runs=1, median_s=imed * scale,
                     min_s=ibest * scale, max_rel_dev_vs_lsim=idev,
                     note=f"timed on {args.slice:g} s, scaled x{scale:.0f}; rtol 1e-10"))

    df = pd.DataFrame(rows)
    df["speedup_of_ehsa"] = df["median_s"] / med
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cores, numpy {np.__version__}, "
          f"scipy {scipy.__version__}")
    print(f"# {TWIZY_45.name} + {design.label} on {cycle.name}: {n_samples} samples at "
          f"{res.sample_rate:g} Hz, {res.model.n_states} states, {len(res.output_labels)} outputs")
    print(f"# memory: {malloc_note}; load average before the runs {load0}; simulate CPU per run: "
          f"user {user_ms:.0f} ms, kernel {sys_ms:.0f} ms (page faults of fresh arrays)")
    with pd.option_context("display.width", 160, "display.max_colwidth", 60):
        print(df.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    ratio = lmed / med
    print(f"\nehsa.simulate is {ratio:.1f}x faster than scipy.signal.lsim (target >= 50x); "
          f"max relative deviation {dev:.2e} (target < 1e-9)")



def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=9, help="timed runs of ehsa.simulate")
    ap.add_argument("--keep-freed-memory", action="store_true",
                    help="re-run with glibc keeping freed memory (MALLOC_*_THRESHOLD_=1e9), see the module notes")
    ap.add_argument("--lsim-runs", type=int, default=3, help="timed runs of scipy.signal.lsim")
    ap.add_argument("--slice", type=float, default=20.0, help="seconds simulated by forced_response/solve_ivp")
    ap.add_argument("--cycle", default="wltc_class3b")
    ap.add_argument("--design", default="rack_pinion")
    ap.add_argument("--no-references", action="store_true", help="skip lsim, python-control and LSODA")
    ap.add_argument("--loop-repeats", type=int, default=3, help="repetitions of the kept/freed loops of five runs")
    ap.add_argument("--memory-child", choices=["kept", "stream"], help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.memory_child:
        print(json.dumps(_memory_child(args.memory_child, args.cycle, args.design)))
        return
    if args.keep_freed_memory and any(os.environ.get(k) != v for k, v in _MALLOC_KEEP.items()):
        # glibc reads these at start-up: re-execute this script with them set
        os.execve(sys.executable, [sys.executable, *sys.argv], {**os.environ, **_MALLOC_KEEP})
    malloc_note = ", ".join(f"{k}={os.environ[k]}" for k in _MALLOC_KEEP if k in os.environ) or "glibc defaults"

    load0 = " ".join(f"{x:.2f}" for x in os.getloadavg())
    cycle = load_cycle(args.cycle)
    design = PAPER_DESIGNS[args.design]
    kw = dict(road_class="C", seed=0, sample_rate=DEFAULT_SAMPLE_RATE)

    t0 = time.perf_counter()
    res = simulate(TWIZY_45, design, cycle, **kw)
    first = time.perf_counter() - t0
    c0 = _cpu_times()
    med, best, res = _median_time(lambda: simulate(TWIZY_45, design, cycle, **kw), args.runs)
    c1 = _cpu_times()
    user_ms, sys_ms = ((b - a) * 1e3 / args.runs for a, b in zip(c0, c1))
    n_samples = res.time.size
    rows = [dict(implementation="ehsa.simulate (end to end)", runs=args.runs, median_s=med, min_s=best,
                 max_rel_dev_vs_lsim=np.nan, note=f"first call {first:.2f} s (numba compile/cache)")]

    if args.no_references:
        print(f"# {TWIZY_45.name} + {design.label} on {cycle.name}: {n_samples} samples; ehsa.simulate median "
              f"{med * 1e3:.1f} ms (first call {first:.2f} s), CPU per run user {user_ms:.0f} ms, kernel {sys_ms:.0f} ms")
    else:
        _references(args, res, med, rows, design, cycle, n_samples, malloc_note, load0, user_ms, sys_ms)

    srows = []
    for key, h in PAPER_DESIGNS.items():
        model = assemble(TWIZY_45, h)
        SpectralModel.from_model(model).mean_powers(20.0)
        cycle_mean_powers(TWIZY_45, h, cycle)
        one, avg = [], []
        for _ in range(7):  # side by side
            t0 = time.perf_counter()
            SpectralModel.from_model(model).mean_powers(20.0)
            one.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            cycle_mean_powers(TWIZY_45, h, cycle)
            avg.append(time.perf_counter() - t0)
        srows.append(dict(design=key, constant_speed_ms=statistics.median(one) * 1e3,
                          cycle_average_ms=statistics.median(avg) * 1e3))
    spec = pd.DataFrame(srows)
    spec["ratio"] = spec["cycle_average_ms"] / spec["constant_speed_ms"]
    print("\nSpectral estimate (median times; target < 10 ms per design at constant speed, the cycle average at "
          "most 3 x that):")
    print(spec.to_string(index=False, float_format=lambda v: f"{v:.2f}"))

    targets = _targets(args, cycle, design, kw, spec)
    print("\nTargets (medians, measured side by side in this run):")
    with pd.option_context("display.width", 160, "display.max_colwidth", 80):
        print(targets.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"# load average after the runs {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


FLOOR_SHAPE = (900_001, 18)


def _floor():
    """The memory floor of storing the states: one fresh 900,001 x 18 float64 array, written."""
    a = np.empty(FLOOR_SHAPE)
    a[:] = 1.0
    return a


def _end_to_end(cycle, design, kw, keep_states):
    r = simulate(TWIZY_45, design, cycle, keep_states=keep_states, **kw)
    r.mean_powers()
    r.ride_metrics()
    return r


def _loops(cycle, design, kw, keep_states, repeats):
    """Median time per run of five runs whose results are kept in a list, and of five whose results are freed."""
    kept, freed = [], []
    for _ in range(repeats):
        out = None
        t0 = time.perf_counter()
        for _ in range(5):
            out = None  # the previous result freed before the run
            out = _end_to_end(cycle, design, kw, keep_states)
        freed.append((time.perf_counter() - t0) / 5)
        out = None
        t0 = time.perf_counter()
        results = [_end_to_end(cycle, design, kw, keep_states) for _ in range(5)]
        kept.append((time.perf_counter() - t0) / 5)
        del results
    return statistics.median(kept), statistics.median(freed)


def _peak_rss_mb() -> float:
    """This process's peak resident memory, MB: ``VmHWM`` (``ru_maxrss`` is carried over from the parent on Linux)."""
    with open("/proc/self/status", encoding="ascii") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # pragma: no cover - not Linux


def _memory_child(mode, cycle_name, design_name):
    """In a fresh process: the peak resident memory before and after one full-cycle run (after a warm-up)."""
    cycle = load_cycle(cycle_name)
    design = PAPER_DESIGNS[design_name]
    keep = mode == "kept"
    _end_to_end(cycle.slice(cycle.time[0], cycle.time[0] + 20.0), design, {}, keep)  # kernels loaded, compiled
    before = _peak_rss_mb()
    r = _end_to_end(cycle, design, {}, keep)
    after = _peak_rss_mb()
    del r
    return dict(before_mb=before, after_mb=after)


def _targets(args, cycle, design, kw, spec) -> pd.DataFrame:
    """The speed and memory targets of issue 13, side by side in this process (and two child processes)."""
    for keep in (True, False):
        _end_to_end(cycle, design, kw, keep)
    floor, e2e_kept, e2e_stream = [], [], []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        a = _floor()
        floor.append(time.perf_counter() - t0)
        del a
        for keep, times in ((True, e2e_kept), (False, e2e_stream)):
            t0 = time.perf_counter()
            r = _end_to_end(cycle, design, kw, keep)
            times.append(time.perf_counter() - t0)
            del r
    floor_s, kept_s, stream_s = (statistics.median(x) for x in (floor, e2e_kept, e2e_stream))
    loop_stream = _loops(cycle, design, kw, False, args.loop_repeats)
    loop_kept = _loops(cycle, design, kw, True, args.loop_repeats)
    mem = {}
    for mode in ("kept", "stream"):
        out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--memory-child", mode, "--cycle",
                              args.cycle, "--design", args.design], check=True, capture_output=True, text=True)
        mem[mode] = json.loads(out.stdout.strip().splitlines()[-1])
    worst_spectral = float(spec["ratio"].max())
    rows = [
        dict(target="memory floor: a fresh 900,001 x 18 float64 write", value=floor_s * 1e3, unit="ms",
             ratio=1.0, limit=np.nan),
        dict(target="simulate + mean_powers + ride_metrics, streaming, / floor", value=stream_s * 1e3, unit="ms",
             ratio=stream_s / floor_s, limit=5.0),
        dict(target="simulate + mean_powers + ride_metrics, states kept, / floor", value=kept_s * 1e3, unit="ms",
             ratio=kept_s / floor_s, limit=5.0),
        dict(target="five runs kept in a list / freed, streaming (per run)", value=loop_stream[0] * 1e3, unit="ms",
             ratio=loop_stream[0] / loop_stream[1], limit=1.5),
        dict(target="five runs kept in a list / freed, states kept (per run; context)", value=loop_kept[0] * 1e3,
             unit="ms", ratio=loop_kept[0] / loop_kept[1], limit=np.nan),
        dict(target="peak resident memory, states kept minus streaming (full cycle)",
             value=mem["kept"]["after_mb"] - mem["stream"]["after_mb"], unit="MB",
             ratio=np.nan, limit=100.0),
        dict(target="spectral: cycle average / constant speed (worst design)", value=worst_spectral, unit="x",
             ratio=worst_spectral, limit=3.0),
        dict(target="spectral: one constant-speed estimate (slowest design)",
             value=float(spec["constant_speed_ms"].max()), unit="ms", ratio=np.nan, limit=10.0),
    ]
    table = pd.DataFrame(rows)
    met = []
    for row in rows:
        if row["unit"] == "MB":
            met.append("met" if row["value"] >= row["limit"] else "NOT MET")
        elif np.isfinite(row["limit"]):  # a ratio, or a time (ms) where no ratio applies
            x = row["ratio"] if np.isfinite(row["ratio"]) else row["value"]
            met.append("met" if x <= row["limit"] else "NOT MET")
        else:
            met.append("")
    table["status"] = met
    print(f"# freed loop per run: streaming {loop_stream[1] * 1e3:.0f} ms, states kept {loop_kept[1] * 1e3:.0f} ms; "
          f"peak RSS of a full-cycle run in a fresh process: states kept {mem['kept']['after_mb']:.0f} MB, "
          f"streaming {mem['stream']['after_mb']:.0f} MB (after a 20 s warm-up run: "
          f"{mem['kept']['before_mb']:.0f} and {mem['stream']['before_mb']:.0f} MB)")
    return table


if __name__ == "__main__":
    main()
