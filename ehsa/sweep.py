"""Large sweeps: many full-cycle simulations per call, as tidy tables, with the spectral cross-check.

The paper compares three designs on one cycle and one road. A designer's
question is how that comparison holds across roads, cycles and speeds. This
module runs such sweeps without the bookkeeping of one call per simulation:

* :class:`SweepPoint` and :func:`sweep_points` — the test conditions (driving
  cycle, ISO 8608 class, road seed, wheel-input convention), as a full
  factorial;
* :func:`run_batch` — every design at every point, the road of a point
  shared by all designs (paired comparisons), returning a :class:`SweepResult`
  of tidy tables (one row per simulation and corner, one per simulation);
  with a ``progress`` callback for long batches (:class:`ProgressBar`);
* :func:`spectral_batch` — the frequency-domain estimate
  (:func:`ehsa.spectral.cycle_mean_powers`) at the same conditions;
* :func:`summarize` — what a sweep is for: mean and spread over seeds of
  the harvested power and the energy per km, the comfort and road-holding
  ratios to a baseline damper on the same roads, the ranking of the designs
  at every condition and where it changes, and the agreement of the time
  domain with the spectral estimate.

Two levels of metrics
---------------------
Every metric is that of :class:`~ehsa.simulation.SimulationResult`: its
:meth:`~ehsa.simulation.SimulationResult.mean_powers` and
:meth:`~ehsa.simulation.SimulationResult.ride_metrics`, computed in the
compiled pass that follows the propagation of a streaming simulation
(``keep_states=False``: no state history is stored). ``metrics="sweep"``
(the default) reports the comfort and road-holding columns of
:data:`RIDE_COLUMNS` and the per-corner ones; ``metrics="full"`` adds the
vibration dose value, the seat metrics and the energy audit's relative
residual, as :func:`ehsa.compare.run_comparison` reports them.

Road classes and linearity
--------------------------
Each ISO 8608 class is the same random profile shape scaled by
:math:`\\sqrt{G_d(n_0)}` (the same seed draws the same numbers), and the model
is linear. Driven by the road alone, every mean power of one seed scales
exactly with :math:`G_d(n_0)` (a factor 4 per class) and every ride ratio to
the baseline is the same in every class. The pitch moment of the cycle's
accelerations (``pitch_from_acceleration``) is a second, deterministic input
that does not scale: a mean power is then exactly
:math:`g R + \\sqrt{g} X + A` in the road intensity :math:`g`, with
:math:`A` what the accelerations alone harvest on a perfectly smooth road —
which makes a smooth road's share of it visible. :func:`spectral_batch`
(road only) uses the linearity outright: computed once per design, cycle and
convention, scaled to each class (exact, see its Notes). So can
:func:`run_batch` (``superpose_classes=True``): with the state response ``x_r``
to one class's road alone and ``x_a`` to the accelerations alone, class
:math:`g` has ``sqrt(g / g_ref) x_r + x_a``, and its metrics' pass (every
quadratic or peak metric) runs over that combination — two propagations for
any number of classes. The class factors are powers of two (4 per class in
:math:`G_d(n_0)`), so the combined inputs are exact; the states agree with
each class's own simulation to rounding.
"""

from __future__ import annotations

import itertools
import math
import sys
import time as _time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ._validation import require_choice, require_positive
from .model import assemble
from .powers import POWER_COLUMNS, POWER_TERMS
from .road import ROAD_CLASSES, WHEEL_INPUTS, RoadBand, road_class as _road_class
from .sampling import _GROUPS_AT_ONCE, check_sampling
from .simulation import DEFAULT_SAMPLE_RATE, _drive, _prepare, _run, _run_scaled, _split_inputs

__all__ = [
    "BASELINE",
    "POINT_KEYS",
    "RIDE_COLUMNS",
    "RATIO_COLUMNS",
    "SweepPoint",
    "sweep_points",
    "SweepResult",
    "design_table",
    "run_batch",
    "spectral_batch",
    "ProgressBar",
    "run_totals",
    "summarize",
]

#: Columns that identify a test condition in every table, in this order.
POINT_KEYS = ("cycle", "road_class", "wheel_input", "seed")

#: Name of the reference design in every comparison: a
#: :class:`~ehsa.harvesters.ViscousDamper` of the target damping (technology
#: ``"viscous"``), run on the same roads as the harvesters.
BASELINE = "baseline"

#: Ride metrics of ``metrics="sweep"`` (per corner ones are added for every corner).
RIDE_COLUMNS = ("cog_aw", "cog_rms", "cog_peak", "tire_load_ratio_max", "travel_rms_max", "travel_peak_max")

#: Ride metrics reported as ratios to the baseline on the same road (lower is better).
RATIO_COLUMNS = ("cog_aw", "tire_load_ratio_max", "travel_rms_max")

_METRICS = ("sweep", "full")


@dataclass(frozen=True)
class SweepPoint:
    """One test condition: a driving cycle on one road.

    Parameters
    ----------
    cycle : str
        Name of the driving cycle (a key of the ``cycles`` mapping given to
        :func:`run_batch`).
    road_class : str
        ISO 8608 class, "A" … "H".
    seed : int
        Road seed (>= 0).
    wheel_input : {"physical", "paper"}
        Wheel-input convention of :func:`ehsa.road.wheel_inputs`.
    """

    cycle: str
    road_class: str
    seed: int
    wheel_input: str

    def __post_init__(self) -> None:
        if not isinstance(self.cycle, str) or not self.cycle:
            raise ValueError(f"cycle must be a non-empty name, got {self.cycle!r}")
        require_choice("road_class", self.road_class, ROAD_CLASSES)
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise ValueError(f"seed must be a non-negative int, got {self.seed!r}")
        object.__setattr__(self, "seed", int(self.seed))
        require_choice("wheel_input", self.wheel_input, WHEEL_INPUTS)

    def keys(self) -> dict:
        """The point as the columns :data:`POINT_KEYS`."""
        return {"cycle": self.cycle, "road_class": self.road_class, "wheel_input": self.wheel_input,
                "seed": self.seed}


def _nonempty_unique(name: str, values) -> list:
    values = list(values)
    if not values:
        raise ValueError(f"{name} is empty: give at least one value")
    twice = sorted({v for v in values if values.count(v) > 1}, key=str)
    if twice:
        raise ValueError(f"{name} names {twice} more than once")
    return values


def sweep_points(cycles: Sequence[str], road_classes: Sequence[str], seeds: Sequence[int],
                 wheel_inputs: Sequence[str]) -> list[SweepPoint]:
    """Every combination of the given conditions (full factorial).

    Ordered by cycle, road class, convention, then seed (the order of the
    arguments), so that one cycle's points are contiguous.

    Examples
    --------
    >>> pts = sweep_points(["us06"], ["B", "C"], [0, 1], ["physical"])
    >>> len(pts), pts[1]
    (4, SweepPoint(cycle='us06', road_class='B', seed=1, wheel_input='physical'))
    """
    cycles = _nonempty_unique("cycles", cycles)
    road_classes = _nonempty_unique("road_classes", road_classes)
    seeds = _nonempty_unique("seeds", seeds)
    wheel_inputs = _nonempty_unique("wheel_inputs", wheel_inputs)
    return [SweepPoint(c, k, s, w) for c, k, w, s in itertools.product(cycles, road_classes, wheel_inputs, seeds)]


@dataclass(frozen=True)
class SweepResult:
    """Tidy results of :func:`run_batch`.

    Attributes
    ----------
    per_corner : DataFrame
        One row per point, design and corner: :data:`POINT_KEYS`, ``design``,
        ``corner`` and the columns :data:`ehsa.powers.POWER_COLUMNS` (W means over the
        moving time; ``energy_Wh`` over the whole run, ``Wh_per_km``).
    ride : DataFrame
        One row per point and design: :data:`POINT_KEYS`, ``design``, the
        ride metrics (:data:`RIDE_COLUMNS` and per corner ones; with
        ``metrics="full"`` all of :meth:`~ehsa.simulation.SimulationResult.ride_metrics`
        and ``energy_audit_relative_residual``), ``distance_km`` and ``samples``.
    meta : dict
        Settings of the batch, the numbers of results and of simulations run
        and the wall time (s) spent (not part of the tables, which are
        reproducible to the bit).
    """

    per_corner: pd.DataFrame
    ride: pd.DataFrame
    meta: dict = field(default_factory=dict)

    def totals(self) -> pd.DataFrame:
        """One row per simulation: the power and energy columns summed over the corners."""
        return run_totals(self.per_corner)

    def to_tables(self) -> dict[str, pd.DataFrame]:
        """The tables by name: ``per_corner``, ``ride``, ``totals``."""
        return {"per_corner": self.per_corner, "ride": self.ride, "totals": self.totals()}


def _twins(designs: Mapping[str, object]) -> dict[str, str]:
    """Design name -> the first name of the same device (itself if none comes before).

    Two names may well hold one device: a variant snapped to the catalogue
    value that the configured design already has, say. On the same road such
    designs give bit-identical results, so :func:`run_batch` and
    :func:`spectral_batch` compute each device once.
    """
    first: list[tuple[str, object]] = []
    out = {}
    for name, device in designs.items():
        out[name] = next((n for n, d in first if type(d) is type(device) and d == device), name)
        if out[name] == name:
            first.append((name, device))
    return out


def design_table(designs: Mapping[str, object], variants: Mapping[str, str] | None = None) -> pd.DataFrame:
    """The designs of a batch as a table: which technology and variant each name is, and which names share a device.

    Parameters
    ----------
    designs : mapping
        Name → device, as given to :func:`run_batch`.
    variants : mapping, optional
        Name → variant label (e.g. ``"config"``, ``"sized"``, ``"snapped"``);
        default ``"config"`` for every name.

    Returns
    -------
    DataFrame
        One row per name, in order: ``design``, ``technology`` (the device's,
        ``"viscous"`` for a :class:`~ehsa.harvesters.ViscousDamper`;
        ``"mixed"`` for per-corner devices), ``variant`` and ``device_of`` —
        the first name that holds the same device (the name itself if none
        comes before): :func:`run_batch` simulates it once, and the results
        of the names that share it are bit-identical.
    """
    variants = {} if variants is None else dict(variants)
    unknown = sorted(set(variants) - set(designs))
    if unknown:
        raise ValueError(f"variants names design(s) {unknown} that are not in designs ({list(designs)})")
    twin = _twins(designs)
    return pd.DataFrame({
        "design": list(designs),
        "technology": [getattr(d, "technology", "mixed") for d in designs.values()],
        "variant": [variants.get(name, "config") for name in designs],
        "device_of": [twin[name] for name in designs],
    })


def run_batch(
    designs: Mapping[str, object],
    vehicle,
    cycles: Mapping[str, object],
    points: Sequence[SweepPoint],
    *,
    sample_rate: float = DEFAULT_SAMPLE_RATE,
    band: RoadBand | None = None,
    pitch_from_acceleration: bool = True,
    roads: Callable[[SweepPoint], np.ndarray] | None = None,
    metrics: str = "sweep",
    seat: tuple[float, float] | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    superpose_classes: bool = False,
) -> SweepResult:
    """Simulate every design over the full cycle at every point, the road of a point shared by all designs.

    Parameters
    ----------
    designs : mapping
        Name → device (or per-corner devices, as :func:`ehsa.simulation.simulate`
        takes). Include a baseline (e.g. ``ViscousDamper(1500.0)``) to get
        paired ratios from :func:`summarize`. Names that hold equal devices
        get the results of one simulation (bit-identical to simulating each).
    vehicle : FullCar or QuarterCar
    cycles : mapping
        Cycle name → :class:`~ehsa.cycles.DrivingCycle`; every point's
        ``cycle`` must be a key.
    points : sequence of SweepPoint
    sample_rate, band, pitch_from_acceleration
        As in :func:`ehsa.simulation.simulate`.
    roads : callable, optional
        ``roads(point) -> (N, ncorner)`` road heights on the simulation's
        time grid (e.g. read from files); by default each point's road is
        generated once (by the first design's run) and reused by the others.
    metrics : {"sweep", "full"}
        See the module notes: ``"full"`` adds the vibration dose value, the
        seat metrics (with ``seat``) and the energy audit's relative residual.
    seat : (x, y), optional
        Seat position for ``metrics="full"`` (m from the CoG).
    progress : callable, optional
        ``progress(done, total, message)`` after each design at each point
        (e.g. a :class:`ProgressBar`).
    superpose_classes : bool
        Run the ISO 8608 classes of one cycle, seed and convention from one
        pair of propagations (see the module notes, "Road classes and
        linearity"): each design's response to the road alone and to the
        cycle's accelerations alone, every class a combination of the two
        (``ehsa.simulation._run_scaled``) — a fifth of the propagations and
        of the roads for five classes. Equal to simulating each class to
        rounding (1e-13 relative, against the bits of separate runs); not
        with ``roads``, which gives every point its own road.

    Returns
    -------
    SweepResult
        Same inputs → bit-identical tables. ``meta`` holds ``simulations``
        (results: points × designs), ``simulated`` (the distinct devices'
        simulations run), ``twins`` (name → the name whose device it
        shares) and ``elapsed_s``.

    Raises
    ------
    ValueError
        No design or no point, a point whose cycle is not in ``cycles``
        (naming it), an unknown ``metrics``, a ``seat`` with ``"sweep"``
        metrics, a non-positive ``sample_rate``.
    """
    if not designs:
        raise ValueError("designs is empty: nothing to simulate")
    points = list(points)
    if not points:
        raise ValueError("points is empty: give at least one SweepPoint")
    bad = [p for p in points if not isinstance(p, SweepPoint)]
    if bad:
        raise ValueError(f"points must be SweepPoint objects, got {bad[0]!r}")
    missing = sorted({p.cycle for p in points} - set(cycles))
    if missing:
        raise ValueError(f"points name cycle(s) {missing} that are not in cycles ({sorted(cycles)})")
    require_choice("metrics", metrics, _METRICS)
    if seat is not None and metrics != "full":
        raise ValueError("seat metrics need metrics='full'")
    if superpose_classes and roads is not None:
        raise ValueError("superpose_classes scales each point's generated road: it cannot take roads=")
    require_positive("sample_rate", sample_rate)

    twin = _twins(designs)
    total = len(points) * len(designs)
    done = 0
    sims, powers, ride = [], [], []  # per result: keys, (ncorner, 8) powers, ride metrics
    corners = None
    start = _time.perf_counter()
    seats = () if seat is None else (seat,)
    # every design's model, discretization and pass layout once per batch, checked as simulate checks them
    prepared = {name: _prepare(assemble(vehicle, device, pitch_from_acceleration=pitch_from_acceleration),
                               float(sample_rate), seats) for name, device in designs.items() if twin[name] == name}
    checked = set()
    # the points whose runs come from one pair of propagations: the classes of one cycle, seed and convention
    groups = {}
    for point in points:
        key = (point.cycle, point.seed, point.wheel_input) if superpose_classes else point
        groups.setdefault(key, []).append(point)
    results = {}  # point -> design name -> (powers, ride metrics)
    # with the classes superposed, the groups of one cycle are run in batches of a few, design by design: the
    # response to the cycle's accelerations alone is the same on every road, so each design computes it once per
    # batch (``_run_scaled``'s ``accel_part``)
    batches = []
    for members in groups.values():
        last = batches[-1] if batches else None
        if (superpose_classes and last is not None and len(last) < _GROUPS_AT_ONCE
                and last[0][0].cycle == members[0].cycle):
            last.append(members)
        else:
            batches.append([members])
    for batch in batches:
        inputs = []
        for members in batch:
            first = members[0]
            cycle = cycles[first.cycle]
            for name, prep in prepared.items():
                if (name, first.cycle, first.wheel_input) not in checked:
                    check_sampling(prep.model, cycle, float(sample_rate), first.wheel_input, band=band,
                                   road_given=roads is not None, keep_states=False)
                    checked.add((name, first.cycle, first.wheel_input))
            # the inputs (time grid, kinematics, road), built once and shared by the designs
            drive = _drive(vehicle, cycle, float(sample_rate), road_class=first.road_class, seed=first.seed,
                           wheel_input=first.wheel_input, band=band,
                           road=None if roads is None else np.asarray(roads(first), dtype=float))
            ref = _road_class(first.road_class).gd_n0
            scales = [math.sqrt(_road_class(p.road_class).gd_n0 / ref) for p in members]
            u_a = _split_inputs(drive) if superpose_classes else None
            if u_a is not None and inputs and np.array_equal(inputs[0][2], u_a):
                u_a = inputs[0][2]  # the same accelerations: one array for the batch
            inputs.append((members, drive, u_a, scales))
            for point in members:
                results[point] = {}
        for name in designs:
            if twin[name] != name:
                continue
            accel_part = {}
            for members, drive, u_a, scales in inputs:
                if superpose_classes:
                    runs = _run_scaled(prepared[name], drive, u_a, scales, [p.road_class for p in members],
                                       accel_part=accel_part)
                else:
                    runs = [_run(prepared[name], drive, keep_states=False, seats=seats)]
                for point, r in zip(members, runs):
                    corners = r.corners
                    mp = r.mean_powers()[list(POWER_COLUMNS)].to_numpy()
                    if metrics == "full":
                        rm = r.ride_metrics(seat=seat).to_dict()
                        rm["energy_audit_relative_residual"] = float(r.energy_audit()["relative_residual"])
                    else:
                        rm = r.ride_metrics().drop("cog_vdv").to_dict()
                    rm["distance_km"] = r.distance / 1000.0
                    rm["samples"] = r.n_samples
                    results[point][name] = (mp, rm)
        del inputs
        for members in batch:
            for point in members:
                for name in designs:
                    keys = {**point.keys(), "design": name}
                    mp, rm = results[point][twin[name]]
                    sims.append(keys)
                    powers.append(mp)
                    ride.append({**keys, **rm})
                    done += 1
                    if progress is not None:
                        note = "" if twin[name] == name else f" (the device of {twin[name]}: not simulated again)"
                        progress(done, total, f"{point.cycle} {point.road_class} {point.wheel_input} seed "
                                              f"{point.seed} {name}: {mp[:, 0].sum():.2f} W{note}")
    # the tables in the order of the points, whatever the grouping
    order = {point: k for k, point in enumerate(points)}
    rank = sorted(range(len(sims)), key=lambda i: (order[SweepPoint(sims[i]["cycle"], sims[i]["road_class"],
                                                                    sims[i]["seed"], sims[i]["wheel_input"])], i))
    sims, powers, ride = [sims[i] for i in rank], [powers[i] for i in rank], [ride[i] for i in rank]
    elapsed = _time.perf_counter() - start
    nc = len(corners)
    table = {k: np.repeat([keys[k] for keys in sims], nc) for k in (*POINT_KEYS, "design")}
    table["corner"] = np.tile(np.asarray(corners, dtype=object), len(sims))
    values = np.concatenate(powers)
    table.update({c: values[:, k] for k, c in enumerate(POWER_COLUMNS)})
    distinct = sum(1 for name in designs if twin[name] == name)
    meta = dict(designs=list(designs), twins={n: t for n, t in twin.items() if n != t}, n_points=len(points),
                simulations=total, simulated=distinct * len(points), metrics=metrics,
                sample_rate=float(sample_rate), elapsed_s=elapsed)
    return SweepResult(pd.DataFrame(table), pd.DataFrame(ride), meta)


def spectral_batch(
    designs: Mapping[str, object],
    vehicle,
    cycles: Mapping[str, object],
    road_classes: Sequence[str],
    wheel_inputs: Sequence[str],
    *,
    band: RoadBand | None = None,
    n_speeds: int = 24,
    n_freq: int = 2000,
    progress: Callable[[int, int, str], None] | None = None,
) -> pd.DataFrame:
    """The spectral estimate of the mean powers per corner at every design, cycle, class and convention.

    Parameters
    ----------
    designs, vehicle, cycles
        As in :func:`run_batch` (every cycle of ``cycles`` is estimated).
    road_classes, wheel_inputs : sequence of str
    band, n_speeds, n_freq
        As in :func:`ehsa.spectral.cycle_mean_powers`.
    progress : callable, optional
        ``progress(done, total, message)`` after each (design, cycle, convention).

    Returns
    -------
    DataFrame
        One row per cycle, class, convention, design and corner: the columns
        of :data:`ehsa.powers.POWER_TERMS` (W, means over the moving time).
        No seed: the estimate is the expectation over roads.

    Notes
    -----
    The estimate is computed once per design, cycle and convention, for the
    first class, and scaled by :math:`G_d(n_0)` of each class over that of the
    first. That is exact: both conventions' cross-spectral densities
    (:func:`ehsa.road.wheel_cross_spectrum`) are proportional to
    :math:`G_d(n_0)`, and every mean power is linear in them. Names that hold
    equal devices share one estimate.
    """
    from .spectral import cycle_mean_powers

    if not designs:
        raise ValueError("designs is empty: nothing to estimate")
    if not cycles:
        raise ValueError("cycles is empty: nothing to estimate")
    road_classes = _nonempty_unique("road_classes", road_classes)
    wheel_inputs = _nonempty_unique("wheel_inputs", wheel_inputs)
    for k in road_classes:
        require_choice("road_class", k, ROAD_CLASSES)
    for w in wheel_inputs:
        require_choice("wheel_input", w, WHEEL_INPUTS)
    ref = road_classes[0]
    scale = {k: _road_class(k).gd_n0 / _road_class(ref).gd_n0 for k in road_classes}
    twin = _twins(designs)
    total = len(designs) * len(cycles) * len(wheel_inputs)
    done = 0
    rows = []
    for cname, cycle in cycles.items():
        for w in wheel_inputs:
            estimates = {}
            for name, device in designs.items():
                if twin[name] == name:
                    estimates[name] = cycle_mean_powers(vehicle, device, cycle, road_class=ref, wheel_input=w,
                                                        band=band, n_speeds=n_speeds, n_freq=n_freq)
                base = estimates[twin[name]]
                for k in road_classes:
                    tab = (base[list(POWER_TERMS)] * scale[k]).reset_index()
                    for i, (col, v) in enumerate(dict(cycle=cname, road_class=k, wheel_input=w,
                                                      design=name).items()):
                        tab.insert(i, col, v)
                    rows.append(tab)
                done += 1
                if progress is not None:
                    progress(done, total, f"{cname} {w} {name}: {base['harvested'].sum():.2f} W (class {ref})")
    return pd.concat(rows, ignore_index=True)


class ProgressBar:
    """A text progress bar for logs: one line per update (log files have no carriage return).

    ``bar = ProgressBar(write=log.info)``; pass ``bar`` as the ``progress``
    of :func:`run_batch`. Each call writes e.g.
    ``[#########...........]  18/40  45% 2.3/s ETA 0:00:09 | <message>``.

    Parameters
    ----------
    write : callable, optional
        Called with each line (default: write it to ``sys.stderr``).
    width : int
        Characters of the bar.
    clock : callable
        Seconds, monotonic (for the rate and the time left).
    """

    def __init__(self, write: Callable[[str], None] | None = None, width: int = 20,
                 clock: Callable[[], float] = _time.monotonic):
        if int(width) < 1:
            raise ValueError(f"width must be a positive number of characters, got {width!r}")
        self.write = write if write is not None else (lambda line: print(line, file=sys.stderr, flush=True))
        self.width = int(width)
        self.clock = clock
        self.start = clock()

    def format(self, done: int, total: int, message: str = "") -> str:
        """The line for ``done`` of ``total``."""
        if total < 1 or not 0 <= done <= total:
            raise ValueError(f"need 0 <= done <= total and total >= 1, got done={done!r}, total={total!r}")
        filled = self.width * done // total
        elapsed = self.clock() - self.start
        rate = done / elapsed if elapsed > 0 else float("nan")
        left = (total - done) / rate if done and rate > 0 else float("nan")
        eta = "?" if not math.isfinite(left) else str(_dt_seconds(left))
        line = (f"[{'#' * filled}{'.' * (self.width - filled)}] {done:>{len(str(total))}}/{total} "
                f"{100 * done // total:3d}% {rate:.2f}/s ETA {eta}")
        return f"{line} | {message}" if message else line

    def __call__(self, done: int, total: int, message: str = "") -> None:
        self.write(self.format(done, total, message))


def _dt_seconds(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


# -- aggregation ----------------------------------------------------------------------------


def run_totals(per_corner: pd.DataFrame) -> pd.DataFrame:
    """One row per simulation (:data:`POINT_KEYS` and ``design``): power and energy columns summed over corners."""
    keys = [*POINT_KEYS, "design"]
    _require_columns("per_corner", per_corner, keys + ["harvested", "dissipated"])
    cols = [c for c in POWER_COLUMNS if c in per_corner.columns]
    return per_corner.groupby(keys, sort=False)[cols].sum().reset_index()


def _require_columns(name: str, table: pd.DataFrame, columns) -> None:
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ValueError(f"{name} lacks column(s) {missing}")


def _ranking(values: pd.Series) -> str:
    """Designs by decreasing value, ``a > b > c`` (ties keep the given order)."""
    return " > ".join(values.sort_values(ascending=False, kind="mergesort").index)


def summarize(
    per_corner: pd.DataFrame,
    ride: pd.DataFrame,
    spectral: pd.DataFrame | None = None,
    *,
    baseline: str | None = BASELINE,
    ranked: Sequence[str] | None = None,
    reference: Mapping[str, object] | None = None,
    design_info: pd.DataFrame | None = None,
) -> dict[str, pd.DataFrame]:
    """Tables of a sweep (the concatenation of any number of :func:`run_batch` results).

    Parameters
    ----------
    per_corner, ride : DataFrame
        :attr:`SweepResult.per_corner` and :attr:`SweepResult.ride` (of one
        or many batches).
    spectral : DataFrame, optional
        :func:`spectral_batch` at the same conditions, for the agreement table.
    baseline : str or None
        Design whose ride metrics on the same road are the reference of the
        ratios (``None``: no ratios).
    ranked : sequence of str, optional
        Designs to rank (default: all but the baseline).
    reference : mapping, optional
        The condition whose ranking the others are compared with, e.g.
        ``{"cycle": "wltc_class3b", "road_class": "C", "wheel_input": "paper"}``
        (default: the first condition of the sweep).
    design_info : DataFrame, optional
        :func:`design_table` of the sweep's designs: adds its ``technology``
        and ``variant`` columns after ``design`` in ``runs``, ``summary`` and
        ``agreement``, and returns it as ``designs``.

    Returns
    -------
    dict of DataFrame
        ``runs`` — one row per simulation: summed powers, energy per km and
        the ride metrics, with ``<metric>_ratio`` to the baseline on the same
        road (:data:`RATIO_COLUMNS`); ``summary`` — per design, cycle, class
        and convention: mean, standard deviation and number of seeds of the
        harvested power (``harvested_W``), the dissipated power, the energy
        per km and the ratios; ``rankings`` — per cycle, class and
        convention: the ranked designs by mean harvested power, the leader,
        whether the ranking equals the reference's, and the share of seeds
        whose own ranking equals it; ``agreement`` (with ``spectral``) —
        per design, cycle, class and convention: the time-domain mean over
        seeds, its standard error, the spectral estimate, their ratio and the
        difference in standard errors (``z``); ``designs`` (``design_info``).
    """
    keys = [*POINT_KEYS, "design"]
    cond = ["cycle", "road_class", "wheel_input"]
    _require_columns("ride", ride, keys)
    totals = run_totals(per_corner).rename(columns={term: f"{term}_W" for term in POWER_TERMS})
    runs = totals.merge(ride, on=keys, how="left", validate="one_to_one")
    designs = list(dict.fromkeys(runs["design"]))
    ratio_cols = []
    if baseline is not None:
        if baseline not in designs:
            raise ValueError(f"baseline {baseline!r} is not among the designs {designs}")
        base = runs[runs["design"] == baseline].set_index(list(POINT_KEYS))
        idx = pd.MultiIndex.from_frame(runs[list(POINT_KEYS)])
        for m in RATIO_COLUMNS:
            if m in runs.columns:
                runs[f"{m}_ratio"] = runs[m].to_numpy() / base[m].reindex(idx).to_numpy()
                ratio_cols.append(f"{m}_ratio")
    ranked = [d for d in designs if d != baseline] if ranked is None else list(ranked)
    unknown = [d for d in ranked if d not in designs]
    if unknown:
        raise ValueError(f"ranked names design(s) {unknown} that are not in the sweep ({designs})")

    value_cols = ["harvested_W", "dissipated_W", "Wh_per_km", *ratio_cols]
    g = runs.groupby(["design", *cond], sort=False)[value_cols]
    summary = g.mean().add_suffix("_mean").join(g.std(ddof=1).add_suffix("_std"))
    summary["n_seeds"] = g.size()
    summary["harvest_fraction"] = summary["harvested_W_mean"] / summary["dissipated_W_mean"]
    summary = summary.reset_index()

    # rankings: by the mean over seeds, and seed by seed
    sel = summary[summary["design"].isin(ranked)]
    per_seed = runs[runs["design"].isin(ranked)]
    seed_rank = per_seed.groupby(list(POINT_KEYS), sort=False).apply(
        lambda t: _ranking(t.set_index("design")["harvested_W"]), include_groups=False).rename("ranking")
    rows = []
    for c, tab in sel.groupby(cond, sort=False):
        ranking = _ranking(tab.set_index("design")["harvested_W_mean"])
        seeds_rank = seed_rank.xs(c, level=cond) if len(cond) else seed_rank
        rows.append({**dict(zip(cond, c)), "ranking": ranking, "leader": ranking.split(" > ")[0],
                     "seeds_same_ranking": float(np.mean(seeds_rank.to_numpy() == ranking)),
                     "n_seeds": int(seeds_rank.size)})
    rankings = pd.DataFrame(rows)
    if reference is None:
        ref_row = rankings.iloc[0]
    else:
        bad = [k for k in reference if k not in cond]
        if bad:
            raise ValueError(f"reference may only name {cond}, got {bad}")
        match = np.logical_and.reduce([rankings[k] == v for k, v in reference.items()])
        if not match.any():
            raise ValueError(f"reference {dict(reference)} is not a condition of the sweep")
        ref_row = rankings[match].iloc[0]
    rankings["same_as_reference"] = rankings["ranking"] == ref_row["ranking"]
    rankings.attrs["reference"] = {k: ref_row[k] for k in cond}
    out = {"runs": runs, "summary": summary, "rankings": rankings}

    if spectral is not None:
        _require_columns("spectral", spectral, [*cond, "design", "harvested"])
        spec = spectral.groupby(["design", *cond], sort=False)[["harvested", "dissipated"]].sum()
        spec = spec.rename(columns={"harvested": "spectral_harvested_W", "dissipated": "spectral_dissipated_W"})
        agree = summary.set_index(["design", *cond])[["harvested_W_mean", "harvested_W_std", "n_seeds"]]
        missing = agree.index.difference(spec.index)
        if len(missing):
            raise ValueError(f"spectral has no estimate for {list(missing[:3])} (and {max(len(missing) - 3, 0)} more)")
        agree = agree.join(spec, how="left")
        agree["stderr_W"] = agree["harvested_W_std"] / np.sqrt(agree["n_seeds"])
        agree["time_over_spectral"] = agree["harvested_W_mean"] / agree["spectral_harvested_W"]
        agree["z"] = (agree["harvested_W_mean"] - agree["spectral_harvested_W"]) / agree["stderr_W"]
        out["agreement"] = agree.reset_index()
    if design_info is not None:
        _require_columns("design_info", design_info, ["design", "technology", "variant", "device_of"])
        missing = sorted(set(runs["design"]) - set(design_info["design"]))
        if missing:
            raise ValueError(f"design_info has no row for design(s) {missing}")
        kind = design_info.set_index("design")[["technology", "variant"]]
        for name in ("runs", "summary", "agreement"):
            if name in out:
                table = out[name]
                at = table.columns.get_loc("design") + 1
                for k, col in enumerate(("technology", "variant")):
                    table.insert(at + k, col, table["design"].map(kind[col]).to_numpy())
        out["designs"] = design_info.reset_index(drop=True)
    return out
