"""Compiled kernels of :mod:`ehsa.simulation`: every metric of a run in one pass over its states.

Every metric of :class:`~ehsa.simulation.SimulationResult` (mean powers,
energies, ride metrics with the W_k weighting and the vibration dose value,
the energy audit) is a sum, a mean square or a peak of a few outputs
``y = C x + D u``, or of their W_k-weighted values. One block routine,
:func:`accumulate`, computes all of them for 64 consecutive samples at a
time: per sample only the ~30 outputs they need, from the nonzero entries
of their rows of ``C`` and ``D`` (a few hundred multiply-adds instead of the
~1,000 of the full output map), and the weighting filter's recursion
(:class:`ehsa.metrics.DiscreteWeighting`). It is driven either over a stored
state trajectory (:func:`trajectory_pass`) or straight from the propagation,
chunk by chunk, without a state history (:func:`streaming_pass`); both walk
the samples in the same order with the same arithmetic, so they give the same
bits. How it is organised and why: the book's chapter "How the simulator
works".
"""

from __future__ import annotations

import numba
import numpy as np

from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

from ._kernels_lti import _fma, add_rows, copy_row, free_block, full_steps, modal_power_into, modal_steps

# A compiled callee is compiled once per signature, and numba types a constant argument (``0``, ``True``) or a
# counter that starts at ``0`` by its literal value on its way to a signature: a call with ``g0 = 0; while ...:
# f(g0); g0 += L`` compiles ``f`` for ``Literal[int](0)`` and for ``int64``, the first never run, and every
# callee of ``f`` that the argument reaches twice as well (what it cost: benchmarks/README.md). Hence
# ``np.int64(0)`` for such counters and variables or ``np.bool_`` for flags: one signature per callee
# (tests/test_warmup.py checks the kernels' calls).


@intrinsic
def _load_acquire(typingctx, arr, i):
    """``arr[i]`` of an int64 array, an atomic load with acquire ordering (the pipeline's progress counters)."""
    sig = types.int64(arr, i)

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [args[1]])
        return builder.load_atomic(ptr, ordering="acquire", align=8)

    return sig, codegen


@intrinsic
def _store_release(typingctx, arr, i, v):
    """``arr[i] = v`` of an int64 array, an atomic store with release ordering."""
    sig = types.void(arr, i, v)

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [args[1]])
        builder.store_atomic(args[2], ptr, ordering="release", align=8)
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _yield_cpu(typingctx):
    """``sched_yield()``: a waiting task gives its core away (the machine may be shared)."""
    sig = types.int32()

    def codegen(context, builder, signature, args):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(32), []), "sched_yield")
        return builder.call(fn, [])

    return sig, codegen
from ._kernels_metrics import weighting_step

#: Outputs per corner read by the kernel, in its row order (the drive's only where a corner needs them).
PASS_OUTPUTS = ("current", "strut_velocity", "device_force", "tire_force", "strut_displacement",
                "drive_velocity", "drive_acceleration")
#: Products per corner the kernel sums: those of :data:`ehsa.powers.PRODUCTS`, in that order, of the current
#: i, strut velocity v, device force f, drive velocity v_d and acceleration a_d.
PASS_PRODUCTS = ("i^2", "v^2", "f v", "i v_d", "(v - v_d)^2", "a_d v_d")
#: Samples per block of the kernel, and partial sums per sum.
LANES = 64
#: Entries of the kernel's integer layout (``lay``): corners, power outputs per corner (the first ``ng`` of
#: :data:`PASS_OUTPUTS`), acceleration channels, first wheel-velocity row, pitch-velocity row (-1: none),
#: first acceleration-channel row (3 rows per channel: acceleration, its rate, its feedthrough of the
#: inputs), column of the longitudinal acceleration in the inputs (-1: none).
LAYOUT = ("nc", "ng", "nacc", "row_wheel_velocity", "row_pitch_velocity", "row_acceleration", "col_accel_x")
#: Sums per acceleration channel: of a², of a_w² and of a_w⁴.
CHANNEL_SUMS = ("a^2", "a_w^2", "a_w^4")


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def accumulate(x, r0, L, u, k0, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt,
               wl, ws, wo, wf, wc, wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb,
               aw):
    """Add samples ``k0 .. k0 + L - 1`` (``L <= LANES``, ``k0`` a multiple of ``LANES``) to the pass's sums.

    ``x[r0 + kk]`` is the state of sample ``k0 + kk`` (a stored trajectory or
    a block buffer), ``u`` (N, m) the inputs, ``weight`` (N,) 1.0 where the
    vehicle moves and 0.0 elsewhere. Output ``q`` is ``sum_e xv[e] x[k, xi[e]]
    + sum_e uv[e] u[k, ui[e]]`` over the entries of row ``q`` (CSR: ``xp``,
    ``up``); rows are laid out as :data:`LAYOUT` says: row ``g * nc + j`` is
    quantity ``g`` of :data:`PASS_OUTPUTS` at corner ``j``, then the wheel
    velocities, the pitch velocity, and three rows per acceleration channel.
    ``s0`` (nc,): the strut displacements at the start; ``kt`` (nc,) the tyre
    stiffnesses; ``acoef`` the pitch moment per unit longitudinal acceleration
    (-m_s h, or 0); ``wl, ws, wo, wf, wc, wr`` the weighting filter
    (:class:`ehsa.metrics.DiscreteWeighting`: modal eigenvalues, forcing,
    output, rest state).

    Accumulators (``LANES`` partial sums each, one per lane ``k mod LANES``):
    ``part`` the products of :data:`PASS_PRODUCTS` over all samples (row
    ``p * nc + j``), then over the moving ones, then the squared tyre force
    and travel; ``peak`` the largest |travel|; ``chan`` (nacc, 3, LANES) the
    sums of :data:`CHANNEL_SUMS`, ``chanpk`` the largest |a|; ``road`` (nc,
    LANES) the road's work on each tyre, step ``k -> k + 1`` in lane ``k mod
    LANES`` (trapezoid with its Euler-Maclaurin end correction: per step the
    road velocity is constant and the tyre force has slope ``k_t (r' - z_u')``);
    ``accin`` the pitch moment's power. Carried from block to block: ``wst``
    (nacc, nw) the filter states, ``carry`` (nacc, 3) the last sample's
    acceleration data and ``carry_t`` (nc, 3) its tyre force, wheel velocity
    and road height. Products of a drive output are 0 when ``ng``
    leaves it out.

    Samples are transposed into small buffers so that every operation runs
    along the block (SIMD) and only over the nonzero entries of ``C`` and
    ``D``; each sum is kept as ``LANES`` partial sums, added at the end: that
    vectorizes without reordering any addition, and bounds the rounding.
    The filter's recursion is sequential, on the modal form (one rotation per
    pole pair and sample).
    """
    block_outputs(x, r0, L, u, k0, xp, xi, xv, up, ui, uv, xt, ut, y)
    accumulate_rows(y, ut, L, k0, weight, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc, wr, part, peak, chan, chanpk,
                    road, accin, wst, carry, carry_t, q, wb, aw)


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def block_outputs(x, r0, L, u, k0, xp, xi, xv, up, ui, uv, xt, ut, y):
    """The rows of :func:`accumulate` for samples ``k0 .. k0 + L - 1``: ``y[q, :L]``, and ``xt``, ``ut`` transposed."""
    n = x.shape[1]
    m = u.shape[1]
    nq = xp.shape[0] - 1
    for kk in range(L):
        for s in range(n):
            xt[s, kk] = x[r0 + kk, s]
        for s in range(m):
            ut[s, kk] = u[k0 + kk, s]
    for q_ in range(nq):
        yq = y[q_]
        for kk in range(L):
            yq[kk] = 0.0
        # four entries per walk along the block (one load and store of the row instead of four), added in the
        # same order as one at a time
        e = xp[q_]
        e1 = xp[q_ + 1]
        while e + 4 <= e1:
            c0, c1, c2, c3 = xv[e], xv[e + 1], xv[e + 2], xv[e + 3]
            x0, x1, x2, x3 = xt[xi[e]], xt[xi[e + 1]], xt[xi[e + 2]], xt[xi[e + 3]]
            for kk in range(L):
                t = yq[kk] + c0 * x0[kk]
                t = t + c1 * x1[kk]
                t = t + c2 * x2[kk]
                yq[kk] = t + c3 * x3[kk]
            e += 4
        while e < e1:
            c = xv[e]
            xs = xt[xi[e]]
            for kk in range(L):
                yq[kk] += c * xs[kk]
            e += 1
        for e in range(up[q_], up[q_ + 1]):
            c = uv[e]
            us = ut[ui[e]]
            for kk in range(L):
                yq[kk] += c * us[kk]


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def accumulate_rows(y, ut, L, k0, weight, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc, wr, part, peak, chan, chanpk,
                    road, accin, wst, carry, carry_t, q, wb, aw):
    """:func:`accumulate` from the block's rows ``y`` and transposed inputs ``ut`` (:func:`block_outputs`)."""
    nc = lay[0]
    ng = lay[1]
    nacc = lay[2]
    rwv = lay[3]
    rpv = lay[4]
    racc = lay[5]
    acol = lay[6]
    npr = len(PASS_PRODUCTS)
    mov = npr * nc  # first row of the moving sums
    ride = 2 * npr * nc
    w = weight[k0 : k0 + L]
    # one loop per pair of sums (over all samples, over the moving ones): few enough arrays per loop for the
    # compiler to vectorize it along the block
    for j in range(nc):
        yi, yv, yf, yt, ys = y[j], y[nc + j], y[2 * nc + j], y[3 * nc + j], y[4 * nc + j]
        _pair_sq(yi, w, L, part[j], part[mov + j])
        _pair_sq(yv, w, L, part[nc + j], part[mov + nc + j])
        _pair_prod(yf, yv, w, L, part[2 * nc + j], part[mov + 2 * nc + j])
        tt = part[ride + j]
        for kk in range(L):
            t = yt[kk]
            tt[kk] += t * t
        ss, pk = part[ride + nc + j], peak[j]
        sj = s0[j]
        for kk in range(L):
            d = ys[kk] - sj
            ss[kk] += d * d
            pk[kk] = max(pk[kk], abs(d))
        if ng > 5:
            yvd = y[5 * nc + j]
            _pair_prod(yi, yvd, w, L, part[3 * nc + j], part[mov + 3 * nc + j])
            cab, cabm = part[4 * nc + j], part[mov + 4 * nc + j]
            for kk in range(L):
                p = (yv[kk] - yvd[kk]) * (yv[kk] - yvd[kk])
                cab[kk] += p
                cabm[kk] += w[kk] * p
        if ng > 6:
            _pair_prod(y[6 * nc + j], y[5 * nc + j], w, L, part[5 * nc + j], part[mov + 5 * nc + j])
    # acceleration channels: unweighted sums and peaks, then the weighting filter
    for ch in range(nacc):
        ya = y[racc + 3 * ch]
        a2 = chan[ch, 0]
        apk = chanpk[ch]
        for kk in range(L):
            a = ya[kk]
            a2[kk] += a * a
            apk[kk] = max(apk[kk], abs(a))
        weighted_block(ya, y[racc + 3 * ch + 1], y[racc + 3 * ch + 2], L, k0, dt, wl, ws, wo, wf, wc, wr, wst[ch],
                       carry[ch], q, wb, aw)
        w2 = chan[ch, 1]
        w4 = chan[ch, 2]
        for kk in range(L):
            t = aw[kk] * aw[kk]
            w2[kk] += t
            w4[kk] += t * t
    # energy audit: the road's work on the tyres, the pitch moment's power
    c12 = dt / 12.0
    for j in range(nc):
        yf = y[3 * nc + j]
        yz = y[rwv + j]
        uj = ut[j]
        rd = road[j]
        ktj = kt[j]
        for kk in range(1, L):
            rd[kk - 1] += (uj[kk] - uj[kk - 1]) * (0.5 * (yf[kk - 1] + yf[kk]) + c12 * ktj * (yz[kk] - yz[kk - 1]))
        if k0 > 0:
            rd[LANES - 1] += (uj[0] - carry_t[j, 2]) * (0.5 * (carry_t[j, 0] + yf[0])
                                                         + c12 * ktj * (yz[0] - carry_t[j, 1]))
        carry_t[j, 0] = yf[L - 1]
        carry_t[j, 1] = yz[L - 1]
        carry_t[j, 2] = uj[L - 1]
    if rpv >= 0:
        ypv = y[rpv]
        ua = ut[acol]
        for kk in range(L):
            accin[kk] += acoef * ua[kk] * ypv[kk]


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True, inline="always")
def _pair_sq(a, w, L, tot, mov):
    """``tot += a²`` and ``mov += w a²`` lane by lane."""
    for kk in range(L):
        p = a[kk] * a[kk]
        tot[kk] += p
        mov[kk] += w[kk] * p


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True, inline="always")
def _pair_prod(a, b, w, L, tot, mov):
    """``tot += a b`` and ``mov += w a b`` lane by lane."""
    for kk in range(L):
        p = a[kk] * b[kk]
        tot[kk] += p
        mov[kk] += w[kk] * p


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def weighted_block(ya, yj, yd, L, k0, dt, wl, ws, wo, wf, wc, wr, st, carry, q, wb, aw):
    """The W_k-weighted acceleration ``aw[:L]`` of a block: the filter ``st`` driven by the cubic Hermite input.

    ``ya``, ``yj``, ``yd``: the acceleration, its rate and its feedthrough of
    the inputs at the block's samples; ``carry`` (3,) those of the sample
    before the block (its acceleration, ``dt`` times its rate, its
    feedthrough), updated to the block's last. The record starts at rest
    (``k0 == 0``).
    """
    nw = wc.shape[0]
    # Hermite data of the interval that ends at each sample: [a_k, dt a'_k+, a_k+1, dt a'_k+1-]; the
    # inputs' feedthrough makes the rate jump at the samples by (D u_k+1 - D u_k) / dt
    q0, q1, q2, q3 = q[0], q[1], q[2], q[3]
    for kk in range(1, L):
        dd = yd[kk] - yd[kk - 1]
        q0[kk] = ya[kk - 1]
        q1[kk] = dt * yj[kk - 1] + dd
        q2[kk] = ya[kk]
        q3[kk] = dt * yj[kk] + dd
    if k0 > 0:
        dd = yd[0] - carry[2]
        q0[0] = carry[0]
        q1[0] = carry[1] + dd
        q2[0] = ya[0]
        q3[0] = dt * yj[0] + dd
    if wl.shape[0] == 0 and ws.shape[0] == 4:
        _weighted_states_4(ya, L, k0, wf, st, ws, wo, wr, q0, q1, q2, q3, wb)
    else:
        for kk in range(L):
            if k0 + kk == 0:
                for s in range(nw):
                    st[s] = wr[s] * ya[0]
            else:
                weighting_step(st, wl, ws, wo, wf, q0[kk], q1[kk], q2[kk], q3[kk])
            for s in range(nw):
                wb[s, kk] = st[s]
    for kk in range(L):
        aw[kk] = 0.0
    for s in range(nw):
        cs = wc[s]
        ws_ = wb[s]
        for kk in range(L):
            aw[kk] += cs * ws_[kk]
    carry[0] = ya[L - 1]
    carry[1] = dt * yj[L - 1]
    carry[2] = yd[L - 1]


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def _weighted_states_4(ya, L, k0, wf, st, ws, wo, wr, q0, q1, q2, q3, wb):
    """The filter states of :func:`weighted_block` for four pole pairs and no real pole (W_k): ``wb[:, :L]``.

    The same arithmetic as :func:`ehsa._kernels_metrics.weighting_step`, in
    two stages: the forcing ``forcing @ q`` of every sample, which runs along
    the block (SIMD), then the rotations, sequential, on states held in
    registers.
    """
    for s in range(8):
        f0, f1, f2, f3 = wf[s, 0], wf[s, 1], wf[s, 2], wf[s, 3]
        fs_ = wb[s]
        for kk in range(L):
            fs_[kk] = _fma(f3, q3[kk], _fma(f2, q2[kk], _fma(f0, q0[kk], f1 * q1[kk])))
    s0, s1, s2, s3 = ws[0], ws[1], ws[2], ws[3]
    o0, o1, o2, o3 = wo[0], wo[1], wo[2], wo[3]
    a0, a1, a2, a3, b0, b1, b2, b3 = st[0], st[1], st[2], st[3], st[4], st[5], st[6], st[7]
    w0, w1, w2, w3, w4, w5, w6, w7 = wb[0], wb[1], wb[2], wb[3], wb[4], wb[5], wb[6], wb[7]
    for kk in range(L):
        if k0 + kk == 0:
            a = ya[0]
            a0, a1, a2, a3 = wr[0] * a, wr[1] * a, wr[2] * a, wr[3] * a
            b0, b1, b2, b3 = wr[4] * a, wr[5] * a, wr[6] * a, wr[7] * a
        else:
            a0, b0 = _fma(s0, a0, o0 * b0) + w0[kk], _fma(s0, b0, -(o0 * a0)) + w4[kk]
            a1, b1 = _fma(s1, a1, o1 * b1) + w1[kk], _fma(s1, b1, -(o1 * a1)) + w5[kk]
            a2, b2 = _fma(s2, a2, o2 * b2) + w2[kk], _fma(s2, b2, -(o2 * a2)) + w6[kk]
            a3, b3 = _fma(s3, a3, o3 * b3) + w3[kk], _fma(s3, b3, -(o3 * a3)) + w7[kk]
        w0[kk], w1[kk], w2[kk], w3[kk], w4[kk], w5[kk], w6[kk], w7[kk] = a0, a1, a2, a3, b0, b1, b2, b3
    st[0], st[1], st[2], st[3], st[4], st[5], st[6], st[7] = a0, a1, a2, a3, b0, b1, b2, b3


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _buffers(n, m, nq, nsum, nc, nacc, nw):
    B = LANES
    return (np.zeros((n, B)), np.zeros((m, B)), np.zeros((nq, B)), np.zeros((nsum, B)), np.zeros((nc, B)),
            np.zeros((nacc, 3, B)), np.zeros((nacc, B)), np.zeros((nc, B)), np.zeros(B), np.zeros((nacc, nw)),
            np.zeros((nacc, 3)), np.zeros((nc, 3)), np.zeros((4, B)), np.zeros((nw, B)), np.zeros(B))


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _reduce(part, peak, chan, chanpk, road, accin):
    """The partial sums of :func:`accumulate`, each added lane by lane in order, and the peaks."""
    B = LANES
    nsum = part.shape[0]
    nc = peak.shape[0]
    nacc = chan.shape[0]
    sums = np.zeros(nsum)
    for r in range(nsum):
        t = 0.0
        for kk in range(B):
            t += part[r, kk]
        sums[r] = t
    peaks = np.zeros(nc)
    for j in range(nc):
        peaks[j] = np.max(peak[j])
    channels = np.zeros((nacc, 4))
    for ch in range(nacc):
        for i in range(3):
            t = 0.0
            for kk in range(B):
                t += chan[ch, i, kk]
            channels[ch, i] = t
        channels[ch, 3] = np.max(chanpk[ch])
    audit = np.zeros(nc + 1)
    for j in range(nc):
        t = 0.0
        for kk in range(B):
            t += road[j, kk]
        audit[j] = t
    t = 0.0
    for kk in range(B):
        t += accin[kk]
    audit[nc] = t
    return sums, peaks, channels, audit


@numba.njit(cache=True, boundscheck=False, nogil=True)
def trajectory_pass(x, u, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc, wr):
    """The sums behind every metric of :class:`ehsa.simulation.SimulationResult`, over a stored trajectory.

    ``x`` (N, n) states; the other arguments as in :func:`accumulate`.
    Returns ``sums`` (2 * len(PASS_PRODUCTS) * nc + 2 * nc,) as ``part`` of
    :func:`accumulate` says, ``peaks`` (nc,) the largest |travel|,
    ``channels`` (nacc, 4) the sums of :data:`CHANNEL_SUMS` and the largest
    |a| of each acceleration channel, and ``audit`` (nc + 1,) the road's work
    on each tyre and the sum of the pitch moment's power.
    """
    nsamp, n = x.shape
    nc = lay[0]
    nsum = 2 * len(PASS_PRODUCTS) * nc + 2 * nc
    xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw = _buffers(
        n, u.shape[1], xp.shape[0] - 1, nsum, nc, lay[2], wc.shape[0])
    for b0 in range(0, nsamp, LANES):
        L = min(LANES, nsamp - b0)
        accumulate(x, b0, L, u, b0, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc,
                   wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw)
    return _reduce(part, peak, chan, chanpk, road, accin)


#: Rows per step of :func:`streaming_pass`'s pipeline (whole blocks of the propagation, about this many).
PIECE = 8192


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def _produce(HsT, lam_r, sig, om, PhiT, modal, MyT, u, starts, st0, true, H, pw_r, mu_r, mu_i, fuse, bs, blk,
             b0, b1, ring, R, st, zst, prev, nxt, F, S, Z, tmp, ichunk, first_x, last_x, last, sync,
             piped):  # pragma: no cover
    """Propagate blocks ``b0 .. b1 - 1`` of ``blk`` (their first samples) and write their state rows into ``ring``.

    The loop body of ``ehsa._kernels_lti.chunks`` and ``free_corrections``,
    block by block: row ``k`` goes to ``ring[k % R]``. At the first block of
    chunk ``c`` the state restarts from ``st0[c]``; with ``fuse`` (one-pass
    scheme) the chunk's true start state is first computed from the end of
    the previous chunk, as :meth:`ehsa.lti._Plan.true_starts` would
    (``true[0]`` is given). ``ichunk[0]`` is the chunk being walked. When
    ``piped``, a block waits for the consumer (``sync[1]``: samples
    accumulated) to have freed its rows of the ring, and publishes the
    samples written in ``sync[0]``.
    """
    N = u.shape[0]
    n = st.shape[0]
    nchunk = starts.shape[0]
    MyT_xi = MyT[:n]
    for b in range(b0, b1):
        k0 = blk[b]
        c = ichunk[0]
        if c + 1 < nchunk and k0 == starts[c + 1]:
            c += 1
            ichunk[0] = c
            if fuse:
                if c == 1:
                    for j in range(n):
                        prev[j] = 0.0
                else:
                    for j in range(n):
                        prev[j] = true[c - 1, j]
                tc = true[c]
                modal_power_into(pw_r, mu_r, mu_i, prev, tc)
                for j in range(n):
                    tc[j] = tc[j] + st[j]
            for j in range(n):
                st[j] = st0[c, j]
                zst[j] = true[c, j]
        elif k0 == 0:
            for j in range(n):
                st[j] = st0[0, j]
                zst[j] = true[0, j]
        lo = starts[c]
        hi = starts[c + 1] if c + 1 < nchunk else N
        zend = min(lo + H, hi) if (H > 0 and c >= 1) else lo
        k1 = min(hi, k0 + bs)
        nb = k1 - k0
        np.dot(u[k0:k1], HsT, F[:nb])
        if modal:
            modal_steps(F, lam_r, sig, om, u, k0, k1, st, S, np.bool_(True))
        else:
            full_steps(F, PhiT, u, k0, k1, st, nxt, S, np.bool_(True))
        if piped:
            while _load_acquire(sync, 1) < k1 - R:
                _yield_cpu()
        r = k0 % R
        wrap = r + nb > R
        out = tmp[:nb] if wrap else ring[r : r + nb]
        np.dot(S[:nb], MyT, out)
        if k0 < zend:
            nz = min(k1, zend) - k0
            free_block(Z, zst, nz, lam_r, sig, om)
            np.dot(Z[:nz], MyT_xi, F[:nz])  # F is free again: the block's forcing is spent
            add_rows(out, 0, F, nz)
        if k0 == 0:
            copy_row(first_x, out[0])
        if k1 == N:
            copy_row(last, S[nb - 1])
            copy_row(last_x, out[nb - 1])
        if wrap:
            for rr in range(nb):
                rk = (r + rr) % R
                for j in range(n):
                    ring[rk, j] = tmp[rr, j]
        if piped:
            _store_release(sync, 0, k1)


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _consume(ring, R, lim, final, u, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc,
             wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw, g):  # pragma: no cover
    """Accumulate the complete groups of ``LANES`` samples from ``g[0]`` below ``lim`` (all of them if ``final``)."""
    g0 = g[0]
    while g0 + LANES <= lim or (final and g0 < lim):
        L = min(LANES, lim - g0)
        accumulate(ring, g0 % R, L, u, g0, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf,
                   wc, wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw)
        g0 += L
    g[0] = g0


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _consume_piped(ring, R, N, u, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc, wr, xt,
                   ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw, sync):  # pragma: no cover
    """Every group of ``LANES`` samples in order, each once the producer has published it (``sync[0]``)."""
    g0 = np.int64(0)  # not 0: one signature per callee (see the note after the imports)
    while g0 < N:
        L = min(LANES, N - g0)
        while _load_acquire(sync, 0) < g0 + L:
            _yield_cpu()
        accumulate(ring, g0 % R, L, u, g0, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf,
                   wc, wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw)
        g0 += L
        _store_release(sync, 1, g0)


@numba.njit(cache=True, boundscheck=False, nogil=True, parallel=True)
def streaming_pass(HsT, lam_r, sig, om, PhiT, modal, MyT, u, starts, st0, true, H, pw_r, mu_r, mu_i, fuse, bs,
                   piped, first_x, last_x, last, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc,
                   wr):
    """:func:`trajectory_pass` of the states :func:`ehsa.lti.propagate` would return, without storing them.

    Walks the chunks of the propagation's plan (``ehsa.lti._Plan``) in order,
    each in the blocks of ``bs`` samples that ``ehsa._kernels_lti.chunks``
    uses, with its kernels and products: chunk ``c`` from ``st0[c]``, then,
    when ``H > 0`` (one-pass scheme), the free response of its true start
    state ``true[c]`` added to its first ``H`` rows as
    ``ehsa._kernels_lti.free_corrections`` adds it. With ``fuse`` (one-pass
    scheme) the true start states of chunks ``1 ..`` are computed on the way,
    from the end of the chunk before (``Λ^L`` as ``pw_r``, ``mu_r + i mu_i``;
    written to ``true``), so no pass of the chunks' ends comes first.

    The state rows go through a ring buffer (O(PIECE) memory): the
    propagation (:func:`_produce`) writes them, the sums (:func:`accumulate`
    on complete groups of ``LANES`` rows) read them, each walk sequential and
    in the order of a walk over a stored trajectory, so the states and every
    sum are those of the stored trajectory to the bit. With ``piped`` (two
    or more numba threads) the two walks run at once, one thread each, the
    progress of each published to the other with atomic counters (a waiting
    thread yields its core); otherwise they alternate, a piece of about
    :data:`PIECE` rows at a time. Writes the first and last state rows to
    ``first_x`` and ``last_x`` and the final row ``[ξ, u]`` to ``last``;
    returns what :func:`trajectory_pass` returns.
    """
    N, m = u.shape
    n = HsT.shape[1]
    nchunk = starts.shape[0]
    nc = lay[0]
    nsum = 2 * len(PASS_PRODUCTS) * nc + 2 * nc
    xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb, aw = _buffers(
        n, m, xp.shape[0] - 1, nsum, nc, lay[2], wc.shape[0])
    # the blocks of every chunk (their first samples), and the pieces: runs of whole blocks of >= PIECE rows
    nblk = np.int64(0)
    for c in range(nchunk):
        lo = starts[c]
        hi = starts[c + 1] if c + 1 < nchunk else N
        nblk += (hi - lo + bs - 1) // bs
    blk = np.empty(nblk + 1, dtype=np.int64)
    i = 0
    for c in range(nchunk):
        lo = starts[c]
        hi = starts[c + 1] if c + 1 < nchunk else N
        for k0 in range(lo, hi, bs):
            blk[i] = k0
            i += 1
    blk[nblk] = N
    per = max(1, PIECE // bs)
    npiece = (nblk + per - 1) // per
    R = ((2 * (per * bs) + 2 * LANES + LANES - 1) // LANES) * LANES
    ring = np.empty((R, n))
    st, zst, prev, nxt = np.zeros(n), np.zeros(n), np.zeros(n), np.empty(n)
    F = np.empty((bs, n))
    S = np.empty((bs, n + m))
    Z = np.empty((bs, n))
    tmp = np.empty((bs, n))
    ichunk = np.zeros(1, dtype=np.int64)
    g = np.zeros(1, dtype=np.int64)
    sync = np.zeros(2, dtype=np.int64)
    if piped:
        for task in numba.prange(2):
            if task == 0:
                _produce(HsT, lam_r, sig, om, PhiT, modal, MyT, u, starts, st0, true, H, pw_r, mu_r, mu_i, fuse, bs,
                         blk, np.int64(0), nblk, ring, R, st, zst, prev, nxt, F, S, Z, tmp, ichunk, first_x, last_x,
                         last, sync, piped)
            else:
                _consume_piped(ring, R, N, u, weight, xp, xi, xv, up, ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf,
                               wc, wr, xt, ut, y, part, peak, chan, chanpk, road, accin, wst, carry, carry_t, q, wb,
                               aw, sync)
        return _reduce(part, peak, chan, chanpk, road, accin)
    for step in range(npiece + 1):
        for task in range(2):
            if task == 0:
                if step < npiece:
                    _produce(HsT, lam_r, sig, om, PhiT, modal, MyT, u, starts, st0, true, H, pw_r, mu_r, mu_i, fuse,
                             bs, blk, step * per, min(nblk, (step + 1) * per), ring, R, st, zst, prev, nxt, F, S, Z,
                             tmp, ichunk, first_x, last_x, last, sync, piped)
            elif step > 0:
                _consume(ring, R, blk[min(nblk, step * per)], step == npiece, u, weight, xp, xi, xv, up,
                         ui, uv, s0, lay, dt, acoef, kt, wl, ws, wo, wf, wc, wr, xt, ut, y, part, peak, chan, chanpk,
                         road, accin, wst, carry, carry_t, q, wb, aw, g)
    return _reduce(part, peak, chan, chanpk, road, accin)


#: Moments of a product of two combinations ``s l_r + l_a`` and ``s r_r + r_a``: of ``s^2``, ``s``, ``1``.
MOMENTS = ("rr", "ra + ar", "aa")
#: Moments of the fourth power of ``s w_r + w_a``: ``w_r^(4-k) w_a^k`` for k = 0..4 (binomial weights at the end).
FOURTH_MOMENTS = ("r4", "r3a", "r2a2", "ra3", "a4")


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True, inline="always")
def _add3(mom, row, L, lr, la, rr, ra, w):
    """Add to ``mom[:, row]`` the moments of ``(s lr + la)(s rr + ra)`` over the block, weighted by ``w`` if given."""
    m0, m1, m2 = mom[0, row], mom[1, row], mom[2, row]
    if w.shape[0] == 0:
        for kk in range(L):
            m0[kk] += lr[kk] * rr[kk]
            m1[kk] += lr[kk] * ra[kk] + la[kk] * rr[kk]
            m2[kk] += la[kk] * ra[kk]
    else:
        for kk in range(L):
            wk = w[kk]
            m0[kk] += wk * (lr[kk] * rr[kk])
            m1[kk] += wk * (lr[kk] * ra[kk] + la[kk] * rr[kk])
            m2[kk] += wk * (la[kk] * ra[kk])


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True, inline="always")
def _peaks(pk, L, scales, xr, xa):
    """``pk[c] = max(pk[c], |scales[c] xr + xa|)`` lane by lane, for every run ``c``."""
    for c in range(scales.shape[0]):
        sc = scales[c]
        p = pk[c]
        for kk in range(L):
            p[kk] = max(p[kk], abs(sc * xr[kk] + xa[kk]))


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def moments_block(y_r, y_a, ut_r, ut_a, L, k0, weight, s0_r, s0_a, scales, lay, dt, acoef, kt, wl, ws, wo, wf, wc,
                  wr, mom, pk, cm, cpk, rw, ain, wst_r, wst_a, car_r, car_a, car_t, q, wb, aw_r, aw_a, d_r, d_a, amode,
                  awa):
    """The moments behind every sum of :func:`accumulate_rows` for runs whose rows are ``s y_r + y_a``.

    Every sum of a product of two outputs is, for the run of scale ``s``,
    ``s^2 R + s X + A`` with the moments ``R = sum l_r r_r``, ``X = sum
    (l_r r_a + l_a r_r)``, ``A = sum l_a r_a`` (``mom`` (3, nsum, LANES), in
    the layout of ``part``); the weighted acceleration's fourth power has
    five moments (``cm[:, 6:11]``); the road's work is ``s^2`` and ``s``
    terms (the road scales, the tyre force is ``s f_r + f_a``: ``rw``), the
    pitch moment's power ``s`` and ``1`` terms (``ain``). Only the peaks
    need every run: ``pk`` (nruns, nc, LANES) of |travel|, ``cpk`` (nruns,
    nacc, LANES) of |a|. ``cm`` (nacc, 11, LANES): the moments of a², a_w²
    and a_w⁴. The weighting filter runs once on each part (``wst_r``,
    ``wst_a``): W_k is linear. ``car_t`` (nc, 5): the last sample's
    ``f_r, f_a, z_r, z_a, road_r`` of the audit; ``d_r``, ``d_a``: buffers.
    ``amode`` 1: the weighted accelerations of the ``a`` part are also
    written to ``awa`` (nacc, LANES); 2: they are read from it (the filter
    of the ``a`` part does not run).
    """
    nc = lay[0]
    ng = lay[1]
    nacc = lay[2]
    rwv = lay[3]
    rpv = lay[4]
    racc = lay[5]
    acol = lay[6]
    npr = len(PASS_PRODUCTS)
    mov = npr * nc
    ride = 2 * npr * nc
    w = weight[k0 : k0 + L]
    none = weight[:0]
    for j in range(nc):
        ir, ia_ = y_r[j], y_a[j]
        vr, va = y_r[nc + j], y_a[nc + j]
        fr, fa = y_r[2 * nc + j], y_a[2 * nc + j]
        tr, ta = y_r[3 * nc + j], y_a[3 * nc + j]
        sr, sa = y_r[4 * nc + j], y_a[4 * nc + j]
        _add3(mom, j, L, ir, ia_, ir, ia_, none)
        _add3(mom, mov + j, L, ir, ia_, ir, ia_, w)
        _add3(mom, nc + j, L, vr, va, vr, va, none)
        _add3(mom, mov + nc + j, L, vr, va, vr, va, w)
        _add3(mom, 2 * nc + j, L, fr, fa, vr, va, none)
        _add3(mom, mov + 2 * nc + j, L, fr, fa, vr, va, w)
        _add3(mom, ride + j, L, tr, ta, tr, ta, none)
        c0r, c0a = s0_r[j], s0_a[j]
        for kk in range(L):
            d_r[kk] = sr[kk] - c0r
            d_a[kk] = sa[kk] - c0a
        _add3(mom, ride + nc + j, L, d_r, d_a, d_r, d_a, none)
        _peaks(pk[:, j], L, scales, d_r, d_a)
        if ng > 5:
            vdr, vda = y_r[5 * nc + j], y_a[5 * nc + j]
            _add3(mom, 3 * nc + j, L, ir, ia_, vdr, vda, none)
            _add3(mom, mov + 3 * nc + j, L, ir, ia_, vdr, vda, w)
            for kk in range(L):
                d_r[kk] = vr[kk] - vdr[kk]
                d_a[kk] = va[kk] - vda[kk]
            _add3(mom, 4 * nc + j, L, d_r, d_a, d_r, d_a, none)
            _add3(mom, mov + 4 * nc + j, L, d_r, d_a, d_r, d_a, w)
            if ng > 6:
                adr, ada = y_r[6 * nc + j], y_a[6 * nc + j]
                _add3(mom, 5 * nc + j, L, adr, ada, vdr, vda, none)
                _add3(mom, mov + 5 * nc + j, L, adr, ada, vdr, vda, w)
    for ch in range(nacc):
        row = racc + 3 * ch
        ar, aa = y_r[row], y_a[row]
        c0, c1, c2 = cm[ch, 0], cm[ch, 1], cm[ch, 2]
        for kk in range(L):
            x = ar[kk]
            z = aa[kk]
            c0[kk] += x * x
            c1[kk] += 2.0 * x * z
            c2[kk] += z * z
        _peaks(cpk[:, ch], L, scales, ar, aa)
        weighted_block(ar, y_r[row + 1], y_r[row + 2], L, k0, dt, wl, ws, wo, wf, wc, wr, wst_r[ch], car_r[ch], q,
                       wb, aw_r)
        if amode == 2:
            awz = awa[ch]
        else:
            weighted_block(aa, y_a[row + 1], y_a[row + 2], L, k0, dt, wl, ws, wo, wf, wc, wr, wst_a[ch], car_a[ch],
                           q, wb, aw_a)
            awz = aw_a
            if amode == 1:
                for kk in range(L):
                    awa[ch, kk] = aw_a[kk]
        c3, c4, c5, c6, c7, c8, c9, c10 = (cm[ch, 3], cm[ch, 4], cm[ch, 5], cm[ch, 6], cm[ch, 7], cm[ch, 8],
                                           cm[ch, 9], cm[ch, 10])
        for kk in range(L):
            x = aw_r[kk]
            z = awz[kk]
            x2 = x * x
            z2 = z * z
            c3[kk] += x2
            c4[kk] += 2.0 * x * z
            c5[kk] += z2
            c6[kk] += x2 * x2
            c7[kk] += x2 * x * z
            c8[kk] += x2 * z2
            c9[kk] += x * z * z2
            c10[kk] += z2 * z2
    c12 = dt / 12.0
    for j in range(nc):
        fr_, fa_ = y_r[3 * nc + j], y_a[3 * nc + j]
        zr_, za_ = y_r[rwv + j], y_a[rwv + j]
        uj = ut_r[j]  # the road (the accelerations' inputs have no road)
        ktj = kt[j]
        r0, r1 = rw[0, j], rw[1, j]
        for kk in range(1, L):
            du = uj[kk] - uj[kk - 1]
            r0[kk - 1] += du * (0.5 * (fr_[kk - 1] + fr_[kk]) + c12 * ktj * (zr_[kk] - zr_[kk - 1]))
            r1[kk - 1] += du * (0.5 * (fa_[kk - 1] + fa_[kk]) + c12 * ktj * (za_[kk] - za_[kk - 1]))
        if k0 > 0:
            du = uj[0] - car_t[j, 4]
            r0[LANES - 1] += du * (0.5 * (car_t[j, 0] + fr_[0]) + c12 * ktj * (zr_[0] - car_t[j, 2]))
            r1[LANES - 1] += du * (0.5 * (car_t[j, 1] + fa_[0]) + c12 * ktj * (za_[0] - car_t[j, 3]))
        car_t[j, 0] = fr_[L - 1]
        car_t[j, 1] = fa_[L - 1]
        car_t[j, 2] = zr_[L - 1]
        car_t[j, 3] = za_[L - 1]
        car_t[j, 4] = uj[L - 1]
    if rpv >= 0:
        ua = ut_a[acol]  # the accelerations (the road's inputs have none)
        pr, pa = y_r[rpv], y_a[rpv]
        a0, a1 = ain[0], ain[1]
        for kk in range(L):
            a0[kk] += acoef * ua[kk] * pr[kk]
            a1[kk] += acoef * ua[kk] * pa[kk]


@numba.njit(cache=True, boundscheck=False, nogil=True)
def _lane_sums(a):
    """``a`` (..., LANES) summed over its lanes in order."""
    flat = a.reshape(-1, a.shape[-1])
    out = np.zeros(flat.shape[0])
    for r in range(flat.shape[0]):
        t = 0.0
        for kk in range(flat.shape[1]):
            t += flat[r, kk]
        out[r] = t
    return out.reshape(a.shape[:-1])


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def superposed_pass(HsT, lam_r, sig, om, PhiT, modal, MyT, u_r, u_a, xi0_r, xi0_a, scales, bs, rows_r, rows_a,
                    last_r, last_a, weight, xp, xi, xv, up, ui, uv, s0_r, s0_a, lay, dt, acoef, kt, wl, ws, wo, wf,
                    wc, wr, amode, ya_store, awa_store):
    """The pass of several runs whose inputs are ``scales[c] u_r + u_a``, from two propagations.

    The model is linear: the states of run ``c`` are ``scales[c] x_r + x_a``,
    with ``x_r`` driven by ``u_r`` from ``xi0_r`` and ``x_a`` by ``u_a`` from
    ``xi0_a`` (shifted modal start states; ``s0_r``, ``s0_a`` their strut
    displacements). Both are propagated once, in one sequential walk over the
    record (no chunks), the rows of every block once each
    (:func:`block_outputs`), and :func:`moments_block` sums the moments from
    which every run's sums follow. Writes the first and last state rows of
    both propagations to ``rows_r``, ``rows_a`` (2, n) and their final rows
    ``[ξ, u]`` to ``last_r``, ``last_a``. Returns the moments, lane-summed:
    ``mom`` (3, nsum), ``cm`` (nacc, 11), ``rw`` (2, nc), ``ain`` (2,), and
    the peaks ``pk`` (nruns, nc) and ``cpk`` (nruns, nacc).

    The ``a`` part does not depend on the road: ``amode`` 1 also keeps its
    rows and weighted accelerations, group by group, in ``ya_store``
    (ngroups, nq, LANES) and ``awa_store`` (ngroups, nacc, LANES); ``amode``
    2 reads them from there instead of propagating ``u_a`` (``rows_a`` and
    ``last_a`` are then left as given) — the same numbers, so the same bits,
    for the other roads of one cycle. ``amode`` 0: neither.
    """
    N, m = u_r.shape
    n = HsT.shape[1]
    ncls = scales.shape[0]
    nc = lay[0]
    nacc = lay[2]
    nw = wc.shape[0]
    nq = xp.shape[0] - 1
    B = LANES
    nsum = 2 * len(PASS_PRODUCTS) * nc + 2 * nc
    xt, ut_r, y_r = np.zeros((n, B)), np.zeros((m, B)), np.zeros((nq, B))
    ut_a, y_a = np.zeros((m, B)), np.zeros((nq, B))
    q, wb, aw_r, aw_a = np.zeros((4, B)), np.zeros((nw, B)), np.zeros(B), np.zeros(B)
    d_r, d_a = np.zeros(B), np.zeros(B)
    mom = np.zeros((3, nsum, B))
    pk = np.zeros((ncls, nc, B))
    cm = np.zeros((nacc, 11, B))
    cpk = np.zeros((ncls, nacc, B))
    rw = np.zeros((2, nc, B))
    ain = np.zeros((2, B))
    wst_r, wst_a = np.zeros((nacc, nw)), np.zeros((nacc, nw))
    car_r, car_a = np.zeros((nacc, 3)), np.zeros((nacc, 3))
    car_t = np.zeros((nc, 5))
    stage_r = np.empty((bs + LANES, n))
    stage_a = np.empty((bs + LANES, n))
    F = np.empty((bs, n))
    S_r = np.empty((bs, n + m))
    S_a = np.empty((bs, n + m))
    nxt = np.empty(n)
    st_r = xi0_r.copy()
    st_a = xi0_a.copy()
    nst = np.int64(0)
    g0 = np.int64(0)
    for k0 in range(0, N, bs):
        k1 = min(N, k0 + bs)
        nb = k1 - k0
        for which in range(1 if amode == 2 else 2):
            u = u_r if which == 0 else u_a
            st = st_r if which == 0 else st_a
            S = S_r if which == 0 else S_a
            stage = stage_r if which == 0 else stage_a
            np.dot(u[k0:k1], HsT, F[:nb])
            if modal:
                modal_steps(F, lam_r, sig, om, u, k0, k1, st, S, np.bool_(True))
            else:
                full_steps(F, PhiT, u, k0, k1, st, nxt, S, np.bool_(True))
            np.dot(S[:nb], MyT, stage[nst : nst + nb])
        if k0 == 0:
            copy_row(rows_r[0], stage_r[0])
            if amode != 2:
                copy_row(rows_a[0], stage_a[0])
        if k1 == N:
            copy_row(last_r, S_r[nb - 1])
            copy_row(rows_r[1], stage_r[nst + nb - 1])
            if amode != 2:
                copy_row(last_a, S_a[nb - 1])
                copy_row(rows_a[1], stage_a[nst + nb - 1])
        nst += nb
        off = np.int64(0)
        while nst - off > 0 and (nst - off >= LANES or k1 == N):
            L = min(LANES, nst - off)
            block_outputs(stage_r, off, L, u_r, g0, xp, xi, xv, up, ui, uv, xt, ut_r, y_r)
            gi = g0 // LANES
            if amode == 2:
                ya = ya_store[gi]
                for s_ in range(m):
                    for kk in range(L):
                        ut_a[s_, kk] = u_a[g0 + kk, s_]
            else:
                block_outputs(stage_a, off, L, u_a, g0, xp, xi, xv, up, ui, uv, xt, ut_a, y_a)
                ya = y_a
                if amode == 1:
                    for r_ in range(nq):
                        for kk in range(L):
                            ya_store[gi, r_, kk] = y_a[r_, kk]
            awg = awa_store[gi] if amode != 0 else awa_store[0]
            moments_block(y_r, ya, ut_r, ut_a, L, g0, weight, s0_r, s0_a, scales, lay, dt, acoef, kt, wl, ws, wo,
                          wf, wc, wr, mom, pk, cm, cpk, rw, ain, wst_r, wst_a, car_r, car_a, car_t, q, wb, aw_r, aw_a,
                          d_r, d_a, amode, awg)
            off += L
            g0 += L
        if off:
            for r in range(nst - off):
                for j in range(n):
                    stage_r[r, j] = stage_r[off + r, j]
                    if amode != 2:
                        stage_a[r, j] = stage_a[off + r, j]
            nst -= off
    peaks = np.zeros((ncls, nc))
    cpeaks = np.zeros((ncls, nacc))
    for c in range(ncls):
        for j in range(nc):
            peaks[c, j] = np.max(pk[c, j])
        for ch in range(nacc):
            cpeaks[c, ch] = np.max(cpk[c, ch])
    return _lane_sums(mom), _lane_sums(cm), _lane_sums(rw), _lane_sums(ain), peaks, cpeaks
