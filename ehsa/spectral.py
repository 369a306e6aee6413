"""Frequency-domain (spectral) estimates of the mean powers, without time simulation.

For a stationary road at constant speed ``v`` the wheel inputs have the
one-sided cross-spectral density matrix :math:`S(f)` of
:func:`ehsa.road.wheel_cross_spectrum`, and any two outputs ``a``, ``b`` of
the linear model have the mean product

.. math::

   E[y_a y_b] = \\int_0^\\infty \\mathrm{Re}\\,[H_a(f)\\, S(f)\\, H_b(f)^H]\\, df,
   \\qquad H(f) = C (j 2\\pi f I - A)^{-1} B + D.

Every mean power of :meth:`ehsa.simulation.SimulationResult.mean_powers` is a
linear combination of such products (:math:`R_e E[i^2]`, :math:`E[F v]`, …),
so it is obtained without simulating. This is the cross-check of the time
domain (they agree within the time average's statistical error, see the
tests) and the fast path for large sweeps.

Over a driving cycle the estimate is quasi-stationary: the mean over moving
time of the constant-speed means at the cycle's instantaneous speed (speed
distribution of :func:`cycle_mean_powers`). It ignores transients and the
pitch moment of accelerations, which are deterministic inputs, not road.

Implementation: :math:`H` is evaluated through the eigendecomposition of
:math:`A` (:math:`(CV)\\,\\mathrm{diag}(1/(j\\omega-\\lambda))\\,(V^{-1}B)`),
on a logarithmic grid of temporal frequency covering the road's band at that
speed (``n_freq`` points, default 2000, resolving the cable drive's lightly
damped cable mode).

A cycle at the cost of one speed
--------------------------------
The frequency response does not depend on speed; only the road's spectrum
does, and at speed :math:`v` it is a scaling of one spectrum: in the paper's
convention :math:`S_v(f) = v\\, S_1(f)` on a fixed frequency grid, and in the
physical one :math:`G(f, v) = G_d(f/v)/v` on the band :math:`[n_{min} v,
n_{max} v]`, with the rear wheels' delay :math:`L/v` a phase
:math:`e^{\\pm i 2\\pi f L/v}`. :meth:`SpectralModel.product_expectations`
therefore evaluates :math:`H` once, on one logarithmic grid spanning every
speed's band with the spacing of a single speed's grid (plus each band's two
edges), forms the speed-independent products of the responses, and weights
them per speed — the same trapezoidal rule as at one speed, on the same
spacing, so the cycle average agrees with the speed-by-speed evaluation to
its own quadrature's higher-order terms (below 1e-6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ._kernels_spectral import physical_factors
from .cycles import MOVING_SPEED
from .model import Model, assemble
from .powers import POWER_TERMS, PRODUCTS, coefficients, expected_products, product_pairs
from .road import PAPER_DELAYS, RoadBand, _check_band, _road_class_arg, _temporal_psd, wheel_cross_spectrum
from .vehicle import FullCar

__all__ = ["SpectralModel", "mean_powers_spectral", "cycle_mean_powers"]


@dataclass(frozen=True)
class SpectralModel:
    """A model prepared for fast frequency-response evaluation.

    Build with :meth:`from_model`; then :meth:`covariance` and
    :meth:`mean_powers` for any speed.
    """

    model: Model
    eigenvalues: np.ndarray
    cv: np.ndarray  # (p, n) C V for the selected outputs
    vib: np.ndarray  # (n, nr) V^-1 B for the road inputs
    d: np.ndarray  # (p, nr)
    labels: tuple

    @classmethod
    def from_model(cls, model: Model, labels=None) -> "SpectralModel":
        """Precompute the eigendecomposition; ``labels`` defaults to the outputs the powers need."""
        if labels is None:  # the outputs of every product of ehsa.powers whose expectation is not zero
            stems = dict.fromkeys(stem for p in PRODUCTS if not p.stationary_zero for stem in p.outputs)
            labels = [f"{stem}_{c}" for c in model.corners for stem in stems]
        idx = [model.output_index(lab) for lab in labels]
        lam, v = np.linalg.eig(model.A)
        cond = np.linalg.cond(v)
        if not np.isfinite(cond) or cond > 1e10:
            raise ValueError(f"eigenvector matrix of A is ill-conditioned (cond {cond:.3g}); spectral path refused")
        nr = len(model.corners)
        vib = np.linalg.solve(v, model.B[:, :nr])
        return cls(model, lam, model.C[idx] @ v, vib, model.D[idx][:, :nr], tuple(labels))

    def frequency_response(self, f) -> np.ndarray:
        """``H`` from the road inputs to the selected outputs, shape (nf, p, nroad).

        ``H(f) = sum_n (CV)[:, n] (V^-1 B)[n, :] / (j 2 pi f - lambda_n) + D``:
        one matrix product of the resolvents ``(nf, n)`` with the modal
        residues ``(n, p nroad)``.
        """
        s = 2j * np.pi * np.asarray(f, dtype=float)
        res = 1.0 / (s[:, None] - self.eigenvalues[None, :])  # (nf, n)
        p, nr = self.d.shape
        residues = (self.cv.T[:, :, None] * self.vib[:, None, :]).reshape(-1, p * nr)  # (n, p nr)
        return (res @ residues).reshape(-1, p, nr) + self.d[None]

    def covariance(self, speed: float, *, wheel_input="physical", road_class="C", band=None, n_freq=2000,
                   delays=PAPER_DELAYS, paper_f0=0.0628) -> pd.DataFrame:
        """Mean products :math:`E[y_a y_b]` of the selected outputs at constant ``speed`` (m/s)."""
        band = RoadBand() if band is None else band
        speed = _checked_speed(speed)
        p = len(self.labels)
        if speed == 0:
            return pd.DataFrame(np.zeros((p, p)), index=self.labels, columns=self.labels)
        if wheel_input == "physical":
            f_lo, f_hi = band.n_min * speed, band.n_max * speed
        else:  # the paper's filter has no band: integrate over the dynamics' range
            f_lo, f_hi = 1e-3, 2e3
        f = np.geomspace(f_lo, f_hi, n_freq)
        kw = dict(wheel_input=wheel_input, road_class=road_class, delays=delays, paper_f0=paper_f0)
        if wheel_input == "physical":
            kw.update(band=band, wheelbase=self._wheelbase())
        s = wheel_cross_spectrum(f, speed, **kw)
        nr = self.vib.shape[1]
        s = s[:, :nr, :nr] if nr == 4 else s[:, :1, :1]
        h = self.frequency_response(f)
        # Re[H S H^H] integrated by the trapezoidal rule: weights w_k, then one contraction
        w = np.empty_like(f)
        df = np.diff(f)
        w[0], w[-1] = 0.5 * df[0], 0.5 * df[-1]
        w[1:-1] = 0.5 * (df[:-1] + df[1:])
        hs = np.matmul(h, s)
        hs *= w[:, None, None]
        # np.tensordot(hs, h.conj(), axes=([0, 2], [0, 2])): the same product of the same two matrices, with the
        # conjugate written once in the layout the product reads (tensordot copies it twice)
        hc = np.conjugate(h.transpose(0, 2, 1), out=np.empty((n_freq, nr, p), dtype=h.dtype))
        cov = np.dot(hs.transpose(1, 0, 2).reshape(p, n_freq * nr), hc.reshape(n_freq * nr, p)).real
        return pd.DataFrame(cov, index=self.labels, columns=self.labels)

    def product_expectations(self, speeds, *, wheel_input="physical", road_class="C", band=None, n_freq=2000,
                             delays=PAPER_DELAYS, paper_f0=0.0628) -> np.ndarray:
        """The expectations of every corner's products (:data:`ehsa.powers.PRODUCTS`) at several constant speeds.

        Parameters
        ----------
        speeds : array_like
            m/s, >= 0 (0 gives zeros).
        wheel_input, road_class, band, n_freq, delays, paper_f0
            As in :meth:`covariance`.

        Returns
        -------
        ndarray (nspeed, ncorner, len(PRODUCTS))
            ``E[product]`` of each corner (0 for a product flagged
            ``stationary_zero``): with :func:`ehsa.powers.coefficients`, the
            mean powers of :meth:`mean_powers` at each speed.

        Notes
        -----
        The frequency response is evaluated once (see the module notes), and
        only the products of two outputs that the products need
        (:func:`ehsa.powers.product_pairs`) are formed. In the paper's
        convention, on the fixed grid of :meth:`covariance`, every
        expectation is proportional to the speed. In the physical one, on the
        logarithmic grid ``n_min v_lo r^j`` with the ratio ``r`` of one
        speed's ``n_freq`` points over ``[n_min v, n_max v]``, ``v_lo`` the
        lowest positive speed, and at every band's two edges; speed ``v``
        integrates, by the trapezoidal rule, over its band's edges and the
        grid points between them, ``Re[H_a S H_b^H] = G(f, v) (α(f) + Re(e^{i
        2 pi f L/v} β(f)))`` with ``α, β`` the speed-independent products of
        the two outputs' responses (``_physical_factors``: left and right
        tracks independent, rear = front delayed by ``L/v``).
        """
        band = RoadBand() if band is None else band
        v = np.asarray(speeds, dtype=float).reshape(-1)
        if np.any(~np.isfinite(v)) or np.any(v < 0):
            raise ValueError(f"speeds must be finite and >= 0 m/s, got {speeds!r}")
        corners = self.model.corners
        expansion = [product_pairs(c) for c in corners]
        pairs = sorted({tuple(sorted((self.labels.index(a), self.labels.index(b))))
                        for terms in expansion for t in terms for a, b, _ in t})
        ia, ib = (np.array(x, dtype=int) for x in zip(*pairs))
        where = {pair: k for k, pair in enumerate(pairs)}
        e_pairs = np.zeros((v.size, len(pairs)))  # E[y_a y_b] per speed and pair
        moving = v > 0
        nr = self.vib.shape[1]
        if moving.any() and wheel_input == "physical":
            vm = v[moving]
            r = (band.n_max / band.n_min) ** (1.0 / (n_freq - 1))
            f_lo, f_hi = band.n_min * vm.min(), band.n_max * vm.max()
            grid = f_lo * r ** np.arange(int(np.ceil(np.log(f_hi / f_lo) / np.log(r))) + 1)
            lo_edges, hi_edges = band.n_min * vm, band.n_max * vm  # each speed's band, as covariance() has it
            f = np.concatenate([grid, lo_edges, hi_edges])
            h = self.frequency_response(f)
            alpha, beta = _physical_factors(h, ia, ib)
            wheelbase = self._wheelbase()
            rc = _road_class_arg(road_class)  # temporal_psd's checks, once for every speed
            _check_band(band)
            # per speed, the trapezoidal weights times the road's PSD over its band's edges and the grid between
            wr = np.zeros((vm.size, f.size))
            wc = np.zeros((vm.size, f.size), dtype=complex) if beta is not None else None  # with the delay's phase
            for k, speed in enumerate(vm):
                inner = np.nonzero((grid > lo_edges[k]) & (grid < hi_edges[k]))[0]
                idx = np.concatenate([[grid.size + k], inner, [grid.size + vm.size + k]])
                fk = f[idx]
                df = np.diff(fk)
                w = np.empty_like(fk)
                w[0], w[-1] = 0.5 * df[0], 0.5 * df[-1]
                w[1:-1] = 0.5 * (df[:-1] + df[1:])
                g = w * _temporal_psd(fk, speed, rc, band, 2.0)
                wr[k, idx] = g
                if wc is not None:
                    wc[k, idx] = g * np.exp(2j * np.pi * fk * (wheelbase / speed))
            values = wr @ alpha.T
            if wc is not None:  # Re(wc beta) = Re wc Re beta - Im wc Im beta
                values += wc.real @ beta[0].T - wc.imag @ beta[1].T
            e_pairs[moving] = values
        elif moving.any():  # the paper's spectrum is proportional to the speed on a speed-independent grid
            f = np.geomspace(1e-3, 2e3, n_freq)
            s1 = wheel_cross_spectrum(f, 1.0, wheel_input=wheel_input, road_class=road_class, delays=delays,
                                      paper_f0=paper_f0)
            s1 = s1[:, :nr, :nr] if nr == 4 else s1[:, :1, :1]
            h = self.frequency_response(f)
            df = np.diff(f)
            w = np.empty_like(f)
            w[0], w[-1] = 0.5 * df[0], 0.5 * df[-1]
            w[1:-1] = 0.5 * (df[:-1] + df[1:])
            hs = np.matmul(h[:, ia], s1) * w[:, None, None]  # (nf, npair, nroad)
            unit = np.einsum("fki,fki->k", hs, h[:, ib].conj()).real
            e_pairs[moving] = v[moving][:, None] * unit[None, :]
        out = np.zeros((v.size, len(corners), len(PRODUCTS)))
        for j, terms in enumerate(expansion):
            for k, t in enumerate(terms):
                for a, b, wgt in t:
                    key = tuple(sorted((self.labels.index(a), self.labels.index(b))))
                    out[:, j, k] += wgt * e_pairs[:, where[key]]
        return out

    def _wheelbase(self) -> float:
        veh = self.model.vehicle
        return veh.wheelbase if isinstance(veh, FullCar) else 2.337

    def mean_powers(self, speed: float, **kw) -> pd.DataFrame:
        """Mean powers per corner at constant speed, W (columns :data:`ehsa.powers.POWER_TERMS`)."""
        cov = self.covariance(speed, **kw)
        return _powers_from_cov(self.model, cov)


def _physical_factors(h: np.ndarray, ia: np.ndarray, ib: np.ndarray):
    """``α, β`` with ``Re[H_a S H_b^H] = G (α + Re(e^{iφ} β))`` for the physical convention's ``S``.

    :func:`ehsa.road.wheel_cross_spectrum` (physical): ``S = G`` on the
    diagonal, ``S[FL, RL] = S[FR, RR] = G e^{iφ}`` and their conjugates
    below, every other entry 0, ``φ = 2 pi f L / v`` (a quarter car: ``S =
    G``). So ``α = Re sum_i H_a,i conj(H_b,i)`` and ``β = H_a,FL conj(H_b,RL)
    + H_a,FR conj(H_b,RR) + conj(H_a,RL) H_b,FL + conj(H_a,RR) H_b,FR``.
    ``h`` (nf, p, nroad) the responses, ``ia, ib`` the two outputs of each
    pair. Returns ``α`` (npair, nf) and ``β`` as its real and imaginary
    parts (None for a quarter car).
    """
    if h.shape[2] == 1:
        return (h.real[:, ia, 0] * h.real[:, ib, 0] + h.imag[:, ia, 0] * h.imag[:, ib, 0]).T, None
    alpha, beta_re, beta_im = physical_factors(np.ascontiguousarray(h), ia, ib)
    return alpha, (beta_re, beta_im)


def _checked_speed(speed) -> float:
    """``speed`` (m/s) as a float: a real number >= 0, with a warning above a plausible road speed."""
    from ._validation import require_nonnegative
    from .cycles import _warn_implausible_speed

    if isinstance(speed, (bool, np.bool_)) or not isinstance(speed, (int, float, np.integer, np.floating)):
        raise TypeError(f"speed must be a number (m/s), got {speed!r} ({type(speed).__name__})")
    v = require_nonnegative("speed", speed)
    _warn_implausible_speed("speed", v)
    return v


def _powers_from_cov(model: Model, cov: pd.DataFrame) -> pd.DataFrame:
    """The power terms of every corner from the covariance of its outputs (:mod:`ehsa.powers`)."""
    rows = [coefficients(info) @ expected_products(cov, info.corner) for info in model.corner_info]
    return pd.DataFrame(rows, columns=list(POWER_TERMS), index=pd.Index(model.corners, name="corner"))


def mean_powers_spectral(vehicle, devices, speed: float, *, road_class="C", wheel_input="physical",
                         band=None, n_freq=2000, pitch_from_acceleration=True) -> pd.DataFrame:
    """Mean powers per corner at constant ``speed`` (m/s) from the road spectrum, W.

    Same columns as :meth:`ehsa.simulation.SimulationResult.mean_powers`
    (without the energy columns).

    Raises
    ------
    TypeError, ValueError
        A ``speed`` that is not a number or is negative (a speed above 70 m/s
        warns: most likely km/h), a ``pitch_from_acceleration`` that is not a bool.
    """
    from ._validation import require_bool

    _checked_speed(speed)
    require_bool("pitch_from_acceleration", pitch_from_acceleration)
    model = assemble(vehicle, devices, pitch_from_acceleration=pitch_from_acceleration)
    return SpectralModel.from_model(model).mean_powers(
        speed, road_class=road_class, wheel_input=wheel_input, band=band, n_freq=n_freq
    )


def cycle_mean_powers(vehicle, devices, cycle, *, road_class="C", wheel_input="physical", band=None,
                      n_speeds=24, n_freq=2000) -> pd.DataFrame:
    """Quasi-stationary mean powers over the moving time of ``cycle``, W.

    The constant-speed means are computed at ``n_speeds`` speeds spanning the
    cycle's moving speeds (Chebyshev nodes, plus 0 where P = 0), interpolated
    with a cubic spline in speed and averaged over the cycle's speed samples
    at 10 Hz (moving samples only, as the time domain's ``moving_only``).
    The constant-speed means come from one evaluation of the frequency
    response (:meth:`SpectralModel.product_expectations`): the cost of one
    speed, where the speed-by-speed evaluation costs ``n_speeds + 1``.
    """
    from scipy.interpolate import CubicSpline

    from .cycles import DrivingCycle

    if not isinstance(cycle, DrivingCycle):
        raise TypeError(f"cycle must be a DrivingCycle, got {type(cycle).__name__}")
    model = assemble(vehicle, devices)
    sm = SpectralModel.from_model(model)
    t = np.arange(cycle.time[0], cycle.time[-1], 0.1)
    v = cycle.speed_at(t)
    v = v[v > MOVING_SPEED]
    if v.size == 0:
        raise ValueError(f"cycle {cycle.name!r} never moves: no moving-time mean exists")
    vmax = float(v.max())
    k = np.arange(n_speeds)
    nodes = np.sort(0.5 * vmax * (1 - np.cos(np.pi * (k + 0.5) / n_speeds)))
    nodes = np.concatenate([[0.0], nodes, [vmax]])
    expected = sm.product_expectations(nodes, road_class=road_class, wheel_input=wheel_input, band=band,
                                       n_freq=n_freq)  # (nspeed, ncorner, nproducts)
    T = np.array([coefficients(info) for info in model.corner_info])  # (ncorner, nterms, nproducts)
    powers = np.einsum("ctp,scp->stc", T, expected)  # (nspeed, nterms, ncorner)
    mean = CubicSpline(nodes, powers, axis=0)(v).mean(axis=0)  # every term and corner in one spline
    out = {term: mean[k] for k, term in enumerate(POWER_TERMS)}
    return pd.DataFrame(out, index=pd.Index(model.corners, name="corner"))
