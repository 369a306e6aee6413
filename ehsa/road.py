"""ISO 8608 road roughness: classes, spectra, profiles and wheel inputs.

Implements §2.4 of the paper (Eqs. 44-45) and the physically consistent
alternative used by default for new studies.

Conventions used throughout this module
---------------------------------------
* Spatial frequency ``n`` in cycles/m, temporal frequency ``f`` in Hz.
* All power spectral densities (PSDs) are **one-sided**: the mean square of a
  signal is the integral of its PSD over ``0 < f < inf``. The ISO 8608
  displacement PSD ``G_d(n)`` is in m^3 (= m^2 per cycle/m), temporal PSDs in
  m^2/Hz.
* Fourier transform ``X(f) = integral x(t) exp(-i 2 pi f t) dt``. The one-sided
  cross-spectral density matrix of wheel inputs is
  ``S_ij(f) = lim (2/T) E[X_i(f) conj(X_j(f))]``, i.e. ``S = E[X X^H]``
  (Hermitian). For a response ``y = sum_i H_i x_i`` the output PSD is
  ``H S H^H``. Equivalently ``S_ij(f) = 2 * integral R_ij(tau) exp(-i 2 pi f
  tau) dtau`` with ``R_ij(tau) = E[x_i(t + tau) x_j(t)]``. If ``x_j(t) =
  x_i(t - d)`` (wheel j sees what wheel i saw ``d`` seconds earlier) then
  ``S_ij = G(f) exp(+i 2 pi f d)``. Note that :func:`scipy.signal.csd`
  ``(x_i, x_j)`` estimates ``E[conj(X_i) X_j]`` = ``conj(S_ij)`` = ``S_ji``.
* Corner order everywhere: ``("FL", "FR", "RL", "RR")``.

Two wheel-input conventions are provided by :func:`wheel_inputs`:

``"physical"`` (default)
    Two independent ISO 8608 track profiles (left, right) defined over
    distance; the front wheels read them at the distance driven, the rear
    wheels one wheelbase behind. Stops stop the excitation and speed scales
    the temporal spectrum exactly, because the profile is sampled along the
    distance driven.
``"paper"``
    The paper's Eq. 45 first-order filter driven by white noise, one signal
    delayed by the fixed times :data:`PAPER_DELAYS` (Fig. 20; the book's
    chapter "Deviations from the paper", rows §2.4 and Figs. 22-23).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numba
import numpy as np
import scipy.fft

from ._kernels_road import interp_axles, interp_uniform, max_step, ou_recursion
from ._validation import (
    float_array,
    readonly_view,
    require_choice,
    require_finite,
    require_increasing,
    require_nonnegative,
    require_positive,
)

__all__ = [
    "N0",
    "RoadClass",
    "ROAD_CLASSES",
    "RoadBand",
    "RoadProfile",
    "road_class",
    "iso8608_psd",
    "band_variance",
    "generate_profile",
    "interpolation_response",
    "wheel_inputs",
    "temporal_psd",
    "paper_filter_psd",
    "wheel_cross_spectrum",
    "fit_gd_n0",
    "classify",
    "WHEEL_INPUTS",
    "PAPER_DELAYS",
    "AMPLITUDE_MODES",
]

#: Reference spatial frequency of ISO 8608, cycles/m.
N0 = 0.1

#: Wheel-input conventions accepted by :func:`wheel_inputs` (the ``wheel_input`` argument everywhere).
WHEEL_INPUTS = ("physical", "paper")

#: The paper's fixed delays of the wheel inputs FL, FR, RL, RR, s (Fig. 20; the
#: caption of Fig. 22 prints 0.01 s for FR, a slip): the ``"paper"`` convention.
PAPER_DELAYS = (0.0, 0.1, 0.2, 0.3)

#: Amplitude modes of the spectral synthesis in :func:`generate_profile`.
AMPLITUDE_MODES = ("random", "deterministic")

_CORNERS = ("FL", "FR", "RL", "RR")

#: Default grid step of generated profiles, as a fraction of the shortest
#: wavelength 1/n_max of the band (see :func:`generate_profile`).
_DX_PER_SHORTEST_WAVELENGTH = 1.0 / 8.0

#: Minimum period of the synthesised (periodic) profile, in units of the
#: longest wavelength 1/n_min of the band.
_MIN_PERIOD_LONGEST_WAVELENGTHS = 16.0


# --------------------------------------------------------------------------
# Road classes
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadClass:
    """One ISO 8608 road class.

    Parameters
    ----------
    name : str
        Class letter, "A" (very good) to "H" (very poor).
    gd_n0 : float
        Geometric mean of the class, ``G_d(n0)`` at ``n0 = 0.1`` cycles/m, m^3.
    lower, upper : float
        Class bounds of ``G_d(n0)``, m^3 (``lower <= G_d(n0) < upper``). ISO
        8608 gives no lower bound for A and no upper bound for H; they are
        0 and ``inf`` here.
    waviness : float
        Exponent ``w`` of ``G_d(n) = G_d(n0) (n/n0)^-w``; 2 in ISO 8608.

    Notes
    -----
    ``gd_omega0`` gives the same class in angular spatial frequency
    (``Omega0 = 1 rad/m``, ISO 8608 Table), ``G_d(Omega0) = 2 pi n0^2 G_d(n0)``
    for ``w = 2``.
    """

    name: str
    gd_n0: float
    lower: float
    upper: float
    waviness: float = 2.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        require_positive("gd_n0", self.gd_n0)
        require_nonnegative("lower", self.lower)
        upper = float(self.upper)
        if math.isnan(upper) or upper == -math.inf:
            raise ValueError(f"upper must be a real number or inf, got {self.upper!r}")
        if not self.lower <= self.gd_n0 < upper:
            raise ValueError(
                f"class {self.name}: need lower <= gd_n0 < upper, got lower={self.lower!r}, "
                f"gd_n0={self.gd_n0!r}, upper={self.upper!r}"
            )
        require_positive("waviness", self.waviness)

    @property
    def gd_omega0(self) -> float:
        """``G_d(Omega0)`` at ``Omega0 = 1 rad/m``, m^3 (angular-frequency table)."""
        omega0 = 1.0
        n = omega0 / (2.0 * math.pi)
        return self.gd_n0 * (n / N0) ** (-self.waviness) / (2.0 * math.pi)

    def contains(self, gd_n0: float) -> bool:
        """Whether a fitted ``G_d(n0)`` (m^3) falls in this class."""
        return self.lower <= gd_n0 < self.upper


def _make_classes() -> Mapping[str, RoadClass]:
    classes = {}
    for i, name in enumerate("ABCDEFGH"):
        mean = 16e-6 * 4.0**i  # ISO 8608 geometric means, factor 4 per class
        lower = 0.0 if name == "A" else mean / 2.0
        upper = math.inf if name == "H" else mean * 2.0
        classes[name] = RoadClass(name=name, gd_n0=mean, lower=lower, upper=upper)
    return MappingProxyType(classes)


#: ISO 8608 road classes "A".."H" (read-only mapping).
ROAD_CLASSES: Mapping[str, RoadClass] = _make_classes()


def road_class(name: str | RoadClass) -> RoadClass:
    """Return the :class:`RoadClass` called ``name`` (case-insensitive).

    A :class:`RoadClass` instance is returned unchanged.

    Raises
    ------
    ValueError
        If ``name`` is not one of "A".."H".
    """
    if isinstance(name, RoadClass):
        return name
    key = name.strip().upper() if isinstance(name, str) else name
    if key not in ROAD_CLASSES:
        raise ValueError(
            f"unknown road_class {name!r}; valid values are: {', '.join(ROAD_CLASSES)}"
        )
    return ROAD_CLASSES[key]


# --------------------------------------------------------------------------
# Band
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadBand:
    """Spatial-frequency band of a generated road, cycles/m.

    Parameters
    ----------
    n_min, n_max : float
        Band limits, ``0 < n_min < n_max``. The defaults 0.011 and 2.83
        cycles/m (wavelengths 91 m to 0.35 m) are the ISO 8608
        classification range. Below ``n_min`` the profile has no content
        (long hills are not road roughness); above ``n_max`` the tyre
        contact patch filters the road anyway. At speed ``v`` the band maps
        to ``[n_min v, n_max v]`` Hz (0.3-102 Hz at 130 km/h).
    """

    n_min: float = 0.011
    n_max: float = 2.83

    def __post_init__(self) -> None:
        require_positive("n_min", self.n_min)
        require_positive("n_max", self.n_max)
        if not self.n_min < self.n_max:
            raise ValueError(
                f"need n_min < n_max, got n_min={self.n_min!r}, n_max={self.n_max!r}"
            )

    def contains(self, n: Any) -> np.ndarray:
        """Boolean mask of spatial frequencies inside ``[n_min, n_max]``."""
        n = np.asarray(n, dtype=float)
        return (n >= self.n_min) & (n <= self.n_max)

    def temporal(self, speed: float) -> tuple[float, float]:
        """Temporal band ``(n_min v, n_max v)`` in Hz at speed ``v`` (m/s)."""
        v = require_nonnegative("speed", speed)
        return self.n_min * v, self.n_max * v


# --------------------------------------------------------------------------
# Spectra
# --------------------------------------------------------------------------
def _as_freq(name: str, values: Any, *, allow_zero: bool) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    bad = (arr < 0) if allow_zero else (arr <= 0)
    if np.any(bad):
        kind = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} must be {kind}, got {arr[bad].flat[0]!r}")
    return arr


def iso8608_psd(n: Any, road_class: str | RoadClass = "C", waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 one-sided displacement PSD ``G_d(n) = G_d(n0) (n/n0)^-w``.

    Parameters
    ----------
    n : array_like
        Spatial frequency, cycles/m, > 0.
    road_class : str or RoadClass
        Class letter (geometric mean of the class is used).
    waviness : float
        Exponent ``w`` (2 in ISO 8608).

    Returns
    -------
    numpy.ndarray
        ``G_d(n)`` in m^3 (m^2 per cycle/m), same shape as ``n``. No band
        limits are applied (see :func:`temporal_psd` for the band-limited
        spectrum actually generated).

    Examples
    --------
    >>> float(iso8608_psd(0.1, "C"))
    0.000256
    """
    rc = _road_class_arg(road_class)
    w = require_positive("waviness", waviness)
    n = _as_freq("n", n, allow_zero=False)
    return rc.gd_n0 * (n / N0) ** (-w)


def _psd_antiderivative(n: np.ndarray, gd_n0: float, w: float) -> np.ndarray:
    """Antiderivative of ``gd_n0 (n/N0)^-w`` with respect to ``n``."""
    if w == 1.0:
        return gd_n0 * N0 * np.log(n)
    return gd_n0 * N0**w * n ** (1.0 - w) / (1.0 - w)


def band_variance(
    road_class: str | RoadClass = "C", band: RoadBand = RoadBand(), waviness: float = 2.0
) -> float:
    """Mean square height ``integral_{n_min}^{n_max} G_d(n) dn`` of the band, m^2.

    For ``w = 2`` this is ``G_d(n0) n0^2 (1/n_min - 1/n_max)``; for class C
    and the default band, 2.32e-4 m^2 (RMS 15.2 mm).
    """
    rc = _road_class_arg(road_class)
    w = require_positive("waviness", waviness)
    _check_band(band)
    lims = np.array([band.n_min, band.n_max])
    f = _psd_antiderivative(lims, rc.gd_n0, w)
    return float(f[1] - f[0])


def temporal_psd(
    f: Any,
    speed: float,
    road_class: str | RoadClass = "C",
    band: RoadBand = RoadBand(),
    waviness: float = 2.0,
) -> np.ndarray:
    """One-sided temporal PSD of the road height seen by one wheel, m^2/Hz.

    At constant speed ``v`` a profile over distance with spatial PSD
    ``G_d(n)`` is seen in time with ``G(f) = G_d(f/v) / v``; this returns
    that within the temporal band ``[n_min v, n_max v]`` and 0 outside, i.e.
    the spectrum of the profiles produced by :func:`generate_profile` and the
    ``"physical"`` convention of :func:`wheel_inputs`.

    Parameters
    ----------
    f : array_like
        Temporal frequency, Hz, >= 0.
    speed : float
        Vehicle speed, m/s, >= 0. At 0 the road is seen as a constant and the
        PSD is 0 at every ``f > 0`` (the returned array is all zeros).
    road_class, band, waviness
        As in :func:`generate_profile`.
    """
    rc = _road_class_arg(road_class)
    w = require_positive("waviness", waviness)
    _check_band(band)
    v = require_nonnegative("speed", speed)
    f = _as_freq("f", f, allow_zero=True)
    if v == 0.0:
        return np.zeros_like(f)
    return _temporal_psd(f, v, rc, band, w)


def _temporal_psd(f: np.ndarray, v: float, rc: RoadClass, band: RoadBand, w: float) -> np.ndarray:
    """:func:`temporal_psd` without its checks, for callers that make them once: ``f`` (Hz) an array, ``v`` > 0 m/s."""
    out = np.zeros_like(f)
    n = f / v
    inside = band.contains(n)
    out[inside] = rc.gd_n0 * (n[inside] / N0) ** (-w) / v
    return out


def paper_filter_psd(
    f: Any, speed: float, road_class: str | RoadClass = "C", paper_f0: float = 0.0628
) -> np.ndarray:
    """One-sided PSD of the paper's Eq. 45 signal at constant speed, m^2/Hz.

    ``G_z(f) = n0^2 G_d(n0) u / (f^2 + f0^2)``: the first-order (Eq. 44)
    spectrum of the filter ``2 pi n0 sqrt(G_d(n0) u) / (s + 2 pi f0)`` driven
    by white noise of one-sided PSD 1 (see :func:`wheel_inputs`). For
    ``f >> f0`` it equals ISO 8608's ``G_d(f/u)/u`` with ``w = 2``; it has no
    band limits.
    """
    rc = _road_class_arg(road_class)
    f0 = require_positive("paper_f0", paper_f0)
    u = require_nonnegative("speed", speed)
    f = _as_freq("f", f, allow_zero=True)
    return N0**2 * rc.gd_n0 * u / (f**2 + f0**2)


def wheel_cross_spectrum(
    f: Any,
    speed: float,
    *,
    wheel_input: str = "physical",
    wheelbase: float = 2.337,
    delays: Sequence[float] = PAPER_DELAYS,
    road_class: str | RoadClass = "C",
    band: RoadBand = RoadBand(),
    paper_f0: float = 0.0628,
    waviness: float = 2.0,
) -> np.ndarray:
    """One-sided cross-spectral density matrix of the four wheel inputs.

    Parameters
    ----------
    f : array_like, shape (m,)
        Temporal frequency, Hz, >= 0.
    speed : float
        Constant vehicle speed, m/s, >= 0.
    wheel_input : {"physical", "paper"}
        ``"physical"``: left and right tracks independent, each with
        :func:`temporal_psd` ``G(f)``; rear wheel = front wheel of the same
        side delayed by ``tau = wheelbase / speed``. ``"paper"``: one signal
        with the Eq. 44 first-order spectrum :func:`paper_filter_psd` on all
        four wheels, wheel ``i`` delayed by ``delays[i]``; ``band`` and
        ``wheelbase`` are not used (the paper's filter has no band limits).
    wheelbase, delays, road_class, band, paper_f0, waviness
        As in :func:`wheel_inputs`.

    Returns
    -------
    numpy.ndarray, shape (m, 4, 4), complex
        ``S[k, i, j] = S_ij(f_k)`` in m^2/Hz, corner order FL, FR, RL, RR.

    Notes
    -----
    Phase convention: ``S_ij = lim (2/T) E[X_i conj(X_j)]`` with
    ``X(f) = integral x(t) exp(-i 2 pi f t) dt``, so that ``S = E[X X^H]``
    and the PSD of ``y = sum_i H_i(f) x_i`` is ``H S H^H``. A wheel ``j``
    that sees the signal of wheel ``i`` delayed by ``d`` gives
    ``S_ij = G exp(+i 2 pi f d)`` and ``S_ji = G exp(-i 2 pi f d)``:

    * physical: ``S[FL, RL] = S[FR, RR] = G exp(+i 2 pi f wheelbase/speed)``,
      ``S[FL, FR] = S[FL, RR] = 0``;
    * paper: ``S_ij = G_z exp(-i 2 pi f (d_i - d_j))``.

    :func:`scipy.signal.csd` ``(x_i, x_j)`` estimates ``conj(S_ij)``.
    At ``speed = 0`` the matrix is all zeros.
    """
    conv = require_choice("wheel_input", wheel_input, WHEEL_INPUTS)
    v = require_nonnegative("speed", speed)
    f = _as_freq("f", f, allow_zero=True)
    if f.ndim != 1:
        raise ValueError(f"f must be 1-D, got shape {f.shape}")
    out = np.zeros((f.size, 4, 4), dtype=complex)
    if conv == "physical":
        wb = require_positive("wheelbase", wheelbase)
        g = temporal_psd(f, v, road_class, band, waviness)
        if v == 0.0:
            return out
        phase = np.exp(2j * np.pi * f * (wb / v))
        for front, rear in ((0, 2), (1, 3)):
            out[:, front, front] = g
            out[:, rear, rear] = g
            out[:, front, rear] = g * phase
            out[:, rear, front] = g * np.conj(phase)
        return out
    d = _check_delays(delays)
    _check_paper_waviness(waviness)
    g = paper_filter_psd(f, v, road_class, paper_f0)
    for i in range(4):
        for j in range(4):
            out[:, i, j] = g * np.exp(-2j * np.pi * f * (d[i] - d[j]))
    return out


def fit_gd_n0(
    n: Any, psd: Any, band: RoadBand = RoadBand(), waviness: float = 2.0
) -> float:
    """Fit ``G_d(n0)`` (m^3) of a measured displacement PSD with fixed waviness.

    The estimate is the mean over the bins inside ``band`` of
    ``psd(n) (n/n0)^w``. For a Welch or periodogram estimate every bin has
    the same relative error, so this plain mean is unbiased (a log-domain fit
    would be biased low by the skewness of the chi-square distribution).

    Parameters
    ----------
    n : array_like
        Spatial frequencies, cycles/m (bins with ``n <= 0`` are ignored).
    psd : array_like
        One-sided displacement PSD at ``n``, m^3.
    band : RoadBand
        Bins used for the fit (default: ISO 8608 classification range).
    waviness : float
        Fixed exponent ``w``.
    """
    w = require_positive("waviness", waviness)
    _check_band(band)
    n = np.asarray(n, dtype=float)
    psd = np.asarray(psd, dtype=float)
    if n.shape != psd.shape or n.ndim != 1:
        raise ValueError(f"n and psd must be 1-D of equal length, got {n.shape} and {psd.shape}")
    if not (np.all(np.isfinite(n)) and np.all(np.isfinite(psd))):
        raise ValueError("n and psd must be finite")
    use = (n > 0) & band.contains(n)
    if not np.any(use):
        raise ValueError(f"no frequency bin of n lies inside the band [{band.n_min}, {band.n_max}]")
    return float(np.mean(psd[use] * (n[use] / N0) ** w))


def classify(n: Any, psd: Any, band: RoadBand = RoadBand()) -> str:
    """ISO 8608 class ("A".."H") of a measured displacement PSD.

    Fits ``G_d(n0)`` with ``w = 2`` over ``band`` (:func:`fit_gd_n0`) and
    returns the class whose bounds contain it.
    """
    g = fit_gd_n0(n, psd, band, 2.0)
    for name, rc in ROAD_CLASSES.items():
        if rc.contains(g):
            return name
    raise ValueError(f"fitted G_d(n0)={g!r} m^3 is not positive; cannot classify")


# --------------------------------------------------------------------------
# Profiles over distance
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RoadProfile:
    """A road height profile over distance on a uniform grid.

    Parameters
    ----------
    x : numpy.ndarray
        Distance, m, ``x[k] = k dx`` from 0.
    height : numpy.ndarray
        Height, m, same shape as ``x``.
    road_class : RoadClass
    seed : int or numpy.random.SeedSequence
        Seed the profile was generated from.
    band : RoadBand
    dx : float
        Grid step, m.
    waviness : float
    amplitudes : {"random", "deterministic"}
        Synthesis mode (see :func:`generate_profile`).
    period : float
        Period of the underlying periodic synthesis, m (>= ``length``).

    Notes
    -----
    Arrays are made read-only. :meth:`height_at` interpolates with the
    4-point (cubic) Lagrange formula (:func:`interpolation_response`) and
    refuses distances outside ``[0, length]`` (no periodic wrap: the profile
    is only defined where it was generated).
    """

    x: np.ndarray
    height: np.ndarray
    road_class: RoadClass
    seed: Any
    band: RoadBand
    dx: float
    waviness: float = 2.0
    amplitudes: str = "random"
    period: float = field(default=math.nan)

    def __post_init__(self) -> None:
        dx = require_positive("dx", self.dx)
        x = np.asarray(self.x, dtype=float)
        h = np.asarray(self.height, dtype=float)
        if x.ndim != 1 or x.size < 2 or h.shape != x.shape:
            raise ValueError(
                f"x and height must be 1-D of equal length >= 2, got {x.shape} and {h.shape}"
            )
        if not np.all(np.isfinite(h)):
            raise ValueError("height must be finite")
        if x[0] != 0.0 or not np.allclose(np.diff(x), dx, rtol=1e-9, atol=0.0):
            raise ValueError("x must start at 0 and have uniform step dx")
        require_choice("amplitudes", self.amplitudes, AMPLITUDE_MODES)
        if not isinstance(self.road_class, RoadClass):
            raise ValueError(f"road_class must be a RoadClass, got {self.road_class!r}")
        _check_band(self.band)
        for name, arr in (("x", x), ("height", h)):
            arr = arr.copy() if arr is getattr(self, name) else arr
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def _trusted(cls, height: np.ndarray, dx: float, **kw) -> "RoadProfile":
        """A profile built by :func:`generate_profile` (valid by construction: not re-checked)."""
        x = np.arange(height.size, dtype=float) * dx
        self = object.__new__(cls)
        for name, value in dict(kw, x=x, height=height, dx=dx).items():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
            object.__setattr__(self, name, value)
        return self

    @property
    def length(self) -> float:
        """Length covered by the profile, m (``x[-1]``)."""
        return float(self.x[-1])

    def height_at(self, x: Any) -> np.ndarray:
        """Height at distances ``x`` (m) by 4-point (cubic) Lagrange interpolation.

        Each value is the cubic through the four grid points around ``x``
        (one-sided at the first and last interval; linear when the profile
        has fewer than four points): see :func:`interpolation_response` for
        its transfer function. Exact (bit-identical) at grid points. Raises
        ``ValueError`` for any ``x`` outside ``[0, length]`` or not finite.
        """
        x = np.asarray(x, dtype=float)
        if not np.all(np.isfinite(x)):
            raise ValueError("x must be finite")
        if x.size and (x.min() < 0.0 or x.max() > self.length):
            raise ValueError(
                f"x must lie in [0, {self.length!r}] m, got range "
                f"[{x.min()!r}, {x.max()!r}]"
            )
        flat = np.ascontiguousarray(x, dtype=float).ravel()
        out = np.empty_like(flat)
        interp_uniform(self.height, float(self.dx), flat, out)
        return out.reshape(x.shape)


def interpolation_response(n: Any, dx: float) -> np.ndarray:
    """Amplitude transfer of :meth:`RoadProfile.height_at` at spatial frequency ``n`` (cycles/m).

    The 4-point Lagrange interpolation is a convolution of the grid samples
    with the kernel ``K(s)`` (``s`` in grid steps)::

        K(s) = (|s| + 1)(|s| - 1)(|s| - 2) / 2      for |s| < 1
        K(s) = -(|s| - 1)(|s| - 2)(|s| - 3) / 6     for 1 <= |s| < 2

    whose Fourier transform is, with ``w = 2 pi n dx``,

    .. math::

        H = 2 \\int_0^2 K(s) \\cos(w s)\\, ds = \\frac{2 (w^2 + 6) (1 - \\cos w)^2}{3 w^4}
          = 1 - \\frac{11 w^4}{720} + \\frac{23 w^6}{15120} - \\dots

    A harmonic sampled at positions unrelated to the grid has its power
    multiplied by ``H^2`` (plus images near multiples of ``1/dx``). With the
    default ``dx = 1/(8 n_max)``: ``H^2`` = 0.989 at ``n_max``, 0.9993 at
    ``n_max/2``.
    """
    w = 2.0 * np.pi * np.asarray(n, dtype=float) * float(dx)
    out = np.ones_like(w)
    nz = w != 0.0
    wn = w[nz]
    # (1 - cos w)^2 = 4 sin^4(w/2): no cancellation at small w
    out[nz] = 8.0 * (wn**2 + 6.0) * np.sin(0.5 * wn) ** 4 / (3.0 * wn**4)
    return out


def generate_profile(
    length: float,
    road_class: str | RoadClass = "C",
    seed: int | np.random.SeedSequence = 0,
    band: RoadBand = RoadBand(),
    dx: float | None = None,
    waviness: float = 2.0,
    amplitudes: str = "random",
) -> RoadProfile:
    """Generate an ISO 8608 road profile over distance by spectral synthesis.

    Parameters
    ----------
    length : float
        Length to cover, m, > 0. The returned profile covers
        ``[0, ceil(length/dx) dx]``.
    road_class : str or RoadClass
        ISO 8608 class; its geometric mean ``G_d(n0)`` is used.
    seed : int or numpy.random.SeedSequence
        Seed of :func:`numpy.random.default_rng`. Same arguments give a
        bit-identical profile.
    band : RoadBand
        Spatial-frequency band; the profile has no content outside it.
    dx : float, optional
        Grid step, m. Default ``1 / (8 n_max)`` (44 mm for the default
        band): the spatial Nyquist frequency is ``4 n_max``. The samples are
        exact; the cubic (4-point Lagrange) interpolation of
        :meth:`RoadProfile.height_at` multiplies the PSD by
        ``interpolation_response(n, dx)**2``: -1.1 % at ``n_max``, -0.07 %
        at ``n_max/2`` (largest error of a harmonic at ``n_max``, over the
        offsets within a step, 0.85 % of its amplitude; the linear
        interpolation of a grid twice as fine would lose 2.5 % at ``n_max``
        with 1.9 % errors, for twice the FFT). An explicit ``dx`` must
        satisfy ``n_max < 1/(2 dx)``.
    waviness : float
        Exponent ``w`` of the ISO 8608 PSD.
    amplitudes : {"random", "deterministic"}
        ``"random"`` (default): each harmonic's complex amplitude is
        ``sqrt(P_k) (xi_1 + i xi_2)`` with independent standard normals,
        i.e. Rayleigh amplitudes and uniform phases, so the profile is an
        exact realisation of a (periodic) stationary Gaussian process, as the
        paper's filtered white noise is, and replicate roads vary as real
        finite roads do. ``"deterministic"``: amplitude ``sqrt(2 P_k)`` and
        uniform random phase (the classical ISO 8608 / sum-of-harmonics
        recipe); every realisation has exactly the band's mean square.

    Returns
    -------
    RoadProfile

    Notes
    -----
    Synthesis: ``h(x_j) = sum_k A_k cos(2 pi n_k x_j + phi_k)`` with
    ``n_k = k / P``, evaluated by one inverse real FFT of size ``N``
    (``O(N log N)``), where the period ``P = N dx`` is at least the length
    and at least ``16 / n_min`` (so that the longest wavelengths of the band
    are represented by many harmonics). The power of harmonic ``k`` is the
    ISO 8608 PSD integrated over its bin,
    ``P_k = integral G_d(n) dn`` over ``[n_k - dn/2, n_k + dn/2]``
    intersected with the band (``dn = 1/P``), so the expected mean square
    equals :func:`band_variance` exactly whatever ``P``. The DC and Nyquist
    coefficients are zero. Random draws come from
    ``numpy.random.default_rng(seed)``, only for the harmonics that carry
    power (the bins whose interval meets the band, in increasing frequency:
    about 1/8 of the ``N//2 + 1`` bins with the default ``dx``): a
    ``(2, nb)`` array of standard normals (``"random"``), or ``nb`` uniform
    phases (``"deterministic"``).
    """
    L = require_positive("length", length)
    rc = _road_class_arg(road_class)
    _check_band(band)
    w = require_positive("waviness", waviness)
    mode = require_choice("amplitudes", amplitudes, AMPLITUDE_MODES)
    _check_seed(seed)
    if dx is None:
        dx = _DX_PER_SHORTEST_WAVELENGTH / band.n_max
    else:
        dx = require_positive("dx", dx)
        if not band.n_max < 0.5 / dx:
            raise ValueError(
                f"dx={dx!r} m puts the spatial Nyquist frequency 1/(2 dx)={0.5 / dx!r} "
                f"cycles/m at or below n_max={band.n_max!r}; use dx < {0.5 / band.n_max!r}"
            )
    height, period = _profile_heights(L, rc, seed, band, dx, w, mode)
    return RoadProfile._trusted(
        height=height,
        road_class=rc,
        seed=seed,
        band=band,
        dx=dx,
        waviness=w,
        amplitudes=mode,
        period=period,
    )


def _profile_heights(length, rc, seed, band, dx, w, mode):
    """Heights of :func:`generate_profile` on ``k dx``, ``k = 0 … ceil(length/dx)``, and the period (m).

    Arguments already validated.
    """
    m = int(math.ceil(length / dx))
    n_fft = max(m + 1, int(math.ceil(_MIN_PERIOD_LONGEST_WAVELENGTHS / (band.n_min * dx))))
    n_fft = scipy.fft.next_fast_len(n_fft, real=True)
    height = _synthesize(n_fft, dx, m + 1, rc.gd_n0, w, band, mode, np.random.default_rng(seed))
    return height, n_fft * dx


def _synthesize(n_fft, dx, n_out, gd_n0, w, band, mode, rng):
    """The first ``n_out`` samples of one spectral synthesis (see :func:`generate_profile`).

    Only the bins whose interval ``[n_k - dn/2, n_k + dn/2]`` meets the band
    carry power; they alone get random draws and a power, the other
    coefficients stay zero.
    """
    dn = 1.0 / (n_fft * dx)
    nfreq = n_fft // 2 + 1
    # bins k with (k + 1/2) dn > n_min and (k - 1/2) dn < n_max, without DC and Nyquist
    k0 = max(1, int(math.floor(band.n_min / dn - 0.5)) + 1)
    k1 = min(nfreq - (2 if n_fft % 2 == 0 else 1), int(math.ceil(band.n_max / dn + 0.5)) - 1)
    k = np.arange(k0, k1 + 1, dtype=float)
    lo = np.clip((k - 0.5) * dn, band.n_min, band.n_max)
    hi = np.clip((k + 0.5) * dn, band.n_min, band.n_max)
    power = _psd_antiderivative(hi, gd_n0, w) - _psd_antiderivative(lo, gd_n0, w)
    power[hi <= lo] = 0.0
    # irfft(c)[j] = (1/N) [c_0 + 2 Re sum_k c_k e^{2 pi i k j / N}], so
    # c_k = (N/2) A_k e^{i phi_k} gives sum_k A_k cos(2 pi n_k x_j + phi_k).
    coef = np.zeros(nfreq, dtype=complex)
    band_coef = coef[k0 : k1 + 1]
    if mode == "random":
        xi = rng.standard_normal((2, k.size))
        amp = np.sqrt(power) * (n_fft / 2.0)
        np.multiply(amp, xi[0], out=band_coef.real)
        np.multiply(amp, xi[1], out=band_coef.imag)
    else:
        phi = rng.uniform(0.0, 2.0 * np.pi, k.size)
        band_coef[:] = (np.sqrt(2.0 * power) * (n_fft / 2.0)) * np.exp(1j * phi)
    return scipy.fft.irfft(coef, n=n_fft, overwrite_x=True)[:n_out]


# --------------------------------------------------------------------------
# Wheel inputs over time
# --------------------------------------------------------------------------
def wheel_inputs(
    time: Any,
    position: Any,
    speed: Any,
    *,
    road_class: str | RoadClass = "C",
    seed: int | np.random.SeedSequence = 0,
    wheel_input: str = "physical",
    wheelbase: float = 2.337,
    track: float = 1.192,
    band: RoadBand = RoadBand(),
    delays: Sequence[float] = PAPER_DELAYS,
    paper_f0: float = 0.0628,
    waviness: float = 2.0,
    amplitudes: str = "random",
) -> np.ndarray:
    """Road heights under the four wheels on the simulation time grid.

    Parameters
    ----------
    time : array_like, shape (m,)
        Simulation time, s, strictly increasing (uniform or not).
    position : array_like, shape (m,)
        Distance driven, m, non-decreasing (computed by the caller from the
        driving cycle).
    speed : array_like, shape (m,)
        Vehicle speed, m/s, >= 0. It must agree with ``position``: the
        distance ``position[-1] - position[0]`` and the trapezoidal integral
        of ``speed`` may differ by at most 1 % + 1 m (this catches km/h vs m/s
        slips and mismatched arrays).
    road_class : str or RoadClass
        ISO 8608 class (geometric mean of the class).
    seed : int or numpy.random.SeedSequence
        Same inputs and seed give bit-identical outputs.
    wheel_input : {"physical", "paper"}
        The convention, see below.
    wheelbase : float
        m (physical convention).
    track : float
        Track width, m. Validated, but not used: the left and right tracks
        are modelled as statistically independent, whatever their distance.
    band : RoadBand
        Spatial band of the profiles (physical convention only).
    delays : sequence of 4 floats
        Fixed delays FL, FR, RL, RR in s (paper convention only; default
        :data:`PAPER_DELAYS`, the paper's).
    paper_f0 : float
        Cut-off frequency ``f0`` of Eq. 45, Hz (paper convention only).
    waviness : float
        ISO exponent ``w``; must be 2 for the paper convention.
    amplitudes : {"random", "deterministic"}
        Synthesis mode of the profiles (physical convention only), see
        :func:`generate_profile`.

    Returns
    -------
    numpy.ndarray, shape (m, 4)
        Heights in m, columns FL, FR, RL, RR.

    Notes
    -----
    **"physical"** (default for new studies). Two profiles, left ``hL`` and
    right ``hR``, from :func:`generate_profile` with the two children of
    ``numpy.random.SeedSequence(seed).spawn(2)`` (statistically independent
    tracks; a caller's SeedSequence is not advanced). Both cover road coordinates ``[0, D + wheelbase]`` with
    ``D = position[-1] - position[0]``: the rear axle starts at road
    coordinate 0 and the front axle one wheelbase ahead, so that the rear
    wheels roll over exactly the road the front wheels rolled over,
    including the first wheelbase (no padding or zero start)::

        s = position - position[0]
        FL = hL(s + wheelbase)   FR = hR(s + wheelbase)
        RL = hL(s)               RR = hR(s)

    Stops stop the excitation (``position`` stops) and the temporal spectrum
    at speed ``v`` is :func:`temporal_psd`. To avoid aliasing, the distance
    driven in one time step must not exceed half the shortest wavelength,
    ``1 / (2 n_max)`` (0.177 m for the default band; e.g. ``dt <= 4.9 ms`` at
    130 km/h); a coarser grid raises ``ValueError``. The profiles depend on
    ``D``: a different cycle gives a different road for the same seed.

    **"paper"** (reproduction of §2.4, Eqs. 44-45). One signal ``z(t)``::

        dz/dt = -2 pi f0 z + 2 pi n0 sqrt(G_d(n0) u(t)) w(t)

    Eq. 45 is printed without ``n0`` and with ``G_q = 2.56e-6``; since
    ``n0^2 G_d(n0) = 0.01 * 256e-6 = 2.56e-6`` this is the same equation
    with the ISO 8608 class C mean ``G_d(n0) = 256e-6 m^3`` (the book's
    deviations chapter, §2.4). Noise intensity: ``w(t)`` is taken as white noise of **one-sided
    PSD 1** (two-sided 1/2, ``E[w(t) w(t')] = delta(t - t')/2``). Then
    ``G_z(f) = n0^2 G_d(n0) u / (f^2 + f0^2)`` (:func:`paper_filter_psd`),
    which equals ISO 8608's ``G_d(f/u)/u`` for ``f >> f0``. (With the other
    reading of "unit white noise", ``E[w w'] = delta``, the PSD would be
    twice ISO 8608.)

    Discretisation is exact: between consecutive sample times the speed is
    linear (as on the caller's grid) and the SDE is integrated exactly,
    ``z_{k+1} = exp(-2 pi f0 h) z_k + sqrt(V_k) xi_k`` with the exact
    conditional variance
    ``V_k = K integral_0^h exp(-4 pi f0 (h - s)) u(t_k + s) ds``,
    ``K = (2 pi n0)^2 G_d(n0) / 2``. The process is sampled on the union of
    the time grid and the delayed times ``time - delays[i]`` (points closer
    than 1e-6 of the smallest step are merged), so the four wheels see
    exactly the same sample path, shifted by the fixed delays (exact on any
    grid). Start: the process starts at ``time[0] - max(delays)`` in its
    stationary state for the speed ``speed[0]``, held constant before
    ``time[0]``. When the cycle starts at rest (``speed[0] = 0``, as the WLTP
    does) the delayed signals are therefore exactly zero before they reach
    the first sample (``t < time[0] + delays[i]``). During a stop the
    excitation does not stop: ``z`` relaxes to zero with time constant
    ``1 / (2 pi f0) = 2.53 s`` (an artefact of Eq. 45, whose cut-off is
    temporal, not spatial). ``band``, ``wheelbase`` and ``amplitudes`` are
    not used by this convention.
    """
    conv = require_choice("wheel_input", wheel_input, WHEEL_INPUTS)
    t = require_increasing("time", time)
    pos = float_array("position", position)
    v = float_array("speed", speed)
    if pos.shape != t.shape or v.shape != t.shape:
        raise ValueError(
            f"time, position and speed must have the same length, got {t.shape}, "
            f"{pos.shape} and {v.shape}"
        )
    if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(v))):
        raise ValueError("position and speed must be finite")
    back = np.flatnonzero(np.diff(pos) < 0)
    if back.size:
        i = int(back[0])
        raise ValueError(
            f"position must be non-decreasing; position[{i}]={pos[i]!r} and "
            f"position[{i + 1}]={pos[i + 1]!r}"
        )
    neg = np.flatnonzero(v < 0)
    if neg.size:
        raise ValueError(f"speed must be non-negative; speed[{int(neg[0])}]={v[neg[0]]!r}")
    if v.size:
        from .cycles import _warn_implausible_speed

        _warn_implausible_speed("speed", float(v.max()))
    distance = float(pos[-1] - pos[0])
    integral = float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)))
    if abs(distance - integral) > 0.01 * max(distance, integral) + 1.0:
        raise ValueError(
            f"position and speed disagree: position advances {distance!r} m but the "
            f"integral of speed over time is {integral!r} m"
        )
    require_positive("track", track)
    return _wheel_inputs(
        t, pos, v, road_class=road_class, seed=seed, wheel_input=conv, wheelbase=wheelbase, band=band,
        delays=delays, paper_f0=paper_f0, waviness=waviness, amplitudes=amplitudes,
    )


def _wheel_inputs(time, position, speed, *, road_class="C", seed=0, wheel_input="physical", wheelbase=2.337,
                  band=RoadBand(), delays=PAPER_DELAYS, paper_f0=0.0628, waviness=2.0,
                  amplitudes="random", out=None):
    """:func:`wheel_inputs` without the checks of the time series against each other.

    For callers whose ``time``, ``position`` and ``speed`` are consistent by
    construction (:func:`ehsa.simulation.simulate` samples them from a
    validated :class:`~ehsa.cycles.DrivingCycle` on an increasing grid); the
    scalar arguments and the aliasing limit are still checked. ``out``, an
    ``(m, 4)`` float64 array (or a column slice of a wider one), receives the
    heights.
    """
    conv = require_choice("wheel_input", wheel_input, WHEEL_INPUTS)
    rc = _road_class_arg(road_class)
    _check_seed(seed)
    require_positive("wheelbase", wheelbase)
    _check_band(band)
    require_positive("waviness", waviness)
    if conv == "physical":
        return _physical_inputs(position, rc, seed, float(wheelbase), band, float(waviness), amplitudes, out)
    _check_paper_waviness(waviness)
    d = _check_delays(delays)
    f0 = require_positive("paper_f0", paper_f0)
    r = _paper_inputs(time, speed, rc, seed, d, f0)
    if out is None:
        return r
    out[...] = r
    return out


def _physical_inputs(pos, rc, seed, wheelbase, band, waviness, amplitudes, out=None):
    require_choice("amplitudes", amplitudes, AMPLITUDE_MODES)
    pos = readonly_view(pos)  # whatever the caller's flags: one signature of the kernels below
    limit = 0.5 / band.n_max
    if max_step(pos) > limit:
        step = np.diff(pos)
        i = int(np.argmax(step))
        raise ValueError(
            f"time grid too coarse for the road band: the vehicle advances {step[i]!r} m "
            f"between samples {i} and {i + 1}, more than half the shortest wavelength "
            f"1/(2 n_max)={limit!r} m (aliasing); refine the time step or lower band.n_max"
        )
    length = float(pos[-1] - pos[0]) + wheelbase
    out = np.empty((pos.size, 4)) if out is None else out

    dx = _DX_PER_SHORTEST_WAVELENGTH / band.n_max  # generate_profile's default

    def track(col, ss):
        # the heights of generate_profile(length, rc, ss, band, ...), without the RoadProfile
        height, _ = _profile_heights(length, rc, ss, band, dx, waviness, amplitudes)
        # front wheel at s + wheelbase, rear at s = pos - pos[0]: both in [0, length]
        # by construction (height_at's checks are not needed)
        interp_axles(height, dx, pos, wheelbase, out[:, col], out[:, col + 2])

    # The two tracks are independent (their own child seeds), so they can be
    # synthesised side by side: numpy's generator, scipy's FFT and the
    # interpolation kernel release the GIL. The result does not depend on it.
    _run_both(track, enumerate(_children(seed, 2)))
    return out


def _run_both(fn, args) -> None:
    """``fn(*a)`` for each ``a`` in ``args``: in two threads when numba may use two or more."""
    args = list(args)
    if numba.get_num_threads() < 2 or len(args) < 2:
        for a in args:
            fn(*a)
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=len(args)) as pool:
        for f in [pool.submit(fn, *a) for a in args]:
            f.result()


def _paper_inputs(t, v, rc, seed, delays, f0):
    dmax = float(delays.max())
    h_min = float(np.min(np.diff(t)))
    tol = 1e-6 * h_min
    t0 = t[0]
    pieces = [t] + [t - d for d in delays if d > 0.0] + [np.array([t0 - dmax])]
    allt = np.concatenate(pieces)
    order = np.argsort(allt, kind="stable")
    srt = allt[order]
    new_group = np.empty(srt.size, dtype=bool)
    new_group[0] = True
    new_group[1:] = np.diff(srt) > tol
    group = np.cumsum(new_group) - 1
    grid = srt[new_group]
    index = np.empty(allt.size, dtype=np.int64)
    index[order] = group
    # speed on the union grid: linear between caller samples, held before t0
    u = np.interp(grid, t, v)
    alpha = 2.0 * np.pi * f0
    K = (2.0 * np.pi * N0) ** 2 * rc.gd_n0 * 0.5
    h = np.diff(grid)
    x = 2.0 * alpha * h
    a = np.exp(-alpha * h)
    i0 = -np.expm1(-x) / (2.0 * alpha)
    i1 = (-np.expm1(-x) - x * np.exp(-x)) / (2.0 * alpha) ** 2
    ua, ub = u[:-1], u[1:]
    var = K * (ub * i0 - (ub - ua) / h * i1)
    sd = np.sqrt(np.maximum(var, 0.0))
    rng = np.random.default_rng(seed)
    xi = rng.standard_normal(grid.size)
    z0 = math.sqrt(K * u[0] / (2.0 * alpha)) * xi[0]
    z = ou_recursion(z0, a, sd, xi[1:])
    out = np.empty((t.size, 4))
    m = t.size
    offset = m
    for i, d in enumerate(delays):
        if d > 0.0:
            out[:, i] = z[index[offset : offset + m]]
            offset += m
        else:
            out[:, i] = z[index[:m]]
    return out


# --------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------
def _road_class_arg(value: str | RoadClass) -> RoadClass:
    return road_class(value)


def _check_band(band: Any) -> None:
    if not isinstance(band, RoadBand):
        raise ValueError(f"band must be a RoadBand, got {band!r}")


def _check_delays(delays: Any) -> np.ndarray:
    d = np.asarray(delays, dtype=float)
    if d.shape != (4,):
        raise ValueError(f"delays must have 4 values (FL, FR, RL, RR), got shape {d.shape}")
    for name, val in zip(_CORNERS, d):
        require_nonnegative(f"delays[{name}]", val)
    return d


def _check_paper_waviness(waviness: float) -> None:
    if require_finite("waviness", waviness) != 2.0:
        raise ValueError(
            f"the paper's Eq. 45 filter only represents waviness 2, got waviness={waviness!r}"
        )


def _check_seed(seed: Any) -> None:
    if isinstance(seed, np.random.SeedSequence):
        return
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative int or a SeedSequence, got {seed!r}")


def _children(seed: int | np.random.SeedSequence, count: int) -> list[np.random.SeedSequence]:
    """The first ``count`` children of ``SeedSequence(seed)``.

    Identical to ``SeedSequence(seed).spawn(count)`` but never mutates a
    caller's SeedSequence (``spawn`` advances its child counter, which would
    make a second call with the same object give a different road).
    """
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(int(seed))
    return [
        np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key + (i,), pool_size=ss.pool_size)
        for i in range(count)
    ]
