"""Ride comfort and road holding metrics on time series.

Pure functions on arrays (SI units: accelerations in m/s², forces in N,
sampling rates in Hz):

* :func:`wk_weighting` -- the ISO 2631-1:1997 frequency weighting W_k
  (vertical whole-body vibration, seated/standing/recumbent), from the
  standard's analog filter definition;
* :func:`weighted_acceleration`, :func:`weighted_rms`,
  :func:`vibration_dose_value` -- frequency-weighted acceleration a_w(t), its
  r.m.s. value a_w (ISO 2631-1 Eq. 1) and the fourth-power vibration dose
  value (ISO 2631-1 Eq. 5);
* :func:`rms`, :func:`peak`, :func:`crest_factor`;
* :func:`dynamic_tire_load_ratio` -- RMS of the dynamic tyre force over the
  static wheel load (road holding);
* :func:`ride_metrics` -- all of the above for one run (a :class:`RideRecord`),
  the metrics :meth:`ehsa.simulation.SimulationResult.ride_metrics` reports.

The paper asks that an EHSA keep "the comfort and stability of the vehicle"
but gives no metric; these are the standard ones and are additions to the
paper's methodology.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.fft

from ._validation import require_array, require_choice, require_positive

__all__ = [
    "WK_PARAMETERS",
    "wk_weighting",
    "wk_state_space",
    "DiscreteWeighting",
    "discrete_weighting",
    "weighted_acceleration_hermite",
    "weighted_acceleration",
    "weighted_rms",
    "vibration_dose_value",
    "rms",
    "peak",
    "crest_factor",
    "dynamic_tire_load_ratio",
    "AccelerationSums",
    "RideRecord",
    "ride_metrics",
]

#: Parameters of W_k (Annex A of ISO 2631-1, 1997 edition; the same values are in the
#: weighting-parameter table of ISO 8041). Frequencies in Hz.
WK_PARAMETERS: dict[str, float] = {
    "f1": 0.4,  # band-limiting high-pass corner
    "f2": 100.0,  # band-limiting low-pass corner
    "Q1": 1.0 / math.sqrt(2.0),  # Butterworth quality factor of both band limits
    "f3": 12.5,  # a-v transition, numerator corner
    "f4": 12.5,  # a-v transition, denominator corner
    "Q4": 0.63,
    "f5": 2.37,  # upward step, numerator corner
    "Q5": 0.91,
    "f6": 3.35,  # upward step, denominator corner
    "Q6": 0.91,
    "K": 1.0,  # gain
}

_WEIGHTINGS = ("k",)


def _as_frequency(frequency: Any) -> np.ndarray:
    try:
        f = np.asarray(frequency, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"frequency must be real numbers in Hz, got {frequency!r}") from None
    if not np.all(np.isfinite(f)):
        raise ValueError("frequency must be finite")
    if np.any(f < 0.0):
        bad = f[f < 0.0].flat[0]
        raise ValueError(f"frequency must be non-negative (Hz), got {bad!r}")
    return f


def wk_weighting(frequency: Any) -> np.ndarray:
    """Complex ISO 2631-1 frequency weighting W_k at the given frequencies.

    Parameters
    ----------
    frequency : array_like
        Frequencies in Hz, >= 0.

    Returns
    -------
    numpy.ndarray
        Complex response ``H(j 2 pi f)``, same shape as ``frequency``;
        ``abs()`` of it is the weighting factor tabulated in the standard.

    Notes
    -----
    ISO 2631-1:1997 Annex A defines W_k as the product of four analog
    transfer functions (``s = j 2 pi f``, ``w_i = 2 pi f_i``):

    * high pass ``H_h = s^2 / (s^2 + s w1/Q1 + w1^2)``,
    * low pass ``H_l = w2^2 / (s^2 + s w2/Q1 + w2^2)``,
    * acceleration-velocity transition
      ``H_t = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)``,
    * upward step ``H_s = (s^2 + s w5/Q5 + w5^2) / (s^2 + s w6/Q6 + w6^2)``
      (it rises from ``(f5/f6)^2`` ~ 0.5 below ~2 Hz to 1 above ~4 Hz),

    times the gain ``K = 1``, with the parameters of :data:`WK_PARAMETERS`.
    At the one-third-octave nominal frequencies this reproduces the values of
    the standard's Table 3 to 0.3 % (the table has three significant digits).

    Examples
    --------
    >>> round(float(abs(wk_weighting(8.0))), 3)
    1.036
    """
    f = _as_frequency(frequency)
    p = WK_PARAMETERS
    s = 2j * np.pi * f
    w1, w2, w3, w4, w5, w6 = (2.0 * np.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6"))
    q1, q4, q5, q6 = p["Q1"], p["Q4"], p["Q5"], p["Q6"]
    h_high = s**2 / (s**2 + s * w1 / q1 + w1**2)
    h_low = w2**2 / (s**2 + s * w2 / q1 + w2**2)
    h_transition = (1.0 + s / w3) / (1.0 + s / (q4 * w4) + s**2 / w4**2)
    h_step = (s**2 + s * w5 / q5 + w5**2) / (s**2 + s * w6 / q6 + w6**2)
    return p["K"] * h_high * h_low * h_transition * h_step


def _second_order_section(b2: float, b1: float, b0: float, w: float, q: float):
    """``(b2 s^2 + b1 s + b0) / (s^2 + s w/q + w^2)`` as a scaled 2-state system ``(A, B, C, D)``.

    States ``x1' = w x2``, ``x2' = -w x1 - (w/q) x2 + u``: both of the order
    of ``u / w`` whatever ``w`` (no companion-form coefficients of ``w^2``).
    """
    A = np.array([[0.0, w], [-w, -w / q]])
    B = np.array([0.0, 1.0])
    C = np.array([(b0 - b2 * w * w) / w, b1 - b2 * w / q])
    return A, B, C, float(b2)


def wk_state_space(weighting: str = "k") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ISO 2631-1 weighting as an analog state-space system ``x' = A x + b a``, ``a_w = c x``.

    Parameters
    ----------
    weighting : {"k"}

    Returns
    -------
    A : ndarray (8, 8)
    b, c : ndarray (8,)
        No feedthrough: W_k is strictly proper (its low pass and its a-v
        transition fall off at high frequency).

    Notes
    -----
    ISO 2631-1:1997 Annex A defines W_k as the product of four second-order
    analog transfer functions (:func:`wk_weighting`): the band-limiting high
    pass ``H_h`` and low pass ``H_l``, the acceleration-velocity transition
    ``H_t`` and the upward step ``H_s``, times the gain ``K``. They are
    realised here one by one (each in scaled form) and connected in series,
    a -> H_h -> H_l -> H_t -> H_s, which keeps the realisation well
    conditioned: a single eighth-order polynomial would span the 0.4-100 Hz
    range of its corners in its coefficients. The frequency response
    ``c (j 2 pi f I - A)^-1 b`` equals :func:`wk_weighting` to rounding.
    """
    require_choice("weighting", weighting, _WEIGHTINGS)
    p = WK_PARAMETERS
    w1, w2, w3, w4, w5, w6 = (2.0 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6"))
    sections = [
        _second_order_section(1.0, 0.0, 0.0, w1, p["Q1"]),  # high pass s^2 / (s^2 + s w1/Q1 + w1^2)
        _second_order_section(0.0, 0.0, w2 * w2, w2, p["Q1"]),  # low pass w2^2 / (...)
        _second_order_section(0.0, w4 * w4 / w3, w4 * w4, w4, p["Q4"]),  # (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
        _second_order_section(1.0, w5 / p["Q5"], w5 * w5, w6, p["Q6"]),  # upward step
    ]
    # series connection: the output y_i = C_i x_i + D_i u_i of each section drives the next
    n = 2 * len(sections)
    A = np.zeros((n, n))
    b = np.zeros(n)
    c_prev = np.zeros(n)  # output row of the chain so far, over the states
    d_prev = 1.0  # its feedthrough from a
    for i, (Ai, Bi, Ci, Di) in enumerate(sections):
        sl = slice(2 * i, 2 * i + 2)
        A[sl, sl] = Ai
        A[sl, :] += np.outer(Bi, c_prev)
        b[sl] = Bi * d_prev
        c_new = Di * c_prev
        c_new[sl] += Ci
        c_prev, d_prev = c_new, Di * d_prev
    if d_prev != 0.0:  # pragma: no cover - the low pass makes the chain strictly proper
        raise AssertionError("W_k has no feedthrough")
    return A, b, p["K"] * c_prev


@dataclass(frozen=True, eq=False)
class DiscreteWeighting:
    """An ISO 2631-1 weighting discretized exactly for a cubic Hermite input, in modal form.

    On every sampling interval ``[t_k, t_k + dt]`` the input is taken to be
    the cubic that interpolates the acceleration and its rate at both ends
    (Hermite), and the analog filter of :func:`wk_state_space` is integrated
    exactly over it: with the modal state ``xi``,

    ``xi_{k+1} = Λ xi_k + forcing @ [a_k, dt ȧ_k⁺, a_{k+1}, dt ȧ_{k+1}⁻]``,
    ``a_w(t_k) = output @ xi_k``

    (``Λ`` real block-diagonal: ``lam_real`` and the pairs ``sigma ± i omega``,
    as :class:`ehsa.lti.ModalForm`; one-sided rates where the acceleration's
    rate jumps at the samples). A record starts at rest: ``xi_0 = rest a_0``,
    the state that a constant ``a_0`` held for ever leaves (``a_w = 0`` there,
    since W_k(0) = 0). Built by :func:`discrete_weighting`.

    Attributes
    ----------
    fs : float
        Sampling rate, Hz.
    lam_real, sigma, omega : ndarray
    forcing : ndarray (nw, 4)
    output, rest : ndarray (nw,)
    """

    fs: float
    lam_real: np.ndarray
    sigma: np.ndarray
    omega: np.ndarray
    forcing: np.ndarray
    output: np.ndarray
    rest: np.ndarray


#: Monomial coefficients (rows: 1, τ, τ², τ³) of the cubic Hermite basis on [0, 1]
#: (columns: a_0, dt ȧ_0, a_1, dt ȧ_1).
_HERMITE = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-3.0, -2.0, 3.0, -1.0], [2.0, 1.0, -2.0, 1.0]])


@functools.lru_cache(maxsize=16)
def discrete_weighting(fs: float, weighting: str = "k") -> DiscreteWeighting:
    """:func:`wk_state_space` discretized exactly for a cubic Hermite input (:class:`DiscreteWeighting`).

    Parameters
    ----------
    fs : float
        Sampling rate, Hz (> 0).
    weighting : {"k"}

    Notes
    -----
    With ``τ = (t - t_k)/dt`` the input on an interval is ``p(τ) = sum_i c_i τ^i``
    (``c = H [a_k, dt ȧ_k, a_{k+1}, dt ȧ_{k+1}]``, ``H`` the Hermite basis),
    and the state after it is ``Φ x_k + sum_i c_i i! G_i`` with
    ``G_i = ∫_0^1 e^{A dt (1-τ)} b dt τ^i / i! dτ``. Van Loan's block
    exponential gives ``Φ`` and every ``G_i`` at once: the exponential of
    ``[[A dt, b dt, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1], 0]``
    has ``Φ`` in its top-left block and ``G_0 … G_3`` in the columns after it
    (the first-order hold of :func:`ehsa.lti.discretize_foh` is the same
    construction with a chain of one).
    """
    from .lti import _expm_one_blas_thread, _modal_form

    fs = require_positive("fs", fs)
    A, b, c = wk_state_space(weighting)
    nw = A.shape[0]
    dt = 1.0 / fs
    M = np.zeros((nw + 4, nw + 4))
    M[:nw, :nw] = A * dt
    M[:nw, nw] = b * dt
    for i in range(3):
        M[nw + i, nw + i + 1] = 1.0
    E = _expm_one_blas_thread(M)
    Phi = E[:nw, :nw]
    G = E[:nw, nw:] * np.array([1.0, 1.0, 2.0, 6.0])  # i! G_i
    mf = _modal_form(Phi)
    if not mf.cond < 1e6:  # pragma: no cover - W_k's poles are distinct
        raise np.linalg.LinAlgError(f"modal form of the weighting is ill-conditioned (cond {mf.cond:.3g})")
    rest = -np.linalg.solve(A, b)  # x at rest under a constant unit input
    arrays = dict(lam_real=mf.lam_real, sigma=mf.sigma, omega=mf.omega, forcing=mf.T_inv @ (G @ _HERMITE),
                  output=c @ mf.T, rest=mf.T_inv @ rest)
    for a in arrays.values():
        a.setflags(write=False)
    return DiscreteWeighting(fs=fs, **{k: np.ascontiguousarray(v) for k, v in arrays.items()})


def weighted_acceleration_hermite(acceleration: Any, rate: Any, fs: float, weighting: str = "k") -> np.ndarray:
    """Frequency-weighted acceleration a_w(t) by the causal filter of :func:`discrete_weighting`.

    Parameters
    ----------
    acceleration, rate : array_like
        The acceleration (m/s²) and its rate of change (m/s³) at the same
        uniform samples, 1-D, at least 2 samples.
    fs : float
        Sampling rate, Hz.
    weighting : {"k"}

    Returns
    -------
    numpy.ndarray
        a_w at the samples, the record taken to start at rest.

    Notes
    -----
    The streaming definition of the simulation's ride metrics
    (:meth:`ehsa.simulation.SimulationResult.ride_metrics`), which compute
    the same recursion in their compiled pass with the rate an output of the
    model. It is the analog W_k applied to the cubic Hermite interpolant of
    the samples: for a smooth record its response at frequency f differs
    from W_k(f) by the interpolation's error, of order ``(2 pi f / fs)^4 /
    720`` (2e-6 at 16 Hz and 500 Hz), where a first-order hold on the
    samples alone attenuates by ``sinc²(f / fs)`` (-0.3 % at 16 Hz) and the
    bilinear transform warps frequencies towards Nyquist. It differs from
    :func:`weighted_acceleration` (the FFT definition, which takes the
    record as one period of a periodic signal) by the start of the record:
    a causal filter starts at rest, the FFT joins the end to the start.
    """
    from ._kernels_metrics import weighted_series

    a = _as_series("acceleration", acceleration, min_size=2)
    r = _as_series("rate", rate, min_size=2)
    if r.size != a.size:
        raise ValueError(f"rate has {r.size} samples, acceleration {a.size}")
    fs = require_positive("fs", fs)
    dw = discrete_weighting(fs, weighting)
    out = np.empty(a.size)
    weighted_series(np.ascontiguousarray(a), np.ascontiguousarray(r / fs), dw.lam_real, dw.sigma, dw.omega,
                    dw.forcing, dw.output, dw.rest, out)
    return out


def _as_series(name: str, x: Any, min_size: int = 1) -> np.ndarray:
    return require_array(name, x, 1, min_size)


def _weighting_response(weighting: str, f: np.ndarray) -> np.ndarray:
    require_choice("weighting", weighting, _WEIGHTINGS)
    return wk_weighting(f)


def weighted_acceleration(acceleration: Any, fs: float, weighting: str = "k") -> np.ndarray:
    """Frequency-weighted acceleration a_w(t) (ISO 2631-1 Sec. 6.4).

    Parameters
    ----------
    acceleration : array_like
        Uniformly sampled acceleration in m/s², 1-D, at least 2 samples.
    fs : float
        Sampling rate in Hz, > 0.
    weighting : {"k"}
        ISO 2631-1 weighting (W_k: vertical, z axis).

    Returns
    -------
    numpy.ndarray
        Weighted acceleration, same length.

    Notes
    -----
    The weighting is applied in the frequency domain: the record's real FFT
    is multiplied by the exact analog response ``W_k(f)`` at each bin and
    transformed back. This keeps the analog magnitude and phase at every
    frequency up to Nyquist (a bilinear IIR filter warps frequencies near
    Nyquist), and makes the result satisfy Parseval exactly. The record is
    treated as one period of a periodic signal: there is no start-up
    transient, but a jump between the last and first samples leaks a little
    energy. For records much longer than the 0.4 Hz high-pass time scale
    (a few seconds) the difference from a causal filter is negligible. The
    mean (a static 1 g offset, say) is removed exactly because W_k(0) = 0.
    Content above Nyquist cannot be weighted: sample at >= 160 Hz to cover
    the standard's 0.5-80 Hz band. For even lengths the Nyquist bin is
    multiplied by the real part of W_k there.
    """
    a = _as_series("acceleration", acceleration, min_size=2)
    fs = require_positive("fs", fs)
    spectrum = scipy.fft.rfft(a) * _weighting_at_bins(weighting, a.size, fs)
    return scipy.fft.irfft(spectrum, n=a.size)


@functools.lru_cache(maxsize=8)
def _weighting_at_bins(weighting: str, n: int, fs: float) -> np.ndarray:
    """The weighting at the real-FFT bins of an ``n``-sample record (read-only, cached).

    Cached because the records of a sweep share a few lengths, and W_k at
    ~10^6 bins costs as much as an FFT.
    """
    w = _weighting_response(weighting, scipy.fft.rfftfreq(n, d=1.0 / fs))
    w.setflags(write=False)
    return w


@functools.lru_cache(maxsize=8)
def _energy_weights(weighting: str, n: int, fs: float) -> np.ndarray:
    """``g`` with ``sum_t a_w(t)^2 = sum_k g_k |A_k|^2 / n`` for the half spectrum ``A = rfft(a)`` (read-only).

    :func:`weighted_acceleration` is ``irfft(A W, n)``. By Parseval its energy
    counts each bin strictly between DC and Nyquist twice (with its mirror
    image) and the DC bin and, for an even ``n``, the Nyquist bin once, of
    which ``irfft`` keeps the real part only: ``A_k`` is real there for a
    real record, so those bins give ``Re(W_k)^2 A_k^2``.
    """
    w = _weighting_at_bins(weighting, n, fs)
    g = 2.0 * (w.real**2 + w.imag**2)
    g[0] = w[0].real ** 2
    if n % 2 == 0:
        g[-1] = w[-1].real ** 2
    g.setflags(write=False)
    return g


def weighted_rms(acceleration: Any, fs: float, weighting: str = "k") -> float:
    """Frequency-weighted r.m.s. acceleration a_w in m/s² (ISO 2631-1 Eq. 1).

    ``a_w = sqrt(mean(a_w(t)^2))`` over the whole record, with the weighting
    applied as in :func:`weighted_acceleration`; evaluated from the weighted
    spectrum by Parseval's theorem (one FFT instead of a forward and an
    inverse one; equal to ``rms(weighted_acceleration(...))`` to rounding).

    Examples
    --------
    A 4 Hz sine of amplitude 1 m/s² (integer number of periods):

    >>> t = np.arange(0, 10, 1 / 256)
    >>> round(weighted_rms(np.sin(2 * np.pi * 4 * t), 256), 4)
    0.6839
    """
    a = _as_series("acceleration", acceleration, min_size=2)
    fs = require_positive("fs", fs)
    g = _energy_weights(weighting, a.size, fs)
    spec = scipy.fft.rfft(a)
    return math.sqrt(max(float(g @ (spec.real**2 + spec.imag**2)), 0.0)) / a.size


def vibration_dose_value(acceleration: Any, fs: float, weighting: str | None = "k") -> float:
    """Fourth-power vibration dose value VDV in m/s^1.75 (ISO 2631-1 Eq. 5).

    ``VDV = (integral of a_w(t)^4 dt)^(1/4)``, the integral taken as the sum
    of samples over ``fs``.

    Parameters
    ----------
    acceleration : array_like
        Acceleration in m/s².
    fs : float
        Sampling rate in Hz, > 0.
    weighting : {"k", None}
        Weighting applied first; ``None`` if ``acceleration`` is already
        weighted.
    """
    fs = require_positive("fs", fs)
    if weighting is None:
        aw = _as_series("acceleration", acceleration)
    else:
        aw = weighted_acceleration(acceleration, fs, weighting)
    return float(np.sum(aw**4) / fs) ** 0.25


def rms(x: Any) -> float:
    """Root mean square ``sqrt(mean(x^2))`` of a 1-D series (mean not removed)."""
    a = _as_series("x", x)
    return float(np.sqrt(np.mean(a * a)))


def peak(x: Any) -> float:
    """Largest absolute value of a 1-D series."""
    return float(np.max(np.abs(_as_series("x", x))))


def crest_factor(x: Any) -> float:
    """Peak over r.m.s. (ISO 2631-1 Sec. 6.2 uses it on a_w(t); the basic
    r.m.s. method is considered sufficient for crest factors up to 9)."""
    r = rms(x)
    if r == 0.0:
        raise ValueError("crest factor is undefined for an all-zero x (rms = 0)")
    return peak(x) / r


def dynamic_tire_load_ratio(tire_force_dynamic: Any, static_load: float) -> float:
    """Road-holding index RMS(F_dyn) / F_static.

    Parameters
    ----------
    tire_force_dynamic : array_like
        Dynamic part of the vertical tyre force in N (deviation from the
        static load; positive when the tyre is compressed more). Passing the
        total force instead would count the static load.
    static_load : float
        Static wheel load in N, > 0.

    Returns
    -------
    float
        Dimensionless ratio. Values near 1/3 mean the tyre briefly leaves
        the road with about 0.1 % probability for Gaussian loads (3 sigma).
    """
    load = require_positive("static_load", static_load)
    return rms(_as_series("tire_force_dynamic", tire_force_dynamic)) / load


@dataclass(frozen=True, eq=False)
class AccelerationSums:
    """What the comfort metrics of one vertical acceleration need: sums over its record.

    Attributes
    ----------
    samples : int
        Samples of the record.
    sq, peak : float
        Sum of the squared acceleration (m²/s⁴) and its largest absolute value (m/s²).
    weighted_sq, weighted_4th : float or None
        Sums of the second and fourth powers of its W_k-weighted value a_w(t)
        (ISO 2631-1 Eqs. 1 and 5); None where not computed.
    """

    samples: int
    sq: float
    peak: float
    weighted_sq: float | None = None
    weighted_4th: float | None = None

    @classmethod
    def from_series(cls, acceleration: Any, fs: float, *, weighted: bool = True) -> "AccelerationSums":
        """The sums of a record, weighted by the FFT definition (:func:`weighted_acceleration`)."""
        a = _as_series("acceleration", acceleration, min_size=2 if weighted else 1)
        fs = require_positive("fs", fs)
        w2 = w4 = None
        if weighted:
            aw = weighted_acceleration(a, fs)
            aw2 = aw * aw
            w2, w4 = float(np.sum(aw2)), float(np.sum(aw2 * aw2))
        return cls(int(a.size), float(np.sum(a * a)), float(np.max(np.abs(a))), w2, w4)

    def metrics(self, fs: float, prefix: str, *, weighted: bool = True) -> dict[str, float]:
        """``<prefix>_aw``, ``<prefix>_vdv`` (with ``weighted``), ``<prefix>_rms`` and ``<prefix>_peak``."""
        res = {}
        if weighted:
            if self.weighted_sq is None or self.weighted_4th is None:
                raise ValueError(f"{prefix}: the weighted sums were not computed; use weighted=False")
            res[f"{prefix}_aw"] = math.sqrt(max(self.weighted_sq, 0.0) / self.samples)
            res[f"{prefix}_vdv"] = (max(self.weighted_4th, 0.0) / fs) ** 0.25
        res[f"{prefix}_rms"] = float(np.sqrt(self.sq / self.samples))
        res[f"{prefix}_peak"] = float(self.peak)
        return res


@dataclass(frozen=True, eq=False)
class RideRecord:
    """What the ride metrics of one run are computed from: sums, mean squares and peaks.

    Every ride metric is a mean square, a fourth-power sum or a peak of a few
    quantities, so a single pass over a run accumulates all of them
    (:meth:`ehsa.simulation.SimulationResult.ride_metrics` builds the record
    that way, the W_k weighting by the streaming filter of
    :func:`discrete_weighting`); :meth:`from_series` builds it from time
    series, weighting by the FFT definition (:func:`weighted_acceleration`).

    Attributes
    ----------
    fs : float
        Sampling rate, Hz.
    samples : int
        Samples of the run.
    body : AccelerationSums
        The vertical acceleration of the body at its centre of gravity.
    corners : tuple of str
    static_tire_load : ndarray (ncorner,)
        Static wheel loads, N (> 0).
    tire_force_sq : ndarray (ncorner,)
        Sum over the samples of the squared dynamic tyre force, N².
    travel_sq, travel_peak : ndarray (ncorner,)
        Sum of the squared suspension travel about static equilibrium (m²)
        and its largest absolute value (m).
    seat : AccelerationSums, optional
        The vertical acceleration at a seat.
    """

    fs: float
    samples: int
    body: AccelerationSums
    corners: tuple
    static_tire_load: np.ndarray
    tire_force_sq: np.ndarray
    travel_sq: np.ndarray
    travel_peak: np.ndarray
    seat: AccelerationSums | None = None

    @property
    def n(self) -> int:
        """Number of samples."""
        return self.samples

    @classmethod
    def from_series(
        cls,
        fs: float,
        body_acceleration: Any,
        tire_force: Mapping[str, Any],
        static_tire_load: Mapping[str, float],
        travel: Mapping[str, Any],
        seat_acceleration: Any = None,
    ) -> "RideRecord":
        """The record of time series, all of one length.

        Parameters
        ----------
        fs : float
            Sampling rate, Hz (> 0).
        body_acceleration : array_like
            m/s², 1-D.
        tire_force, travel : mapping of str to array_like
            Per corner (the keys name the corners): the dynamic tyre force
            (N, deviation from the static load) and the suspension travel
            about static equilibrium (m). The same corners in both.
        static_tire_load : mapping of str to float
            Static wheel load per corner, N (> 0).
        seat_acceleration : array_like, optional

        Notes
        -----
        The weighted sums are those of :func:`weighted_acceleration`, the FFT
        definition (the record taken as one period of a periodic signal):
        the reference the simulation's streaming filter is tested against.
        """
        fs = require_positive("fs", fs)
        acc = _as_series("body_acceleration", body_acceleration)
        corners = tuple(tire_force)
        if set(travel) != set(corners) or set(static_tire_load) < set(corners):
            raise ValueError(f"tire_force, travel and static_tire_load must name the same corners, got "
                             f"{sorted(tire_force)}, {sorted(travel)} and {sorted(static_tire_load)}")

        def series(name, x):
            a = _as_series(name, x)
            if a.size != acc.size:
                raise ValueError(f"{name} has {a.size} samples, body_acceleration {acc.size}")
            return a

        tire = [series(f"tire_force[{c!r}]", tire_force[c]) for c in corners]
        trav = [series(f"travel[{c!r}]", travel[c]) for c in corners]
        static = np.array([require_positive(f"static_tire_load[{c!r}]", static_tire_load[c]) for c in corners])
        weighted = acc.size >= 2
        seat = None
        if seat_acceleration is not None:
            seat = AccelerationSums.from_series(series("seat_acceleration", seat_acceleration), fs,
                                                weighted=weighted)
        return cls(fs, int(acc.size), AccelerationSums.from_series(acc, fs, weighted=weighted), corners, static,
                   np.array([np.sum(x * x) for x in tire]), np.array([np.sum(x * x) for x in trav]),
                   np.array([np.max(np.abs(x)) for x in trav]), seat)


def ride_metrics(record: RideRecord, *, weighted: bool = True) -> dict[str, float]:
    """Ride-comfort and road-holding metrics of one run.

    Parameters
    ----------
    record : RideRecord
    weighted : bool
        Include the W_k-weighted metrics (``cog_aw``, ``cog_vdv`` and the
        seat's).

    Returns
    -------
    dict of str to float
        In this order: ``cog_aw`` — ISO 2631-1 W_k-weighted r.m.s. vertical
        acceleration at the CoG (m/s², ISO 2631-1 Eq. 1, as
        :func:`weighted_rms`), ``cog_vdv`` (m/s^1.75, Eq. 5, as
        :func:`vibration_dose_value`), ``cog_rms`` and ``cog_peak``
        (unweighted); with a seat the same four as ``seat_*``; per corner
        ``tire_load_ratio_<c>`` — r.m.s. dynamic tyre load over the static
        load (:func:`dynamic_tire_load_ratio`), then ``travel_rms_<c>`` and
        ``travel_peak_<c>`` (m); and the worst corner of each
        (``tire_load_ratio_max``, ``travel_rms_max``, ``travel_peak_max``).
        Every value is over the whole record.
    """
    fs, n = record.fs, record.samples
    res = record.body.metrics(fs, "cog", weighted=weighted)
    if record.seat is not None:
        res.update(record.seat.metrics(fs, "seat", weighted=weighted))
    for j, c in enumerate(record.corners):
        res[f"tire_load_ratio_{c}"] = float(np.sqrt(record.tire_force_sq[j] / n) / record.static_tire_load[j])
    for j, c in enumerate(record.corners):
        res[f"travel_rms_{c}"] = float(np.sqrt(record.travel_sq[j] / n))
        res[f"travel_peak_{c}"] = float(record.travel_peak[j])
    for stem in ("tire_load_ratio", "travel_rms", "travel_peak"):
        res[f"{stem}_max"] = max(res[f"{stem}_{c}"] for c in record.corners)
    return res
