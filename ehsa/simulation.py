"""Full-cycle time-domain simulation of a vehicle fitted with harvesters.

:func:`simulate` drives the assembled LTI model of :mod:`ehsa.model` with the
road heights under each tyre (an ISO 8608 profile sampled along the distance
the driving cycle covers, :mod:`ehsa.road`) and the cycle's longitudinal
acceleration, and returns a :class:`SimulationResult`.

Discretization is exact for the model: the matrix exponential of the
continuous system with a first-order hold on the input (the input is taken
piecewise linear between samples, which is what :func:`scipy.signal.lsim`
does), propagated by :mod:`ehsa.lti`. The only approximation is therefore the
sampling of the input itself, controlled by ``sample_rate``.

Array convention
----------------
Every time series has time along axis 0. The run's solution is its state
trajectory ``result.states``, ``(N, n)``, one column per label of
``model.state_labels``, and its inputs ``result.inputs``, ``(N, m)`` (road
heights ``road_FL`` … then ``accel_x``). Outputs are derived from them on
demand (``y = C x + D u``): ``result[label]`` returns one output, input, or
``"speed"``/``"position"`` as a 1-D array; ``result.outputs`` is the full
``(N, p)`` output matrix with columns ``result.output_labels``. Per-corner
quantities are named ``<quantity>_<corner>``.

Streaming runs
--------------
Every summary of a run — :meth:`~SimulationResult.mean_powers`,
:meth:`~SimulationResult.ride_metrics`, :meth:`~SimulationResult.energy_audit`
— comes from one compiled pass over the states (``ehsa._kernels_simulation``).
``simulate(..., keep_states=False)`` runs that pass straight behind the
propagation, chunk by chunk, and keeps no time series: its result holds the
summaries only (a few kilobytes, where a kept WLTC class 3b run holds 190 MB),
equal to the bit to those of the same run with its states kept; its
time-series accessors raise :class:`StatesNotKeptError`. Batch jobs
(:func:`ehsa.sweep.run_batch`) run so.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass, field

import numba
import numpy as np
import pandas as pd

from . import lti
from ._kernels_lti import chunk_ends
from ._kernels_simulation import LANES, LAYOUT, PASS_OUTPUTS, PASS_PRODUCTS, streaming_pass, superposed_pass, \
    trajectory_pass
from ._validation import readonly_view, require_bool, require_choice, require_rate
from .cycles import MOVING_SPEED, _grid_kinematics_into, time_grid
from .model import Model, _seat_weights, assemble
from .metrics import AccelerationSums, RideRecord, discrete_weighting, ride_metrics as _ride_metrics
from .nonlinear import NonlinearModel, NonlinearResults, assemble_nonlinear, is_nonlinear
from .nonlinear import propagate as _propagate_nonlinear
from .powers import ENERGY_SINKS, POWER_TERMS, PRODUCTS, block_matrix, coefficients, needed_products, \
    products_of_series
from .road import WHEEL_INPUTS, RoadBand, _check_seed, _wheel_inputs, road_class as _road_class, wheel_inputs
from .sampling import check_sampling
from .vehicle import FullCar

__all__ = ["DEFAULT_SAMPLE_RATE", "NonlinearSimulationResult", "SimulationResult", "StatesNotKeptError",
           "simulate", "road_inputs_for"]

#: Default sampling rate, Hz, chosen by a convergence test on WLTC class 3b,
#: class C road, Twizy with each of the paper's designs (``benchmarks/
#: convergence.py``): doubling it from this value changes every per-corner mean
#: power by less than 0.5 % (0.18 % at most). See the docstring of :func:`simulate`.
DEFAULT_SAMPLE_RATE = 500.0



def road_inputs_for(vehicle, cycle, time, *, road_class="C", seed=0, wheel_input="physical", band=None):
    """Road heights under each tyre on ``time`` (N, ncorner), m.

    For a quarter car the front-left wheel input of the same convention is used.
    """
    band = RoadBand() if band is None else band
    speed, position, _ = cycle.kinematics_at(time)
    if isinstance(vehicle, FullCar):
        kw = dict(wheelbase=vehicle.wheelbase, track=vehicle.track)
    else:
        kw = {}
    r = wheel_inputs(
        time, position, speed, road_class=road_class, seed=seed, wheel_input=wheel_input, band=band, **kw
    )
    return r if isinstance(vehicle, FullCar) else r[:, :1]


class StatesNotKeptError(RuntimeError):
    """A time series of a run simulated with ``keep_states=False`` was asked for.

    Such a run keeps its summaries only (:meth:`SimulationResult.mean_powers`,
    :meth:`~SimulationResult.ride_metrics`, :meth:`~SimulationResult.energy_audit`).
    """

    def __init__(self, what: str):
        super().__init__(
            f"{what} is a time series, and this run was simulated with keep_states=False: its states were not "
            f"kept (nor its inputs, time, speed and position). Its summaries are there (mean_powers(), "
            f"ride_metrics(), energy_audit()); simulate again with keep_states=True for time series.")


#: The fields of :class:`SimulationResult` that hold time series (``None`` in a streaming run).
_SERIES_FIELDS = ("time", "states", "inputs", "speed", "position")


@dataclass(frozen=True)
class SimulationResult:
    """Time series of one simulation and the quantities derived from them.

    Attributes
    ----------
    time : ndarray (N,)
        s, uniform. ``time``, ``speed`` and ``position`` are read-only: the
        runs on one cycle at one rate share them.
    states : ndarray (N, n)
        State trajectory, columns ``model.state_labels`` (SI units).
    inputs : ndarray (N, m)
        Road heights under each tyre (m) and, for a full car, ``accel_x``.
    speed, position : ndarray (N,)
        Vehicle speed (m/s) and distance driven (m).
    model : Model
        The assembled model (replay the run with :meth:`~ehsa.model.Model.to_state_space`
        and :func:`scipy.signal.lsim` on ``inputs`` from ``initial_state``).
    initial_state, final_state : ndarray (n,)
    meta : dict
        Cycle name, road class, seed, wheel-input convention, sample rate,
        ``samples`` and ``keep_states``.

    Notes
    -----
    A run simulated with ``keep_states=False`` (:func:`simulate`) holds no
    time series: ``time``, ``states``, ``inputs``, ``speed``, ``position``
    and every method that returns a series raise :class:`StatesNotKeptError`;
    its summaries are computed during the run and equal those of the same
    run with its states kept.
    """

    time: np.ndarray = field(repr=False)
    states: np.ndarray = field(repr=False)
    inputs: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    position: np.ndarray = field(repr=False)
    model: Model = field(repr=False)
    initial_state: np.ndarray = field(repr=False)
    final_state: np.ndarray = field(repr=False)
    meta: dict = field(default_factory=dict)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # -- access ----------------------------------------------------------------------
    @property
    def states_kept(self) -> bool:
        """Whether the run kept its time series (``simulate(..., keep_states=True)``)."""
        return self.__dict__["_states"] is not None

    @property
    def n_samples(self) -> int:
        """Number of samples of the run."""
        t = self.__dict__["_time"]
        return int(t.size) if t is not None else int(self.meta["samples"])

    @property
    def corners(self) -> tuple:
        """Corner labels, in the order of every per-corner table."""
        return self.model.corners

    @property
    def sample_rate(self) -> float:
        """Sampling rate of the run, Hz."""
        return float(self.meta["sample_rate"])

    @property
    def moving(self) -> np.ndarray:
        """Samples at which the vehicle moves (speed above :data:`ehsa.cycles.MOVING_SPEED`)."""
        return self.speed > MOVING_SPEED

    @property
    def distance(self) -> float:
        """Distance driven over the run, m."""
        s = self._one_pass()
        return float(s["distance_m"])

    @property
    def output_labels(self) -> tuple:
        """Labels of the model's outputs, the columns of :attr:`outputs`."""
        return self.model.output_labels

    @property
    def input_labels(self) -> tuple:
        """Labels of the inputs, the columns of :attr:`inputs`."""
        return self.model.input_labels

    def series(self, *labels: str) -> np.ndarray:
        """Outputs ``labels`` as a ``(len(labels), N)`` array, computed in one pass over the states.

        Each row is contiguous; results are cached on the result object.
        """
        missing = [lab for lab in labels if lab not in self._cache]
        if missing:
            for lab in missing:
                if lab not in self.output_labels:
                    raise KeyError(f"unknown output {lab!r}; outputs are {', '.join(self.output_labels)}")
            idx = [self.output_labels.index(lab) for lab in missing]
            c, d = self.model.C[idx], self.model.D[idx]
            y = c @ self.states.T
            if np.any(d):
                y += d @ self.inputs.T
            for lab, row in zip(missing, y):
                self._cache[lab] = row
        return np.array([self._cache[lab] for lab in labels]) if len(labels) != 1 else self._cache[labels[0]][None]

    @property
    def outputs(self) -> np.ndarray:
        """All outputs, ``(N, p)``, columns :attr:`output_labels` (computed from the states)."""
        return self.states @ self.model.C.T + self.inputs @ self.model.D.T

    def __getitem__(self, label: str) -> np.ndarray:
        if label in self.output_labels:
            return self.series(label)[0]
        if label in self.input_labels:
            return self.inputs[:, self.input_labels.index(label)]
        if label in ("speed", "position", "time"):
            return getattr(self, label)
        raise KeyError(f"unknown series {label!r}; outputs are {', '.join(self.output_labels)}")

    def __repr__(self) -> str:
        kept = "states kept" if self.states_kept else "states not kept"
        return (f"SimulationResult({self.meta.get('cycle')!r}, road {self.meta.get('road_class')!r}, seed "
                f"{self.meta.get('seed')!r}, {self.meta.get('wheel_input')!r}, {self.n_samples} samples at "
                f"{self.sample_rate:g} Hz, {kept})")

    # -- powers ------------------------------------------------------------------------
    def power_series(self) -> pd.DataFrame:
        """Instantaneous powers per corner, W, on :attr:`time`.

        Columns ``<term>_<corner>`` for the terms of :data:`ehsa.powers.POWER_TERMS`
        (:func:`ehsa.powers.coefficients` defines them):

        * ``harvested`` — :math:`R_e i^2`, delivered to the load resistor;
        * ``copper_loss`` — :math:`R_i i^2`, in the generator's winding;
        * ``mechanical_loss`` — transmission losses of the efficiency model
          (zero when every efficiency is 1): the strut-side power minus the
          ideal drivetrain's, :math:`(m_{eq}-m_{ideal}) a v + (n k_i/\\eta - n k_e) i v`;
        * ``cable_loss`` — :math:`c_s (\\dot s - \\dot x_d)^2` (the series element of a cable drive or a hydraulic EHSA);
        * ``viscous_loss`` — :math:`c \\dot s^2` (viscous damper);
        * ``dissipated`` — force × velocity at the strut: the total power the
          device takes out of the suspension (including the instantaneous
          exchange with its stored energy, which averages out).
        """
        stems = dict.fromkeys(stem for p in PRODUCTS for stem in p.outputs)
        self.series(*[f"{q}_{c}" for c in self.corners for q in stems])  # one pass over the states for all of them
        cols = {}
        for info in self.model.corner_info:
            powers = products_of_series(self.__getitem__, info.corner) @ coefficients(info).T
            for k, term in enumerate(POWER_TERMS):
                cols[f"{term}_{info.corner}"] = powers[:, k]
        return pd.DataFrame(cols, index=pd.Index(self.time, name="time_s"))

    def mean_powers(self, moving_only: bool = True) -> pd.DataFrame:
        """Mean powers per corner and the energy harvested over the run.

        Parameters
        ----------
        moving_only : bool
            Average over the samples at which the vehicle moves (the paper's
            Figs. 21–23 exclude "the full-stop times in the driving cycle").

        Returns
        -------
        DataFrame
            Indexed by corner (FL, FR, RL, RR; ``Q`` for a quarter car), columns
            ``harvested``, ``copper_loss``, ``mechanical_loss``, ``cable_loss``,
            ``viscous_loss``, ``dissipated`` (W, means), ``energy_Wh`` (energy
            delivered to the load over the whole run, Wh) and ``Wh_per_km``.

        Notes
        -----
        The terms are those of :meth:`power_series`, averaged without forming
        them: one compiled pass over the states, shared with
        :meth:`ride_metrics` and :meth:`energy_audit`, sums the products of
        the outputs they are made of (``energy_Wh`` by the trapezoidal rule).
        """
        s = self._one_pass()
        n = s["n_moving"] if moving_only else s["n"]
        if n == 0:
            raise ValueError("the vehicle never moves in this run: no moving-time mean exists")
        means = (s["moving"] if moving_only else s["all"]) / n
        dt = 1.0 / self.sample_rate
        km = s["distance_m"] / 1000.0
        energy = _trapezoid(s, 0, dt) / 3600.0  # J -> Wh, over the whole run
        table = {t: means[k] for k, t in enumerate(POWER_TERMS)}
        table["energy_Wh"] = energy
        table["Wh_per_km"] = energy / km if km > 0 else np.full(energy.shape, np.nan)
        return pd.DataFrame(table, index=pd.Index(self.corners, name="corner"))

    def _one_pass(self) -> dict:
        """Everything the metric methods need from the outputs, in one compiled pass.

        The pass (``ehsa._kernels_simulation``) sums the products of
        :data:`ehsa.powers.PRODUCTS` at every corner, the ride quantities
        (with the weighting filter of :func:`ehsa.metrics.discrete_weighting`)
        and the energy audit's inputs; :func:`ehsa.powers.block_matrix` turns
        the power sums into power terms. A streaming run computes it during
        :func:`simulate`; a run with its states kept on the first call. Keys:
        see :func:`_pass_results`.
        """
        out = self._cache.get(_PASS_KEY)
        if out is None:
            spec = _PassSpec.of(self.model, self.sample_rate, self.meta.get("seats", ()))
            out = spec.over_states(self.states, self.inputs, self.moving.astype(float),
                                   float(self.position[-1] - self.position[0]), self.initial_state)
            self._cache[_PASS_KEY] = out
        return out

    def total_mean_power(self, moving_only: bool = True) -> pd.Series:
        """Sum over corners of :meth:`mean_powers` (the paper's :math:`\\overline{P_{Tave}}`)."""
        return self.mean_powers(moving_only).sum(axis=0)

    # -- ride comfort and road holding --------------------------------------------------
    def body_acceleration_at(self, x: float = 0.0, y: float = 0.0) -> np.ndarray:
        """Vertical acceleration of the body at ``(x, y)`` in the body frame (m from the CoG), m/s².

        :math:`\\ddot z - x\\ddot\\theta + y\\ddot\\varphi` (small angles; pitch nose-down and
        roll left-up positive, as in :mod:`ehsa.vehicle`). A quarter car has only bounce.
        """
        a = self["bounce_acceleration"].copy()
        if "pitch_acceleration" in self.output_labels:
            a += -x * self["pitch_acceleration"] + y * self["roll_acceleration"]
        return a

    def ride_metrics(self, seat: tuple[float, float] | None = None, *, weighted: bool = True) -> pd.Series:
        """Ride-comfort and road-holding metrics of the run.

        Parameters
        ----------
        seat : (x, y), optional
            Seat position in the body frame, m from the CoG (forward, left).
            Adds ``seat_aw`` etc. for the vertical acceleration there
            (:meth:`body_acceleration_at`). A streaming run knows the seats
            given to :func:`simulate` only.
        weighted : bool
            Include the W_k-weighted metrics (``cog_aw``, ``cog_vdv`` and the
            seat's).

        Returns
        -------
        Series
            :func:`ehsa.metrics.ride_metrics` of the run: ``cog_aw`` (ISO
            2631-1 W_k-weighted r.m.s. vertical acceleration at the CoG),
            ``cog_vdv``, ``cog_rms``, ``cog_peak``, the seat's, per corner
            ``tire_load_ratio_<c>``, ``travel_rms_<c>`` and ``travel_peak_<c>``
            (suspension travel about static equilibrium) and the worst corner
            of each. Computed over the whole run (stops included).

        Notes
        -----
        All of them come from the compiled pass over the states, the W_k
        weighting included: the analog filter of ISO 2631-1 Annex A,
        discretized exactly for an input that follows the cubic Hermite
        interpolant of the acceleration and its rate (both outputs of the
        model), see :func:`ehsa.metrics.discrete_weighting`. They agree with
        the FFT definition (:func:`ehsa.metrics.weighted_rms`) to within the
        start of the record: a causal filter starts at rest, the FFT takes
        the record as periodic (1e-5 relative on full driving cycles, which
        start and end at rest).
        """
        s = self._one_pass()
        seat_sums = None
        if seat is not None:
            key = _seat_key(seat)
            if key in s["seats"]:
                seat_sums = s["channels"][1 + s["seats"].index(key)]
            elif self.states_kept:
                cached = self._cache.get(("<seat pass>", key))
                if cached is None:
                    spec = _PassSpec.of(self.model, self.sample_rate, (key,))
                    cached = spec.over_states(self.states, self.inputs, self.moving.astype(float),
                                              s["distance_m"], self.initial_state)["channels"][1]
                    self._cache[("<seat pass>", key)] = cached
                seat_sums = cached
            else:
                raise StatesNotKeptError(f"the seat acceleration at {key} (this run's seats: {list(s['seats'])})")
        return _ride_series(self, s, seat_sums, weighted)

    def initial_state_strut(self, j: int) -> float:
        """Strut deflection at the start of the run (equilibrium on the initial road), m."""
        c = self.corners[j]
        row = self.model.C[self.model.output_labels.index(f"strut_displacement_{c}")]
        return float(row @ self.initial_state)

    # -- energy audit -----------------------------------------------------------------
    def stored_energy(self, x: np.ndarray, u: np.ndarray) -> float:
        """Energy stored in state ``x`` with input ``u``, J.

        Kinetic energy of body, wheels and (ideal) drivetrains, strain energy
        of springs, tyres and cables, magnetic energy of the windings.
        """
        m = self.model
        nq = len(m.dof_labels)
        q, qd = x[:nq], x[nq : 2 * nq]
        M = m.mass.copy()
        K = m.stiffness.copy()
        strut = _strut_rows(m)
        for j, info in enumerate(m.corner_info):
            w = m.dof_labels.index(f"wheel_{info.corner}")
            K[w, w] -= info.tire_stiffness  # replaced by the tyre's own term below
            dm = info.reflected_mass - info.ideal_mass
            if info.has_drive_dof:
                k = m.dof_labels.index(f"drive_{info.corner}")
                M[k, k] -= dm
            elif dm:
                M -= dm * np.outer(strut[j], strut[j])
        e = 0.5 * qd @ M @ qd + 0.5 * q @ K @ q
        for j, info in enumerate(m.corner_info):
            w = m.dof_labels.index(f"wheel_{info.corner}")
            e += 0.5 * info.tire_stiffness * (u[j] - q[w]) ** 2
        for s, lab in enumerate(m.state_labels):
            if lab.startswith("current_"):
                c = lab.split("_", 1)[1]
                info = m.corner_info[m.corners.index(c)]
                e += 0.5 * info.inductance * x[s] ** 2
        return float(e)

    def energy_audit(self) -> pd.Series:
        """Energy balance of the run, J.

        ``road_input`` (tyre force × road velocity, summed over the tyres) +
        ``acceleration_input`` (pitch moment × pitch rate) must equal the
        dissipated energies (``harvested``, ``copper_loss``,
        ``mechanical_loss``, ``cable_loss``, ``viscous_loss``) plus the change
        of ``stored`` energy; ``residual`` is what is left and
        ``relative_residual`` its ratio to the input. Integrals are by the
        trapezoidal rule on the samples (the road velocity is exactly
        piecewise constant under the first-order hold; the tyre force's
        integral over a step has its Euler-Maclaurin end correction, exact to
        O(dt^4) per step), summed in the compiled pass over the states.
        """
        dt = 1.0 / self.sample_rate
        s = self._one_pass()
        road_in = float(np.sum(s["road_work"]))
        acc_in = float(dt * (s["accel_power"] - 0.5 * (s["accel_power_first"] + s["accel_power_last"])))
        out = {"road_input": road_in, "acceleration_input": acc_in}
        for term in ENERGY_SINKS:
            out[term] = float(np.sum(_trapezoid(s, POWER_TERMS.index(term), dt)))
        e0 = self.stored_energy(self.initial_state, s["u_first"])
        e1 = self.stored_energy(self.final_state, s["u_last"])
        out["stored"] = e1 - e0
        total_in = road_in + acc_in
        spent = sum(out[t] for t in ENERGY_SINKS)
        out["residual"] = total_in - spent - out["stored"]
        out["relative_residual"] = out["residual"] / total_in if total_in else np.nan
        return pd.Series(out, name="energy_J")

    # -- export -------------------------------------------------------------------------
    def to_pandas(self) -> pd.DataFrame:
        """All series in one DataFrame indexed by time (s): outputs, inputs, speed, position."""
        df = pd.DataFrame(self.outputs, columns=list(self.output_labels))
        for k, lab in enumerate(self.input_labels):
            df[lab] = self.inputs[:, k]
        df["speed"] = self.speed
        df["position"] = self.position
        df.index = pd.Index(self.time, name="time_s")
        return df


def _series_field(name: str) -> property:
    """The time-series field ``name`` of :class:`SimulationResult`: raises if the run did not keep it."""
    key = f"_{name}"

    def get(self):
        value = self.__dict__[key]
        if value is None:
            raise StatesNotKeptError(name)
        return value

    def put(self, value):  # only the dataclass's __init__ gets here: the class is frozen
        self.__dict__[key] = value

    return property(get, put)  # documented in the class's Attributes (one entry each in the API reference)


# The series fields are properties over the dataclass's fields (set after the class is built, so that
# the dataclass keeps its fields and constructor), to raise a clear error in a run that did not keep them.
for _name in _SERIES_FIELDS:
    setattr(SimulationResult, _name, _series_field(_name))
del _name

@dataclass(frozen=True)
class NonlinearSimulationResult(NonlinearResults, SimulationResult):
    """The result of a nonlinear run: a :class:`SimulationResult` with :class:`ehsa.nonlinear.NonlinearResults`.

    ``states`` are the augmented states of :class:`ehsa.nonlinear.NonlinearModel`
    and ``modes`` (N, ne) the elements' modes (:func:`ehsa.nonlinear.propagate`);
    the power terms, the energy audit and the stored energy include every
    nonlinear element, and ``engagement_fraction``, ``conduction_fraction``
    and ``limit_times`` report how long each spent in each state (see
    :class:`ehsa.nonlinear.NonlinearResults`).
    """

    modes: np.ndarray = field(default=None, repr=False)

    def ride_metrics(self, seat: tuple[float, float] | None = None, *, weighted: bool = True) -> pd.Series:
        """Ride-comfort and road-holding metrics of the run, as :meth:`SimulationResult.ride_metrics`.

        From the compiled pass over the run's states
        (:func:`ehsa.nonlinear.summary_pass`), with the linear path's W_k
        filter (:func:`ehsa.metrics.discrete_weighting`) on the cubic Hermite
        interpolant of the acceleration and its rate; the rate's share from
        the elements' channels is their change over each step (exact for
        channels linear over a step; a motion rectifier's clutch force, held
        constant over a step, jumps at the samples and is spread over the
        step). Within the tolerance of the linear path against the FFT
        definition (:func:`ehsa.metrics.weighted_rms`; ``tests/test_nonlinear.py``).
        """
        key = None if seat is None else _seat_key(seat)
        s = self._summary(key)
        return _ride_series(self, s, None if key is None else s["channels"][1 + s["seats"].index(key)], weighted)


#: Key of the one-pass results in ``SimulationResult._cache`` (no output has this label).
_PASS_KEY = "<one pass>"
# The compiled pass sums the products of ehsa.powers, in that order.
assert PASS_PRODUCTS == tuple(p.name for p in PRODUCTS), "ehsa._kernels_simulation and ehsa.powers disagree"


def _ride_series(result, s: dict, seat_sums, weighted: bool) -> pd.Series:
    """The ride metrics of a run from its compiled pass's sums ``s`` (linear or nonlinear), seat sums optional."""
    n = s["n"]

    def sums(row):
        return AccelerationSums(samples=n, sq=float(row[0]), peak=float(row[3]), weighted_sq=float(row[1]),
                                weighted_4th=float(row[2]))

    record = RideRecord(
        fs=result.sample_rate,
        samples=n,
        body=sums(s["channels"][0]),
        corners=result.corners,
        static_tire_load=np.asarray(result.model.static_tire_load, dtype=float),
        tire_force_sq=s["tire_sq"],
        travel_sq=s["travel_sq"],
        travel_peak=s["travel_peak"],
        seat=None if seat_sums is None else sums(seat_sums),
    )
    return pd.Series(_ride_metrics(record, weighted=weighted), name="ride_metrics")


def _seat_key(seat) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in seat)
    except (TypeError, ValueError):
        raise ValueError(f"seat must be an (x, y) position in m, got {seat!r}") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise ValueError(f"seat must be finite, got {seat!r}")
    return (x, y)


def _trapezoid(s: dict, term: int, dt: float) -> np.ndarray:
    """Trapezoidal integral over the whole run of power term ``term`` of :data:`ehsa.powers.POWER_TERMS`, per corner, J."""
    return dt * (s["all"][term] - 0.5 * (s["first"][term] + s["last"][term]))


def _sparse_rows(mat: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row pointers, column indices and values of the nonzero entries of ``mat`` (CSR)."""
    nz = mat != 0.0
    ptr = np.concatenate([[0], np.cumsum(nz.sum(axis=1))]).astype(np.int64)
    cols = np.nonzero(nz)[1].astype(np.int64)
    return ptr, cols, np.ascontiguousarray(mat[nz], dtype=float)


def _strut_rows(model: Model) -> np.ndarray:
    nq = len(model.dof_labels)
    rows = []
    for c in model.corners:
        i = model.output_labels.index(f"strut_displacement_{c}")
        rows.append(model.C[i, :nq])
    return np.array(rows)


@dataclass(frozen=True, eq=False)
class _PassSpec:
    """What the compiled pass of a model reads and how (the arguments of ``ehsa._kernels_simulation``).

    Rows of outputs, in the kernel's layout (:data:`ehsa._kernels_simulation.LAYOUT`):
    the power outputs of every corner (the drivetrain's only where a power term
    needs them), the wheel velocities and the pitch velocity (energy audit),
    and per acceleration channel — the CoG's bounce, then one per seat — the
    acceleration, its rate ``c_a (A x + B u)`` and its feedthrough of the
    inputs ``D_a u`` (the Hermite data of the weighting filter).
    """

    model: Model
    seats: tuple
    C: np.ndarray
    D: np.ndarray
    lay: np.ndarray
    dt: float
    acoef: float
    kt: np.ndarray
    s0_rows: np.ndarray  # strut-displacement rows of C (travel about the initial state)
    filt: tuple

    @classmethod
    def of(cls, model: Model, sample_rate: float, seats=()) -> "_PassSpec":
        seats = tuple(_seat_key(s) for s in seats)
        labels = model.output_labels
        nc = len(model.corners)
        infos = model.corner_info
        # the drivetrain's outputs only where a corner's power terms need them
        needed = dict(zip((p.name for p in PRODUCTS), needed_products(infos)))
        ng = 7 if needed["a_d v_d"] else 6 if needed["i v_d"] or needed["(v - v_d)^2"] else 5
        rows = [f"{q}_{c}" for q in PASS_OUTPUTS[:ng] for c in model.corners]
        rows += [f"wheel_velocity_{c}" for c in model.corners]
        C = [model.C[labels.index(lab)] for lab in rows]
        D = [model.D[labels.index(lab)] for lab in rows]
        pitch = bool(model.pitch_from_acceleration and "accel_x" in model.input_labels)
        if pitch:
            C.append(model.C[labels.index("pitch_velocity")])
            D.append(model.D[labels.index("pitch_velocity")])
        row_acc = len(C)

        def channel(weights):  # acceleration, its rate, its feedthrough, of a combination of body accelerations
            ca = sum(w * model.C[labels.index(lab)] for lab, w in weights)
            da = sum(w * model.D[labels.index(lab)] for lab, w in weights)
            if len(weights) == 1:  # the output itself, to the bit
                ca, da = model.C[labels.index(weights[0][0])], model.D[labels.index(weights[0][0])]
            return [(ca, da), (ca @ model.A, ca @ model.B), (np.zeros_like(ca), da)]

        chans = [channel([("bounce_acceleration", 1.0)])]
        for x, y in seats:
            chans.append(channel(_seat_weights(labels, x, y)))
        for ch in chans:
            for c_row, d_row in ch:
                C.append(c_row)
                D.append(d_row)
        veh = model.vehicle
        acoef = -veh.sprung_mass * veh.cog_height if pitch else 0.0
        lay = np.array([nc, ng, len(chans), len(rows) - nc, len(rows) if pitch else -1, row_acc,
                        model.input_labels.index("accel_x") if pitch else -1], dtype=np.int64)
        assert len(lay) == len(LAYOUT)
        dw = discrete_weighting(float(sample_rate))
        filt = (dw.lam_real, dw.sigma, dw.omega, dw.forcing, dw.output, dw.rest)
        s0_rows = np.array([model.C[labels.index(f"strut_displacement_{c}")] for c in model.corners])
        return cls(model=model, seats=seats, C=np.array(C), D=np.array(D), lay=lay, dt=1.0 / float(sample_rate),
                   acoef=float(acoef), kt=np.array([info.tire_stiffness for info in infos], dtype=float),
                   s0_rows=s0_rows, filt=filt)

    def _args(self, x0: np.ndarray) -> tuple:
        xp, xi, xv = _sparse_rows(self.C)
        up, ui, uv = _sparse_rows(self.D)
        s0 = np.array([float(row @ x0) for row in self.s0_rows])
        return (xp, xi, xv, up, ui, uv, s0, self.lay, self.dt, self.acoef, self.kt, *self.filt)

    def over_states(self, x: np.ndarray, u: np.ndarray, weight: np.ndarray, distance: float,
                    x0: np.ndarray) -> dict:
        """The pass over a stored trajectory ``x`` (N, n) from ``x0`` with inputs ``u``; ``weight`` 1.0 where moving."""
        x = np.ascontiguousarray(x, dtype=float)
        # read-only, as the streaming pass's inputs (ehsa.lti's plan): one signature of trajectory_pass and of its
        # callees for both, which the warm-up's streaming group compiles first
        u = readonly_view(u)
        args = self._args(x0)
        raw = trajectory_pass(x, u, weight, *args)
        ends = [trajectory_pass(x[k : k + 1], u[k : k + 1], weight[k : k + 1], *args) for k in (0, x.shape[0] - 1)]
        return self._results(raw, ends, x.shape[0], weight, distance, u[0], u[-1])

    def streaming(self, plan: "lti._Plan", weight: np.ndarray, distance: float, x0: np.ndarray):
        """The pass straight behind the propagation of ``plan`` (no state history); also the final state."""
        n, m, N = plan.disc.n, plan.disc.m, plan.N
        u = plan.u
        nchunk = plan.starts.size
        if plan.one_pass:
            # the chunks' true start states are computed during the walk, from the end of the chunk before
            st_pass = plan.pass_starts
            true = np.empty((nchunk, n))
            true[0] = plan.xi0
            pw_r, mu_r, mu_i = lti._modal_powers(plan.disc.modal, plan.L)
        else:
            ends = np.zeros((nchunk, n))
            chunk_ends(*plan.kernel_args[:5], plan.modal, u, plan.starts, ends, ends, nchunk - 1, lti._BLOCK)
            st_pass = true = plan.true_starts(ends)
            pw_r = mu_r = mu_i = lti._DUMMY_1D
        first_x, last_x, last = np.empty(n), np.empty(n), np.empty(n + m)
        args = self._args(x0)
        # the two walks side by side need two threads that really run at once: with numba's JIT disabled
        # (NUMBA_DISABLE_JIT, a debugging switch) prange is range, and the producer would wait for ever
        piped = numba.get_num_threads() >= 2 and not numba.config.DISABLE_JIT
        raw = streaming_pass(*plan.kernel_args[:7], u, plan.starts, st_pass, true, plan.horizon, pw_r, mu_r, mu_i,
                             plan.one_pass, lti._BLOCK, piped, first_x, last_x, last, weight, *args)
        ends = [trajectory_pass(row[None], u[k : k + 1], weight[k : k + 1], *args)
                for row, k in ((first_x, 0), (last_x, N - 1))]
        if plan.one_pass:
            plan.correct_last(last, true)
        return self._results(raw, ends, N, weight, distance, u[0], u[-1]), plan.final_state(last)

    def _results(self, raw, ends, N, weight, distance, u_first, u_last) -> dict:
        """The pass's sums as the metric methods read them.

        Keys: ``all``, ``moving``, ``first``, ``last`` — (6, ncorner) sums
        over all samples and over the moving ones, and first and last values,
        of the terms of :data:`ehsa.powers.POWER_TERMS` as
        :meth:`SimulationResult.power_series` defines them; ``tire_sq``,
        ``travel_sq``, ``travel_peak`` — (ncorner,) sums of the squared tyre
        force and travel about the initial strut deflection and the largest
        |travel|; ``channels`` — (1 + seats, 4) per acceleration channel (the
        CoG, then ``seats``) the sums of a², a_w², a_w⁴ and the largest |a|;
        ``road_work`` (ncorner,), ``accel_power`` and its first and last
        values — the energy audit's inputs; ``n``, ``n_moving``,
        ``distance_m``, ``u_first``, ``u_last``, ``seats``.
        """
        sums, peaks, channels, audit = raw
        infos = self.model.corner_info
        nc = len(infos)
        p = len(PRODUCTS) * nc
        terms = block_matrix(infos)
        out = dict(all=terms @ sums[:p], moving=terms @ sums[p : 2 * p], first=terms @ ends[0][0][:p],
                   last=terms @ ends[1][0][:p], tire_sq=sums[2 * p : 2 * p + nc], travel_sq=sums[2 * p + nc :],
                   travel_peak=peaks, channels=channels, road_work=audit[:nc], accel_power=float(audit[nc]),
                   accel_power_first=float(ends[0][3][nc]), accel_power_last=float(ends[1][3][nc]), n=int(N),
                   n_moving=int(np.count_nonzero(weight)), distance_m=float(distance),
                   u_first=np.array(u_first, dtype=float), u_last=np.array(u_last, dtype=float), seats=self.seats)
        for key in ("all", "moving", "first", "last"):
            out[key] = out[key].reshape(len(POWER_TERMS), nc)
        return out


# -- the arguments of simulate, checked before anything is allocated -------------------------


def _checked_arguments(cycle, road_class, seed, sample_rate, wheel_input, pitch_from_acceleration, band):
    """``simulate``'s cycle (a name loaded) and sample rate (as a float), after checking every scalar argument.

    The errors name the argument: a wrong type raises ``TypeError``, a wrong
    value ``ValueError`` (see :func:`simulate`).
    """
    from .cycles import DrivingCycle, load_cycle

    if isinstance(cycle, str):
        cycle = load_cycle(cycle)
    elif not isinstance(cycle, DrivingCycle):
        raise TypeError(f"cycle must be a DrivingCycle or the name of a shipped cycle, got {type(cycle).__name__}")
    rate = require_rate("sample_rate", sample_rate)
    require_choice("wheel_input", wheel_input, WHEEL_INPUTS)
    require_bool("pitch_from_acceleration", pitch_from_acceleration)
    _road_class(road_class)
    _check_seed(seed)
    if band is not None and not isinstance(band, RoadBand):
        raise TypeError(f"band must be a RoadBand, got {type(band).__name__}")
    return cycle, rate


def simulate(
    vehicle,
    devices,
    cycle,
    road_class: str = "C",
    seed: int = 0,
    sample_rate: float = DEFAULT_SAMPLE_RATE,
    wheel_input: str = "physical",
    *,
    pitch_from_acceleration: bool = True,
    band: RoadBand | None = None,
    road=None,
    keep_states: bool = True,
    seats=(),
    limits=None,
) -> SimulationResult:
    """Simulate ``vehicle`` with ``devices`` over ``cycle`` on a random road.

    Parameters
    ----------
    vehicle : FullCar or QuarterCar
    devices : device, mapping or sequence
        Harvesters or viscous dampers: one device for every corner, or one
        per corner (see :func:`ehsa.model.normalize_devices`).
    cycle : DrivingCycle or str
        The driving cycle, or the name of a shipped one (:func:`ehsa.cycles.load_cycle`).
    road_class : str
        ISO 8608 class "A" … "H".
    seed : int
        Seed of the road profile (``numpy.random.Generator``); the same
        arguments give bit-identical results.
    sample_rate : float
        Hz, at least :func:`ehsa.sampling.minimum_sample_rate` (twice the
        larger of the road band's top frequency at the cycle's top speed and
        the model's fastest resonance). The default, 500 Hz, was chosen by a convergence test (WLTC class
        3b, class C road, physical wheel inputs, seed 0, Twizy with each
        design of Tables 4–6; ``benchmarks/convergence.py`` prints the
        table): doubling it to 1000 Hz changes the per-corner mean harvested
        and dissipated powers by at most 0.13 % (ball screw), 0.14 %
        (rack-pinion) and 0.18 % (cable drive), below the 0.5 % criterion,
        while 250 → 500 Hz still changes them by 0.52–0.72 %. The error falls
        as the square of the step (0.03–0.05 % from 1000 to 2000 Hz). The
        road band's upper limit, 2.83 cycles/m, reaches 103 Hz at the
        cycle's top speed.
    wheel_input : {"physical", "paper"}
        Road-input convention of :func:`ehsa.road.wheel_inputs`.
    pitch_from_acceleration : bool
        Include the pitch moment of the cycle's longitudinal acceleration
        (full car). On by default for full-cycle runs.
    band : RoadBand, optional
        Spatial band of the road profile (default ISO 8608's 0.011–2.83 cycles/m).
    road : ndarray (N, ncorner), optional
        Precomputed road heights on the simulation time grid (for replaying a
        run or sharing one road across designs); overrides the road arguments.
    keep_states : bool
        Keep the state trajectory and the inputs, time, speed and position
        (default). ``False`` runs a streaming simulation: the metrics' compiled
        pass follows the propagation chunk by chunk and no state history is
        stored, so the run's memory is that of its inputs and a few buffers
        (about 60 MB instead of 250 MB for WLTC class 3b at 500 Hz) and the
        result holds only its summaries — :meth:`~SimulationResult.mean_powers`,
        :meth:`~SimulationResult.ride_metrics`, :meth:`~SimulationResult.energy_audit`,
        equal to the bit to those of the same run with its states kept; its
        time series raise :class:`StatesNotKeptError`.
    seats : sequence of (x, y)
        Seat positions (m from the CoG, forward and left) whose comfort
        metrics the pass computes (``ride_metrics(seat=...)``; needed in a
        streaming run, which cannot compute them afterwards).
    limits : SuspensionLimits, optional
        Tyre lift-off and bump stops (:mod:`ehsa.limits`); none by default.

    Returns
    -------
    SimulationResult
        A :class:`NonlinearSimulationResult` when the model is
        nonlinear: a device with a rectifier or controlled ``load`` or a
        ``motion_rectifier``, or active ``limits``. Linear models take the
        exact LTI path, unchanged; nonlinear ones the compiled integrator of
        :mod:`ehsa.nonlinear`.

    Raises
    ------
    TypeError
        An argument of the wrong type (a ``sample_rate`` that is not a number,
        a ``pitch_from_acceleration`` that is not a bool, a ``cycle`` that is
        neither a :class:`~ehsa.cycles.DrivingCycle` nor a name, ``limits``
        that are not a :class:`~ehsa.limits.SuspensionLimits`).
    ValueError
        An unknown cycle name, road class or wheel-input convention; a
        ``sample_rate`` below the minimum or one whose arrays would not fit
        in the memory available (:func:`ehsa.sampling.check_sampling`),
        before anything is allocated; a travel limit on the wrong side of a
        corner's static deflection (:meth:`ehsa.limits.BumpStops.clearances`).
    """
    cycle, sample_rate = _checked_arguments(cycle, road_class, seed, sample_rate, wheel_input,
                                            pitch_from_acceleration, band)
    keep_states = require_bool("keep_states", keep_states)
    seats = tuple(_seat_key(seat) for seat in seats)
    nonlinear = is_nonlinear(devices, limits)
    if nonlinear and not keep_states:
        raise ValueError("keep_states=False streams the LTI path only: a nonlinear model (a rectifier or controlled "
                         "load, a motion rectifier or active limits) keeps its states; pass keep_states=True")
    if nonlinear:
        model = assemble_nonlinear(vehicle, devices, limits=limits, pitch_from_acceleration=pitch_from_acceleration)
    else:
        model = assemble(vehicle, devices, pitch_from_acceleration=pitch_from_acceleration)
    check_sampling(model, cycle, sample_rate, wheel_input, band=band, road_given=road is not None,
                   keep_states=keep_states)
    drive = _drive(vehicle, cycle, sample_rate, road_class=road_class, seed=seed, wheel_input=wheel_input, band=band,
                   road=road)
    if isinstance(model, NonlinearModel):
        z, modes, stats = _propagate_nonlinear(model, drive.u, 1.0 / float(sample_rate),
                                               moving=drive.speed > MOVING_SPEED)
        meta = dict({k: v for k, v in drive.meta.items() if k != "corners"},
                    pitch_from_acceleration=model.pitch_from_acceleration, samples=int(drive.u.shape[0]),
                    keep_states=True, seats=seats, nonlinear=True, **stats)
        return NonlinearSimulationResult(time=drive.time, states=z, inputs=drive.u, speed=drive.speed,
                                         position=drive.position, model=model, initial_state=z[0].copy(),
                                         final_state=z[-1].copy(), meta=meta, modes=modes)
    return _run(model, drive, keep_states=bool(keep_states), seats=seats)


@dataclass(frozen=True, eq=False)
class _Drive:
    """The inputs of a run: its time grid, the cycle's speed and position on it, and the model's inputs.

    ``u`` (N, m): road heights under each tyre, then (full car) the cycle's
    longitudinal acceleration. The same for every design on one road
    (:func:`ehsa.sweep.run_batch` builds it once per test condition).
    """

    time: np.ndarray
    u: np.ndarray
    speed: np.ndarray
    position: np.ndarray
    meta: dict


#: The cycles' kinematics on their time grids, most recently used last (:func:`_kinematics`).
_KINEMATICS: OrderedDict = OrderedDict()
#: How many (cycle, sample rate) grids :func:`_kinematics` keeps (about 29 MB each for WLTC class 3b at 500 Hz).
_KINEMATICS_SIZE = 2
_KINEMATICS_LOCK = threading.Lock()


def _kinematics(cycle, sample_rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The time grid of ``cycle`` at ``sample_rate`` and its speed, position and acceleration on it, read-only.

    :func:`ehsa.cycles.time_grid` and :func:`ehsa.cycles.uniform_kinematics`,
    kept for the last :data:`_KINEMATICS_SIZE` cycles and rates: every
    design run on one cycle (a sweep's seeds and classes, a user's loop)
    has the same grid. The key is the cycle's content (its name and a
    digest of its time and speed samples, which are read-only), so an equal
    cycle loaded again finds the same arrays, and the arrays are read-only,
    so no run changes another's: the values are those computed afresh, to
    the bit.
    """
    digest = hashlib.blake2b(np.ascontiguousarray(cycle.time).tobytes(), digest_size=32)
    digest.update(np.ascontiguousarray(cycle.speed).tobytes())
    key = (cycle.name, float(sample_rate), digest.hexdigest())
    with _KINEMATICS_LOCK:
        hit = _KINEMATICS.get(key)
        if hit is not None:
            _KINEMATICS.move_to_end(key)
            return hit
    t = time_grid(cycle, sample_rate)
    n = t.size
    speed, position, accel = np.empty(n), np.empty(n), np.empty(n)
    _grid_kinematics_into(cycle, t, speed, position, accel)
    for a in (t, speed, position, accel):
        a.setflags(write=False)
    with _KINEMATICS_LOCK:
        _KINEMATICS[key] = (t, speed, position, accel)
        while len(_KINEMATICS) > _KINEMATICS_SIZE:
            _KINEMATICS.popitem(last=False)
    return t, speed, position, accel


def _drive(vehicle, cycle, sample_rate, *, road_class="C", seed=0, wheel_input="physical", band=None,
           road=None) -> _Drive:
    """The time grid and inputs of :func:`simulate` (its road generated, or ``road`` checked and copied in)."""
    t, speed, position, accel = _kinematics(cycle, sample_rate)
    n = t.size
    full = isinstance(vehicle, FullCar)
    ncorner = len(vehicle.corners)
    # inputs: road heights under each tyre, then (full car) the cycle's acceleration,
    # written in place into one (N, m) array
    u = np.empty((n, ncorner + 1 if full else ncorner))
    if full:
        u[:, ncorner] = accel
    if road is None:
        band = RoadBand() if band is None else band
        kw = dict(wheelbase=vehicle.wheelbase) if full else {}
        if full:
            _wheel_inputs(t, position, speed, road_class=road_class, seed=seed, wheel_input=wheel_input,
                          band=band, out=u[:, :ncorner], **kw)
        else:  # the front-left input of the same convention
            u[:, 0] = _wheel_inputs(t, position, speed, road_class=road_class, seed=seed,
                                    wheel_input=wheel_input, band=band)[:, 0]
    else:
        r = np.asarray(road, dtype=float)
        if r.shape != (n, ncorner):
            raise ValueError(f"road must have shape {(n, ncorner)}, got {r.shape}")
        u[:, :ncorner] = r
    meta = dict(cycle=cycle.name, road_class=road_class if road is None else "given", seed=seed,
                wheel_input=wheel_input, sample_rate=float(sample_rate), corners=tuple(vehicle.corners))
    return _Drive(time=t, u=u, speed=speed, position=position, meta=meta)


@dataclass(frozen=True, eq=False)
class _Prepared:
    """What a run of ``model`` at ``sample_rate`` needs whatever its inputs: the discretization and the pass's layout."""

    model: Model
    sample_rate: float
    disc: lti.DiscreteFOH
    spec: _PassSpec


def _prepare(model: Model, sample_rate: float, seats: tuple = ()) -> _Prepared:
    """:class:`_Prepared` for ``model`` (:func:`ehsa.sweep.run_batch` prepares each design once per batch)."""
    dt = 1.0 / sample_rate
    # Propagate the states only (outputs are derived on demand: p ~ 50 outputs would
    # cost three times the state recursion in time and memory).
    nx = model.A.shape[0]
    disc = lti.discretize_foh(model.A, model.B, np.eye(nx), np.zeros((nx, model.B.shape[1])), dt)
    return _Prepared(model, float(sample_rate), disc, _PassSpec.of(model, sample_rate, seats))


def _run(model: Model | _Prepared, drive: _Drive, *, keep_states: bool = True, seats=()) -> SimulationResult:
    """Propagate ``model`` over the inputs of ``drive``: the states kept, or the metrics' pass streamed."""
    sample_rate = drive.meta["sample_rate"]
    seats = tuple(_seat_key(seat) for seat in seats)
    prep = model if isinstance(model, _Prepared) else _prepare(model, sample_rate, seats)
    if prep.sample_rate != sample_rate or prep.spec.seats != seats:
        raise ValueError("the prepared model is for another sample rate or other seats")
    model, disc, spec = prep.model, prep.disc, prep.spec
    u = drive.u
    if u.shape[1] != model.B.shape[1]:
        raise ValueError(f"the inputs have {u.shape[1]} columns, the model {model.B.shape[1]}")
    x0 = model.equilibrium(u[0])
    meta = dict({k: v for k, v in drive.meta.items() if k != "corners"},
                pitch_from_acceleration=model.pitch_from_acceleration, samples=int(u.shape[0]),
                keep_states=bool(keep_states), seats=tuple(seats))
    if keep_states:
        xs, x = lti.propagate(disc, u, x0, return_final_state=True)
        return SimulationResult(time=drive.time, states=xs, inputs=u, speed=drive.speed, position=drive.position,
                                model=model, initial_state=x0, final_state=x, meta=meta)
    # streaming: the states the propagation would return go through the metrics' pass and are dropped
    plan = lti._plan(disc, u, x0, "auto", lti.DEFAULT_MAX_COND)
    distance = float(drive.position[-1] - drive.position[0])
    summary, x = spec.streaming(plan, (drive.speed > MOVING_SPEED).astype(float), distance, x0)
    result = SimulationResult(time=None, states=None, inputs=None, speed=None, position=None, model=model,
                              initial_state=x0, final_state=x, meta=meta)
    result._cache[_PASS_KEY] = summary
    return result


def _split_inputs(drive: _Drive) -> np.ndarray:
    """Split the inputs of ``drive`` in place into the road's and the accelerations': ``drive.u`` keeps the road
    (its acceleration column zeroed) and the accelerations' inputs are returned (their road columns zero)."""
    nc = len(drive.meta["corners"])
    u_a = np.zeros_like(drive.u)
    u_a[:, nc:] = drive.u[:, nc:]
    drive.u[:, nc:] = 0.0
    return u_a


def _run_scaled(prep: _Prepared, drive: _Drive, u_a: np.ndarray, scales, labels,
                accel_part: dict | None = None) -> list[SimulationResult]:
    """Streaming runs of ``prep.model`` on the road of ``drive`` scaled by each of ``scales``, from two propagations.

    ``drive.u`` holds the road alone and ``u_a`` the cycle's accelerations
    alone (:func:`_split_inputs`). The road heights of run ``c`` are
    ``scales[c]`` times those of ``drive`` (the same ISO 8608 profile in
    another class: ``sqrt(G_d(n0))`` scales it, a power of two from class to
    class). The model is linear, so its states are ``scales[c] x_r + x_a``:
    ``x_r`` the response to the road alone, ``x_a`` to the accelerations
    alone (``ehsa._kernels_simulation.superposed_pass``). Each run's
    summaries equal those of its own simulation to rounding (1e-13
    relative); ``labels`` name each run's road class in its ``meta``.

    ``accel_part``, a dict kept by the caller for one model and cycle: the
    response to the accelerations alone does not depend on the road, so the
    first call stores its pass rows there and the next ones, on other roads
    of the cycle, read them instead of propagating ``u_a`` again (checked
    to be the same ``u_a``); the results are the same bits.
    """
    model, disc, spec = prep.model, prep.disc, prep.spec
    scales = np.ascontiguousarray(scales, dtype=float)
    u_r = drive.u
    x0_r, x0_a = model.equilibrium(u_r[0]), model.equilibrium(u_a[0])
    plan_r = lti._plan(disc, u_r, x0_r, "auto", lti.DEFAULT_MAX_COND)
    plan_a = lti._plan(disc, u_a, x0_a, "auto", lti.DEFAULT_MAX_COND)
    n, m, N = disc.n, disc.m, u_r.shape[0]
    x0 = scales[:, None] * x0_r[None] + x0_a[None]  # (nruns, n)
    args = spec._args(x0_r)
    s0_r = np.array([float(row @ x0_r) for row in spec.s0_rows])
    s0_a = np.array([float(row @ x0_a) for row in spec.s0_rows])
    s0 = scales[:, None] * s0_r[None] + s0_a[None]
    rows_r, rows_a = np.empty((2, n)), np.empty((2, n))
    last_r, last_a = np.empty(n + m), np.empty(n + m)
    weight = (drive.speed > MOVING_SPEED).astype(float)
    nq, nacc = spec.C.shape[0], int(spec.lay[2])
    stored = accel_part is not None and "rows" in accel_part and np.array_equal(accel_part["u_a"], u_a)
    if stored:
        amode, ya, awa = 2, accel_part["rows"], accel_part["weighted"]
        rows_a[:], last_a[:] = accel_part["rows_a"], accel_part["last_a"]
    elif accel_part is not None:
        ngroup = -(-N // LANES)
        amode, ya, awa = 1, np.empty((ngroup, nq, LANES)), np.empty((ngroup, nacc, LANES))
    else:
        amode, ya, awa = 0, np.zeros((1, nq, LANES)), np.zeros((1, nacc, LANES))
    mom, cm, rw, ain, peaks, cpeaks = superposed_pass(
        *plan_r.kernel_args[:7], plan_r.u, plan_a.u, plan_r.xi0, plan_a.xi0, scales, lti._BLOCK, rows_r, rows_a,
        last_r, last_a, weight, *args[:6], s0_r, s0_a, *args[7:], amode, ya, awa)
    if amode == 1:
        accel_part.clear()
        accel_part.update(u_a=u_a.copy(), rows=ya, weighted=awa, rows_a=rows_a.copy(), last_a=last_a.copy())
    final_r, final_a = last_r @ plan_r.km.MxT, last_a @ plan_a.km.MxT
    distance = float(drive.position[-1] - drive.position[0])
    out = []
    for c, (scale, label) in enumerate(zip(scales, labels)):
        # every sum of the run of scale s from the moments: s^2 R + s X + A (and the fourth power's five)
        sums = scale**2 * mom[0] + scale * mom[1] + mom[2]
        channels = np.column_stack([
            scale**2 * cm[:, 0] + scale * cm[:, 1] + cm[:, 2],
            scale**2 * cm[:, 3] + scale * cm[:, 4] + cm[:, 5],
            scale**4 * cm[:, 6] + 4.0 * scale**3 * cm[:, 7] + 6.0 * scale**2 * cm[:, 8] + 4.0 * scale * cm[:, 9]
            + cm[:, 10],
            cpeaks[c],
        ])
        audit = np.concatenate([scale**2 * rw[0] + scale * rw[1], [scale * ain[0] + ain[1]]])
        uc = readonly_view(scale * u_r[[0, N - 1]] + u_a[[0, N - 1]])  # as over_states' inputs: one signature
        xc = scale * rows_r + rows_a
        run_args = (*args[:6], s0[c], *args[7:])
        ends = [trajectory_pass(xc[k : k + 1], uc[k : k + 1], weight[i : i + 1], *run_args)
                for k, i in ((0, 0), (1, N - 1))]
        summary = spec._results((sums, peaks[c], channels, audit), ends, N, weight, distance, uc[0], uc[1])
        meta = dict({k: v for k, v in drive.meta.items() if k != "corners"}, road_class=label,
                    pitch_from_acceleration=model.pitch_from_acceleration, samples=int(N), keep_states=False,
                    seats=spec.seats)
        result = SimulationResult(time=None, states=None, inputs=None, speed=None, position=None, model=model,
                                  initial_state=x0[c], final_state=scale * final_r + final_a, meta=meta)
        result._cache[_PASS_KEY] = summary
        out.append(result)
    return out
