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
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import lti
from .cycles import uniform_kinematics
from .model import Model, assemble
from .road import RoadBand, _wheel_inputs, wheel_inputs
from .vehicle import FullCar

__all__ = ["DEFAULT_SAMPLE_RATE", "SimulationResult", "simulate", "road_inputs_for"]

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
        time, position, speed, road_class=road_class, seed=seed, convention=wheel_input, band=band, **kw
    )
    return r if isinstance(vehicle, FullCar) else r[:, :1]


@dataclass(frozen=True)
class SimulationResult:
    """Time series of one simulation and the quantities derived from them.

    Attributes
    ----------
    time : ndarray (N,)
        s, uniform.
    states : ndarray (N, n)
        State trajectory, columns ``model.state_labels`` (SI units).
    inputs : ndarray (N, m)
        Road heights under each tyre (m) and, for a full car, ``accel_x``.
    speed, position : ndarray (N,)
        Vehicle speed (m/s) and distance driven (m).
    model : Model
        The assembled model (replay the run with :meth:`Model.to_state_space`
        and :func:`scipy.signal.lsim` on ``inputs`` from ``initial_state``).
    initial_state, final_state : ndarray (n,)
    meta : dict
        Cycle name, road class, seed, wheel-input convention, sample rate.
    """

    time: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    speed: np.ndarray
    position: np.ndarray
    model: Model = field(repr=False)
    initial_state: np.ndarray = field(repr=False)
    final_state: np.ndarray = field(repr=False)
    meta: dict = field(default_factory=dict)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # -- access ----------------------------------------------------------------------
    @property
    def corners(self) -> tuple:
        return self.model.corners

    @property
    def sample_rate(self) -> float:
        return float(self.meta["sample_rate"])

    @property
    def moving(self) -> np.ndarray:
        """Samples at which the vehicle moves (speed > 1 mm/s)."""
        return self.speed > 1e-3

    @property
    def output_labels(self) -> tuple:
        return self.model.output_labels

    @property
    def input_labels(self) -> tuple:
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

    # -- powers ------------------------------------------------------------------------
    def power_series(self) -> pd.DataFrame:
        """Instantaneous powers per corner, W, on :attr:`time`.

        Columns ``<term>_<corner>`` for the terms

        * ``harvested`` — :math:`R_e i^2`, delivered to the load resistor;
        * ``copper_loss`` — :math:`R_i i^2`, in the generator's winding;
        * ``mechanical_loss`` — transmission losses of the efficiency model
          (zero when every efficiency is 1): the strut-side power minus the
          ideal drivetrain's, :math:`(m_{eq}-m_{ideal}) a v + (n k_i/\\eta - n k_e) i v`;
        * ``cable_loss`` — :math:`c_c (\\dot s - \\dot x_c)^2` (cable drive);
        * ``viscous_loss`` — :math:`c \\dot s^2` (viscous damper);
        * ``dissipated`` — force × velocity at the strut: the total power the
          device takes out of the suspension (including the instantaneous
          exchange with its stored energy, which averages out).
        """
        cols = {}
        need = [f"{q}_{c}" for c in self.corners
                for q in ("current", "strut_velocity", "drive_velocity", "drive_acceleration", "device_force")]
        self.series(*need)  # one pass over the states for all of them
        for info in self.model.corner_info:
            c = info["corner"]
            i = self[f"current_{c}"]
            v = self[f"strut_velocity_{c}"]
            vd = self[f"drive_velocity_{c}"]
            ad = self[f"drive_acceleration_{c}"]
            cols[f"harvested_{c}"] = info["load_resistance"] * i**2
            cols[f"copper_loss_{c}"] = info["internal_resistance"] * i**2
            cols[f"mechanical_loss_{c}"] = (info["reflected_mass"] - info["ideal_mass"]) * ad * vd + (
                info["force_constant"] - info["emf_constant"]
            ) * i * vd
            cols[f"cable_loss_{c}"] = info["cable_damping"] * (v - vd) ** 2 if info["cable"] else np.zeros_like(v)
            cols[f"viscous_loss_{c}"] = info["viscous"] * v**2
            cols[f"dissipated_{c}"] = self[f"device_force_{c}"] * v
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
        """
        ps = self.power_series()
        mask = self.moving if moving_only else np.ones(self.time.size, bool)
        if not mask.any():
            raise ValueError("the vehicle never moves in this run: no moving-time mean exists")
        terms = ["harvested", "copper_loss", "mechanical_loss", "cable_loss", "viscous_loss", "dissipated"]
        dt = 1.0 / self.sample_rate
        km = (self.position[-1] - self.position[0]) / 1000.0
        rows = []
        for c in self.corners:
            row = {t: float(ps[f"{t}_{c}"].to_numpy()[mask].mean()) for t in terms}
            energy = float(np.trapezoid(ps[f"harvested_{c}"].to_numpy(), dx=dt)) / 3600.0
            row["energy_Wh"] = energy
            row["Wh_per_km"] = energy / km if km > 0 else np.nan
            rows.append(row)
        return pd.DataFrame(rows, index=pd.Index(self.corners, name="corner"))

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

    def ride_metrics(self, seat: tuple[float, float] | None = None) -> pd.Series:
        """Ride-comfort and road-holding metrics of the run.

        Parameters
        ----------
        seat : (x, y), optional
            Seat position in the body frame, m from the CoG (forward, left).
            Adds ``seat_aw`` etc. for the vertical acceleration there.

        Returns
        -------
        Series
            ``cog_aw`` — ISO 2631-1 W_k-weighted r.m.s. vertical acceleration
            at the CoG (m/s², :func:`ehsa.metrics.weighted_rms`), with
            ``cog_vdv`` (m/s^1.75), ``cog_rms`` and ``cog_peak``; per corner
            ``tire_load_ratio_<c>`` — r.m.s. dynamic tyre load over the static
            load, ``travel_rms_<c>`` and ``travel_peak_<c>`` — suspension
            travel about static equilibrium (m); and the worst corner of each
            (``tire_load_ratio_max``, ``travel_rms_max``, ``travel_peak_max``).
            Computed over the whole run (stops included).
        """
        from . import metrics

        fs = self.sample_rate
        body = [lab for lab in ("bounce_acceleration", "pitch_acceleration", "roll_acceleration")
                if lab in self.output_labels]
        self.series(*body, *[f"{q}_{c}" for c in self.corners for q in ("tire_force", "strut_displacement")])
        series = {"cog": self["bounce_acceleration"]}
        comfort = ["cog"]
        if seat is not None:
            series["seat"] = self.body_acceleration_at(*seat)
            comfort.append("seat")
        static = np.asarray(self.model.vehicle.static_tire_load, dtype=float)
        loads = {}
        for j, c in enumerate(self.corners):
            series[f"tire_{c}"] = self[f"tire_force_{c}"]
            loads[f"tire_{c}"] = float(static[j])
            series[f"travel_{c}"] = self[f"strut_displacement_{c}"] - self.initial_state_strut(j)
        out = metrics.ride_metrics(series, fs, comfort=comfort, tire_loads=loads,
                                   others=[f"travel_{c}" for c in self.corners])
        res = {}
        for k, v in out.items():
            k = k.replace("tire_", "tire_load_ratio_").replace("_dtlr", "") if k.endswith("_dtlr") else k
            if k.startswith("travel_"):
                c, stat = k[len("travel_"):].rsplit("_", 1)
                k = f"travel_{stat}_{c}"
            res[k] = v
        for stem in ("tire_load_ratio", "travel_rms", "travel_peak"):
            res[f"{stem}_max"] = max(res[f"{stem}_{c}"] for c in self.corners)
        return pd.Series(res, name="ride_metrics")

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
            w = m.dof_labels.index(f"wheel_{info['corner']}")
            K[w, w] -= info["tire_stiffness"]  # replaced by the tyre's own term below
            dm = info["reflected_mass"] - info["ideal_mass"]
            if info["cable"]:
                k = m.dof_labels.index(f"drive_{info['corner']}")
                M[k, k] -= dm
            elif dm:
                M -= dm * np.outer(strut[j], strut[j])
        e = 0.5 * qd @ M @ qd + 0.5 * q @ K @ q
        for j, info in enumerate(m.corner_info):
            w = m.dof_labels.index(f"wheel_{info['corner']}")
            e += 0.5 * info["tire_stiffness"] * (u[j] - q[w]) ** 2
        for s, lab in enumerate(m.state_labels):
            if lab.startswith("current_"):
                c = lab.split("_", 1)[1]
                info = m.corner_info[m.corners.index(c)]
                e += 0.5 * info["inductance"] * x[s] ** 2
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
        piecewise constant under the first-order hold).
        """
        dt = 1.0 / self.sample_rate
        extra = ["pitch_velocity"] if "pitch_velocity" in self.output_labels else []
        self.series(*[f"{q}_{c}" for c in self.corners for q in ("tire_force", "wheel_velocity")], *extra)
        road_in = 0.0
        for j, info in enumerate(self.model.corner_info):
            c = info["corner"]
            f = self[f"tire_force_{c}"]
            zu_dot = self[f"wheel_velocity_{c}"]
            r = self.inputs[:, j]
            # per step the road velocity is constant (first-order hold) and the tyre force
            # has slope k_t (r_dot - zu_dot): trapezoid with its Euler-Maclaurin end
            # correction, exact to O(dt^4) per step
            f_int = 0.5 * dt * (f[1:] + f[:-1]) + dt**2 / 12.0 * info["tire_stiffness"] * np.diff(zu_dot)
            road_in += float(np.sum(np.diff(r) / dt * f_int))
        acc_in = 0.0
        if "accel_x" in self.input_labels and self.model.pitch_from_acceleration:
            veh = self.model.vehicle
            p = -veh.sprung_mass * veh.cog_height * self["accel_x"] * self["pitch_velocity"]
            acc_in = float(np.trapezoid(p, dx=dt))
        ps = self.power_series()
        out = {"road_input": road_in, "acceleration_input": acc_in}
        for term in ("harvested", "copper_loss", "mechanical_loss", "cable_loss", "viscous_loss"):
            cols = [f"{term}_{c}" for c in self.corners]
            out[term] = float(np.trapezoid(ps[cols].to_numpy().sum(axis=1), dx=dt))
        e0 = self.stored_energy(self.initial_state, self.inputs[0])
        e1 = self.stored_energy(self.final_state, self.inputs[-1])
        out["stored"] = e1 - e0
        total_in = road_in + acc_in
        spent = sum(out[t] for t in ("harvested", "copper_loss", "mechanical_loss", "cable_loss", "viscous_loss"))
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


def _strut_rows(model: Model) -> np.ndarray:
    nq = len(model.dof_labels)
    rows = []
    for c in model.corners:
        i = model.output_labels.index(f"strut_displacement_{c}")
        rows.append(model.C[i, :nq])
    return np.array(rows)


def simulate(
    vehicle,
    harvesters,
    cycle,
    road_class: str = "C",
    seed: int = 0,
    sample_rate: float = DEFAULT_SAMPLE_RATE,
    wheel_input: str = "physical",
    *,
    pitch_from_acceleration: bool = True,
    band: RoadBand | None = None,
    road=None,
) -> SimulationResult:
    """Simulate ``vehicle`` with ``harvesters`` over ``cycle`` on a random road.

    Parameters
    ----------
    vehicle : FullCar or QuarterCar
    harvesters : device, mapping or sequence
        One device for every corner, or one per corner
        (see :func:`ehsa.model.normalize_harvesters`).
    cycle : DrivingCycle
    road_class : str
        ISO 8608 class "A" … "H".
    seed : int
        Seed of the road profile (``numpy.random.Generator``); the same
        arguments give bit-identical results.
    sample_rate : float
        Hz. The default, 500 Hz, was chosen by a convergence test (WLTC class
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

    Returns
    -------
    SimulationResult
    """
    if not np.isfinite(sample_rate) or sample_rate <= 0:
        raise ValueError(f"sample_rate must be positive, got {sample_rate!r}")
    model = assemble(vehicle, harvesters, pitch_from_acceleration=pitch_from_acceleration)
    dt = 1.0 / float(sample_rate)
    # Propagate the states only (outputs are derived on demand: p ~ 50 outputs would
    # cost three times the state recursion in time and memory).
    nx = model.A.shape[0]
    disc = lti.discretize_foh(model.A, model.B, np.eye(nx), np.zeros((nx, model.B.shape[1])), dt)
    n = int(np.floor(cycle.duration * sample_rate + 1e-9)) + 1
    ncorner = len(model.corners)
    full = isinstance(vehicle, FullCar)
    # inputs: road heights under each tyre, then (full car) the cycle's acceleration,
    # written in place into one (N, m) array
    u = np.empty((n, ncorner + 1 if full else ncorner))
    t, speed, position, _ = uniform_kinematics(cycle, sample_rate, acceleration_out=u[:, ncorner] if full else None)
    if road is None:
        band = RoadBand() if band is None else band
        kw = dict(wheelbase=vehicle.wheelbase) if full else {}
        if full:
            _wheel_inputs(t, position, speed, road_class=road_class, seed=seed, convention=wheel_input,
                          band=band, out=u[:, :ncorner], **kw)
        else:  # the front-left input of the same convention
            u[:, 0] = _wheel_inputs(t, position, speed, road_class=road_class, seed=seed,
                                    convention=wheel_input, band=band)[:, 0]
    else:
        r = np.asarray(road, dtype=float)
        if r.shape != (n, ncorner):
            raise ValueError(f"road must have shape {(n, ncorner)}, got {r.shape}")
        u[:, :ncorner] = r
    x0 = model.equilibrium(u[0])
    xs, x = lti.propagate(disc, u, x0, return_final_state=True)
    meta = dict(
        cycle=cycle.name,
        road_class=road_class if road is None else "given",
        seed=seed,
        wheel_input=wheel_input,
        sample_rate=float(sample_rate),
        pitch_from_acceleration=model.pitch_from_acceleration,
    )
    return SimulationResult(
        time=t,
        states=xs,
        inputs=u,
        speed=speed,
        position=position,
        model=model,
        initial_state=x0,
        final_state=x,
        meta=meta,
    )
