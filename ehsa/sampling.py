"""How finely and how long a simulation samples: the lowest rate that resolves it, and its memory.

:func:`ehsa.simulation.simulate` calls :func:`check_sampling` before it
allocates anything; the workflow calls the same functions when it reads its
config, so that a rate that cannot be right, or a run that cannot fit in
memory, stops before any job.

Minimum sampling rate
---------------------
A simulation represents two signals by their samples: the road under the
tyres and the model's response. Both must be below the Nyquist frequency
``sample_rate / 2``:

* the road's band ``[n_min, n_max]`` (cycles/m) reaches ``n_max · v_max`` Hz
  at the cycle's top speed (103 Hz for ISO 8608's 2.83 cycles/m at WLTC class
  3b's 131.3 km/h). In the ``"physical"`` convention a coarser grid aliases
  the profile (:func:`ehsa.road.wheel_inputs` refuses it); the paper's Eq. 45
  signal has no band limit and, sampled more coarsely, simply loses the part
  of its ISO 8608 spectrum above ``sample_rate / 2``;
* the fastest resonance of the model (its largest natural frequency
  ``|λ| / 2π`` over the complex eigenvalues ``λ`` of ``A``: 8–11 Hz for the
  wheel hop, 48 Hz for the cable drive's cable mode). The discretization is
  exact for any step, but the outputs are samples: a resonance above
  ``sample_rate / 2`` is aliased in every series and in the metrics computed
  from them (weighted r.m.s., peaks). Real eigenvalues (the windings' L/R,
  700–2700 Hz) are not resonances: a first-order lag passes nothing it could
  alias, and the exact discretization integrates it at any step.

So ``sample_rate >= 2 max(n_max v_max, f_mode)`` (:func:`minimum_sample_rate`).
Above it the mean powers converge as the square of the step (the input is
linear between samples); below it they collapse. Mean dissipated power of
the Twizy at constant speed, 8 road seeds, against the spectral estimate
(``python benchmarks/sampling.py`` prints the full table; a minus is power
missing):

=====================  ==========  =======  =======  =======  =======  =======
case                   minimum     × 1/4    × 1/2    × 1      × 2      × 5
=====================  ==========  =======  =======  =======  =======  =======
131 km/h, paper        206 Hz      −6 %     −2 %     0 %      −1 %     −2 %
20 km/h, paper         31 Hz       −94 %    −41 %    −11 %    −4 %     −1.5 %
20 km/h, physical      31 Hz       aliased  aliased  aliased  −8 %     −2 %
20 km/h, cable, paper  96 Hz       −13 %    −7 %     −7 %     0 %      0 %
=====================  ==========  =======  =======  =======  =======  =======

(ball screw unless named; the paper convention's values move by about ±2 %
from seed noise, the physical convention's last −1.1 % is the cubic
interpolation of the profile, :func:`ehsa.road.interpolation_response`.) Without
the guard, WLTC class 3b at 10 Hz in the paper's convention gives 6 W of
harvest for the rack-pinion instead of 71 W. The default 500 Hz is 2.4 times the minimum on that cycle.

Memory
------
A run keeps its state trajectory, inputs, time, speed and position, 8 bytes
each per sample: ``8 (n + m + 3)`` bytes for n states and m inputs (272
bytes per sample for the cable drive's full car, 26 states). A streaming run
(``simulate(..., keep_states=False)``) stores no state trajectory: while it
runs it holds the inputs, time, speed and position, ``8 (m + 3)`` bytes per
sample, and its result keeps none of them. Building the road takes, before
the states exist, ~320 bytes per sample more for the paper convention's
signal (sampled on the union of the delayed grids), or ~80 bytes per point of
the two physical profiles (one point every ``1 / (8 n_max)`` m: 42 MB for
WLTC class 3b); the propagation's buffers ~16 bytes per sample. The metrics
(``mean_powers``, ``ride_metrics``, ``energy_audit``) come from one compiled
pass over the states, which needs ~16 bytes per sample (the moving-time
weights) and buffers of a fixed size: during a streaming run, after a kept
one. These were measured (peak resident memory with the workflow's malloc
settings, freed memory kept; the pass's and the streaming run's with
tracemalloc, 9 and 78 bytes per sample for the rack-pinion, physical road)
and rounded up; the tests check that the estimate bounds the peak of the
arrays a whole-cycle run holds, within a factor of two.
"""

from __future__ import annotations

import math
import numpy as np

from .cycles import PLAUSIBLE_MAX_SPEED, grid_length

__all__ = [
    "fastest_mode",
    "minimum_sample_rate",
    "sampling_limits",
    "memory_estimate",
    "available_memory",
    "check_sampling",
]


#: Bytes per sample kept by a run: states, inputs, and time, speed, position (float64).
_KEPT_PER_SAMPLE_VALUE = 8
_KEPT_SERIES = 3
#: Transient bytes per sample of the paper convention's road (measured 314, rounded up).
_PAPER_ROAD_PER_SAMPLE = 320
#: Transient bytes per point of the two physical profiles (measured ~40 per track).
_PHYSICAL_ROAD_PER_POINT = 80
#: Bytes per sample of the propagation's and the kinematics' buffers (rounding the measurements up).
_OVERHEAD_PER_SAMPLE = 16
#: Bytes per sample of the metrics' compiled pass (mean powers, ride metrics, energy audit): the moving-time
#: weights (measured 9); its buffers are of a fixed size, whatever the run's length.
_METRICS_PER_SAMPLE = 16
#: Groups (a cycle, seed and convention, every class) whose inputs :func:`ehsa.sweep.run_batch` holds at once
#: when it superposes the classes, sharing each design's response to the cycle's accelerations (about 36 MB of
#: inputs each for WLTC class 3b at 500 Hz).
_GROUPS_AT_ONCE = 5


def fastest_mode(model) -> float:
    """Highest natural frequency of the model's resonances, Hz (0 if it has none).

    The largest ``|λ| / 2π`` over the eigenvalues ``λ`` of ``model.A`` with a
    nonzero imaginary part (real eigenvalues are first-order lags, not
    resonances: see the module notes).
    """
    lam = np.asarray(model.eigenvalues())
    osc = lam[np.abs(lam.imag) > 1e-9 * np.maximum(np.abs(lam), 1.0)]
    return float(np.abs(osc).max() / (2.0 * math.pi)) if osc.size else 0.0


def sampling_limits(model, max_speed: float, band=None) -> dict:
    """The frequencies a simulation must resolve and the rate that does, Hz.

    Returns ``road_hz`` (``n_max · max_speed``, the road band's top at the top
    speed), ``mode_hz`` (:func:`fastest_mode`) and ``minimum_hz`` (twice the
    larger of them).
    """
    from .road import RoadBand

    band = RoadBand() if band is None else band
    road = float(band.n_max) * float(max_speed)
    mode = fastest_mode(model)
    return {"road_hz": road, "mode_hz": mode, "minimum_hz": 2.0 * max(road, mode)}


def minimum_sample_rate(vehicle, devices, cycle, *, band=None, pitch_from_acceleration: bool = True) -> float:
    """Lowest sampling rate, Hz, at which :func:`ehsa.simulation.simulate` accepts this run.

    Twice the larger of the road band's top frequency at the cycle's top
    speed and the model's fastest resonance (see the module notes for why,
    and for the error below and above it).

    Examples
    --------
    >>> from ehsa import PAPER_DESIGNS, TWIZY_45, load_cycle
    >>> round(minimum_sample_rate(TWIZY_45, PAPER_DESIGNS["cable_drive"], load_cycle("wltc_class3b")))
    206
    """
    from .cycles import DrivingCycle, load_cycle
    from .model import assemble
    from .nonlinear import assemble_nonlinear, is_nonlinear

    cycle = load_cycle(cycle) if isinstance(cycle, str) else cycle
    if not isinstance(cycle, DrivingCycle):
        raise TypeError(f"cycle must be a DrivingCycle or a cycle name, got {type(cycle).__name__}")
    # a nonlinear device: its reference system (ehsa.nonlinear), whose resonances are those of the run
    build = assemble_nonlinear if is_nonlinear(devices) else assemble
    model = build(vehicle, devices, pitch_from_acceleration=pitch_from_acceleration)
    return sampling_limits(model, cycle.max_speed, band)["minimum_hz"]


def memory_estimate(model, cycle, sample_rate: float, wheel_input: str = "physical", *, band=None,
                    road_given: bool = False, metrics: bool = False, keep_states: bool = True,
                    superposed: bool = False) -> int:
    """Peak memory of :func:`ehsa.simulation.simulate` for this run, bytes (see the module notes).

    Parameters
    ----------
    model : Model
    cycle : DrivingCycle
    sample_rate : float
        Hz.
    wheel_input : {"physical", "paper"}
    band : RoadBand, optional
    road_given : bool
        The road is passed in (``simulate(..., road=...)``): none is generated.
    metrics : bool
        Add what the result's metrics need (mean powers, ride metrics, energy
        audit) when they are computed after the run (``keep_states=True``); a
        streaming run computes them during the run.
    keep_states : bool
        As in :func:`ehsa.simulation.simulate`: ``False`` stores no state
        trajectory, and its result keeps no series.
    superposed : bool
        Streaming runs of several road classes from one pair of
        propagations (:func:`ehsa.sweep.run_batch` with
        ``superpose_classes``): the inputs split in two, ``8 m`` bytes per
        sample more; and what such a batch holds besides, the inputs of the
        other groups it runs together (``_GROUPS_AT_ONCE``) and
        one design's response to the accelerations alone (its pass rows and
        weighted accelerations).
    """
    from .road import _DX_PER_SHORTEST_WAVELENGTH, RoadBand

    band = RoadBand() if band is None else band
    n = grid_length(cycle.duration, sample_rate)
    m = model.B.shape[1]
    series = _KEPT_PER_SAMPLE_VALUE * (m * (2 if superposed else 1) + _KEPT_SERIES) * n  # inputs, time, speed, ...
    # a nonlinear run's states include its elements' channels
    states = _KEPT_PER_SAMPLE_VALUE * len(model.state_labels) * n if keep_states else 0
    road = profiles = 0
    if not road_given and wheel_input == "paper":
        road = series + _PAPER_ROAD_PER_SAMPLE * n
    elif not road_given:
        points = (cycle.total_distance + 5.0) * band.n_max / _DX_PER_SHORTEST_WAVELENGTH
        profiles = int(_PHYSICAL_ROAD_PER_POINT * points)
    run = series + states
    if superposed:
        nc = len(model.corners)
        rows = 8 * nc + 1 + 3 + 1  # the pass's rows at most (ehsa.simulation._PassSpec), the weighted acceleration
        run += _KEPT_PER_SAMPLE_VALUE * ((_GROUPS_AT_ONCE - 1) * m + rows) * n
    if not keep_states or metrics:
        run += _METRICS_PER_SAMPLE * n  # the pass's per-sample weights, during (streaming) or after the run
    return int(max(run, road) + profiles + _OVERHEAD_PER_SAMPLE * n)


def available_memory() -> int | None:
    """Memory available to a new allocation on this machine, bytes (``psutil``), or None if unknown."""
    try:
        import psutil
    except ImportError:  # pragma: no cover - psutil is a dependency
        return None
    return int(psutil.virtual_memory().available)


def _gb(nbytes: float) -> str:
    return f"{nbytes / 1e9:.3g} GB"


def check_sampling(model, cycle, sample_rate: float, wheel_input: str = "physical", *, band=None,
                   road_given: bool = False, where: str = "sample_rate", keep_states: bool = True) -> None:
    """Refuse a run whose rate cannot resolve it or whose arrays cannot fit in memory.

    Raises
    ------
    ValueError
        ``sample_rate`` below :func:`minimum_sample_rate` (the message gives
        the minimum and which of the road band and the fastest resonance sets
        it), or a run whose :func:`memory_estimate` exceeds
        :func:`available_memory` (the message gives the samples, the estimate
        and the memory available). ``where`` names the setting in messages;
        ``keep_states`` is :func:`ehsa.simulation.simulate`'s.
    """
    limits = sampling_limits(model, cycle.max_speed, band)
    if sample_rate < limits["minimum_hz"]:
        if limits["road_hz"] >= limits["mode_hz"]:
            n_max = limits["road_hz"] / cycle.max_speed
            why = (f"the road band's top, n_max = {n_max:g} cycles/m at the cycle's top speed "
                   f"{cycle.max_speed:.4g} m/s, is {limits['road_hz']:.4g} Hz")
        else:
            why = f"the model's fastest resonance is {limits['mode_hz']:.4g} Hz"
        raise ValueError(
            f"{where}={sample_rate:g} Hz is too low for cycle {cycle.name!r}: {why}, so the rate must be at "
            f"least twice that, {limits['minimum_hz']:.4g} Hz (below it that content is lost or aliased and the "
            f"powers come out wrong: up to -40 % at half the minimum, -90 % at a quarter; see ehsa.sampling)"
        )
    need = memory_estimate(model, cycle, sample_rate, wheel_input, band=band, road_given=road_given,
                           keep_states=keep_states)
    have = available_memory()
    if have is not None and need > have:
        n = grid_length(cycle.duration, sample_rate)
        raise ValueError(
            f"{where}={sample_rate:g} Hz over the {cycle.duration:g} s of cycle {cycle.name!r} is {n:,} samples: "
            f"the simulation would need about {_gb(need)} of memory and {_gb(have)} is available; lower "
            f"{where} (minimum {limits['minimum_hz']:.4g} Hz) or simulate a shorter part of the cycle "
            f"(DrivingCycle.slice)"
        )
