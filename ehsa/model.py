"""Assembly of a vehicle and its devices into one continuous linear state-space model.

The model is exact for the linear physics of the paper: the generator current
of every corner is a state (so the inductance acts at every frequency, rather
than through the frequency-dependent equivalents of Eqs. 10–11), each
harvester's reflected mass enters the mass matrix (and the device mass it
carries on the body or the wheel, :attr:`~ehsa.harvesters.Harvester.added_sprung_mass`,
:attr:`~ehsa.harvesters.Harvester.added_unsprung_mass`), and a device with a
series compliance (the cable drive's cable, the hydraulic EHSA's oil) adds its
own drivetrain degree of freedom behind it.

State vector ``x = [q, dq/dt, i]``:

* ``q`` — mechanical coordinates: the body (``bounce``, ``pitch``, ``roll``
  for a :class:`~ehsa.vehicle.FullCar`, ``bounce`` for a
  :class:`~ehsa.vehicle.QuarterCar`), one wheel per corner (``wheel_FL`` …),
  then one drivetrain coordinate per corner whose device has a series
  compliance (``drive_FL`` …: the cable end at the drive pulley's rim, or the
  hydraulic EHSA's oil column in piston travel, m, same sign as strut
  extension);
* ``i`` — one generator current per harvester corner (A), absent for a
  :class:`~ehsa.harvesters.ViscousDamper` or a generator without inductance
  (its current is then algebraic and the circuit is an exact dashpot).

Inputs ``u``: the road height under each tyre, ``road_FL`` … (m), and, for a
full car, the longitudinal acceleration ``accel_x`` (m/s², forward positive),
whose d'Alembert moment :math:`-M_2 H a_x` pitches the body (nose down when
braking) if ``pitch_from_acceleration`` is on.

Equations (Lagrange, small angles): :math:`M\\ddot q + C\\dot q + K q =
B_r u - G_i i`, :math:`L\\, di/dt = G_e \\dot q - R\\, i`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .harvesters import Harvester, ViscousDamper
from .vehicle import GRAVITY, FullCar, QuarterCar

__all__ = ["Model", "CornerInfo", "assemble", "state_space", "mechanical_matrices", "normalize_devices"]


def normalize_devices(vehicle, devices) -> tuple:
    """One device per corner, in the vehicle's corner order.

    ``devices`` may be a single device (a harvester or a
    :class:`~ehsa.harvesters.ViscousDamper`, used at every corner), a mapping
    ``{corner: device}`` covering every corner, or a sequence with one device
    per corner. ``None`` means no device (the bare car, for modal checks).
    """
    if not isinstance(vehicle, (FullCar, QuarterCar)):
        raise ValueError(f"vehicle must be a FullCar or a QuarterCar, got {vehicle!r}")
    corners = vehicle.corners
    if devices is None:
        return (None,) * len(corners)
    if isinstance(devices, (Harvester, ViscousDamper)):
        return (devices,) * len(corners)
    if isinstance(devices, Mapping):
        missing = [c for c in corners if c not in devices]
        extra = [c for c in devices if c not in corners]
        if missing or extra:
            raise ValueError(
                f"devices mapping must have exactly the corners {corners}; "
                f"missing {missing}, unknown {extra}"
            )
        devs = tuple(devices[c] for c in corners)
    elif isinstance(devices, Sequence) and not isinstance(devices, str):
        if len(devices) != len(corners):
            raise ValueError(f"devices needs {len(corners)} devices (one per corner), got {len(devices)}")
        devs = tuple(devices)
    else:
        raise ValueError(f"devices must be a device, a mapping or a sequence, got {devices!r}")
    for c, d in zip(corners, devs):
        if not isinstance(d, (Harvester, ViscousDamper)):
            raise ValueError(f"device for corner {c} is not a harvester or a viscous damper: {d!r}")
    return devs


@dataclass(frozen=True)
class CornerInfo:
    """The constants of one corner that the post-processing reads (powers, energies, ride metrics).

    Built from the corner's device by :meth:`of`, the one place that maps a
    device's parameters onto them: a new device family that provides the
    attributes of :class:`~ehsa.harvesters.Harvester` needs nothing else.
    Every electrical and drivetrain constant is 0 where the corner has no
    generator or no drivetrain coordinate.

    Attributes
    ----------
    corner : str
    device : Harvester or ViscousDamper
    has_generator, has_drive_dof : bool
        A generator current; a drivetrain coordinate of its own behind a
        series element (cable drive, hydraulic EHSA).
    inductance, load_resistance, internal_resistance : float
        H, Ω, Ω.
    force_constant, emf_constant : float
        :math:`n k_i/\\eta` (N/A) and :math:`n k_e` (V·s/m) at the strut
        (or the cable end).
    reflected_mass, ideal_mass : float
        Drivetrain mass with and without the efficiencies, kg.
    series_stiffness, series_damping : float
        N/m and N·s/m of the element in series with the drivetrain (the
        cable drive's cable, the hydraulic EHSA's oil), where
        ``has_drive_dof``.
    viscous_damping : float
        N·s/m of a viscous damper.
    spring_stiffness, tire_stiffness : float
        The corner's suspension spring and tyre, N/m.
    """

    corner: str
    device: object
    has_generator: bool
    has_drive_dof: bool
    inductance: float
    load_resistance: float
    internal_resistance: float
    force_constant: float
    emf_constant: float
    reflected_mass: float
    ideal_mass: float
    series_stiffness: float
    series_damping: float
    viscous_damping: float
    spring_stiffness: float
    tire_stiffness: float

    @classmethod
    def of(cls, corner: str, device, *, spring_stiffness: float, tire_stiffness: float) -> "CornerInfo":
        """The constants of ``device`` at ``corner``."""
        gen = bool(getattr(device, "has_generator", False))
        drive = bool(getattr(device, "has_drive_dof", False))
        return cls(
            corner=corner,
            device=device,
            has_generator=gen,
            has_drive_dof=drive,
            inductance=device.inductance if gen else 0.0,
            load_resistance=device.load_resistance if gen else 0.0,
            internal_resistance=device.internal_resistance if gen else 0.0,
            force_constant=device.force_constant if gen else 0.0,
            emf_constant=device.emf_constant if gen else 0.0,
            reflected_mass=device.reflected_mass,
            ideal_mass=device.ideal_mass,
            series_stiffness=device.series_stiffness if drive else 0.0,
            series_damping=device.series_damping if drive else 0.0,
            viscous_damping=device.damping_coefficient if isinstance(device, ViscousDamper) else 0.0,
            spring_stiffness=float(spring_stiffness),
            tire_stiffness=float(tire_stiffness),
        )


def _label_index(labels, label: str) -> int:
    """Position of ``label`` in ``labels``; an unknown label raises ``ValueError`` listing some valid ones."""
    try:
        return labels.index(label)
    except ValueError:
        raise ValueError(f"unknown output {label!r}; valid outputs include {', '.join(labels[:12])}, ...") from None


def _seat_weights(labels, x: float, y: float) -> list:
    """The body accelerations that make the vertical acceleration at seat ``(x, y)``, as ``(label, weight)``.

    :math:`\\ddot z - x\\ddot\\theta + y\\ddot\\varphi` (small angles, as
    :meth:`ehsa.simulation.SimulationResult.body_acceleration_at`); a quarter
    car, without pitch and roll outputs, has only bounce.
    """
    if "pitch_acceleration" in labels:
        return [("bounce_acceleration", 1.0), ("pitch_acceleration", -x), ("roll_acceleration", y)]
    return [("bounce_acceleration", 1.0)]


def _sorted_eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``A`` (rad/s), sorted by imaginary part then real part."""
    ev = np.linalg.eigvals(A)
    return ev[np.lexsort((ev.real, ev.imag))]


@dataclass(frozen=True)
class Model:
    """A vehicle with its harvesters as a continuous LTI system.

    Attributes
    ----------
    A, B, C, D : ndarray
        ``dx/dt = A x + B u``, ``y = C x + D u``.
    state_labels, input_labels, output_labels : tuple of str
    dof_labels : tuple of str
        The mechanical coordinates ``q``.
    mass, damping, stiffness : ndarray
        :math:`M, C, K` of the mechanical subsystem (reflected masses
        included in :math:`M`).
    corners : tuple of str
    devices : tuple
        The device at each corner.
    corner_info : tuple of CornerInfo
        The constants of each corner's device, in corner order.
    """

    vehicle: object
    devices: tuple
    pitch_from_acceleration: bool
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_labels: tuple
    input_labels: tuple
    output_labels: tuple
    dof_labels: tuple
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    corner_info: tuple = field(repr=False)

    @property
    def corners(self) -> tuple:
        return tuple(self.vehicle.corners)

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def static_tire_load(self) -> np.ndarray:
        """Static load on each tyre, N, in corner order: the vehicle's and the device masses' weight.

        :attr:`ehsa.vehicle.FullCar.static_tire_load` plus, per corner, the
        weight of the masses its device adds to the wheel and to the body at
        the strut's top (:attr:`~ehsa.harvesters.Harvester.added_unsprung_mass`,
        :attr:`~ehsa.harvesters.Harvester.added_sprung_mass`: the linear
        machine's mover and stator). A point mass at a strut's top is carried
        by that corner alone in the vehicle's statically determinate split
        (it sits on the axle and on the track). The road-holding metric is
        the dynamic tyre load over this load.
        """
        return _static_tire_load(self.vehicle, self.devices)

    def output_index(self, label: str) -> int:
        """Column of an output label; unknown labels raise ``ValueError`` listing some valid ones."""
        return _label_index(self.output_labels, label)

    def equilibrium(self, u) -> np.ndarray:
        """Static equilibrium state for a constant input ``u`` (``-A^{-1} B u``)."""
        return -np.linalg.solve(self.A, self.B @ np.asarray(u, dtype=float))

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of ``A`` (rad/s), sorted by imaginary part then real part."""
        return _sorted_eigenvalues(self.A)

    def to_state_space(self) -> "scipy.signal.StateSpace":
        """The model as :class:`scipy.signal.StateSpace` with label attributes attached."""
        import scipy.signal  # imported here: scipy.signal costs ~0.5 s to import

        ss = scipy.signal.StateSpace(self.A, self.B, self.C, self.D)
        ss.state_labels = self.state_labels
        ss.input_labels = self.input_labels
        ss.output_labels = self.output_labels
        return ss


def _static_tire_load(vehicle, devices) -> np.ndarray:
    """Static load on each tyre, N: the vehicle's plus the weight of the device masses at its corner.

    ``devices`` in corner order (None for no device), as :attr:`Model.devices`;
    see :attr:`Model.static_tire_load`.
    """
    added = np.array([getattr(d, "added_sprung_mass", 0.0) + getattr(d, "added_unsprung_mass", 0.0)
                      if d is not None else 0.0 for d in devices])
    return np.asarray(vehicle.static_tire_load, dtype=float) + GRAVITY * added


def mechanical_matrices(vehicle, devices):
    """Mass, damping and stiffness matrices and the layout of the mechanical subsystem.

    The car's own matrices (:meth:`ehsa.vehicle.FullCar.bare_matrices`) with
    each device added along its strut: a viscous damper's damping, a direct
    drive's reflected mass, or the drivetrain coordinate of a device with a
    series element (the cable drive's cable, the hydraulic EHSA's oil)
    behind that element's stiffness and damping; and the device masses carried
    by the wheel and by the body at the strut's top.

    Returns
    -------
    M, C, K : ndarray
        (nq, nq) matrices.
    layout : dict
        ``dof_labels``, ``strut_rows`` (ncorner, nq) strut-deflection rows,
        ``wheel_index``, ``drive_index`` (per corner, None if no drive DOF),
        ``body_labels``, ``tire_stiffness``, ``devices``.
    """
    devs = normalize_devices(vehicle, devices)
    bare = vehicle.bare_matrices()
    corners = vehicle.corners
    nb, nc = bare.n_body, len(corners)
    drive_corners = [j for j, d in enumerate(devs) if d is not None and d.has_drive_dof]
    n0 = nb + nc
    nq = n0 + len(drive_corners)
    dof_labels = list(bare.dof_labels) + [f"drive_{corners[j]}" for j in drive_corners]
    M = np.zeros((nq, nq))
    Cm = np.zeros((nq, nq))
    K = np.zeros((nq, nq))
    M[:n0, :n0] = bare.mass
    K[:n0, :n0] = bare.stiffness
    strut = np.zeros((nc, nq))
    strut[:, :n0] = bare.strut_rows
    wheel_index, drive_index = [nb + j for j in range(nc)], []
    for j, d in enumerate(devs):
        s = strut[j]
        if d is None:
            drive_index.append(None)
            continue
        # device mass riding on the wheel, and on the body at the strut's top (a point mass there)
        M[wheel_index[j], wheel_index[j]] += getattr(d, "added_unsprung_mass", 0.0)
        M[:nb, :nb] += getattr(d, "added_sprung_mass", 0.0) * np.outer(s[:nb], s[:nb])
        if isinstance(d, ViscousDamper):
            Cm += d.damping_coefficient * np.outer(s, s)
            drive_index.append(None)
        elif d.has_drive_dof:
            k = n0 + drive_corners.index(j)
            drive_index.append(k)
            e = np.zeros(nq)
            e[k] = 1.0
            rel = s - e
            M[k, k] += d.reflected_mass
            K += d.series_stiffness * np.outer(rel, rel)
            Cm += d.series_damping * np.outer(rel, rel)
        else:
            drive_index.append(None)
            M += d.reflected_mass * np.outer(s, s)
    layout = dict(
        dof_labels=dof_labels,
        body_labels=list(bare.dof_labels[:nb]),
        strut_rows=strut,
        wheel_index=wheel_index,
        drive_index=drive_index,
        tire_stiffness=bare.tire_stiffness,
        devices=devs,
    )
    return M, Cm, K, layout


def assemble(vehicle, devices, *, pitch_from_acceleration: bool = True) -> Model:
    """Build the state-space model of ``vehicle`` with ``devices``.

    Parameters
    ----------
    vehicle : FullCar or QuarterCar
    devices : device, mapping or sequence
        Harvesters or viscous dampers, see :func:`normalize_devices`.
    pitch_from_acceleration : bool
        Full car only: include the pitch moment :math:`-M_2 H a_x` of the
        longitudinal acceleration input ``accel_x``. When off, the input
        column is kept (so inputs have the same shape) but has no effect.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        If the assembled model is not asymptotically stable (any eigenvalue
        with real part >= -1e-9 rad/s): every passive suspension is, so this
        flags a modelling error rather than a physical regime.
    """
    M, Cm, K, lay = mechanical_matrices(vehicle, devices)
    devs = lay["devices"]
    if any(d is None for d in devs):
        raise ValueError("every corner needs a device (harvester or ViscousDamper) to build a model")
    for c, d in zip(vehicle.corners, devs):
        if not getattr(d, "is_linear", True):
            raise ValueError(
                f"the device at corner {c} is nonlinear (a rectifier or controlled load, or a motion "
                "rectifier): a linear model cannot represent it; ehsa.nonlinear.assemble_nonlinear does "
                "(and ehsa.simulate dispatches to it)"
            )
    corners = vehicle.corners
    nc = len(corners)
    nq = M.shape[0]
    strut = lay["strut_rows"]
    is_full = isinstance(vehicle, FullCar)

    # generator currents: states when L > 0, else algebraic (exact dashpot + current output)
    gen_corners = [j for j, d in enumerate(devs) if getattr(d, "has_generator", False)]
    cur_states = [j for j in gen_corners if devs[j].inductance > 0]
    ni = len(cur_states)
    Gi = np.zeros((nq, ni))  # generalized force per ampere (enters with a minus sign)
    Ge = np.zeros((ni, nq))  # back-EMF per generalized velocity
    Lv = np.zeros(ni)
    Rv = np.zeros(ni)
    drive_rows = {}
    for j in gen_corners:
        d = devs[j]
        if lay["drive_index"][j] is not None:
            row = np.zeros(nq)
            row[lay["drive_index"][j]] = 1.0
        else:
            row = strut[j]
        drive_rows[j] = row
        if j in cur_states:
            g = cur_states.index(j)
            Gi[:, g] = d.force_constant * row
            Ge[g, :] = d.emf_constant * row
            Lv[g] = d.inductance
            Rv[g] = d.total_resistance
        else:  # L = 0: i = emf * v / R, force kf * i -> dashpot kf*emf/R
            Cm = Cm + d.force_constant * d.emf_constant / d.total_resistance * np.outer(row, row)

    # inputs
    input_labels = [f"road_{c}" for c in corners] + (["accel_x"] if is_full else [])
    m_in = len(input_labels)
    Bq = np.zeros((nq, m_in))
    for j in range(nc):
        Bq[lay["wheel_index"][j], j] = lay["tire_stiffness"][j]
    if is_full and pitch_from_acceleration:
        Bq[1, nc] = -vehicle.sprung_mass * vehicle.cog_height

    n = 2 * nq + ni
    Minv = np.linalg.inv(M)
    A = np.zeros((n, n))
    A[:nq, nq : 2 * nq] = np.eye(nq)
    A[nq : 2 * nq, :nq] = -Minv @ K
    A[nq : 2 * nq, nq : 2 * nq] = -Minv @ Cm
    A[nq : 2 * nq, 2 * nq :] = -Minv @ Gi
    if ni:
        A[2 * nq :, nq : 2 * nq] = Ge / Lv[:, None]
        A[2 * nq :, 2 * nq :] = -np.diag(Rv / Lv)
    B = np.zeros((n, m_in))
    B[nq : 2 * nq] = Minv @ Bq

    dof_labels = lay["dof_labels"]
    state_labels = (
        list(dof_labels) + [f"d_{s}" for s in dof_labels] + [f"current_{corners[j]}" for j in cur_states]
    )

    # ---- outputs --------------------------------------------------------------------
    rows_c, rows_d, labels = [], [], []

    def add(label, c_row, d_row=None):
        labels.append(label)
        rows_c.append(np.asarray(c_row, dtype=float))
        rows_d.append(np.zeros(m_in) if d_row is None else np.asarray(d_row, dtype=float))

    def pos(row):
        return np.concatenate([row, np.zeros(nq + ni)])

    def vel(row):
        return np.concatenate([np.zeros(nq), row, np.zeros(ni)])

    def acc(row):  # row . qdd = row . (A[nq:2nq] x + B[nq:2nq] u)
        return row @ A[nq : 2 * nq], row @ B[nq : 2 * nq]

    for b, name in enumerate(lay["body_labels"]):
        e = np.zeros(nq)
        e[b] = 1.0
        add(name, pos(e))
        add(f"{name}_velocity", vel(e))
        add(f"{name}_acceleration", *acc(e))

    info = []
    for j, c in enumerate(corners):
        d = devs[j]
        s = strut[j]
        add(f"strut_displacement_{c}", pos(s))
        add(f"strut_velocity_{c}", vel(s))
        add(f"strut_acceleration_{c}", *acc(s))
        ew = np.zeros(nq)
        ew[lay["wheel_index"][j]] = 1.0
        add(f"wheel_displacement_{c}", pos(ew))
        add(f"wheel_velocity_{c}", vel(ew))
        drow = np.zeros(m_in)
        drow[j] = 1.0
        add(f"tire_deflection_{c}", -pos(ew), drow)  # r - z_u (compression positive)
        kt = lay["tire_stiffness"][j]
        add(f"tire_force_{c}", -kt * pos(ew), kt * drow)  # dynamic tyre load, N
        # drivetrain coordinate (the strut itself for direct drives)
        dr = drive_rows.get(j, s)
        add(f"drive_velocity_{c}", vel(dr))
        add(f"drive_acceleration_{c}", *acc(dr))
        # generator current
        if j in cur_states:
            ei = np.zeros(n)
            ei[2 * nq + cur_states.index(j)] = 1.0
            add(f"current_{c}", ei)
        elif j in gen_corners:
            add(f"current_{c}", d.emf_constant / d.total_resistance * vel(dr))
        else:
            add(f"current_{c}", np.zeros(n))
        # force the device exerts against strut extension, N
        if isinstance(d, ViscousDamper):
            add(f"device_force_{c}", d.damping_coefficient * vel(s))
        elif d.has_drive_dof:
            rel = s - dr
            add(f"device_force_{c}", d.series_stiffness * pos(rel) + d.series_damping * vel(rel))
        else:
            ca, da = acc(s)
            cur_row = rows_c[labels.index(f"current_{c}")]
            add(f"device_force_{c}", d.reflected_mass * ca + d.force_constant * cur_row, d.reflected_mass * da)
        info.append(CornerInfo.of(c, d, spring_stiffness=float(np.asarray(vehicle.spring_stiffness).ravel()[j]),
                                  tire_stiffness=kt))

    C = np.vstack(rows_c)
    D = np.vstack(rows_d)
    ev = np.linalg.eigvals(A)
    worst = ev[np.argmax(ev.real)]
    if worst.real >= -1e-9:
        raise ValueError(
            f"assembled model is not asymptotically stable: eigenvalue {worst:.6g} rad/s "
            "(check masses, stiffnesses and the harvester parameters)"
        )
    return Model(
        vehicle=vehicle,
        devices=devs,
        pitch_from_acceleration=bool(pitch_from_acceleration and is_full),
        A=A,
        B=B,
        C=C,
        D=D,
        state_labels=tuple(state_labels),
        input_labels=tuple(input_labels),
        output_labels=tuple(labels),
        dof_labels=tuple(dof_labels),
        mass=M,
        damping=Cm,
        stiffness=K,
        corner_info=tuple(info),
    )


def state_space(vehicle, devices, *, pitch_from_acceleration: bool = True) -> "scipy.signal.StateSpace":
    """The assembled model as a :class:`scipy.signal.StateSpace`.

    The returned object carries ``state_labels``, ``input_labels`` and
    ``output_labels`` attributes (tuples of str), so anyone can check our
    simulator against :func:`scipy.signal.lsim` on the same system.

    Examples
    --------
    >>> from ehsa.vehicle import TWIZY_45
    >>> from ehsa.harvesters import PAPER_DESIGNS
    >>> ss = state_space(TWIZY_45, PAPER_DESIGNS["rack_pinion"])
    >>> ss.A.shape, ss.input_labels[:2]
    ((18, 18), ('road_FL', 'road_FR'))
    """
    return assemble(vehicle, devices, pitch_from_acceleration=pitch_from_acceleration).to_state_space()
