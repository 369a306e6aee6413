"""Compiled kernels of :mod:`ehsa.lti`: the discrete recursion of a time chunk, chunks in parallel.

Layout: the (shifted) state ξ of one step and the input u_k are kept side by
side in a row ``S[r] = [ξ_k, u_k]`` of a block buffer, so that the output (and
state) maps of a whole block are one small BLAS product ``S @ MyT`` written
straight into ``y``. The forcing ``Hs u_k`` of a block is also one BLAS
product. Only the recursion itself is a numba loop. Why it is organised so:
the book's chapter "How the simulator works".

``fastmath={"contract"}`` lets LLVM fuse ``a*b+c`` into FMA instructions (no
reassociation, no approximations): results stay deterministic.
"""

from __future__ import annotations

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

_FM = {"contract"}


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (LLVM's ``llvm.fma.f64``), for float64 ``a``, ``b``, ``c``."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(f64, [f64, f64, f64]), "llvm.fma.f64")
        return builder.call(fn, args)

    return sig, codegen


@numba.njit(cache=True, boundscheck=False, nogil=True)
def modal_power_into(pw_r, mu_r, mu_i, v, out):  # pragma: no cover - compiled
    """``out = Λ^k v`` in modal coordinates, from the powers ``pw_r`` (real modes) and ``mu_r + i mu_i`` (pairs).

    A pair's coordinates ``(a, b)`` advance as ``z = a − i b`` times ``μ``,
    each part with one fused multiply-add, written out (the arithmetic numpy's
    complex product has used for :func:`ehsa.lti._modal_power`), so the
    chunks' start states are the same bits in :func:`ehsa.lti.propagate` and
    in the streaming pass. Compiled without ``fastmath``: nothing else fuses.
    """
    nr = pw_r.shape[0]
    nc = mu_r.shape[0]
    for j in range(nr):
        out[j] = pw_r[j] * v[j]
    for q in range(nc):
        a = v[nr + q]
        nb = -v[nr + nc + q]  # z = a + i nb
        out[nr + q] = _fma(mu_r[q], a, -(mu_i[q] * nb))
        out[nr + nc + q] = -_fma(mu_r[q], nb, mu_i[q] * a)


# The step kernels index with unsigned integers (while loops): numba then emits
# no negative-index wraparound code and LLVM vectorizes the row copies; measured
# 25 -> 17.5 ms per 900 000 modal steps with stored rows (n = 22).
_U = numba.uint64


@numba.njit(cache=True, boundscheck=False, nogil=True, inline="always")
def free_block(Z, st, nb, lam_r, sig, om):  # pragma: no cover - compiled
    """``Z[:nb]``: the modal state ``st`` and its next ``nb - 1`` free steps (no input); ``st`` ends ``nb`` steps on.

    Real modes decay by ``lam_r``, each complex pair ``(a, b)`` turns by
    ``(sig, om)``: the free response that the one-pass scheme adds to a
    chunk's first rows (inlined in numba's IR, so each caller keeps its own
    arithmetic flags).
    """
    n = st.shape[0]
    nr = lam_r.shape[0]
    npair = sig.shape[0]
    for r in range(nb):
        for j in range(n):
            Z[r, j] = st[j]
        for j in range(nr):
            st[j] = lam_r[j] * st[j]
        for q in range(npair):
            ia = nr + q
            ib = nr + npair + q
            a = st[ia]
            b = st[ib]
            st[ia] = sig[q] * a + om[q] * b
            st[ib] = sig[q] * b - om[q] * a


@numba.njit(cache=True, boundscheck=False, nogil=True, inline="always")
def store_row(S, r, st, u, k, n, m):  # pragma: no cover - compiled
    """``S[r] = [st, u[k]]``: the row of the block buffer that the output products read."""
    one = _U(1)
    j = _U(0)
    while j < n:
        S[r, j] = st[j]
        j += one
    j = _U(0)
    while j < m:
        S[r, n + j] = u[k, j]
        j += one


@numba.njit(cache=True, boundscheck=False, nogil=True, inline="always")
def copy_row(dst, src):  # pragma: no cover - compiled
    """``dst[:] = src`` for two 1-D arrays of one length, element by element.

    A slice assignment from an array makes numba compile its shape-mismatch
    error, whose message (str, join and repr of the shapes) costs seconds of
    a kernel's first compile; the loop is the same copy.
    """
    for j in range(src.shape[0]):
        dst[j] = src[j]


@numba.njit(cache=True, boundscheck=False, nogil=True, inline="always")
def add_rows(dst, r0, src, nr):  # pragma: no cover - compiled
    """``dst[r0 : r0 + nr] += src[:nr]`` for two 2-D arrays of one width, element by element (as :func:`copy_row`)."""
    for r in range(nr):
        for j in range(src.shape[1]):
            dst[r0 + r, j] += src[r, j]


@numba.njit(cache=True, boundscheck=False, fastmath=_FM, nogil=True)
def modal_steps(F, lam_r, sig, om, u, k0, k1, st, S, store):
    """Advance the modal state ``st`` over samples k0..k1-1 (optionally storing [ξ_k, u_k] rows)."""
    one = _U(1)
    n = _U(st.shape[0])
    m = _U(u.shape[1])
    nr = _U(lam_r.shape[0])
    nc = _U(sig.shape[0])
    k = _U(k0)
    kend = _U(k1)
    r = _U(0)
    while k < kend:
        if store:
            store_row(S, r, st, u, k, n, m)
        j = _U(0)
        while j < nr:
            st[j] = lam_r[j] * st[j] + F[r, j]
            j += one
        q = _U(0)
        while q < nc:
            ia = nr + q
            ib = nr + nc + q
            a = st[ia]
            b = st[ib]
            st[ia] = sig[q] * a + om[q] * b + F[r, ia]
            st[ib] = sig[q] * b - om[q] * a + F[r, ib]
            q += one
        k += one
        r += one


@numba.njit(cache=True, boundscheck=False, fastmath=_FM, nogil=True)
def full_steps(F, PhiT, u, k0, k1, st, nxt, S, store):
    """Advance the full state ``st`` over samples k0..k1-1 (optionally storing [ξ_k, u_k] rows)."""
    one = _U(1)
    n = _U(st.shape[0])
    m = _U(u.shape[1])
    k = _U(k0)
    kend = _U(k1)
    r = _U(0)
    while k < kend:
        if store:
            store_row(S, r, st, u, k, n, m)
        i = _U(0)
        while i < n:
            nxt[i] = F[r, i]
            i += one
        j = _U(0)
        while j < n:
            s = st[j]
            i = _U(0)
            while i < n:
                nxt[i] += PhiT[j, i] * s
                i += one
            j += one
        i = _U(0)
        while i < n:
            st[i] = nxt[i]
            i += one
        k += one
        r += one


@numba.njit(cache=True, boundscheck=False, fastmath=_FM, parallel=True)
def chunks(HsT, lam_r, sig, om, PhiT, modal, MyT, MxT, outputs, want_x, u, starts, st0, y, x, ends, last, bs):
    """Propagate every time chunk, the chunks in parallel (one kernel for both passes).

    ``outputs`` false (pass 1): start each chunk but the last from zero and
    write its end state to ``ends[c]``.  ``outputs`` true (pass 2): start chunk
    c from ``st0[c]`` and write y (and x when ``want_x``) block by block;
    ``last`` receives the row [ξ, u] of the final sample.
    """
    N, m = u.shape
    n = HsT.shape[1]
    nchunk = starts.shape[0]
    ntask = nchunk if outputs else nchunk - 1
    for c in numba.prange(ntask):
        st = st0[c].copy() if outputs else np.zeros(n)
        nxt = np.empty(n)
        F = np.empty((bs, n))
        S = np.empty((bs, n + m))
        lo = starts[c]
        hi = starts[c + 1] if c + 1 < nchunk else N
        for k0 in range(lo, hi, bs):
            k1 = min(hi, k0 + bs)
            nb = k1 - k0
            np.dot(u[k0:k1], HsT, F[:nb])
            if modal:
                modal_steps(F, lam_r, sig, om, u, k0, k1, st, S, outputs)
            else:
                full_steps(F, PhiT, u, k0, k1, st, nxt, S, outputs)
            if outputs:
                np.dot(S[:nb], MyT, y[k0:k1])
                if want_x:
                    np.dot(S[:nb], MxT, x[k0:k1])
                if k1 == N:
                    copy_row(last, S[nb - 1])
        copy_row(ends[c], st)


@numba.njit(cache=True, boundscheck=False, fastmath=_FM, parallel=True)
def free_corrections(lam_r, sig, om, MyT, MxT, want_x, starts, N, S, H, y, x, bs):
    """Add the free response of each chunk's true start state to its first ``H`` rows.

    Chunk c >= 1 was propagated from a zero state; its true start state is
    ``S[c]``, whose free response ``Λ^j S[c]`` (no input) is added to the
    outputs of its rows ``starts[c] + j``, ``j < H``, through the ξ-rows of
    ``MyT`` (and ``MxT``). Beyond ``H`` it is below 1e-22 of ``S[c]``.
    """
    n = S.shape[1]
    nchunk = starts.shape[0]
    for c in numba.prange(1, nchunk):
        st = S[c].copy()
        Z = np.empty((bs, n))
        Zy = np.empty((bs, MyT.shape[1]))
        Zx = np.empty((bs, MxT.shape[1]))
        lo = starts[c]
        hi = min(lo + H, starts[c + 1] if c + 1 < nchunk else N)
        for k0 in range(lo, hi, bs):
            k1 = min(hi, k0 + bs)
            nb = k1 - k0
            free_block(Z, st, nb, lam_r, sig, om)
            np.dot(Z[:nb], MyT[:n], Zy[:nb])
            add_rows(y, k0, Zy, nb)
            if want_x:
                np.dot(Z[:nb], MxT[:n], Zx[:nb])
                add_rows(x, k0, Zx, nb)


@numba.njit(cache=True, boundscheck=False, fastmath=_FM, parallel=True)
def chunk_ends(HsT, lam_r, sig, om, PhiT, modal, u, starts, st0, ends, ntask, bs):
    """End state of chunks ``0 .. ntask - 1``, each propagated from ``st0[c]`` without storing anything.

    The recursion of :func:`chunks` (same forcing products, same steps), so
    the ends are bit-identical to the ones :func:`chunks` writes: the first
    pass of a streaming evaluation, which needs every chunk's true start
    state before it walks the record once in order.
    """
    N, m = u.shape
    n = HsT.shape[1]
    nchunk = starts.shape[0]
    for c in numba.prange(ntask):
        st = st0[c].copy()
        nxt = np.empty(n)
        F = np.empty((bs, n))
        S = np.empty((1, n + m))
        lo = starts[c]
        hi = starts[c + 1] if c + 1 < nchunk else N
        for k0 in range(lo, hi, bs):
            k1 = min(hi, k0 + bs)
            nb = k1 - k0
            np.dot(u[k0:k1], HsT, F[:nb])
            if modal:
                # np.bool_, not the literal False: the steps' one signature for every caller (the note in
                # ehsa/_kernels_simulation.py)
                modal_steps(F, lam_r, sig, om, u, k0, k1, st, S, np.bool_(False))
            else:
                full_steps(F, PhiT, u, k0, k1, st, nxt, S, np.bool_(False))
        copy_row(ends[c], st)
