"""Exact, fast discrete-time propagation of continuous LTI systems.

The assembled vehicle + harvester models are continuous linear
time-invariant systems

.. math::

    \\dot x = A x + B u, \\qquad y = C x + D u

with ``n`` ≈ 18–26 states, ``m`` = 5 inputs, ``p`` ≈ 30–60 outputs, driven by
records of 0.5–2 million uniform samples.  This module discretizes them
exactly for an input that is linear between samples (first-order hold, the
same definition as :func:`scipy.signal.lsim` with its default
``interp=True``) and propagates the recursion far faster than ``lsim`` while
agreeing with it to 1e-11 or better (largest per-channel deviation relative to
the channel's range, :func:`max_relative_deviation`).

Array layout
------------
Time runs along axis 0: ``u`` has shape ``(N, m)``, ``y`` ``(N, p)`` and the
states ``x`` ``(N, n)`` (one row per sample), as :func:`scipy.signal.lsim`
returns them.  Unlike ``lsim`` nothing is squeezed: ``y`` is always 2-D.

Discretization
--------------
With the input linear between samples, ``u(t_k + s) = u_k + s (u_{k+1} -
u_k) / dt``, the exact solution over one step is

.. math::

    x_{k+1} = \\Phi x_k + \\Gamma_0 u_k + \\Gamma_1 u_{k+1},

obtained (Van Loan) from the exponential of the block matrix
``[[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]``: ``Φ`` is its top-left block,
``Γ1`` the top-right block and ``Γ0`` the top-middle block minus ``Γ1``.
:func:`discretize_foh` builds that matrix, transposes it and calls
:func:`scipy.linalg.expm` exactly as ``scipy.signal.lsim`` (scipy 1.17,
``scipy/signal/_ltisys.py``) does, so ``Φ, Γ0, Γ1`` are the very matrices
``lsim`` iterates with.

Propagation
-----------
:func:`propagate` evaluates the recursion in modal (real block-diagonal)
form, ``O(n)`` per sample, when the eigenvector matrix is well conditioned
(``cond(T) <= max_cond``, default 1e5), otherwise on the full state; the
record is cut into time chunks propagated in parallel and joined exactly by
superposition (a one-pass variant with the free responses of the chunks'
start states when the modes decay fast enough). The chunking depends on
``N`` only, so the result is bit-identical for any number of threads. The
compiled kernels are in ``ehsa._kernels_lti``; the book's chapter "How the
simulator works" gives the reasoning and ``benchmarks/README.md`` the
measurements.

Examples
--------
>>> import numpy as np
>>> A = np.array([[-2.0]]); B = np.array([[2.0]]); C = np.array([[1.0]]); D = np.array([[0.0]])
>>> t = np.linspace(0.0, 10.0, 1001)
>>> y, x = simulate_lti(A, B, C, D, t, np.ones((t.size, 1)))
>>> round(float(y[-1, 0]), 6)   # steady state -C A^-1 B + D = 1
1.0
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ._kernels_lti import chunks, free_corrections, modal_power_into
from ._validation import readonly_view, require_array, require_choice, require_positive

__all__ = [
    "DiscreteFOH",
    "ModalForm",
    "discretize_foh",
    "propagate",
    "simulate_lti",
    "validate_state_space",
    "require_stable",
    "max_relative_deviation",
    "DEFAULT_MAX_COND",
    "STABILITY_RTOL",
]

#: Largest condition number of the modal transform accepted by ``method="modal"``
#: (``"auto"`` falls back to the full-state recursion above it).
DEFAULT_MAX_COND = 1e5

#: Relative tolerance of :func:`require_stable` (see there).
STABILITY_RTOL = 1e-10

_METHODS = ("auto", "modal", "loop")


# --------------------------------------------------------------------------- validation


def _as_matrix(name: str, value) -> np.ndarray:
    return require_array(name, value, 2)


def validate_state_space(A, B, C, D) -> None:
    """Check that ``(A, B, C, D)`` form a consistent, finite state-space model.

    Parameters
    ----------
    A, B, C, D : array_like
        State matrix ``(n, n)``, input matrix ``(n, m)``, output matrix
        ``(p, n)`` and feedthrough ``(p, m)``.  All must be 2-D (a single
        input or output is a column or row matrix, not a vector).

    Raises
    ------
    ValueError
        Naming the offending matrix, e.g. ``"B has 4 rows but A is 18x18"``.
    """
    A = _as_matrix("A", A)
    B = _as_matrix("B", B)
    C = _as_matrix("C", C)
    D = _as_matrix("D", D)
    n = A.shape[0]
    if A.shape[1] != n or n == 0:
        raise ValueError(f"A must be square and non-empty, got shape {A.shape[0]}x{A.shape[1]}")
    if B.shape[0] != n:
        raise ValueError(f"B has {B.shape[0]} rows but A is {n}x{n}")
    if B.shape[1] == 0:
        raise ValueError("B has no columns: the model needs at least one input")
    if C.shape[1] != n:
        raise ValueError(f"C has {C.shape[1]} columns but A is {n}x{n}")
    if C.shape[0] == 0:
        raise ValueError("C has no rows: the model needs at least one output")
    if D.shape != (C.shape[0], B.shape[1]):
        raise ValueError(
            f"D is {D.shape[0]}x{D.shape[1]} but C has {C.shape[0]} rows and "
            f"B has {B.shape[1]} columns (D must be {C.shape[0]}x{B.shape[1]})"
        )


def require_stable(A, name: str = "A", *, rtol: float = STABILITY_RTOL) -> np.ndarray:
    """Raise unless every eigenvalue of ``A`` has a clearly negative real part.

    Parameters
    ----------
    A : array_like
        Square state matrix of a continuous-time system.
    name : str
        Name used in the error message.
    rtol : float
        ``A`` is refused when ``max Re λ >= -rtol · max(1, ‖A‖₁)``.  The margin
        makes eigenvalues that are zero in exact arithmetic (a missing spring,
        a free rigid-body mode, an integrator) fail even when rounding puts
        them at ``-1e-13``: their computed real parts are of order
        ``eps·‖A‖`` (simple) or ``±sqrt(eps)·‖A‖`` (Jordan block), both above
        the margin.  With the default ``1e-10`` and ``‖A‖₁ ≈ 1e4`` (a stiff
        electrical pole) a real mode would need a time constant beyond
        ``1e6`` s to be refused while stable.

    Returns
    -------
    numpy.ndarray
        The eigenvalues of ``A``.

    Raises
    ------
    ValueError
        Listing the offending eigenvalue(s).
    """
    A = _as_matrix(name, A)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"{name} must be square, got shape {A.shape[0]}x{A.shape[1]}")
    rtol = require_positive("rtol", rtol)
    lam = np.linalg.eigvals(A)
    tol = rtol * max(1.0, float(np.linalg.norm(A, 1)))
    bad = lam[lam.real >= -tol]
    if bad.size:
        shown = ", ".join(f"{z.real:.6g}{z.imag:+.6g}j" for z in bad[:8])
        more = f" (and {bad.size - 8} more)" if bad.size > 8 else ""
        raise ValueError(
            f"{name} is not asymptotically stable: eigenvalue(s) {shown}{more} have real part "
            f">= -{tol:.3g} (rtol={rtol:g} times max(1, ||{name}||_1))"
        )
    return lam


def max_relative_deviation(y, y_ref) -> float:
    """Largest per-channel deviation of ``y`` from ``y_ref``, relative to the channel's range.

    ``max_j max_k |y[k, j] − y_ref[k, j]| / max_k |y_ref[k, j]|`` (time along
    axis 0).  A channel that is identically zero in ``y_ref`` is scaled by the
    largest magnitude of the whole of ``y_ref`` instead (by 1 if that is zero
    too).  This is the "relative agreement" used in the tests and benchmarks:
    pointwise relative error is meaningless at zero crossings.
    """
    y = np.asarray(y, dtype=float)
    r = np.asarray(y_ref, dtype=float)
    if y.shape != r.shape:
        raise ValueError(f"y has shape {y.shape} but y_ref has shape {r.shape}")
    if r.ndim == 1:
        y, r = y[:, None], r[:, None]
    scale = np.max(np.abs(r), axis=0)
    overall = float(np.max(scale)) if scale.size else 0.0
    scale = np.where(scale > 0.0, scale, overall if overall > 0.0 else 1.0)
    return float(np.max(np.max(np.abs(y - r), axis=0) / scale))


# --------------------------------------------------------------------------- discretization


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class ModalForm:
    """Real block-diagonal (modal) form ``Φ = T Λ T⁻¹`` of a discrete step matrix.

    Modal coordinates are ordered ``[real modes | Re of pairs | Im of pairs]``:
    ``lam_real`` holds the real eigenvalues, and each complex pair
    ``σ ± iω`` acts on its ``(a, b)`` coordinates as
    ``a' = σ a + ω b``, ``b' = σ b − ω a``.

    Attributes
    ----------
    T, T_inv : numpy.ndarray
        Real transform (columns: eigenvectors, complex ones split into real
        and imaginary parts, each complex vector scaled to unit 2-norm) and
        its inverse.
    lam_real, sigma, omega : numpy.ndarray
        Real eigenvalues; real and imaginary parts (ω > 0) of the complex pairs.
    cond : float
        2-norm condition number of ``T``.
    """

    T: np.ndarray
    T_inv: np.ndarray
    lam_real: np.ndarray
    sigma: np.ndarray
    omega: np.ndarray
    cond: float

    @property
    def Lambda(self) -> np.ndarray:
        """The real block-diagonal matrix ``Λ`` (dense, for checks)."""
        nr, nc = self.lam_real.size, self.sigma.size
        L = np.zeros((nr + 2 * nc, nr + 2 * nc))
        L[np.arange(nr), np.arange(nr)] = self.lam_real
        a = nr + np.arange(nc)
        b = nr + nc + np.arange(nc)
        L[a, a] = self.sigma
        L[b, b] = self.sigma
        L[a, b] = self.omega
        L[b, a] = -self.omega
        return L


def _modal_form(Phi: np.ndarray) -> ModalForm:
    lam, V = scipy.linalg.eig(Phi)
    V = V / np.linalg.norm(V, axis=0)
    real_idx, pair_idx = [], []
    i, n = 0, lam.size
    while i < n:
        if lam[i].imag == 0.0:
            real_idx.append(i)
            i += 1
        else:
            # LAPACK returns each conjugate pair consecutively, positive imaginary part first.
            if i + 1 >= n or lam[i + 1] != np.conj(lam[i]) or lam[i].imag < 0:
                raise np.linalg.LinAlgError("eigenvalues of Phi are not in conjugate pairs")
            pair_idx.append(i)
            i += 2
    real_idx = np.asarray(real_idx, dtype=int)
    pair_idx = np.asarray(pair_idx, dtype=int)
    T = np.hstack([V[:, real_idx].real, V[:, pair_idx].real, V[:, pair_idx].imag])
    if T.shape[1] != n:  # pragma: no cover - guarded by the pairing loop
        raise np.linalg.LinAlgError("modal transform is not square")
    cond = float(np.linalg.cond(T))
    if not np.isfinite(cond):
        T_inv = np.full_like(T, np.nan)
    else:
        T_inv = np.linalg.inv(T)
    return ModalForm(
        T=_frozen(T),
        T_inv=_frozen(T_inv),
        lam_real=_frozen(lam[real_idx].real),
        sigma=_frozen(lam[pair_idx].real),
        omega=_frozen(lam[pair_idx].imag),
        cond=cond,
    )


@dataclass(frozen=True, eq=False)
class DiscreteFOH:
    """Exact first-order-hold discretization of a continuous LTI system.

    ``x[k+1] = Phi x[k] + Gamma0 u[k] + Gamma1 u[k+1]`` and
    ``y[k] = C x[k] + D u[k]`` hold exactly at the samples when ``u`` is
    linear between them (zero-order hold is the special case of a constant
    ``u``: then ``Gamma0 + Gamma1`` is the ZOH input matrix).

    Attributes
    ----------
    Phi : numpy.ndarray
        ``(n, n)`` step matrix ``exp(A dt)``.
    Gamma0, Gamma1 : numpy.ndarray
        ``(n, m)`` input matrices for the samples at the start and end of a step.
    dt : float
        Sampling interval, s.
    C, D : numpy.ndarray
        ``(p, n)`` output and ``(p, m)`` feedthrough matrices (unchanged).
    """

    Phi: np.ndarray
    Gamma0: np.ndarray
    Gamma1: np.ndarray
    dt: float
    C: np.ndarray
    D: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "dt", require_positive("dt", self.dt))
        Phi = _as_matrix("Phi", self.Phi)
        G0 = _as_matrix("Gamma0", self.Gamma0)
        G1 = _as_matrix("Gamma1", self.Gamma1)
        C = _as_matrix("C", self.C)
        D = _as_matrix("D", self.D)
        n = Phi.shape[0]
        if Phi.shape != (n, n) or n == 0:
            raise ValueError(f"Phi must be square and non-empty, got shape {Phi.shape}")
        if G0.shape[0] != n:
            raise ValueError(f"Gamma0 has {G0.shape[0]} rows but Phi is {n}x{n}")
        if G1.shape != G0.shape:
            raise ValueError(f"Gamma1 is {G1.shape[0]}x{G1.shape[1]} but Gamma0 is {G0.shape[0]}x{G0.shape[1]}")
        if C.shape[1] != n:
            raise ValueError(f"C has {C.shape[1]} columns but Phi is {n}x{n}")
        if D.shape != (C.shape[0], G0.shape[1]):
            raise ValueError(f"D is {D.shape[0]}x{D.shape[1]} but must be {C.shape[0]}x{G0.shape[1]}")
        for name, arr in (("Phi", Phi), ("Gamma0", G0), ("Gamma1", G1), ("C", C), ("D", D)):
            object.__setattr__(self, name, _frozen(arr))

    @property
    def n(self) -> int:
        """Number of states."""
        return self.Phi.shape[0]

    @property
    def m(self) -> int:
        """Number of inputs."""
        return self.Gamma0.shape[1]

    @property
    def p(self) -> int:
        """Number of outputs."""
        return self.C.shape[0]

    @functools.cached_property
    def modal(self) -> ModalForm:
        """Real modal form of ``Phi`` (computed once, on first use)."""
        return _modal_form(self.Phi)

    @functools.cached_property
    def _kernels_full(self):
        """Matrices of the full-state recursion in the shifted state ``ξ = x − Γ1 u``."""
        Phi, G0, G1, C, D = self.Phi, self.Gamma0, self.Gamma1, self.C, self.D
        Hs = Phi @ G1 + G0  # ξ' = Φ ξ + Hs u
        My = np.hstack([C, D + C @ G1])  # y = [C, D + C Γ1] [ξ; u]
        Mx = np.hstack([np.eye(self.n), G1])  # x = ξ + Γ1 u
        return _KernelMats(
            HsT=_cT(Hs), PhiT=_cT(Phi), MyT=_cT(My), MxT=_cT(Mx), shift=_frozen(G1), to_state=None
        )

    @functools.cached_property
    def _kernels_modal(self):
        """Matrices of the modal recursion in shifted modal coordinates ``ξ = T⁻¹x − H1 u``."""
        mf = self.modal
        T, Ti = mf.T, mf.T_inv
        H0 = Ti @ self.Gamma0
        H1 = Ti @ self.Gamma1
        Hs = mf.Lambda @ H1 + H0
        Cm = self.C @ T
        My = np.hstack([Cm, self.D + Cm @ H1])
        Mx = np.hstack([T, T @ H1])
        return _KernelMats(HsT=_cT(Hs), PhiT=None, MyT=_cT(My), MxT=_cT(Mx), shift=_frozen(H1), to_state=Ti)


@dataclass(frozen=True, eq=False)
class _KernelMats:
    HsT: np.ndarray  # (m, n): forcing rows f_k = u_k @ HsT
    PhiT: np.ndarray | None  # (n, n): full-state step, ξ'_i = sum_j PhiT[j, i] ξ_j (loop only)
    MyT: np.ndarray  # (n + m, p): y_k = [ξ_k, u_k] @ MyT
    MxT: np.ndarray  # (n + m, n): x_k = [ξ_k, u_k] @ MxT
    shift: np.ndarray  # (n, m): ξ_0 = to_state @ x_0 − shift @ u_0
    to_state: np.ndarray | None  # (n, n) or None (identity)


def _cT(M: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(np.asarray(M, dtype=float).T)
    out.setflags(write=False)
    return out


@functools.cache
def _blas_controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def _expm_one_blas_thread(M: np.ndarray) -> np.ndarray:
    """:func:`scipy.linalg.expm` with the BLAS libraries limited to one thread for the call.

    ``expm`` ends with a linear solve whose triangular solves wake
    OpenBLAS's threads, which then busy-wait ≈ 0.1 s of CPU after the call
    returns, even for an 8×8 matrix: right before a two-thread propagation
    they take a core from it. One thread costs the small matrices of a
    vehicle model nothing. The limit is process-wide for the duration of the
    call (≈ 0.5 ms) and restored afterwards.
    """
    with _blas_controller().limit(limits=1, user_api="blas"):
        return scipy.linalg.expm(M)


def discretize_foh(A, B, C, D, dt) -> DiscreteFOH:
    """Exact first-order-hold discretization, identical to ``scipy.signal.lsim``'s.

    Parameters
    ----------
    A, B, C, D : array_like
        Continuous state-space matrices, shapes ``(n, n)``, ``(n, m)``,
        ``(p, n)``, ``(p, m)``.
    dt : float
        Sampling interval, s.

    Returns
    -------
    DiscreteFOH

    Notes
    -----
    Van Loan's block exponential, built and evaluated exactly as in
    ``scipy.signal.lsim`` (``interp=True``)::

        M = [[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]       # (n+2m) square
        E = expm(M.T)                                      # lsim's row-vector form
        Phi = E[:n, :n].T
        Gamma1 = E[n+m:, :n].T
        Gamma0 = E[n:n+m, :n].T - Gamma1

    Evaluating ``expm`` of the transpose (rather than transposing ``expm(M)``)
    keeps the rounding identical to ``lsim``'s.
    """
    validate_state_space(A, B, C, D)
    dt = require_positive("dt", dt)
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = B.shape
    M = np.vstack(
        [
            np.hstack([A * dt, B * dt, np.zeros((n, m))]),
            np.hstack([np.zeros((m, n + m)), np.identity(m)]),
            np.zeros((m, n + 2 * m)),
        ]
    )
    expMT = _expm_one_blas_thread(M.T)
    Phi = expMT[:n, :n].T
    Gamma1 = expMT[n + m :, :n].T
    Gamma0 = expMT[n : n + m, :n].T - Gamma1
    return DiscreteFOH(Phi=Phi, Gamma0=Gamma0, Gamma1=Gamma1, dt=dt, C=C, D=D)


# --------------------------------------------------------------------------- propagation

#: Samples per time chunk: ``N/8`` clipped to [_MIN_CHUNK, _CHUNK], so that
#: short records still spread over the threads.  A function of N only (not of
#: the thread count), so the result is bit-identical on any number of threads.
_CHUNK = 32768
_MIN_CHUNK = 4096


def _chunk_length(N: int) -> int:
    return int(min(_CHUNK, max(_MIN_CHUNK, -(-N // 8))))


#: One-pass scheme (modal form): the record is cut into _ONE_PASS_CHUNKS
#: chunks (a function of N only), each propagated once from its start state
#: (zero for all but the first), then corrected by the free response of its
#: true start state over the decay horizon. Used when that horizon is at most
#: 1/_ONE_PASS_MIN_RATIO of a chunk; otherwise the two-pass scheme.
_ONE_PASS_CHUNKS = 8
_ONE_PASS_MIN_RATIO = 4
#: Neglected free response, relative to the start state it comes from.
_DECAY_TOL = 1e-22


def _decay_horizon(mf: "ModalForm") -> float:
    """Samples after which every mode's free response is below ``_DECAY_TOL`` (inf if not decaying)."""
    mags = np.concatenate([np.abs(mf.lam_real), np.hypot(mf.sigma, mf.omega)])
    r = float(mags.max()) if mags.size else 0.0
    if r == 0.0:
        return 1.0
    if not r < 1.0:
        return math.inf
    return math.ceil(math.log(_DECAY_TOL) / math.log(r))


def _modal_power(mf: "ModalForm", v: np.ndarray, k: int) -> np.ndarray:
    """``Λ^k v`` in modal coordinates (binary powering of each eigenvalue).

    Compiled (``ehsa._kernels_lti.modal_power_into``), so that the streaming
    pass, which computes the chunks' start states as it walks, gets the same
    bits on any machine.
    """
    pw, mu_r, mu_i = _modal_powers(mf, k)
    out = np.empty(v.shape[0])
    modal_power_into(pw, mu_r, mu_i, np.ascontiguousarray(v, dtype=float), out)
    return out


def _modal_powers(mf: "ModalForm", k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The factors of :func:`_modal_power`: ``λ^k`` of the real modes and ``μ = (σ + iω)^k`` (real, imaginary)."""
    pw = np.array([float(lam) ** k for lam in mf.lam_real], dtype=float)
    mu = np.array([_cpow(complex(a, b), k) for a, b in zip(mf.sigma, mf.omega)], dtype=complex)
    return _frozen(pw), _frozen(mu.real), _frozen(mu.imag)


#: Rows per block inside a chunk: small enough for the block buffers to stay in
#: L1/L2 and for OpenBLAS to treat each product as a single-thread call.
_BLOCK = 128


# Read-only placeholders for the arguments the other method uses: all matrices
# handed to the kernels are read-only, so each kernel compiles one signature only.
_DUMMY_1D = _frozen(np.zeros(0))
_DUMMY_2D = _frozen(np.zeros((1, 1)))


def _cpow(z: complex, k: int) -> complex:
    """``z**k`` by binary powering (k >= 0)."""
    result = 1.0 + 0.0j
    while k:
        if k & 1:
            result *= z
        z *= z
        k >>= 1
    return result


def _chunk_start_states(disc: DiscreteFOH, modal: bool, ends: np.ndarray, xi0: np.ndarray, L: int) -> np.ndarray:
    """Superpose: s[c+1] = (step matrix)^L s[c] + ends[c], with s[0] = ξ0."""
    nchunk = ends.shape[0]
    st = np.empty_like(ends)
    st[0] = xi0
    if nchunk == 1:
        return st
    if modal:
        mf = disc.modal
        for c in range(1, nchunk):
            st[c] = _modal_power(mf, st[c - 1], L) + ends[c - 1]
    else:
        P = np.linalg.matrix_power(disc.Phi, L)
        for c in range(1, nchunk):
            st[c] = P @ st[c - 1] + ends[c - 1]
    return st


def _resolve_method(disc: DiscreteFOH, method: str, max_cond: float) -> str:
    require_choice("method", method, _METHODS)
    if method == "loop":
        return "loop"
    try:
        cond = disc.modal.cond
    except np.linalg.LinAlgError:
        cond = np.inf
    if cond <= max_cond:
        return "modal"
    if method == "modal":
        raise ValueError(
            f"method='modal' refused: the modal transform of Phi has condition number {cond:.3g} "
            f"> max_cond={max_cond:.3g} (nearly defective eigenvalues); use method='loop' or 'auto'"
        )
    return "loop"


def propagate(
    disc: DiscreteFOH,
    u,
    x0=None,
    *,
    method: str = "auto",
    return_states: bool = False,
    return_final_state: bool = False,
    max_cond: float = DEFAULT_MAX_COND,
    out: np.ndarray | None = None,
):
    """Propagate the discrete FOH recursion over a uniformly sampled input.

    Parameters
    ----------
    disc : DiscreteFOH
        Discretized model (from :func:`discretize_foh`).
    u : array_like
        Input samples, shape ``(N, m)`` (time along axis 0); a 1-D array is
        accepted when ``m == 1``.  The input is taken as linear between
        samples (first-order hold).
    x0 : array_like, optional
        State at the first sample, shape ``(n,)``; zeros by default.
    method : {"auto", "modal", "loop"}
        ``"modal"``: decoupled 1st/2nd-order recursions in real modal
        coordinates (refused if the modal transform's condition number exceeds
        ``max_cond``); ``"loop"``: full-state recursion; ``"auto"``: modal when
        well conditioned, else loop.  See the module docstring.
    return_states : bool
        Also return the states ``x``, shape ``(N, n)``.
    return_final_state : bool
        Also return the state at the last sample, shape ``(n,)`` (cheap: use
        it instead of ``return_states`` to continue a simulation in pieces).
    max_cond : float
        Largest accepted condition number of the modal transform.
    out : numpy.ndarray, optional
        C-contiguous float64 array of shape ``(N, p)`` to write ``y`` into
        (e.g. a row slice of a larger preallocated output), saving the
        allocation and a copy.

    Returns
    -------
    y : numpy.ndarray
        Outputs, shape ``(N, p)`` (``out`` itself when given).
    x : numpy.ndarray
        States, shape ``(N, n)``; only when ``return_states`` is true.
    x_final : numpy.ndarray
        State at the last sample; only when ``return_final_state`` is true.

    Notes
    -----
    ``x[0] = x0``, ``x[k+1] = Φ x[k] + Γ0 u[k] + Γ1 u[k+1]``,
    ``y[k] = C x[k] + D u[k]`` — the recursion of ``scipy.signal.lsim``.
    The result is bit-identical for any number of numba threads.
    """
    plan = _plan(disc, u, x0, method, max_cond)
    n, m, p, N = disc.n, disc.m, disc.p, plan.N
    u = plan.u
    if out is not None:
        if not isinstance(out, np.ndarray) or out.dtype != np.float64 or out.shape != (N, p):
            raise ValueError(f"out must be a float64 array of shape {(N, p)}, got {getattr(out, 'shape', out)!r}")
        if not out.flags.c_contiguous or not out.flags.writeable:
            raise ValueError("out must be C-contiguous and writeable")
    km = plan.km
    y = np.empty((N, p)) if out is None else out
    x = np.empty((N, n)) if return_states else np.empty((0, n))
    last = np.empty(n + m)
    args = plan.kernel_args
    if plan.one_pass:
        # one pass from zero start states, then the free response of the true ones
        ends = np.empty((plan.starts.size, n))
        chunks(*args, True, bool(return_states), u, plan.starts, plan.pass_starts, y, x, ends, last, _BLOCK)
        true = plan.true_starts(ends)
        free_corrections(plan.lam_r, plan.sig, plan.om, km.MyT, km.MxT, bool(return_states), plan.starts, N, true,
                         plan.horizon, y, x, _BLOCK)
        plan.correct_last(last, true)
    else:
        ends = np.zeros((plan.starts.size, n))
        if plan.starts.size > 1:
            chunks(*args, False, False, u, plan.starts, ends, y, x, ends, last, _BLOCK)
        st0 = plan.true_starts(ends)
        chunks(*args, True, bool(return_states), u, plan.starts, st0, y, x, ends, last, _BLOCK)
    result = [y]
    if return_states:
        x[0] = plan.x0  # exact, rather than ξ0 + shift·u0 recomputed
        result.append(x)
    if return_final_state:
        result.append(plan.final_state(last))
    return result[0] if len(result) == 1 else tuple(result)


@dataclass(frozen=True, eq=False)
class _Plan:
    """How :func:`propagate` evaluates one record: the method, the chunks, the scheme and their matrices.

    One definition for :func:`propagate` and for the streaming pass of
    :func:`ehsa.simulation.simulate` (``keep_states=False``), which walks the
    same chunks in the same blocks with the same kernels, so that both give
    the same bits.
    """

    disc: DiscreteFOH
    u: np.ndarray  # (N, m) read-only, C-contiguous
    x0: np.ndarray  # (n,)
    modal: bool
    km: "_KernelMats"
    lam_r: np.ndarray
    sig: np.ndarray
    om: np.ndarray
    PhiT: np.ndarray
    xi0: np.ndarray  # the shifted (modal) start state
    one_pass: bool  # one pass plus free responses, else two passes
    starts: np.ndarray  # first sample of each chunk (int64)
    L: int  # samples per chunk
    horizon: int  # samples of free response added to each chunk but the first (one-pass only)

    @property
    def N(self) -> int:
        return self.u.shape[0]

    @property
    def kernel_args(self) -> tuple:
        """The first arguments of ``ehsa._kernels_lti.chunks``."""
        return (self.km.HsT, self.lam_r, self.sig, self.om, self.PhiT, self.modal, self.km.MyT, self.km.MxT)

    @property
    def pass_starts(self) -> np.ndarray:
        """The state each chunk is propagated from in the pass that writes the outputs, one-pass scheme.

        Chunk 0 from ξ0, every other chunk from zero (its free response is added afterwards).
        """
        st0 = np.zeros((self.starts.size, self.disc.n))
        st0[0] = self.xi0
        return st0

    def true_starts(self, ends: np.ndarray) -> np.ndarray:
        """The true start state of every chunk from the end states of the chunks propagated without them.

        One-pass scheme: ``ends`` of chunks propagated from :attr:`pass_starts`
        (chunk 0's end is already true). Two-pass scheme: ``ends`` of chunks
        propagated from zero (all but the last).
        """
        n = self.disc.n
        if self.one_pass:
            true = _chunk_start_states(self.disc, self.modal, ends, np.zeros(n), self.L)
            true[0] = self.xi0
            return true
        return _chunk_start_states(self.disc, self.modal, ends, self.xi0, self.L)

    def correct_last(self, last: np.ndarray, true: np.ndarray) -> None:
        """Add to the last sample's row (one-pass scheme) the free response of its chunk's true start state."""
        j = self.N - 1 - int(self.starts[-1])  # the final sample's offset in the last chunk
        if self.starts.size > 1:
            last[: self.disc.n] += _modal_power(self.disc.modal, true[-1], j)

    def final_state(self, last: np.ndarray) -> np.ndarray:
        """The state at the last sample from its row ``[ξ, u]``."""
        return self.x0.copy() if self.N == 1 else last @ self.km.MxT


def _plan(disc: DiscreteFOH, u, x0, method: str, max_cond: float) -> _Plan:
    """Check the arguments of :func:`propagate` and choose how to evaluate the record (:class:`_Plan`)."""
    if not isinstance(disc, DiscreteFOH):
        raise ValueError(f"disc must be a DiscreteFOH, got {type(disc).__name__}")
    n, m = disc.n, disc.m
    u = np.asarray(u, dtype=float)
    if u.ndim == 1 and m == 1:
        u = u[:, None]
    if u.ndim != 2 or u.shape[1] != m:
        raise ValueError(f"u must have shape (N, {m}) (time along axis 0), got {u.shape}")
    N = u.shape[0]
    if N == 0:
        raise ValueError("u has no samples")
    # a finite sum proves every sample finite (any inf or nan makes it inf or nan);
    # only then is the elementwise search needed
    if not np.isfinite(np.sum(u)) and not np.all(np.isfinite(u)):
        k = int(np.argwhere(~np.isfinite(u))[0, 0])
        raise ValueError(f"u must be finite, but row {k} is {u[k]!r}")
    u = readonly_view(u)  # one kernel signature whatever the caller's flags
    if x0 is None:
        x0 = np.zeros(n)
    else:
        x0 = np.asarray(x0, dtype=float).reshape(-1)
        if x0.shape != (n,):
            raise ValueError(f"x0 must have {n} elements (one per state), got {x0.size}")
        if not np.all(np.isfinite(x0)):
            raise ValueError("x0 must be finite")
    max_cond = require_positive("max_cond", max_cond)
    modal = _resolve_method(disc, method, max_cond) == "modal"
    if modal:
        km = disc._kernels_modal
        mf = disc.modal
        lam_r, sig, om = mf.lam_real, mf.sigma, mf.omega
        PhiT = _DUMMY_2D
        xi0 = km.to_state @ x0 - km.shift @ u[0]
    else:
        km = disc._kernels_full
        lam_r = sig = om = _DUMMY_1D
        PhiT = km.PhiT
        xi0 = x0 - km.shift @ u[0]
    horizon = _decay_horizon(disc.modal) if modal else math.inf
    L = -(-N // _ONE_PASS_CHUNKS)
    one_pass = bool(modal and N >= 2 * _ONE_PASS_CHUNKS and horizon * _ONE_PASS_MIN_RATIO <= L)
    if not one_pass:
        L = _chunk_length(N)
    starts = np.arange(0, N, L, dtype=np.int64)
    return _Plan(disc=disc, u=u, x0=x0, modal=modal, km=km, lam_r=lam_r, sig=sig, om=om, PhiT=PhiT, xi0=xi0,
                 one_pass=one_pass, starts=starts, L=int(L), horizon=int(horizon) if one_pass else 0)


def simulate_lti(A, B, C, D, t, u, x0=None, *, check_stable: bool = True, rtol_t: float = 1e-6, **kw):
    """Simulate a continuous LTI system over uniform samples (first-order-hold input).

    Parameters
    ----------
    A, B, C, D : array_like
        Continuous state-space matrices.
    t : array_like
        Sample times, s, shape ``(N,)``, uniformly spaced: every ``t[k]`` must
        lie within ``rtol_t · dt`` of ``t[0] + k·dt`` with
        ``dt = (t[-1] − t[0]) / (N − 1)``.
    u : array_like
        Inputs, shape ``(N, m)``.
    x0 : array_like, optional
        State at ``t[0]`` (zeros by default).  Note: ``scipy.signal.lsim``
        takes ``X0`` at ``t = 0`` and propagates it with zero input to
        ``t[0] > 0``; here ``x0`` is the state at the first sample.
    check_stable : bool
        Refuse an ``A`` that is not asymptotically stable (:func:`require_stable`).
    rtol_t : float
        Tolerance of the uniform-spacing check, relative to ``dt``.
    **kw
        Passed to :func:`propagate` (``method``, ``max_cond``).

    Returns
    -------
    y : numpy.ndarray
        Outputs, shape ``(N, p)``.
    x : numpy.ndarray
        States, shape ``(N, n)``.
    """
    validate_state_space(A, B, C, D)
    if check_stable:
        require_stable(A, "A")
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t must be a 1-D array of at least 2 sample times, got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("t must be finite")
    N = t.size
    dt = (t[-1] - t[0]) / (N - 1)
    if not dt > 0:
        raise ValueError(f"t must be increasing, got t[0]={t[0]!r} and t[-1]={t[-1]!r}")
    rtol_t = require_positive("rtol_t", rtol_t)
    dev = np.abs(t - (t[0] + dt * np.arange(N)))
    k = int(np.argmax(dev))
    if dev[k] > rtol_t * dt:
        raise ValueError(
            f"t is not uniformly spaced: t[{k}]={t[k]!r} is {dev[k]:.3g} s off the uniform grid "
            f"of step dt={dt!r} (tolerance {rtol_t:g}·dt)"
        )
    u = np.asarray(u, dtype=float)
    if u.ndim == 0 or u.shape[0] != N:
        raise ValueError(f"u has {u.shape[0] if u.ndim else 0} rows but t has {N} samples")
    disc = discretize_foh(A, B, C, D, dt)
    return propagate(disc, u, x0, return_states=True, **kw)
