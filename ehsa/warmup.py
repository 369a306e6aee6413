"""Compile the simulators' kernels ahead of the runs that use them.

numba compiles a kernel on its first call in a process and, with
``cache=True``, keeps the machine code in a cache beside the source (or in
``NUMBA_CACHE_DIR``): a later process loads it instead of compiling. On an
empty cache the first runs of the simulators compile for minutes, and
processes started side by side before the cache is written (a workflow's
first jobs, the test suite's workers) each compile the same kernels.
:func:`warm_up` makes one group's first calls in one process, and
:func:`warm_up_all` warms the groups up side by side in processes of their
own, so that each kernel is compiled once and every later process loads it.
The workflow calls :func:`warm_up_all` before its first job (``onstart`` in
``workflow/rules/common.smk``), the test suite before its workers start
(``tests/conftest.py``).

The calls are short versions of the runs the study makes, with the argument
types those runs give the kernels (a kernel's machine code is per type
signature: an array's dtype, dimension, layout and whether it is
read-only); a kernel that a later run reaches with another signature is
compiled by that run, as without a warm-up. Nothing here changes a result:
a kernel's machine code does not depend on which process compiled it first
(the note on inlining in ``ehsa/_kernels_nonlinear.py``), and the case
study's tables are the same bits with the warm-up as without it (their
checksums, ``.ci/case_study.sha256``).

From a shell: ``python -m ehsa.warmup`` warms every group up, two at a time
(``--processes N``); ``python -m ehsa.warmup GROUP`` one group in this
process, printing its table.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import replace

import numpy as np
import pandas as pd

__all__ = ["KERNEL_GROUPS", "warm_up", "warm_up_all"]

#: The groups of :func:`warm_up`, in the order :func:`warm_up_all` starts them. The longest to compile (the
#: nonlinear integrator) comes first, and ``"sweep"`` after ``"streaming"``, whose kernels it mostly shares and
#: then loads from the cache instead of compiling them beside it (``benchmarks/README.md`` gives their compile
#: times). The case study needs all but ``"sweep"``, which a sweep (``config/sweep.yaml``) adds.
KERNEL_GROUPS = ("nonlinear", "streaming", "sweep", "states")



def _records():
    """A record long enough for the one-pass propagation of :mod:`ehsa.lti` and a short one."""
    from .cycles import load_cycle

    cycle = load_cycle("wltc_class3b")
    # 600 s at 500 Hz: more than 32 decay horizons of the car's slowest mode
    return cycle, (cycle.slice(0.0, 600.0), cycle.slice(1200.0, 1202.0))


def _streaming_calls() -> None:
    """The batch jobs' runs (:func:`ehsa.sweep.run_batch`, the streaming pass) on both wheel inputs, the spectral
    estimate, the roads and the cycles' kinematics at a user's own times."""
    from .harvesters import PAPER_DESIGNS, ViscousDamper
    from .simulation import road_inputs_for
    from .spectral import cycle_mean_powers
    from .sweep import SweepPoint, run_batch
    from .vehicle import TWIZY_45

    cycle, (long, short) = _records()
    design = PAPER_DESIGNS["ball_screw"]
    # the one-pass scheme's start states (ehsa.lti._modal_power) on the long record; the rest on the short one
    run_batch({"design": design}, TWIZY_45, {"c": long}, [SweepPoint("c", "C", 0, "physical")], metrics="full")
    for wheel_input in ("physical", "paper"):
        run_batch({"design": design, "baseline": ViscousDamper(1500.0)}, TWIZY_45, {"c": short},
                  [SweepPoint("c", "C", 0, wheel_input)], metrics="full")
    cycle_mean_powers(TWIZY_45, design, cycle)
    time_s = np.arange(0.0, 2.0, 0.002)  # writable, as a user's own times are
    cycle.kinematics_at(time_s)
    road_inputs_for(TWIZY_45, cycle, time_s)


def _states_calls() -> None:
    """A run with its states kept (:func:`ehsa.lti.propagate`) and the summaries computed from them."""
    from .harvesters import PAPER_DESIGNS
    from .simulation import simulate
    from .vehicle import TWIZY_45

    for record in _records()[1]:
        r = simulate(TWIZY_45, PAPER_DESIGNS["ball_screw"], record, keep_states=True)
        r.mean_powers(), r.ride_metrics(), r.energy_audit()


def _nonlinear_calls() -> None:
    """The nonlinear simulator's run: a rectifier and battery at every corner, over a moving stretch."""
    from .cycles import load_cycle
    from .harvesters import PAPER_DESIGNS
    from .loads import RectifierBattery
    from .simulation import simulate
    from .vehicle import TWIZY_45

    design = PAPER_DESIGNS["ball_screw"]
    device = replace(design, load=RectifierBattery(12.0, 0.7, design.load_resistance))
    r = simulate(TWIZY_45, device, load_cycle("wltc_class3b").slice(1200.0, 1202.0))
    r.mean_powers(), r.ride_metrics(), r.energy_audit()


def _sweep_calls() -> None:
    """The sweep's batch jobs: every class of a seed from one pair of propagations
    (``run_batch(..., superpose_classes=True)``), two seeds (the second reads the first's response to the
    cycle's accelerations), on the long record and the short one."""
    from .harvesters import PAPER_DESIGNS, ViscousDamper
    from .sweep import run_batch, sweep_points
    from .vehicle import TWIZY_45

    for record in _records()[1]:
        run_batch({"design": PAPER_DESIGNS["ball_screw"], "baseline": ViscousDamper(1500.0)}, TWIZY_45,
                  {"c": record}, sweep_points(["c"], ["B", "C"], [0, 1], ["physical"]), superpose_classes=True)


_CALLS = {"streaming": _streaming_calls, "sweep": _sweep_calls, "nonlinear": _nonlinear_calls,
          "states": _states_calls}


def _dispatchers():
    """Every compiled kernel of ehsa's kernel modules (``ehsa._kernels_*``), by ``module.name``."""
    import importlib
    import pkgutil

    import numba.core.registry

    out = {}
    here = [os.path.dirname(__file__)]
    for name in sorted(m.name for m in pkgutil.iter_modules(here) if m.name.startswith("_kernels_")):
        module = importlib.import_module(f"ehsa.{name}")
        for attr, value in vars(module).items():
            if isinstance(value, numba.core.registry.CPUDispatcher) and value.__module__ == module.__name__:
                out[f"{name}.{attr}"] = value
    return out


def _checked_group(group: str) -> str:
    if group not in _CALLS:
        raise ValueError(f"group must be one of {KERNEL_GROUPS}, got {group!r}")
    return group


def warm_up(group: str) -> pd.DataFrame:
    """Compile the kernels of ``group`` (or load them from numba's cache) by short runs of the simulators.

    Parameters
    ----------
    group : {"streaming", "sweep", "nonlinear", "states"}
        ``"streaming"``: the batch jobs' streaming pass (on a long and a
        short record, both wheel inputs), the spectral estimate, the roads
        and the cycles' kinematics. ``"nonlinear"``: the nonlinear
        integrator and its summaries' pass. ``"states"``: the propagation
        that keeps the states and the summaries computed from them.
        ``"sweep"``: the sweep's batch pass, the road classes of a seed
        superposed.

    Returns
    -------
    pandas.DataFrame
        One row per kernel that has a compiled signature in this process:
        ``kernel`` (``module.function``), ``signatures``, and of the calls
        that found no machine code in the process, ``compiled`` (none in
        numba's cache either) and ``loaded`` (from the cache); a kernel
        reached only through another kernel, whose machine code is inlined
        there, counts in neither. The group's wall time, s, is in
        ``attrs["seconds"]``.

    Raises
    ------
    ValueError
        For a group that is not one of :data:`KERNEL_GROUPS`.

    Examples
    --------
    >>> table = warm_up("states")  # doctest: +SKIP
    >>> list(table.columns)  # doctest: +SKIP
    ['kernel', 'signatures', 'compiled', 'loaded']
    """
    _checked_group(group)
    t0 = time.perf_counter()
    _CALLS[group]()
    seconds = time.perf_counter() - t0
    rows = []
    for name, dispatcher in _dispatchers().items():
        if not dispatcher.signatures:
            continue
        stats = dispatcher.stats
        rows.append(dict(kernel=name, signatures=len(dispatcher.signatures),
                         compiled=int(sum(stats.cache_misses.values())), loaded=int(sum(stats.cache_hits.values()))))
    table = pd.DataFrame(rows, columns=["kernel", "signatures", "compiled", "loaded"])
    table.attrs["seconds"] = seconds
    return table


def _summary(group: str, table: pd.DataFrame) -> str:
    return (f"{group}: {table.attrs['seconds']:.1f} s, {int(table['compiled'].sum())} compiled, "
            f"{int(table['loaded'].sum())} loaded from numba's cache")


def warm_up_all(processes: int = 2, groups=KERNEL_GROUPS, *, log_dir=None) -> dict[str, int]:
    """Warm ``groups`` up, ``processes`` at a time, each in a Python process of its own.

    Each process runs ``python -m ehsa.warmup GROUP`` with one numba,
    OpenMP and BLAS thread (as the workflow's jobs run), the groups started
    in the order given (by default, that of :data:`KERNEL_GROUPS`).

    Parameters
    ----------
    processes : int
        How many groups at a time (at least 1; the workflow gives its cores).
    groups : sequence of str
        Some of :data:`KERNEL_GROUPS`.
    log_dir : path-like, optional
        Where each group's output goes, as ``GROUP.log``; by default it is
        discarded.

    Returns
    -------
    dict
        Group → the exit status of its process (0: warmed up). A failed
        group is not an error here: a run that needs its kernels compiles
        them, and fails there with the simulator's own message.

    Raises
    ------
    ValueError
        For ``processes`` below 1 or a group not in :data:`KERNEL_GROUPS`
        (before any process starts).
    """
    import subprocess
    from concurrent.futures import ThreadPoolExecutor

    processes = int(processes)
    if processes < 1:
        raise ValueError(f"processes must be at least 1, got {processes}")
    groups = [_checked_group(group) for group in groups]
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
               MKL_NUM_THREADS="1")
    if log_dir is not None:
        os.makedirs(log_dir, exist_ok=True)

    def run(group: str) -> int:
        command = [sys.executable, "-m", "ehsa.warmup", group]
        if log_dir is None:
            return subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, env=env).returncode
        with open(os.path.join(log_dir, f"{group}.log"), "w") as out:
            return subprocess.run(command, stdout=out, stderr=subprocess.STDOUT, env=env).returncode

    with ThreadPoolExecutor(max_workers=processes) as pool:  # started in the order given, N at a time
        return dict(zip(groups, pool.map(run, groups)))


def main(argv: list[str] | None = None) -> int:
    """``python -m ehsa.warmup [--processes N] [GROUP ...]``."""
    args = list(sys.argv[1:] if argv is None else argv)
    processes = 2
    if args[:1] == ["--processes"]:
        if len(args) < 2 or not args[1].isdigit():
            print("usage: python -m ehsa.warmup [--processes N] [GROUP ...]", file=sys.stderr)
            return 2
        processes, args = int(args[1]), args[2:]
        if len(args) != 0:
            print("--processes warms every group up: give no group with it", file=sys.stderr)
            return 2
    for group in args:
        if group not in _CALLS:  # before any group runs: a typo does not cost minutes of compiling first
            print(f"unknown group {group!r}: the groups are {', '.join(KERNEL_GROUPS)}", file=sys.stderr)
            return 2
    if not args:
        t0 = time.perf_counter()
        status = warm_up_all(processes)
        print(f"{len(status)} groups in {time.perf_counter() - t0:.1f} s, {processes} at a time: "
              + ", ".join(f"{g} {'ok' if rc == 0 else f'failed (exit {rc})'}" for g, rc in status.items()))
        return max(status.values())
    for group in args:
        table = warm_up(group)
        print(_summary(group, table))
        print(table.to_string(index=False), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
