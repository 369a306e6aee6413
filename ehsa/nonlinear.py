"""Nonlinear simulation: rectifier and battery, controlled loads, the motion rectifier, tyre lift-off, bump stops.

:func:`ehsa.simulation.simulate` keeps its exact LTI path for linear models. A model
with any of the nonlinear elements below is assembled here
(:func:`assemble_nonlinear`) and integrated by a compiled kernel
(``ehsa._kernels_nonlinear``); the run returns a
:class:`~ehsa.simulation.NonlinearSimulationResult`, a :class:`~ehsa.simulation.SimulationResult`
with the new power terms, the energy audit of every loss and the times each
element spends in each of its states.

Elements
--------
Each element acts on the linear *reference* system through one or two scalar
**channels** :math:`g` (a voltage or a force) along fixed directions
:math:`E`, and its law ties the channel to a few **measurements**
:math:`y = S_x x + S_u u` (a current, a velocity, a deflection):

* rectifier and battery (:mod:`ehsa.loads`): the terminal voltage in
  excess of :math:`R_s i`, :math:`g \\in V_0\\,\\mathrm{Sgn}(i)` with
  :math:`V_0 = V_b + 2V_d` (the bridge blocks, :math:`i = 0`, while
  :math:`|g| < V_0`);
* controlled load (:mod:`ehsa.loads`): :math:`g = (R_e - R_{ref})\\, i`,
  :math:`R_e` set by the controller from the measured motion;
* motion rectifier (:mod:`ehsa.clutch`): the clutch forces
  :math:`\\lambda_e, \\lambda_c \\ge 0`, complementary to
  :math:`w - v \\ge 0` and :math:`w + v \\ge 0`;
* tyre lift-off (:mod:`ehsa.limits`): the wheel force
  :math:`g = k_t \\max(-\\delta_t - \\delta_s, 0)`;
* bump stops (:mod:`ehsa.limits`): the strut force
  :math:`\\pm\\max(k\\delta + c\\dot\\delta, 0)` beyond a travel limit.

The reference system is the vehicle of :mod:`ehsa.model` with each nonlinear
load replaced by a resistor (the rectifier's :math:`R_s`; a fixed resistance
inside a controlled load's range), each motion rectifier's flywheel free
(its own velocity state :math:`w`, the generator on it) and no limits. It is
exactly linear, so every element enters as a departure from it.

Method
------
The reference system :math:`\\dot x = A x + B u + E g` is discretized
exactly (:func:`ehsa.lti.discretize_foh`, the Van Loan exponential) for
inputs :math:`u` and channels :math:`g` linear over a step. One step is then

.. math::

    x_{k+1} = \\Phi x_k + \\Gamma_0 u_k + \\Gamma_1 u_{k+1}
              + W_0 g_k^+ + W_{end}\\, g_{k+1},

where a channel held first-order (electrical and contact channels: their
value varies continuously) uses :math:`W_{end} = W_1` and its start value
:math:`g_k^+`, and a constraint force (the clutches) is held zero-order:
constant over the step, :math:`W_{end} = W_0 + W_1`, fixed by the step's end
(the time stepping of Moreau (1988) for unilateral constraints, which
cannot make a clutch force oscillate from step to step). The end values
:math:`g_{k+1}` make every element's law hold at :math:`x_{k+1}`: with
:math:`y_{k+1} = \\hat y + G g_{k+1}` (:math:`G = S_x W_{end}`) this is a small
mixed complementarity problem, solved exactly by an active-set iteration
(each element's mode — conducting or blocked, engaged or free, in contact or
not — makes its law linear; modes are switched until every element is
consistent, usually in one or two iterations). The implicit treatment keeps
the stiff circuits (an electrical time constant :math:`L/R` of 0.1–0.3 ms
against a 2 ms step) and a blocked bridge exact at the samples, with no
chattering.

Three refinements make the steps around a bridge's threshold as exact as the
others (``ehsa._kernels_nonlinear.integrate``):

* a bridge blocked at both ends of a step is blocked throughout: the step
  uses the reference with that bridge's current held at zero
  (:math:`A + E_c h`, :math:`h x` the voltage that keeps it there, the
  channel's direction removed; one table per set of such bridges), so the
  mechanics feel no current inside the step, and the channel reads the
  open-circuit voltage;
* over a step in which a bridge with a threshold conducts, the power terms
  that follow its current are integrated by Simpson's rule (the midpoint
  state from the half-step tables; near its threshold the current flows in
  pulses a step or two long, which the samples' trapezoid cuts short);
* optionally (``SUBSTEPS`` > 1; off by default for speed) a step in which
  an element switches (a mode at its end differs from the one at its
  start; a bridge without threshold excepted, it is its resistor) is redone
  from its start in ``SUBSTEPS`` sub-steps, the inputs linear between the
  samples, each with its own active-set solve: the switch is located to a
  sub-step, the sample at the step's end is the sub-stepped result, and
  the power terms over it are integrated on the sub-steps. The differences from the
  samples' trapezoid are returned by :func:`propagate` and added to the
  run's energies and mean powers; the stored samples stay those of the
  sampling rate. A motion rectifier's clutch is sub-stepped so by default,
  in ``CLUTCH_SUBSTEPS`` (4) sub-steps, whatever ``SUBSTEPS``: on the whole
  WLTC class 3b (class C road) the rack-pinion's audit closes to 0.021 %
  instead of 0.119 %, the ball screw's to 0.041 % instead of 0.095 %,
  for about twice the CPU of those runs (0.9 to 2 s; a fifth of the steps
  are redone).

One more makes a controlled load's steps at a bound exact: a load whose
resistance sits at the same bound (``r_min`` or ``r_max``, where the
clipped laws of skyhook type spend most of their time) at both ends of a
step keeps it over the step, which uses the tables of the reference with
that resistance (one per combination of loads at their bounds), the
channel absorbed. A step in which a controlled load with inductance reaches
or leaves a bound (where the on/off laws jump) is redone in
``CONTROL_SUBSTEPS`` (4) sub-steps by default, whatever ``SUBSTEPS``, as a
clutch's is. And over a (sub-)step in which such a load is not at one bound
throughout, its channel held linear, the circuit's dissipation is taken from
the circuit's energy balance rather than the samples' trapezoid:
:math:`L\\,di/dt = k_e v_d - (R_i + R_{ref}) i - g` gives
:math:`\\int [(R_i + R_{ref}) i^2 + g\\,i]\\,dt = k_e \\int v_d\\,i\\,dt -
L \\Delta(i^2)/2`, with the current's moments :math:`\\int (t/h)^k i\\,dt`,
k = 0..3, exact (Van Loan tables beside the step's) and the drive velocity
the cubic through its end values and slopes. The winding's share stays the
trapezoid of :math:`R_i i^2` at the samples; the load gets the rest. At a
jump from ``r_min`` to ``r_max`` the current, whose time constant falls to
microseconds, gives up the inductance's energy :math:`L i^2/2` inside the
step; the samples do not see it, and it does not fall with the step (it is
the transient's energy, per jump).

Consequences, each tested (``tests/test_nonlinear.py``):

* with every element inactive (zero bus voltage and diode drops, a
  controlled load with ``r_min == r_max``, no clutch, no limit reached) the
  step *is* the exact LTI step: the run agrees with the LTI path to rounding;
* a rectifier with :math:`V_0 = 0` is its series resistance exactly, and
  while the bridge conducts its channel is the constant :math:`\\pm V_0`, so
  the step is exact between switches;
* elsewhere the error is that of the channels' hold over a step. Against
  :func:`scipy.integrate.solve_ivp` (LSODA, rtol 1e-9, every switch located
  as an event; ``tests/nonlinear_reference.py``) on one second of a quarter
  car at 72 km/h, at the default 500 Hz: the mechanical states agree to
  0.1 % of their range with a rectifier or a controlled load and to
  0.3–0.5 % with a motion rectifier, tyre lift-off (on a class F road) or
  damped bump stops (class E); the energy delivered to the load to 0.04 %
  with the loads (0.11 % for an on/off skyhook from a shorted to a nearly
  open generator), 0.1 % with a motion rectifier or stops, 0.3 % with
  lift-off. The error falls as the square of the step where each channel's
  value is continuous in time (rectifier, motion rectifier, lift-off,
  undamped stops) and as the step where it jumps (the on/off character of
  skyhook-type laws; a damped stop's force at contact): from 500 to 2000 Hz
  by 10–20× and by 3–8× respectively. The generator current, whose 0.2 ms
  time constant is resolved only at the samples, agrees to 0.5–5 % of its
  range at 500 Hz, while the energies built on it are as above. The
  hardest case is a bridge working near its threshold, switching every few
  steps: on the 7-DOF car with 12 V batteries on WLTC class 3b (class C
  road; ``benchmarks/bench_nonlinear.py``) the energy delivered to the
  batteries over 2 s as the car pulls away (from 600 s) is within 0.2 % of
  solve_ivp's at 500 Hz and 0.02 % at 1000 Hz, and within 0.02 % at 500 Hz
  at 86 km/h (from 1200 s) — comparable to what the input's sampling costs
  the LTI path at 500 Hz (``DEFAULT_SAMPLE_RATE``);
* the energy audit (road input = harvested + every loss + change of stored
  energy, :meth:`NonlinearResults.energy_audit`) checks that the power
  terms, integrated as above, account for the trajectory the integrator
  produced. On the test records with every element on it closes to 0.1 %
  at 500 Hz (``tests/test_nonlinear.py``). The hardest case, bridges near
  their threshold conducting in pulses of one or two steps (the ball screw
  on a 48 V bus, class A road, 60 s at 86 km/h from 1180 s of WLTC class
  3b), closes to 0.07 % at 500 Hz, 0.018 % at 1000 Hz and 0.007 % at
  2000 Hz, and its mean harvest at 500 Hz is within 0.04 % of its 2000 Hz
  value (without the refinements: 1.1 %, 0.14 % and 0.011 %, the harvest
  1.3 % below); with the switching steps redone in 8 sub-steps, 0.012 % at
  500 Hz (what is left sits in those steps), for 0.8 s more of CPU on the
  full-cycle benchmark (``benchmarks/README.md``). Where the residual came from without them: a blocked
  bridge's channel, held linear over the step, let a current flow inside
  the step (zero only at the samples) whose work no power term books, and
  the samples' trapezoid cut the conducting pulses short; the steps in
  which a bridge switches carried little of it. The controlled loads
  (on 40 s of WLTC class 3b at 86 km/h from 1180 s, class C road, loads
  from 0 to 1000 Ω at 1500 N·s/m, 500 Hz) close to 0.07 % with each
  controller and each of the three designs (the samples' trapezoid alone,
  the steps held whole: up to 0.24 %, the cable drive's skyhook and
  groundhook), and on the whole cycle to 0.044 % (0.15–0.21 % for the
  skyhooks and the cable drive's groundhook before), at two to three times
  the CPU of a run without the sub-steps (a quarter of the steps are redone;
  ``benchmarks/README.md`` has the times). Against
  solve_ivp on the quarter car (class D road, 2 s at 72 km/h, the same
  loads, 500 Hz) the harvest of the ball screw's skyhook is within 0.08 %
  (0.14 % before), of its groundhook 0.02 % (0.06 %), of the
  rack-pinion's 0.12 % (0.07 %) and 0.01 % (0.00 %). Taking the load's
  share from the step's own current as well (:math:`R_{ref} \\int i^2 +
  \\int g\\,i`) closes the audits too but moves the harvest from solve_ivp
  by up to 0.2 % at 500 Hz (0.4 % without the sub-steps): the linear hold
  of the channel misshapes the current inside the step, most in the steps
  inside the range, so the winding's share comes from the current at the
  samples.

References
----------
* J. J. Moreau, "Unilateral contact and dry friction in finite freedom
  dynamics", in *Nonsmooth Mechanics and Applications*, CISM Courses and
  Lectures 302, Springer, 1988, 1–82 (time stepping for unilateral
  constraints).
* Z. Li, L. Zuo, J. Kuang, G. Luhrs, "Energy-harvesting shock absorber
  with a mechanical motion rectifier", Smart Materials and Structures
  22(2), 025008, 2013.
* C. F. Van Loan, "Computing integrals involving the matrix
  exponential", IEEE Transactions on Automatic Control 23(3), 395–404, 1978.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from . import _kernels_nonlinear as _k
from . import lti
from .clutch import MotionRectifier
from .harvesters import Harvester, ViscousDamper
from .limits import SuspensionLimits, static_deflection
from .loads import ControlledLoad, RectifierBattery
from .model import (assemble, _label_index, mechanical_matrices, normalize_devices, _seat_weights,
                    _sorted_eigenvalues, _static_tire_load)
from .vehicle import FullCar

__all__ = [
    "NonlinearModel",
    "NonlinearResults",
    "POWER_TERMS",
    "assemble_nonlinear",
    "is_nonlinear",
    "propagate",
    "summary_pass",
]

#: Power terms of :meth:`NonlinearResults.power_series`, per corner, W.
POWER_TERMS = ("harvested", "battery_stored", "copper_loss", "diode_loss", "mechanical_loss", "cable_loss",
               "viscous_loss", "clutch_loss", "stop_loss", "dissipated")
#: Sub-steps of a step in which an element switches (redone at ``dt / SUBSTEPS``; 1: not redone, the default:
#: at 8 the audit near a threshold closes about six times better, the full-cycle benchmark costs 0.8 s more).
SUBSTEPS = 1
#: Sub-steps of a step in which a motion rectifier's clutch engages or frees (redone so even with ``SUBSTEPS``
#: 1: a clutch switches a few times per wheel oscillation, and its step, held otherwise, leaves the largest
#: audit residual of the passive elements; the runs with a motion rectifier cost about twice as much).
CLUTCH_SUBSTEPS = 4
#: Sub-steps of a step in which a controlled load with inductance reaches or leaves a bound of its range (redone
#: so even with ``SUBSTEPS`` 1: there the on/off laws of skyhook type jump, and the linear hold of the channel over a
#: whole step misplaces the jump; the controlled runs cost two to three times as much).
CONTROL_SUBSTEPS = 4
#: The terms that leave the suspension for good: with ``stored`` they balance the input.
assert POWER_TERMS == _k.SUMMARY_TERMS, "ehsa.nonlinear and its summary kernel disagree"
_SPENT = ("harvested", "copper_loss", "diode_loss", "mechanical_loss", "cable_loss", "viscous_loss",
          "clutch_loss", "stop_loss")

_KIND_NAMES = {_k.RECT: "rectifier", _k.RECT0: "rectifier", _k.CTRL: "controlled_load",
               _k.CTRL0: "controlled_load", _k.CLUTCH: "motion_rectifier", _k.TYRE: "tyre", _k.STOP: "bump_stops"}


def _check_limits(limits) -> SuspensionLimits | None:
    if limits is None:
        return None
    if not isinstance(limits, SuspensionLimits):
        raise TypeError(f"limits must be a SuspensionLimits or None, got {type(limits).__name__}")
    return limits if limits.active else None


def is_nonlinear(harvesters, limits=None) -> bool:
    """True when ``harvesters`` (a device, mapping or sequence) or ``limits`` need the nonlinear integrator."""
    if _check_limits(limits) is not None:
        return True
    if isinstance(harvesters, (Harvester, ViscousDamper)) or harvesters is None:
        devs = [harvesters]
    elif isinstance(harvesters, Mapping):
        devs = list(harvesters.values())
    else:
        try:
            devs = list(harvesters)
        except TypeError:
            return False
    return any(not getattr(d, "is_linear", True) for d in devs)


def _linear_counterpart(d):
    """The device with each nonlinear option replaced by its linear reference (resistor, direct drive)."""
    if not isinstance(d, Harvester) or d.is_linear:
        return d
    changes = {"load": None}
    if "motion_rectifier" in d.__dataclass_fields__:
        changes["motion_rectifier"] = None
    if isinstance(d.load, RectifierBattery):
        changes["load_resistance"] = d.load.reference_resistance
    elif isinstance(d.load, ControlledLoad):
        changes["load_resistance"] = d.load.reference_resistance(d.internal_resistance)
    return replace(d, **changes)


def _input_side(d):
    """The device without what sits behind a motion rectifier's clutches (gearbox and generator inertia)."""
    return replace(d, gearbox_inertia=0.0, generator=replace(d.generator, inertia=0.0))


@dataclass(frozen=True, eq=False)
class NonlinearModel:
    """A vehicle with nonlinear harvesters or limits: the linear reference and its elements.

    Attributes
    ----------
    A, B : ndarray
        The reference system ``dx/dt = A x + B u + E g`` of the ``n``
        physical states (see the module docstring).
    E : ndarray (n, ng)
        Directions of the elements' channels.
    C, D : ndarray
        Outputs ``y = C z + D u`` of the *augmented* state ``z = [x, g,
        aux]``: the physical states, the channels' values and each
        controlled load's resistance. Same output labels as
        :class:`ehsa.model.Model`, plus ``stop_force_<c>`` (with bump stops)
        and ``load_resistance_<c>`` (controlled loads).
    state_labels : tuple of str
        Labels of ``z``: ``q``, ``d_q``, ``flywheel_<c>`` (a motion
        rectifier's flywheel velocity, m/s at the strut), ``current_<c>``,
        then the channels (``load_voltage_<c>`` V, ``clutch_extension_<c>``,
        ``clutch_compression_<c>``, ``tyre_lift_<c>``, ``stop_force_<c>``
        N) and ``load_resistance_<c>`` (Ω).
    linear : Model
        The linear counterpart: every nonlinear load replaced by its
        reference resistor, every motion rectifier by the direct drive, no
        limits (what the model reduces to with every nonlinearity disabled).
    mass, damping, stiffness : ndarray
        Mechanical matrices of the reference (a motion rectifier's strut
        carries only the inertia before its clutches).
    element_labels : tuple of str
        One per element, ``<kind>_<corner>``; the columns of
        ``modes`` of the run's result (:func:`propagate`).
    """

    vehicle: object
    devices: tuple
    limits: SuspensionLimits | None
    pitch_from_acceleration: bool
    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_labels: tuple
    input_labels: tuple
    output_labels: tuple
    dof_labels: tuple
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    linear: object = field(repr=False)
    element_labels: tuple = ()
    #: per corner: the constants of the nonlinear power terms and energies
    nonlinear_info: tuple = field(default=(), repr=False)
    _tables: dict = field(default_factory=dict, repr=False)
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def corners(self) -> tuple:
        return tuple(self.vehicle.corners)

    @property
    def static_tire_load(self) -> np.ndarray:
        """Static load on each tyre, N, the device masses' weight included (:attr:`ehsa.model.Model.static_tire_load`)."""
        return self.linear.static_tire_load

    @property
    def corner_info(self) -> tuple:
        """The linear counterpart's per-corner constants (:attr:`ehsa.model.Model.corner_info`)."""
        return self.linear.corner_info

    @property
    def n_states(self) -> int:
        """Number of physical states ``n`` (the augmented state has ``n + ng + naux``)."""
        return self.A.shape[0]

    @property
    def n_channels(self) -> int:
        return self.E.shape[1]

    def output_index(self, label: str) -> int:
        """Column of an output label; unknown labels raise ``ValueError``."""
        return _label_index(self.output_labels, label)

    def equilibrium(self, u) -> np.ndarray:
        """Augmented static equilibrium for a constant input ``u``: the reference's, every channel at 0.

        At rest every element is inactive (no current through a bridge, no
        clutch force, tyres on the road, struts off their stops), so the
        reference equilibrium is the model's; a controlled load's resistance
        is filled in by the run.
        """
        x = -np.linalg.solve(self.A, self.B @ np.asarray(u, dtype=float))
        return np.concatenate([x, np.zeros(len(self.state_labels) - x.size)])

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the reference ``A`` (rad/s)."""
        return _sorted_eigenvalues(self.A)

    def to_state_space(self):
        """Not available: a nonlinear model has no state-space form (``.linear`` is its linear counterpart)."""
        raise ValueError(
            "a nonlinear model has no state-space form; model.linear.to_state_space() is its linear "
            "counterpart (reference resistors, direct drives, no limits)"
        )

    # -- the kernel's tables ------------------------------------------------------------
    def kernel_tables(self, dt: float) -> dict:
        """The discretized reference and the element tables for a step ``dt`` (cached per ``dt``)."""
        key = float(dt)
        tabs = self._cache.get(key)
        if tabs is not None:
            return tabs
        t = self._tables
        n, m = self.B.shape
        ng = self.E.shape[1]
        BE = np.hstack([self.B, self.E])
        foh = t["foh"]
        Sx, Su = t["Sx"], t["Su"]

        # the bridges (rectifier elements): bit r of a table's index set while bridge r is blocked throughout
        # the step, its current held at zero: A + E_c h (h the row of the voltage that keeps it there), E_c = 0
        rect = [e for e, kd in enumerate(t["el_kind"]) if kd in (_k.RECT, _k.RECT0)]
        rect_bit = np.zeros(t["el_kind"].size, dtype=np.int64)
        for r, e in enumerate(rect):
            rect_bit[e] = 1 << r
        # the controlled loads with a range: digit q (base 3, above the bridges' bits) 1 while load q keeps
        # r_min throughout the step, 2 while it keeps r_max: the reference with that resistance, E_c = 0
        par = t["el_par"]
        ctrl = [e for e, kd in enumerate(t["el_kind"]) if kd in (_k.CTRL, _k.CTRL0) and par[e, 0] < par[e, 1]]
        ctrl_unit = np.zeros(t["el_kind"].size, dtype=np.int64)
        for q, e in enumerate(ctrl):
            ctrl_unit[e] = (1 << len(rect)) * 3**q
        n_tab = (1 << len(rect)) * 3 ** len(ctrl)
        # the controlled loads with inductance and a range: their current's moments over a step (the circuit's
        # energy balance where the channel is held linear, see _k.integrate); mom_el[e] the element's block of
        # four rows, mom_par[e] = (L, k_e, corner)
        ctl_l = [e for e in ctrl if t["el_kind"][e] == _k.CTRL]
        Cq = np.array([Sx[t["el_y"][e, 0]] for e in ctl_l]).reshape(len(ctl_l), n)
        mom_el = np.full(t["el_kind"].size, -1, dtype=np.int64)
        mom_par = np.zeros((t["el_kind"].size, 3))
        for q, e in enumerate(ctl_l):
            j = self.corners.index(self.element_labels[e].rsplit("_", 1)[1])
            ld = self.nonlinear_info[j]["load"]
            mom_el[e] = q
            mom_par[e] = ld["inductance"], ld["emf_constant"], j

        def step_tables(h, index):
            A, B, E = self.A.copy(), self.B.copy(), self.E.copy()
            for r, e in enumerate(rect):
                if index >> r & 1:
                    c = t["el_ch"][e, 0]
                    A += np.outer(self.E[:, c], Sx[t["el_y"][e, 1]])
                    E[:, c] = 0.0
            for q, e in enumerate(ctrl):
                digit = index // ctrl_unit[e] % 3
                if digit:
                    c, y0 = t["el_ch"][e, 0], t["el_y"][e, 0]
                    d_r = par[e, digit - 1] - par[e, 2]  # R_e - R_ref at the bound
                    # the channel's law: g = d_r i (with inductance), g = d_r / (R_i + R_e) e (without)
                    a = d_r if t["el_kind"][e] == _k.CTRL else d_r / (par[e, 3] + par[e, digit - 1])
                    A += a * np.outer(self.E[:, c], Sx[y0])
                    B += a * np.outer(self.E[:, c], Su[y0])
                    E[:, c] = 0.0
            disc = lti.discretize_foh(A, np.hstack([B, E]), np.eye(n), np.zeros((n, m + ng)), h)
            G0, G1 = disc.Gamma0, disc.Gamma1
            W0 = np.ascontiguousarray(G0[:, m:])
            W1 = np.ascontiguousarray(G1[:, m:])
            Wend = np.where(foh[None, :], W1, W0 + W1)
            return disc, G0, G1, W0, Wend, _current_moments(A, np.hstack([B, E]), Cq, h, m)

        # the elements whose switches redo a step in sub-steps: every element with SUBSTEPS > 1, else the clutches
        is_clutch = t["el_kind"] == _k.CLUTCH
        is_ctl = np.zeros(is_clutch.size, dtype=np.bool_)
        is_ctl[ctl_l] = True
        if SUBSTEPS > 1:
            nsub, el_sub = SUBSTEPS, np.ones(is_clutch.size, dtype=np.bool_)
        else:
            nsub = max(CLUTCH_SUBSTEPS if is_clutch.any() else 1, CONTROL_SUBSTEPS if is_ctl.any() else 1)
            el_sub = is_clutch | is_ctl
        steps = [step_tables(key, index) for index in range(n_tab)]
        # the sub-step's tables (the step's when no step is redone) and the half step's (Simpson's rule, used
        # where a bridge has a threshold; otherwise never read: the step's stand in)
        subs = steps if nsub == 1 else [step_tables(key / nsub, index) for index in range(n_tab)]
        has_threshold = any(par[e, 0] > 0.0 for e in rect)
        halves = [step_tables(key / 2, index) for index in range(n_tab)] if has_threshold else steps
        tabs_m = steps + subs + halves
        disc, G0, G1, W0, Wend, _ = tabs_m[0]
        pc, pd, coef, _ = _power_rows(self)
        pz_ptr, pz_idx, pz_val = _csr(pc)
        pu_ptr, pu_idx, pu_val = _csr(pd)
        # Simpson's rule's rows (ehsa._kernels_nonlinear.integrate): the current and the drive velocity per corner,
        # and the corners with a threshold bridge
        nc = len(self.corners)
        outs = list(_k.SUMMARY_OUTPUTS)
        # (and the drive acceleration, for the controlled loads' exact booking, with its input rows mom_au)
        blk = lambda q: slice(outs.index(q) * nc, (outs.index(q) + 1) * nc)
        sr = np.vstack([pc[blk("current")], pc[blk("drive_velocity")], pc[blk("drive_acceleration")]])
        assert not sr[:, n + ng :].any() and not pd[blk("current")].any() and not pd[blk("drive_velocity")].any()
        mom_au = np.ascontiguousarray(pd[blk("drive_acceleration")])
        sr_ptr, sr_idx, sr_val = _csr(sr)
        sim_corner = np.zeros(nc, dtype=np.int64)
        for j, nli in enumerate(self.nonlinear_info):
            ld = nli["load"]
            if ld is not None and ld["kind"] == "rectifier_battery" and ld["threshold"] > 0:
                sim_corner[j] = 1
        sx_ptr, sx_idx, sx_val = _csr(Sx)
        su_ptr, su_idx, su_val = _csr(Su)
        tabs = dict(
            PhiT=np.ascontiguousarray(np.stack([d.Phi.T for d, *_ in tabs_m])),
            G0T=np.ascontiguousarray(np.stack([g0[:, :m].T for _, g0, *_ in tabs_m])),
            G1T=np.ascontiguousarray(np.stack([g1[:, :m].T for _, _, g1, *_ in tabs_m])),
            W0T=np.ascontiguousarray(np.stack([tb[3].T for tb in tabs_m])),
            WendT=np.ascontiguousarray(np.stack([tb[4].T for tb in tabs_m])),
            foh=foh,
            sx_ptr=sx_ptr, sx_idx=sx_idx, sx_val=sx_val,
            su_ptr=su_ptr, su_idx=su_idx, su_val=su_val,
            Gy=np.ascontiguousarray(np.stack([Sx @ tb[4] for tb in tabs_m])),
            moments=(np.ascontiguousarray(np.stack([tb[5] for tb in tabs_m])), mom_el, mom_par, mom_au),
            el_kind=t["el_kind"],
            el_ch=t["el_ch"],
            el_y=t["el_y"],
            el_par=t["el_par"],
            el_aux=t["el_aux"],
            nsub=nsub,
            el_sub=el_sub,
            rect_bit=rect_bit,
            ctrl_unit=ctrl_unit,
            power_rows=(pz_ptr, pz_idx, pz_val, pu_ptr, pu_idx, pu_val),
            pcoef=coef,
            simpson=(sr_ptr, sr_idx, sr_val, sim_corner),
        )
        self._cache[key] = tabs
        return tabs


def _current_moments(A, BE, Cq, h, m, order=4):
    """The moments of the currents ``Cq x`` over a step of ``h`` with inputs linear over it (Van Loan).

    For ``dx/dt = A x + BE w(t)``, ``w`` linear from ``w0`` to ``w1`` over the
    step, returns the rows (order nq, n + 2 p): row ``order q + k`` gives
    :math:`\\int_0^h (t/h)^k\\, i_q\\,dt` (``k`` < ``order``) over
    ``[x0, u0, u1, g0, g1]`` (``w = [u, g]``, ``u`` the first ``m``). The
    augmented system ``[x, w, dw/dt, q_1, ..., q_order]`` with
    ``q_1' = Cq x`` and ``q_{r+1}' = q_r`` gives
    :math:`q_r(h) = \\int_0^h (h - t)^{r-1} i\\,dt / (r-1)!`, from which the
    powers of ``t/h`` follow by the binomial theorem.
    """
    from math import comb, factorial

    n, p = BE.shape
    nq = Cq.shape[0]
    if nq == 0:
        return np.zeros((0, n + 2 * p))
    o = n + 2 * p
    N = o + order * nq
    M = np.zeros((N, N))
    M[:n, :n] = A
    M[:n, n : n + p] = BE
    M[n : n + p, n + p : o] = np.eye(p)
    M[o : o + nq, :n] = Cq
    for r in range(1, order):
        M[o + r * nq : o + (r + 1) * nq, o + (r - 1) * nq : o + r * nq] = np.eye(nq)
    X = lti._expm_one_blas_thread(M * h)
    # nu_r = int (1 - t/h)^r i dt, r = 0..order-1
    nu = [X[o + r * nq : o + (r + 1) * nq, :o] * (factorial(r) / h**r) for r in range(order)]
    out = np.empty((order * nq, n + 2 * p))
    for k in range(order):
        Q = sum(comb(k, r) * (-1) ** r * nu[r] for r in range(k + 1))
        cx, cw, cd = Q[:, :n], Q[:, n : n + p], Q[:, n + p :]
        w0, w1 = cw - cd / h, cd / h  # dw/dt = (w1 - w0) / h
        out[k::order] = np.hstack([cx, w0[:, :m], w1[:, :m], w0[:, m:], w1[:, m:]])
    return out


def _power_rows(model: "NonlinearModel"):
    """The rows of :data:`ehsa._kernels_nonlinear.SUMMARY_OUTPUTS` at every corner and the power terms' constants.

    Returns ``(C rows, D rows, coef, tyre_col)``: rows over the augmented
    state and the inputs (a zero row where a corner has no such output),
    ``coef`` (nc, len(SUMMARY_COEFFICIENTS)) and each corner's tyre element
    column (-1: none); shared by the summary pass and the integrator's
    sub-stepped power integrals (cached).
    """
    out = model._cache.get("<power rows>")
    if out is not None:
        return out
    labels = model.output_labels
    nz = len(model.state_labels)
    m = model.B.shape[1]
    rows_c, rows_d = [], []
    for q in _k.SUMMARY_OUTPUTS:
        for c in model.corners:
            lab = f"{q}_{c}"
            if lab in labels:
                rows_c.append(model.C[labels.index(lab)])
                rows_d.append(model.D[labels.index(lab)])
            else:
                rows_c.append(np.zeros(nz))
                rows_d.append(np.zeros(m))
    coef = np.zeros((len(model.corners), len(_k.SUMMARY_COEFFICIENTS)))
    tyre_col = np.full(len(model.corners), -1, dtype=np.int64)
    for j, (info, nli) in enumerate(zip(model.corner_info, model.nonlinear_info)):
        col = dict(zip(_k.SUMMARY_COEFFICIENTS, range(coef.shape[1])))
        ld = nli["load"]
        if ld is not None:
            coef[j, col["internal_resistance"]] = ld["internal_resistance"]
            if ld["kind"] == "rectifier_battery":
                coef[j, col["harvest_i2"]] = ld["load_resistance"]
                coef[j, col["bus_voltage"]] = ld["bus_voltage"]
                coef[j, col["diode_drops"]] = 2.0 * ld["diode_drop"]
            elif ld["kind"] == "controlled":
                coef[j, col["controlled"]] = 1.0
            else:
                coef[j, col["harvest_i2"]] = ld["load_resistance"]
        mi = nli["motion_rectifier"]
        coef[j, col["force_constant_loss"]] = info.force_constant - info.emf_constant
        if mi is not None:
            coef[j, col["input_mass_loss"]] = mi["input_mass"] - mi["input_ideal_mass"]
            coef[j, col["drive_mass_loss"]] = mi["flywheel_mass"] - mi["flywheel_ideal_mass"]
            coef[j, col["clutch_drag"]] = mi["drag"]
        else:
            coef[j, col["drive_mass_loss"]] = info.reflected_mass - info.ideal_mass
        if info.has_drive_dof:
            coef[j, col["series_damping"]] = info.series_damping
        coef[j, col["viscous_damping"]] = info.viscous_damping
        if nli["channels"].get("stop") is not None:
            coef[j, col["stop_stiffness"]] = nli["limits"]["bump_stops"]["stiffness"]
            coef[j, col["bump_clearance"]] = nli["bump_clearance"]
            coef[j, col["rebound_clearance"]] = nli["rebound_clearance"]
            coef[j, col["has_stops"]] = 1.0
        if nli["channels"].get("tyre") is not None:
            tyre_col[j] = model.element_labels.index(f"tyre_{model.corners[j]}")
    out = (np.array(rows_c), np.array(rows_d), np.ascontiguousarray(coef), tyre_col)
    model._cache["<power rows>"] = out
    return out


def _summary_tables(model: "NonlinearModel", sample_rate: float, seats: tuple) -> dict:
    """The arguments of ``ehsa._kernels_nonlinear.summary_pass`` for ``model`` (cached per rate and seats).

    The output rows of :data:`ehsa._kernels_nonlinear.SUMMARY_OUTPUTS` at
    every corner (a zero row where a corner has no such output), the pitch
    velocity, and per acceleration channel (the CoG's bounce, then one per
    seat) the acceleration ``a = c_x x + c_g g + D u``, its rate
    ``c_x (A x + B u + E g)`` and its feedthrough ``c_g g + D u``: the
    Hermite data of the linear pass's weighting filter
    (:func:`ehsa.metrics.discrete_weighting`), whose differences from sample
    to sample carry the inputs' and the channels' share of the rate (exact
    for the first-order-held channels, whose value is linear over a step;
    the clutch forces, held constant over a step, jump at the samples).
    """
    from .metrics import discrete_weighting

    key = ("<summary tables>", float(sample_rate), seats)
    out = model._cache.get(key)
    if out is not None:
        return out
    labels = model.output_labels
    nz = len(model.state_labels)
    n, ng = model.n_states, model.n_channels
    m = model.B.shape[1]
    prows_c, prows_d, coef, tyre_col = _power_rows(model)
    rows_c, rows_d = list(prows_c), list(prows_d)
    pitch = bool(model.pitch_from_acceleration and "accel_x" in model.input_labels)
    if pitch:
        rows_c.append(model.C[labels.index("pitch_velocity")])
        rows_d.append(model.D[labels.index("pitch_velocity")])
    row_acc = len(rows_c)

    def channel(weights):
        if len(weights) == 1:  # the output itself, to the bit
            ca, da = model.C[labels.index(weights[0][0])], model.D[labels.index(weights[0][0])]
        else:
            ca = sum(w * model.C[labels.index(lab)] for lab, w in weights)
            da = sum(w * model.D[labels.index(lab)] for lab, w in weights)
        cx, cg = ca[:n], ca[n : n + ng]
        rate = np.concatenate([cx @ model.A, cx @ model.E, np.zeros(nz - n - ng)])
        feed = np.concatenate([np.zeros(n), cg, np.zeros(nz - n - ng)])
        return [(ca, da), (rate, cx @ model.B), (feed, da)]

    chans = [channel([("bounce_acceleration", 1.0)])]
    for x, y in seats:
        chans.append(channel(_seat_weights(labels, x, y)))
    for ch in chans:
        for c_row, d_row in ch:
            rows_c.append(c_row)
            rows_d.append(d_row)
    veh = model.vehicle
    lay = np.array([len(model.corners), len(chans), row_acc - 1 if pitch else -1, row_acc,
                    model.input_labels.index("accel_x") if pitch else -1], dtype=np.int64)
    assert len(lay) == len(_k.SUMMARY_LAYOUT)
    dw = discrete_weighting(float(sample_rate))
    C, D = np.array(rows_c), np.array(rows_d)
    xp, xi, xv = _csr(C)
    up, ui, uv = _csr(D)
    s_rows = np.array([model.C[labels.index(f"strut_displacement_{c}")] for c in model.corners])
    out = dict(rows=(xp, xi, xv, up, ui, uv), lay=lay, coef=np.ascontiguousarray(coef), tyre_col=tyre_col,
               dt=1.0 / float(sample_rate), acoef=float(-veh.sprung_mass * veh.cog_height) if pitch else 0.0,
               kt=np.array([nli["tire_stiffness"] for nli in model.nonlinear_info], dtype=float),
               filt=(dw.lam_real, dw.sigma, dw.omega, dw.forcing, dw.output, dw.rest), s_rows=s_rows)
    model._cache[key] = out
    return out


def summary_pass(model: "NonlinearModel", z, u, modes, moving, sample_rate: float, seats: tuple = ()) -> dict:
    """Every summary of a nonlinear run from its states, in one compiled pass (``ehsa._kernels_nonlinear``).

    Returns a dict: ``all``, ``moving`` (len(POWER_TERMS), nc) the power
    terms summed over all samples and over the moving ones, ``first``,
    ``last`` their values at the ends; ``tire_sq``, ``travel_sq``,
    ``travel_peak`` (nc,); ``channels`` (1 + seats, 4) the sums of a², a_w²,
    a_w⁴ and the largest ``|a|`` of the CoG's and each seat's vertical
    acceleration; ``road_work`` (nc,), ``accel_power`` and its
    ``accel_power_first``, ``accel_power_last``; ``n``, ``n_moving``,
    ``seats``.
    """
    t = _summary_tables(model, sample_rate, tuple(seats))
    z = np.ascontiguousarray(z, dtype=float)
    u = np.ascontiguousarray(u, dtype=float)
    weight = np.ascontiguousarray(moving, dtype=float)
    s0 = t["s_rows"] @ z[0]
    sums, ends, ride, channels, audit = _k.summary_pass(
        z, u, np.ascontiguousarray(modes), weight, *t["rows"], t["lay"], t["coef"], t["tyre_col"], s0, t["dt"],
        t["acoef"], t["kt"], *t["filt"])
    nt, nc = len(POWER_TERMS), len(model.corners)
    return dict(all=sums[: nt * nc].reshape(nt, nc), moving=sums[nt * nc :].reshape(nt, nc),
                first=ends[0].reshape(nt, nc), last=ends[1].reshape(nt, nc), tire_sq=ride[0], travel_sq=ride[1],
                travel_peak=ride[2], channels=channels, road_work=audit[:nc], accel_power=float(audit[nc]),
                accel_power_first=float(audit[nc + 1]), accel_power_last=float(audit[nc + 2]), n=int(z.shape[0]),
                n_moving=int(np.count_nonzero(weight)), seats=tuple(seats))


def _load_info(d, j):
    """The generator and load constants of corner ``j``'s device ``d`` (None for a viscous damper)."""
    if not getattr(d, "has_generator", False):
        return None
    load = d.load
    info = dict(kind="resistor", internal_resistance=d.internal_resistance, inductance=d.inductance,
                force_constant=d.force_constant, emf_constant=d.emf_constant, bus_voltage=0.0, diode_drop=0.0,
                threshold=0.0, load_resistance=d.load_resistance)
    if isinstance(load, RectifierBattery):
        info.update(kind="rectifier_battery", bus_voltage=load.bus_voltage, diode_drop=load.diode_drop,
                    threshold=load.threshold, load_resistance=load.series_resistance)
    elif isinstance(load, ControlledLoad):
        info.update(kind="controlled", load_resistance=load.reference_resistance(d.internal_resistance),
                    controlled=load)
    info["reference_resistance"] = info["load_resistance"]
    return info


def assemble_nonlinear(vehicle, harvesters, *, limits: SuspensionLimits | None = None,
                       pitch_from_acceleration: bool = True) -> NonlinearModel:
    """Build the nonlinear model of ``vehicle`` with ``harvesters`` and ``limits``.

    Parameters
    ----------
    vehicle : FullCar or QuarterCar
    harvesters : device, mapping or sequence
        As for :func:`ehsa.model.assemble`; devices may have a nonlinear
        ``load`` or a ``motion_rectifier``.
    limits : SuspensionLimits, optional
        Tyre lift-off and bump stops.
    pitch_from_acceleration : bool
        As for :func:`ehsa.model.assemble`.

    Returns
    -------
    NonlinearModel

    Raises
    ------
    ValueError
        If a device is missing, the reference is not asymptotically stable
        (see :func:`ehsa.model.assemble`), or a travel limit lies on the wrong
        side of a corner's static deflection (:meth:`ehsa.limits.BumpStops.clearances`).
    """
    devs = normalize_devices(vehicle, harvesters)
    if any(d is None for d in devs):
        raise ValueError("every corner needs a device (harvester or ViscousDamper) to build a model")
    limits = _check_limits(limits)
    is_full = isinstance(vehicle, FullCar)
    corners = vehicle.corners
    nc = len(corners)
    lin_devs = tuple(_linear_counterpart(d) for d in devs)
    linear = assemble(vehicle, lin_devs, pitch_from_acceleration=pitch_from_acceleration)
    mmr = [j for j, d in enumerate(devs) if getattr(d, "motion_rectifier", None) is not None]
    mech_devs = tuple(_input_side(d) if j in mmr else d for j, d in enumerate(lin_devs))
    M, Cm, K, lay = mechanical_matrices(vehicle, mech_devs)
    nq = M.shape[0]
    strut = lay["strut_rows"]
    kt = np.asarray(lay["tire_stiffness"], dtype=float)
    nf = len(mmr)
    ld = [_load_info(d, j) for j, d in enumerate(devs)]
    gen_corners = [j for j in range(nc) if ld[j] is not None]
    cur = [j for j in gen_corners if ld[j]["inductance"] > 0]
    ni = len(cur)
    n = 2 * nq + nf + ni
    iv = slice(nq, 2 * nq)
    fly_index = {j: 2 * nq + k for k, j in enumerate(mmr)}
    cur_index = {j: 2 * nq + nf + k for k, j in enumerate(cur)}

    # motion rectifiers: the inertia behind the clutches, and the clutches' drag (a dashpot on the strut)
    mmr_info = {}
    for j in mmr:
        d = lin_devs[j]
        m_f = d.reflected_mass - mech_devs[j].reflected_mass
        m_f_ideal = d.ideal_mass - mech_devs[j].ideal_mass
        if not m_f > 0:
            raise ValueError(f"the motion rectifier of corner {corners[j]} has nothing behind its clutches "
                             "(generator and gearbox inertia are zero)")
        cd = devs[j].motion_rectifier.strut_drag(d)
        Cm = Cm + 2.0 * cd * np.outer(strut[j], strut[j])
        mmr_info[j] = dict(flywheel_mass=m_f, flywheel_ideal_mass=m_f_ideal, drag=cd,
                           input_mass=mech_devs[j].reflected_mass, input_ideal_mass=mech_devs[j].ideal_mass)

    Minv = np.linalg.inv(M)
    A = np.zeros((n, n))
    A[:nq, iv] = np.eye(nq)
    A[iv, :nq] = -Minv @ K
    A[iv, iv] = -Minv @ Cm

    def force_dir(j):
        """Effect on dx/dt of a unit force on what corner j's generator drives (along its motion)."""
        z = np.zeros(n)
        if j in fly_index:
            z[fly_index[j]] = 1.0 / mmr_info[j]["flywheel_mass"]
        else:
            row = strut[j] if lay["drive_index"][j] is None else np.eye(nq)[lay["drive_index"][j]]
            z[iv] = Minv @ row
        return z

    def drive_vel(j):
        """Row of x giving the velocity corner j's generator is driven at (strut units)."""
        z = np.zeros(n)
        if j in fly_index:
            z[fly_index[j]] = 1.0
        else:
            z[iv] = strut[j] if lay["drive_index"][j] is None else np.eye(nq)[lay["drive_index"][j]]
        return z

    for j in mmr:
        w = fly_index[j]
        A[w, w] -= 2.0 * mmr_info[j]["drag"] / mmr_info[j]["flywheel_mass"]
    for j in gen_corners:
        info = ld[j]
        kf, ke = info["force_constant"], info["emf_constant"]
        R = info["internal_resistance"] + info["reference_resistance"]
        info["total_resistance"] = R
        fdir, dvel = force_dir(j), drive_vel(j)
        if j in cur_index:
            ci = cur_index[j]
            L = info["inductance"]
            A[ci] += ke / L * dvel
            A[ci, ci] -= R / L
            A[:, ci] -= kf * fdir
        else:
            A -= kf * ke / R * np.outer(fdir, dvel)

    input_labels = list(linear.input_labels)
    m_in = len(input_labels)
    Bq = np.zeros((nq, m_in))
    for j in range(nc):
        Bq[lay["wheel_index"][j], j] = kt[j]
    if is_full and pitch_from_acceleration:
        Bq[1, nc] = -vehicle.sprung_mass * vehicle.cog_height
    B = np.zeros((n, m_in))
    B[iv] = Minv @ Bq

    # -- elements, channels and measurements -------------------------------------------------
    E_cols, ch_labels, foh = [], [], []
    S_rows, Su_rows = [], []
    el_kind, el_ch, el_y, el_par, el_aux, el_labels = [], [], [], [], [], []
    aux_labels = []
    ch_of = {}  # (quantity, corner index) -> channel

    def channel(label, col, first_order):
        E_cols.append(col)
        ch_labels.append(label)
        foh.append(first_order)
        return len(E_cols) - 1

    def meas(row, urow=None):
        S_rows.append(np.asarray(row, dtype=float))
        Su_rows.append(np.zeros(m_in) if urow is None else np.asarray(urow, dtype=float))
        return len(S_rows) - 1

    def qrow(r):
        z = np.zeros(n)
        z[:nq] = r
        return z

    def vrow(r):
        z = np.zeros(n)
        z[iv] = r
        return z

    def element(kind, corner, chans, ys, par, aux=-1):
        el_kind.append(kind)
        el_ch.append(list(chans) + [-1] * (2 - len(chans)))
        el_y.append(list(ys) + [-1] * (4 - len(ys)))
        el_par.append(list(par) + [0.0] * (8 - len(par)))
        el_aux.append(aux)
        el_labels.append(f"{_KIND_NAMES[kind]}_{corners[corner]}")

    ew = [np.eye(nq)[lay["wheel_index"][j]] for j in range(nc)]
    for j in gen_corners:
        info = ld[j]
        if info["kind"] == "resistor":
            continue
        R = info["total_resistance"]
        has_l = j in cur_index
        if has_l:
            e_col = np.zeros(n)
            e_col[cur_index[j]] = -1.0 / info["inductance"]
            y0 = meas(np.eye(n)[cur_index[j]])
        else:
            e_col = info["force_constant"] / R * force_dir(j)
            y0 = meas(info["emf_constant"] * drive_vel(j))
        c = channel(f"load_voltage_{corners[j]}", e_col, True)
        ch_of[("load", j)] = c
        if info["kind"] == "rectifier_battery":
            # second measurement: the voltage that keeps the current at zero (e - R i; without inductance e)
            yv = meas(info["inductance"] * A[cur_index[j]]) if has_l else y0
            element(_k.RECT if has_l else _k.RECT0, j, [c], [y0, yv], [info["threshold"]])
        else:
            cl = info["controlled"]
            a = len(aux_labels)
            aux_labels.append(f"load_resistance_{corners[j]}")
            ys = [y0, meas(vrow(strut[j])), meas(vrow(ew[j]))]
            par = [cl.r_min, cl.r_max, info["reference_resistance"], info["internal_resistance"],
                   info["force_constant"] * info["emf_constant"], cl.gain, cl.weight, float(cl.controller_code)]
            element(_k.CTRL if has_l else _k.CTRL0, j, [c], ys, par, aux=a)
    for j in mmr:
        w = fly_index[j]
        mf = mmr_info[j]["flywheel_mass"]
        col_e = np.zeros(n)
        col_e[w] = 1.0 / mf
        col_c = col_e.copy()
        col_e[iv] -= Minv @ strut[j]  # the extension clutch resists extension
        col_c[iv] += Minv @ strut[j]  # the compression clutch resists compression
        ce = channel(f"clutch_extension_{corners[j]}", col_e, False)
        cc = channel(f"clutch_compression_{corners[j]}", col_c, False)
        ch_of[("clutch_e", j)], ch_of[("clutch_c", j)] = ce, cc
        element(_k.CLUTCH, j, [ce, cc], [meas(vrow(strut[j])), meas(np.eye(n)[w])], [])
    static_tire = _static_tire_load(vehicle, devs).ravel()  # the device masses' weight included (a linear machine's)
    lim_info = dict(tyre_lift_off=False, bump_stops=None)
    if limits is not None and limits.tyre_lift_off:
        lim_info["tyre_lift_off"] = True
        for j in range(nc):
            col = np.zeros(n)
            col[iv] = Minv @ ew[j]
            c = channel(f"tyre_lift_{corners[j]}", col, True)
            ch_of[("tyre", j)] = c
            urow = np.zeros(m_in)
            urow[j] = 1.0
            element(_k.TYRE, j, [c], [meas(-qrow(ew[j]), urow)], [kt[j], static_tire[j] / kt[j]])
    if limits is not None and limits.bump_stops is not None:
        bs = limits.bump_stops
        cb, cr = bs.clearances(vehicle)
        lim_info["bump_stops"] = dict(stiffness=bs.stiffness, damping=bs.damping, bump_clearance=cb,
                                      rebound_clearance=cr)
        for j in range(nc):
            col = np.zeros(n)
            col[iv] = -Minv @ strut[j]
            c = channel(f"stop_force_{corners[j]}", col, True)
            ch_of[("stop", j)] = c
            element(_k.STOP, j, [c], [meas(qrow(strut[j])), meas(vrow(strut[j]))],
                    [bs.stiffness, bs.damping, cb[j], cr[j]])
    ng = len(E_cols)
    naux = len(aux_labels)
    E = np.column_stack(E_cols) if ng else np.zeros((n, 0))
    nz = n + ng + naux

    # -- outputs over z = [x, g, aux] -------------------------------------------------------------
    rows_c, rows_d, labels = [], [], []

    def add(label, c_row, d_row=None):
        labels.append(label)
        rows_c.append(np.asarray(c_row, dtype=float))
        rows_d.append(np.zeros(m_in) if d_row is None else np.asarray(d_row, dtype=float))

    def zx(xrow):
        return np.concatenate([xrow, np.zeros(ng + naux)])

    def zch(c, scale=1.0):
        z = np.zeros(nz)
        z[n + c] = scale
        return z

    def pos(r):
        return zx(qrow(r))

    def vel(r):
        return zx(vrow(r))

    def acc(r):
        return np.concatenate([r @ A[iv], r @ E[iv], np.zeros(naux)]), r @ B[iv]

    def rate(xrow):
        """Row of z giving d/dt of the state combination ``xrow``, and its input part."""
        return np.concatenate([xrow @ A, xrow @ E, np.zeros(naux)]), xrow @ B

    for b, name in enumerate(lay["body_labels"]):
        e = np.zeros(nq)
        e[b] = 1.0
        add(name, pos(e))
        add(f"{name}_velocity", vel(e))
        add(f"{name}_acceleration", *acc(e))
    for j, c in enumerate(corners):
        d = devs[j]
        s = strut[j]
        add(f"strut_displacement_{c}", pos(s))
        add(f"strut_velocity_{c}", vel(s))
        add(f"strut_acceleration_{c}", *acc(s))
        add(f"wheel_displacement_{c}", pos(ew[j]))
        add(f"wheel_velocity_{c}", vel(ew[j]))
        drow = np.zeros(m_in)
        drow[j] = 1.0
        add(f"tire_deflection_{c}", -pos(ew[j]), drow)
        tf = -kt[j] * pos(ew[j])
        if ("tyre", j) in ch_of:
            tf = tf + zch(ch_of[("tyre", j)])
        add(f"tire_force_{c}", tf, kt[j] * drow)
        if j in fly_index:
            add(f"drive_velocity_{c}", zx(drive_vel(j)))
            add(f"drive_acceleration_{c}", *rate(drive_vel(j)))
        else:
            dr = s if lay["drive_index"][j] is None else np.eye(nq)[lay["drive_index"][j]]
            add(f"drive_velocity_{c}", vel(dr))
            add(f"drive_acceleration_{c}", *acc(dr))
        if j in cur_index:
            cur_row = zx(np.eye(n)[cur_index[j]])
        elif j in gen_corners:
            R = ld[j]["total_resistance"]
            cur_row = ld[j]["emf_constant"] / R * zx(drive_vel(j))
            if ("load", j) in ch_of:
                cur_row = cur_row - zch(ch_of[("load", j)], 1.0 / R)
        else:
            cur_row = np.zeros(nz)
        add(f"current_{c}", cur_row)
        if isinstance(d, ViscousDamper):
            add(f"device_force_{c}", d.damping_coefficient * vel(s))
        elif d.has_drive_dof:
            rel = s - np.eye(nq)[lay["drive_index"][j]]
            add(f"device_force_{c}", d.series_stiffness * pos(rel) + d.series_damping * vel(rel))
        elif j in fly_index:
            ca, da = acc(s)
            mi = mmr_info[j]
            f = (mi["input_mass"] * ca + zch(ch_of[("clutch_e", j)]) - zch(ch_of[("clutch_c", j)])
                 + 2.0 * mi["drag"] * vel(s))
            add(f"device_force_{c}", f, mi["input_mass"] * da)
        else:
            ca, da = acc(s)
            add(f"device_force_{c}", d.reflected_mass * ca + d.force_constant * cur_row, d.reflected_mass * da)
        if ("stop", j) in ch_of:
            add(f"stop_force_{c}", zch(ch_of[("stop", j)]))
    for a, lab in enumerate(aux_labels):
        z = np.zeros(nz)
        z[n + ng + a] = 1.0
        add(lab, z)

    # The reference may be only marginally stable: a motion rectifier's strut is undamped while its
    # flywheel free-wheels (ideal clutches), and the clutches' engagement damps it. Growing modes are refused.
    ev = np.linalg.eigvals(A)
    worst = ev[np.argmax(ev.real)]
    if worst.real > 1e-9 * max(1.0, float(np.abs(ev).max())):
        raise ValueError(
            f"the nonlinear model's reference is unstable: eigenvalue {worst:.6g} rad/s "
            "(check masses, stiffnesses and the harvester parameters)"
        )
    dof_labels = tuple(lay["dof_labels"])
    state_labels = (list(dof_labels) + [f"d_{s}" for s in dof_labels] + [f"flywheel_{corners[j]}" for j in mmr]
                    + [f"current_{corners[j]}" for j in cur] + ch_labels + aux_labels)
    nonlinear_info = []
    for j in range(nc):
        nonlinear_info.append(dict(
            corner=corners[j], load=ld[j], motion_rectifier=mmr_info.get(j),
            flywheel_index=fly_index.get(j), current_index=cur_index.get(j),
            tire_stiffness=float(kt[j]), static_tire_load=float(static_tire[j]),
            channels={q: ch_of[(q, j)] for q in ("load", "clutch_e", "clutch_c", "tyre", "stop") if (q, j) in ch_of},
            aux_index=(n + ng + aux_labels.index(f"load_resistance_{corners[j]}")
                       if f"load_resistance_{corners[j]}" in aux_labels else None),
            limits=lim_info,
            bump_clearance=None if lim_info["bump_stops"] is None else float(lim_info["bump_stops"]["bump_clearance"][j]),
            rebound_clearance=None if lim_info["bump_stops"] is None
            else float(lim_info["bump_stops"]["rebound_clearance"][j]),
        ))
    Sx = np.array(S_rows, dtype=float).reshape(len(S_rows), n)
    Su = np.array(Su_rows, dtype=float).reshape(len(S_rows), m_in)
    tables = dict(
        foh=np.array(foh, dtype=np.bool_),
        Sx=np.ascontiguousarray(Sx),
        Su=np.ascontiguousarray(Su),
        el_kind=np.array(el_kind, dtype=np.int64),
        el_ch=np.array(el_ch, dtype=np.int64).reshape(len(el_kind), 2),
        el_y=np.array(el_y, dtype=np.int64).reshape(len(el_kind), 4),
        el_par=np.array(el_par, dtype=float).reshape(len(el_kind), 8),
        el_aux=np.array([n + ng + a if a >= 0 else -1 for a in el_aux], dtype=np.int64),
    )
    return NonlinearModel(
        vehicle=vehicle,
        devices=devs,
        limits=limits,
        pitch_from_acceleration=bool(pitch_from_acceleration and is_full),
        A=A,
        B=B,
        E=E,
        C=np.vstack(rows_c),
        D=np.vstack(rows_d),
        state_labels=tuple(state_labels),
        input_labels=tuple(input_labels),
        output_labels=tuple(labels),
        dof_labels=dof_labels,
        mass=M,
        damping=Cm,
        stiffness=K,
        linear=linear,
        element_labels=tuple(el_labels),
        nonlinear_info=tuple(nonlinear_info),
        _tables=tables,
    )


def propagate(model: NonlinearModel, u, dt: float, z0=None, modes0=None, moving=None):
    """Integrate ``model`` over the inputs ``u`` (N, m) sampled every ``dt`` seconds.

    Parameters
    ----------
    model : NonlinearModel
    u : array_like (N, m)
        Inputs, linear between samples (first-order hold), as for :func:`ehsa.lti.propagate`.
    dt : float
        Sampling interval, s.
    z0 : array_like, optional
        Augmented state at the first sample (default: the equilibrium on
        ``u[0]``), e.g. one row of a previous run's ``states`` to continue it.
    modes0 : array_like of int, optional
        The elements' modes at the first sample (a previous run's ``modes``
        row, with its ``z0``); by default those of ``z0``: a bridge conducts
        where its current flows (without inductance: where its back-EMF
        exceeds the threshold), a clutch is engaged where its force is
        positive, a tyre is off the road and a strut on a stop where their
        channel's force is nonzero.

    Returns
    -------
    z : ndarray (N, n + ng + naux)
        The augmented states (see :class:`NonlinearModel`).
    modes : ndarray (N, ne) of int8
        Each element's mode at each sample: rectifier −1/0/+1 (conducting
        negative, blocked, conducting positive; a bridge without inductance
        0 = below threshold); clutch 0 free, +1 extension clutch engaged, −1
        compression clutch engaged; tyre 0 on the road, 1 lifted off; stops 0
        free, −1 on the bump stop, +1 on the rebound stop.
    stats : dict
        ``unconverged_steps``: the (sub-)steps whose active set did not
        settle in ``MAX_ITER`` iterations (the step keeps its last iterate:
        a bridge at its threshold whose modes flip, where the current would
        slide along zero; redone in sub-steps they become fewer, not none,
        and the energies move by parts in 1e7); ``active_set_iterations``;
        ``switching_steps``: the steps in which an element's mode changed;
        ``substepped_steps``: the steps redone in sub-steps (every switch
        with ``SUBSTEPS`` > 1, a clutch's with ``CLUTCH_SUBSTEPS``, a
        controlled load's reaching or leaving a bound with
        ``CONTROL_SUBSTEPS``); ``quadrature_correction`` and
        ``quadrature_correction_moving`` (len(POWER_TERMS), nc), J: the power
        terms' integrals where the integrator refines them (sub-steps,
        Simpson's rule, a controlled circuit's energy balance) minus the
        samples' trapezoid over the same steps, over every step and weighted
        by the step's moving flag (the run's energies and means add them).
    """
    u = np.ascontiguousarray(np.asarray(u, dtype=float))
    n, m = model.B.shape
    if u.ndim != 2 or u.shape[1] != m or u.shape[0] < 1:
        raise ValueError(f"u must have shape (N, {m}) with N >= 1, got {u.shape}")
    if not np.all(np.isfinite(u)):
        k = int(np.argwhere(~np.isfinite(u))[0, 0])
        raise ValueError(f"u must be finite, but row {k} is {u[k]!r}")
    tabs = model.kernel_tables(dt)
    ng, ne = model.n_channels, tabs["el_kind"].size
    nz = len(model.state_labels)
    if z0 is None:
        z0 = model.equilibrium(u[0])
        modes0 = np.zeros(ne, dtype=np.int64)
    else:
        z0 = np.asarray(z0, dtype=float).reshape(-1)
        if z0.shape != (nz,):
            raise ValueError(f"z0 must have {nz} elements, got {z0.size}")
        if not np.all(np.isfinite(z0)):
            raise ValueError("z0 must be finite")
        if modes0 is None:
            modes0 = _modes_of(model, tabs, z0, u[0])
    modes0 = np.asarray(modes0, dtype=np.int64).reshape(-1)
    if modes0.shape != (ne,):
        raise ValueError(f"modes0 must have {ne} elements (one per element), got {modes0.size}")
    N = u.shape[0]
    out = np.empty((N, nz))
    modes = np.empty((N, ne), dtype=np.int8)
    stats = np.zeros(4, dtype=np.int64)
    x0 = np.ascontiguousarray(z0[:n])
    g0 = np.ascontiguousarray(z0[n : n + ng])
    weight = np.ones(u.shape[0]) if moving is None else np.ascontiguousarray(moving, dtype=float).reshape(-1)
    if weight.shape != (u.shape[0],):
        raise ValueError(f"moving must have {u.shape[0]} elements (one per sample), got {weight.size}")
    c_all, c_mov = _k.integrate(
        tabs["PhiT"], tabs["G0T"], tabs["G1T"], tabs["W0T"], tabs["WendT"], tabs["foh"], tabs["sx_ptr"],
        tabs["sx_idx"], tabs["sx_val"], tabs["su_ptr"], tabs["su_idx"], tabs["su_val"], tabs["Gy"], u, x0, g0,
        modes0, tabs["el_kind"], tabs["el_ch"], tabs["el_y"], tabs["el_par"], tabs["el_aux"], out, modes, stats,
        tabs["nsub"], tabs["rect_bit"], *tabs["power_rows"], tabs["pcoef"], float(dt), weight,
        *tabs["simpson"], tabs["ctrl_unit"], tabs["el_sub"], *tabs["moments"])
    nc = len(model.corners)
    return out, modes, dict(unconverged_steps=int(stats[0]), active_set_iterations=int(stats[1]),
                            switching_steps=int(stats[2]), substepped_steps=int(stats[3]),
                            quadrature_correction=c_all.reshape(len(POWER_TERMS), nc),
                            quadrature_correction_moving=c_mov.reshape(len(POWER_TERMS), nc))


def _modes_of(model: NonlinearModel, tabs: dict, z0: np.ndarray, u0: np.ndarray) -> np.ndarray:
    """The elements' modes that the augmented state ``z0`` implies (see :func:`propagate`)."""
    n, ng = model.n_states, model.n_channels
    x, g = z0[:n], z0[n : n + ng]
    y = model._tables["Sx"] @ x + model._tables["Su"] @ u0
    modes = np.zeros(tabs["el_kind"].size, dtype=np.int64)
    for e, kind in enumerate(tabs["el_kind"]):
        c0, c1 = tabs["el_ch"][e]
        ye = y[tabs["el_y"][e, 0]]
        if kind == _k.RECT:
            modes[e] = int(np.sign(ye))
        elif kind == _k.RECT0:
            v0 = tabs["el_par"][e, 0]
            modes[e] = 1 if ye > v0 else -1 if ye < -v0 else 0
        elif kind == _k.CLUTCH:
            modes[e] = 1 if g[c0] > 0 else -1 if g[c1] > 0 else 0
        elif kind == _k.TYRE:
            modes[e] = int(g[c0] > 0)
        elif kind == _k.STOP:
            modes[e] = int(np.sign(g[c0]))
    return modes


class NonlinearResults:
    """What a simulation result of a :class:`NonlinearModel` adds and changes (a mixin).

    :class:`ehsa.simulation.NonlinearSimulationResult` is a
    :class:`~ehsa.simulation.SimulationResult` with these methods: the
    augmented states of :class:`NonlinearModel` as its ``states`` (outputs,
    metrics and ``to_pandas`` work as for a linear run), ``modes`` (N, ne)
    the elements' modes (:func:`propagate`); the power terms, the energy
    audit and the stored energy with every nonlinear element;
    :meth:`engagement_fraction`, :meth:`conduction_fraction` and
    :meth:`limit_times` report how long each element spent in each state.
    The mixin lives here, and the result class beside ``SimulationResult``,
    so that this module builds on :mod:`ehsa.model` and :mod:`ehsa.lti` and
    :mod:`ehsa.simulation` on it (the package's layers).
    """

    # -- powers ---------------------------------------------------------------------------
    def _powers(self) -> dict:
        """Instantaneous power terms, term -> (N, ncorner) array, W (cached)."""
        out = self._cache.get("<nonlinear powers>")
        if out is not None:
            return out
        m = self.model
        nc = len(m.corners)
        N = self.time.size
        P = {t: np.zeros((N, nc)) for t in POWER_TERMS}
        need = [f"{q}_{c}" for c in m.corners
                for q in ("current", "strut_velocity", "strut_acceleration", "drive_velocity",
                          "drive_acceleration", "device_force")]
        if any(i["channels"].get("stop") is not None for i in m.nonlinear_info):
            need += [f"stop_force_{c}" for c in m.corners] + [f"strut_displacement_{c}" for c in m.corners]
        self.series(*need)
        for j, (info, nli) in enumerate(zip(m.corner_info, m.nonlinear_info)):
            c = info.corner
            i = self[f"current_{c}"]
            v = self[f"strut_velocity_{c}"]
            vd = self[f"drive_velocity_{c}"]
            ad = self[f"drive_acceleration_{c}"]
            ld = nli["load"]
            if ld is not None:
                P["copper_loss"][:, j] = ld["internal_resistance"] * i**2
                ai = np.abs(i)
                if ld["kind"] == "rectifier_battery":
                    P["harvested"][:, j] = (ld["bus_voltage"] + ld["load_resistance"] * ai) * ai
                    P["battery_stored"][:, j] = ld["bus_voltage"] * ai
                    P["diode_loss"][:, j] = 2.0 * ld["diode_drop"] * ai
                elif ld["kind"] == "controlled":
                    P["harvested"][:, j] = self.states[:, nli["aux_index"]] * i**2
                else:
                    P["harvested"][:, j] = ld["load_resistance"] * i**2
            mi = nli["motion_rectifier"]
            if mi is not None:
                P["mechanical_loss"][:, j] = (
                    (mi["input_mass"] - mi["input_ideal_mass"]) * self[f"strut_acceleration_{c}"] * v
                    + (mi["flywheel_mass"] - mi["flywheel_ideal_mass"]) * ad * vd
                    + (info.force_constant - info.emf_constant) * i * vd
                )
                P["clutch_loss"][:, j] = mi["drag"] * ((vd - v) ** 2 + (vd + v) ** 2)
            else:
                P["mechanical_loss"][:, j] = (info.reflected_mass - info.ideal_mass) * ad * vd + (
                    info.force_constant - info.emf_constant
                ) * i * vd
            if info.has_drive_dof:
                P["cable_loss"][:, j] = info.series_damping * (v - vd) ** 2
            P["viscous_loss"][:, j] = info.viscous_damping * v**2
            P["dissipated"][:, j] = self[f"device_force_{c}"] * v
            if nli["channels"].get("stop") is not None:
                k = nli["limits"]["bump_stops"]["stiffness"]
                s = self[f"strut_displacement_{c}"]
                db = np.maximum(-s - nli["bump_clearance"], 0.0)
                dr = np.maximum(s - nli["rebound_clearance"], 0.0)
                P["stop_loss"][:, j] = (self[f"stop_force_{c}"] - k * (dr - db)) * v
        self._cache["<nonlinear powers>"] = P
        return P

    def power_series(self) -> pd.DataFrame:
        """Instantaneous powers per corner, W, on the run's ``time``.

        Columns ``<term>_<corner>`` for the terms of :data:`POWER_TERMS`:

        * ``harvested`` — delivered to the load: :math:`R_e i^2` (a resistor
          or a controlled load), :math:`(V_b + R_s |i|)|i|` into a
          rectifier's battery branch;
        * ``battery_stored`` — :math:`V_b |i|`, the part of it the battery stores;
        * ``copper_loss`` — :math:`R_i i^2`; ``diode_loss`` — :math:`2 V_d |i|`;
        * ``mechanical_loss`` — transmission losses of the efficiency model
          (as :meth:`ehsa.simulation.SimulationResult.power_series`, on both
          sides of a motion rectifier's clutches);
        * ``cable_loss``, ``viscous_loss`` — as for a linear run;
        * ``clutch_loss`` — the overrunning drag of a motion rectifier's clutches;
        * ``stop_loss`` — the bump stops' contact damping;
        * ``dissipated`` — device force × strut velocity.
        """
        P = self._powers()
        cols = {f"{t}_{c}": P[t][:, j] for j, c in enumerate(self.corners) for t in POWER_TERMS}
        return pd.DataFrame(cols, index=pd.Index(self.time, name="time_s"))

    def _summary(self, seat: tuple | None = None) -> dict:
        """The run's summaries from one compiled pass over its states (:func:`summary_pass`; cached).

        The pass covers the CoG and the seats given to :func:`ehsa.simulation.simulate`;
        another ``seat`` runs it once more with that seat's channel.
        """
        seats = tuple(self.meta.get("seats", ()))
        if seat is not None and seat not in seats:
            seats = (seat,)
        key = ("<nonlinear summary>", seats)
        out = self._cache.get(key)
        if out is None:
            out = summary_pass(self.model, self.states, self.inputs, self.modes, self.moving, self.sample_rate,
                               seats)
            # the sub-stepped steps' integrals (ehsa.nonlinear.propagate): what the samples' trapezoid misses
            nt, nc = len(POWER_TERMS), len(self.corners)
            out["correction_all"] = self.meta.get("quadrature_correction", np.zeros((nt, nc)))
            out["correction_moving"] = self.meta.get("quadrature_correction_moving", np.zeros((nt, nc)))
            self._cache[key] = out
        return out

    @property
    def distance(self) -> float:
        """Distance driven over the run, m."""
        return float(self.position[-1] - self.position[0])

    def _energies(self) -> dict:
        """Energy of each power term over the whole run, term -> (ncorner,), J.

        The trapezoidal rule on the samples, and in each step the integrator
        redid in sub-steps (an element switched within it) the trapezoid on
        the sub-steps instead (:func:`propagate`'s ``substep_energy``).
        """
        s = self._summary()
        dt = 1.0 / self.sample_rate
        return {t: dt * (s["all"][k] - 0.5 * (s["first"][k] + s["last"][k])) + s["correction_all"][k]
                for k, t in enumerate(POWER_TERMS)}

    def mean_powers(self, moving_only: bool = True) -> pd.DataFrame:
        """Mean powers per corner and the energies over the run.

        Returns
        -------
        DataFrame
            Indexed by corner; the terms of :data:`POWER_TERMS` (W, means
            over the moving samples, or all with ``moving_only=False``), then
            ``energy_Wh`` (delivered to the load over the whole run),
            ``battery_energy_Wh`` (stored in the battery) and ``Wh_per_km``.

        Notes
        -----
        The terms of :meth:`power_series`, averaged without forming them: one
        compiled pass over the states (:func:`summary_pass`), shared with
        :meth:`ehsa.simulation.NonlinearSimulationResult.ride_metrics` and
        :meth:`energy_audit`.
        """
        s = self._summary()
        n = s["n_moving"] if moving_only else s["n"]
        if n == 0:
            raise ValueError("the vehicle never moves in this run: no moving-time mean exists")
        sums = s["moving"] if moving_only else s["all"]
        corr = s["correction_moving"] if moving_only else s["correction_all"]
        rate = self.sample_rate
        table = {t: (sums[k] + rate * corr[k]) / n for k, t in enumerate(POWER_TERMS)}
        E = self._energies()
        km = self.distance / 1000.0
        table["energy_Wh"] = E["harvested"] / 3600.0
        table["battery_energy_Wh"] = E["battery_stored"] / 3600.0
        table["Wh_per_km"] = table["energy_Wh"] / km if km > 0 else np.full(len(self.corners), np.nan)
        return pd.DataFrame(table, index=pd.Index(self.corners, name="corner"))

    # -- energy audit -----------------------------------------------------------------------
    def stored_energy(self, x: np.ndarray, u: np.ndarray) -> float:
        """Energy stored in the augmented state ``x`` with input ``u``, J (about static equilibrium).

        Kinetic energy of body, wheels, ideal drivetrains and motion
        rectifiers' flywheels; strain energy of springs, cables, tyres (with
        lift-off, the tyre's energy and the wheel's weight beyond it) and
        stops; magnetic energy of the windings.
        """
        m = self.model
        nq = len(m.dof_labels)
        q, qd = x[:nq], x[nq : 2 * nq]
        Mi = m.mass.copy()
        K = m.stiffness.copy()
        strut = _strut_rows_of(m)
        e = 0.0
        for j, (info, nli) in enumerate(zip(m.corner_info, m.nonlinear_info)):
            w = m.dof_labels.index(f"wheel_{info.corner}")
            K[w, w] -= info.tire_stiffness
            mi = nli["motion_rectifier"]
            if mi is not None:
                Mi -= (mi["input_mass"] - mi["input_ideal_mass"]) * np.outer(strut[j], strut[j])
                e += 0.5 * mi["flywheel_ideal_mass"] * x[nli["flywheel_index"]] ** 2
            elif info.has_drive_dof:
                k = m.dof_labels.index(f"drive_{info.corner}")
                Mi[k, k] -= info.reflected_mass - info.ideal_mass
            else:
                Mi -= (info.reflected_mass - info.ideal_mass) * np.outer(strut[j], strut[j])
            ld = nli["load"]
            if nli["current_index"] is not None:
                e += 0.5 * ld["inductance"] * x[nli["current_index"]] ** 2
            kt = nli["tire_stiffness"]
            delta = u[j] - q[w]
            if nli["channels"].get("tyre") is not None:
                ds = nli["static_tire_load"] / kt
                if delta < -ds:  # off the road: the weight rises with the wheel, the tyre is unloaded
                    e += -nli["static_tire_load"] * delta - 0.5 * kt * ds**2
                else:
                    e += 0.5 * kt * delta**2
            else:
                e += 0.5 * kt * delta**2
            if nli["channels"].get("stop") is not None:
                k = nli["limits"]["bump_stops"]["stiffness"]
                s = float(strut[j] @ q)
                e += 0.5 * k * (max(-s - nli["bump_clearance"], 0.0) ** 2 + max(s - nli["rebound_clearance"], 0.0) ** 2)
        e += 0.5 * qd @ Mi @ qd + 0.5 * q @ K @ q
        return float(e)

    def energy_audit(self) -> pd.Series:
        """Energy balance of the run, J.

        ``road_input`` (tyre force × road velocity, the tyre force with its
        lift-off) + ``acceleration_input`` must equal the energies of
        ``harvested``, ``copper_loss``, ``diode_loss``, ``mechanical_loss``,
        ``cable_loss``, ``viscous_loss``, ``clutch_loss`` and ``stop_loss``
        plus the change of ``stored`` energy; ``residual`` is what is left,
        ``relative_residual`` its ratio to the input. ``battery_stored`` (the
        part of ``harvested`` the battery keeps) is reported beside them.
        Integrals by the trapezoidal rule on the samples, as for a linear run
        (:meth:`ehsa.simulation.SimulationResult.energy_audit`; the road's
        work with the tyre force's Euler-Maclaurin end correction while the
        tyre is on the road), summed in the compiled pass (:func:`summary_pass`).
        """
        dt = 1.0 / self.sample_rate
        sm = self._summary()
        road_in = float(np.sum(sm["road_work"]))
        acc_in = float(dt * (sm["accel_power"] - 0.5 * (sm["accel_power_first"] + sm["accel_power_last"])))
        E = self._energies()
        out = {"road_input": road_in, "acceleration_input": acc_in}
        for t in _SPENT:
            out[t] = float(np.sum(E[t]))
        out["battery_stored"] = float(np.sum(E["battery_stored"]))
        out["stored"] = self.stored_energy(self.final_state, self.inputs[-1]) - self.stored_energy(
            self.initial_state, self.inputs[0])
        total_in = road_in + acc_in
        out["residual"] = total_in - sum(out[t] for t in _SPENT) - out["stored"]
        out["relative_residual"] = out["residual"] / total_in if total_in else np.nan
        return pd.Series(out, name="energy_J")

    # -- time in each state --------------------------------------------------------------------
    def _mode_column(self, label: str):
        labels = self.model.element_labels
        return self.modes[:, labels.index(label)] if label in labels else None

    def engagement_fraction(self, moving_only: bool = False) -> pd.Series:
        """Fraction of the samples at which each corner's motion rectifier is engaged (NaN without one)."""
        w = self.moving if moving_only else np.ones(self.time.size, dtype=bool)
        out = {}
        for c in self.corners:
            col = self._mode_column(f"motion_rectifier_{c}")
            out[c] = np.nan if col is None else float(np.mean(col[w] != 0)) if w.any() else np.nan
        return pd.Series(out, name="engagement_fraction").rename_axis("corner")

    def conduction_fraction(self, moving_only: bool = False) -> pd.Series:
        """Fraction of the samples at which each corner's rectifier conducts (NaN without one).

        For a generator without inductance: the samples at which the back-EMF
        exceeds the threshold.
        """
        w = self.moving if moving_only else np.ones(self.time.size, dtype=bool)
        out = {}
        for j, c in enumerate(self.corners):
            col = self._mode_column(f"rectifier_{c}")
            out[c] = np.nan if col is None else float(np.mean(col[w] != 0)) if w.any() else np.nan
        return pd.Series(out, name="conduction_fraction").rename_axis("corner")

    def limit_times(self) -> pd.DataFrame:
        """Time spent in tyre lift-off and on each stop, per corner, s (and as a fraction of the run).

        Columns ``lift_off_s``, ``bump_stop_s``, ``rebound_stop_s`` and the
        same as fractions (``*_fraction``); NaN where the limit is off.
        Times are counted in samples (one sample = one step).
        """
        dt = 1.0 / self.sample_rate
        N = self.time.size
        rows = {}
        for c in self.corners:
            tyre = self._mode_column(f"tyre_{c}")
            stop = self._mode_column(f"bump_stops_{c}")
            lift = np.nan if tyre is None else int(np.count_nonzero(tyre == 1))
            bump = np.nan if stop is None else int(np.count_nonzero(stop == -1))
            reb = np.nan if stop is None else int(np.count_nonzero(stop == 1))
            rows[c] = dict(lift_off_s=lift * dt, bump_stop_s=bump * dt, rebound_stop_s=reb * dt,
                           lift_off_fraction=lift / N, bump_stop_fraction=bump / N, rebound_stop_fraction=reb / N)
        return pd.DataFrame.from_dict(rows, orient="index").rename_axis("corner")


def _csr(mat: np.ndarray):
    """Row pointers, column indices and values of the nonzero entries of ``mat``."""
    nz = mat != 0.0
    ptr = np.concatenate([[0], np.cumsum(nz.sum(axis=1))]).astype(np.int64)
    return ptr, np.nonzero(nz)[1].astype(np.int64), np.ascontiguousarray(mat[nz], dtype=float)


def _strut_rows_of(model) -> np.ndarray:
    nq = len(model.dof_labels)
    return np.array([model.C[model.output_labels.index(f"strut_displacement_{c}"), :nq] for c in model.corners])
