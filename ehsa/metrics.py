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
* :func:`ride_metrics` -- all of the above for named series of a simulation.

The paper asks that an EHSA keep "the comfort and stability of the vehicle"
but gives no metric; these are the standard ones and are additions to the
paper's methodology.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numba
import numpy as np
import scipy.fft

from ehsa._validation import require_choice, require_positive

__all__ = [
    "WK_PARAMETERS",
    "wk_weighting",
    "weighted_acceleration",
    "weighted_rms",
    "vibration_dose_value",
    "rms",
    "peak",
    "crest_factor",
    "dynamic_tire_load_ratio",
    "ride_metrics",
]

#: Parameters of W_k (ISO 2631-1:1997 Annex A; the same values are in the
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


def _as_series(name: str, x: Any, min_size: int = 1) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a 1-D array of real numbers") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    if a.size < min_size:
        raise ValueError(f"{name} must have at least {min_size} samples, got {a.size}")
    if not np.all(np.isfinite(a)):
        i = int(np.flatnonzero(~np.isfinite(a))[0])
        raise ValueError(f"{name} must be finite; {name}[{i}] is {a[i]!r}")
    return a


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


def _weighted_rms_many(records: Sequence[Any], fs: float, weighting: str = "k") -> np.ndarray:
    """:func:`weighted_rms` of each of several records of one length, two records per complex FFT.

    With ``Z = FFT(x + i y)`` the spectra of the real records ``x`` and ``y``
    are ``X_j = (Z_j + conj Z_-j) / 2`` and ``Y_j = (Z_j - conj Z_-j) / 2i``,
    so ``|X_j|^2, |Y_j|^2 = (|Z_j|^2 + |Z_-j|^2 +- 2 Re(Z_j Z_-j)) / 4``. A
    full driving cycle has ``duration * fs + 1`` samples, often a prime
    number: its FFT is a Bluestein transform, which costs the same for a
    complex record as for a real one, so a pair of records costs what one
    does. Each record is centred (W_k(0) = 0: the mean has no weight) and
    scaled to unit standard deviation before pairing (a constant record
    gives 0); the pairing's rounding is then of order
    ``eps * (std / a_w)^2`` relative to each result.
    """
    fs = require_positive("fs", fs)
    recs = [_as_series(f"records[{j}]", r, min_size=2) for j, r in enumerate(records)]
    if not recs:
        raise ValueError("records is empty: give at least one record")
    n = recs[0].size
    for j, r in enumerate(recs):
        if r.size != n:
            raise ValueError(f"records must have one length: records[0] has {n} samples, records[{j}] {r.size}")
    g = _energy_weights(weighting, n, fs)
    if g[0] != 0.0:  # pragma: no cover - every weighting of _WEIGHTINGS removes the mean
        raise ValueError(f"weighting {weighting!r} keeps the mean: records cannot be centred")
    mean = [float(r.mean()) for r in recs]
    scale = [float(r.std()) for r in recs]
    todo = [j for j in range(len(recs)) if scale[j] > 0.0]
    out = np.zeros(len(recs))
    for a in range(0, len(todo) - 1, 2):
        j0, j1 = todo[a], todo[a + 1]
        z = np.empty(n, dtype=complex)
        np.subtract(recs[j0], mean[j0], out=z.real)
        np.multiply(z.real, 1.0 / scale[j0], out=z.real)
        np.subtract(recs[j1], mean[j1], out=z.imag)
        np.multiply(z.imag, 1.0 / scale[j1], out=z.imag)
        z = scipy.fft.fft(z, overwrite_x=True)
        e0, e1 = _pair_energies(z, g)
        out[j0] = scale[j0] * math.sqrt(max(e0, 0.0) / 4.0) / n
        out[j1] = scale[j1] * math.sqrt(max(e1, 0.0) / 4.0) / n
    if len(todo) % 2:
        j = todo[-1]
        spec = scipy.fft.rfft(recs[j])
        out[j] = math.sqrt(max(float(g @ (spec.real**2 + spec.imag**2)), 0.0)) / n
    return out


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _pair_energies(z, g):
    """``sum_j g_j (|Z_j|^2 + |Z_-j|^2 +- 2 Re(Z_j Z_-j))`` for ``j`` = 0 .. ``g.size - 1`` (see above)."""
    n = z.size
    e0 = 0.0
    e1 = 0.0
    for j in range(g.size):
        a = z[j]
        b = z[(n - j) % n]
        both = a.real * a.real + a.imag * a.imag + b.real * b.real + b.imag * b.imag
        cross = 2.0 * (a.real * b.real - a.imag * b.imag)
        e0 += g[j] * (both + cross)
        e1 += g[j] * (both - cross)
    return e0, e1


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


def _pick(series: Mapping[str, Any], name: str) -> Any:
    try:
        return series[name]
    except (KeyError, IndexError, TypeError):
        avail = ", ".join(map(str, getattr(series, "keys", lambda: [])()))
        raise ValueError(f"series has no {name!r}; available: {avail or '(none)'}") from None


def ride_metrics(
    series: Mapping[str, Any],
    fs: float,
    *,
    comfort: Iterable[str] = (),
    tire_loads: Mapping[str, float] | None = None,
    others: Iterable[str] = (),
) -> dict[str, float]:
    """Comfort and road-holding metrics of named time series.

    Parameters
    ----------
    series : mapping or pandas.DataFrame
        Name -> uniformly sampled 1-D series.
    fs : float
        Sampling rate in Hz, > 0.
    comfort : iterable of str
        Vertical accelerations (m/s²) to rate with W_k; for each ``name``
        gives ``name_aw`` (:func:`weighted_rms`), ``name_vdv``
        (:func:`vibration_dose_value`), ``name_rms`` and ``name_peak`` (of the
        unweighted series).
    tire_loads : mapping of str to float, optional
        Dynamic tyre force series name -> static wheel load (N); gives
        ``name_dtlr`` (:func:`dynamic_tire_load_ratio`).
    others : iterable of str
        Further series (e.g. suspension travel) reported as ``name_rms`` and
        ``name_peak``.

    Returns
    -------
    dict of str to float
        Flat mapping, usable directly as a DOE response
        (:func:`ehsa.doe.run_doe`).
    """
    fs = require_positive("fs", fs)
    out: dict[str, float] = {}
    for name in comfort:
        a = _pick(series, name)
        out[f"{name}_aw"] = weighted_rms(a, fs)
        out[f"{name}_vdv"] = vibration_dose_value(a, fs)
        out[f"{name}_rms"] = rms(a)
        out[f"{name}_peak"] = peak(a)
    for name, load in (tire_loads or {}).items():
        out[f"{name}_dtlr"] = dynamic_tire_load_ratio(_pick(series, name), load)
    for name in others:
        x = _pick(series, name)
        out[f"{name}_rms"] = rms(x)
        out[f"{name}_peak"] = peak(x)
    return out
