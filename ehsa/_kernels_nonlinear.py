"""Compiled kernels of the nonlinear simulator (the API and the method are in :mod:`ehsa.nonlinear`).

Kept apart from the API as pvlib keeps ``spa.py`` apart from
``solarposition.py``: nothing here validates its arguments.

The step (see :mod:`ehsa.nonlinear` for the derivation): with the reference
linear system ``dx/dt = A x + B u + E g`` discretized exactly for inputs
linear over a step (``Phi``, ``Gamma0``, ``Gamma1`` for ``u``; ``W0``, ``W1``
for the channel values ``g``),

    x[k+1] = Phi x[k] + Gamma0 u[k] + Gamma1 u[k+1] + W0 g[k]+ + Wend g[k+1],

where ``Wend`` is ``W1`` for a channel held first-order (its value linear
over the step, from its start value ``g[k]+``) and ``W0 + W1`` for one held
zero-order (a constraint force constant over the step, set by the step's
end). The end values ``g[k+1]`` solve the elements' laws at ``x[k+1]``: a
small complementarity problem in the measurements ``y = Sx x + Su u``, solved
exactly by an active-set iteration (each element's mode makes its law
linear; modes are updated until every element is consistent).
"""

from __future__ import annotations

import numba
import numpy as np

from ._kernels_simulation import LANES as _LANES
from ._kernels_simulation import _reduce, block_outputs as _block_outputs, weighted_block as _weighted_block

# Element kinds (ehsa.nonlinear builds the tables).
RECT = 0  # rectifier + battery, generator with inductance: g in V0 Sgn(i), y = (i,)
RECT0 = 1  # rectifier, no inductance: g = sat(e, V0), y = (e,) the back-EMF
CTRL = 2  # controlled load, inductance: g = (R_e - R_ref) i, y = (i, v_strut, v_wheel)
CTRL0 = 3  # controlled load, no inductance: g = (R_e - R_ref)/(R_i + R_e) e, y = (e, v_strut, v_wheel)
CLUTCH = 4  # motion rectifier: channels (lambda_ext, lambda_comp), y = (v_strut, w)
TYRE = 5  # tyre lift-off: g = k_t max(-delta - delta_s, 0), y = (delta,)
STOP = 6  # bump stops: y = (s, ds/dt)

#: Samples per block of the input forcing (one BLAS product per block).
BLOCK = 256
#: Active-set iterations before a step is counted as unconverged.
MAX_ITER = 60


# The kernels' callees are inlined in Numba's IR (``inline="always"``), so that the machine code of the
# kernels, and their bits, do not depend on what a process compiled before: a callee compiled on its own
# first (called from Python, as the tests do) is otherwise linked as it was optimized alone, and LLVM's
# contraction of a * b + c into one fused multiply-add (fastmath "contract") comes out differently.
@numba.njit(cache=True, nogil=True, inline="always")
def controlled_resistance(code, gain, weight, r_min, r_max, r_i, kk, vs, vw):
    """The resistance a ControlledLoad's controller sets (ehsa.loads.ControlledLoad.resistance)."""
    vb = vs + vw
    fd = 0.0
    if code == 0 or code == 2:
        if vb * vs > 0.0:
            fd += (weight if code == 2 else 1.0) * gain * vb
    if code == 1 or code == 2:
        if -vw * vs > 0.0:
            fd += ((1.0 - weight) if code == 2 else 1.0) * gain * (-vw)
    if fd * vs <= 0.0:
        return r_max
    r = kk * vs / fd - r_i
    return min(max(r, r_min), r_max)


@numba.njit(cache=True, nogil=True, inline="always")
def bound_digit(r, r_min, r_max):
    """A controlled load's table digit for its resistance ``r``: 1 at ``r_min``, 2 at ``r_max``, else 0."""
    if r == r_min:
        return 1
    if r == r_max:
        return 2
    return 0


@numba.njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _invert(K, Kinv, na):
    """``Kinv[:na, :na] = inverse of K[:na, :na]`` (Gauss-Jordan, partial pivoting; K is overwritten)."""
    for a in range(na):
        for b in range(na):
            Kinv[a, b] = 1.0 if a == b else 0.0
    for col in range(na):
        p = col
        best = abs(K[col, col])
        for row in range(col + 1, na):
            v = abs(K[row, col])
            if v > best:
                best = v
                p = row
        if best == 0.0:
            return False
        if p != col:
            for c2 in range(na):
                t = K[col, c2]
                K[col, c2] = K[p, c2]
                K[p, c2] = t
                t = Kinv[col, c2]
                Kinv[col, c2] = Kinv[p, c2]
                Kinv[p, c2] = t
        piv = 1.0 / K[col, col]
        for c2 in range(na):
            K[col, c2] *= piv
            Kinv[col, c2] *= piv
        for row in range(na):
            if row != col:
                f = K[row, col]
                if f != 0.0:
                    for c2 in range(na):
                        K[row, c2] -= f * K[col, c2]
                        Kinv[row, c2] -= f * Kinv[col, c2]
    return True


@numba.njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _add_rows(acc, MT, x, nr, na):
    """``acc[i] += sum_s MT[s, i] x[s]`` for ``i < na``, over the rows ``s < nr`` of ``MT`` in ascending order.

    Four rows per pass along ``acc`` (each element stays in a register across
    them), each element's sum in the same order and with the same fused
    multiply-adds as one row per pass.
    """
    s4 = nr - nr % 4
    for s in range(0, s4, 4):
        xa = x[s]
        xb = x[s + 1]
        xc = x[s + 2]
        xd = x[s + 3]
        for i in range(na):
            acc[i] = (((acc[i] + MT[s, i] * xa) + MT[s + 1, i] * xb) + MT[s + 2, i] * xc) + MT[s + 3, i] * xd
    for s in range(s4, nr):
        xs = x[s]
        for i in range(na):
            acc[i] += MT[s, i] * xs


@numba.njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _power_terms(x, g, dR, el_aux, el_par, uu, n, ng, zb, PzT, PuT, yp, pcoef, p):
    """The power terms of :data:`SUMMARY_TERMS` at one point (``p[t * nc + j]``), as :func:`summary_pass` forms them.

    ``zb`` receives the augmented state ``[x, g, aux]`` (a controlled load's
    resistance ``dR + R_ref``), ``yp`` the rows of :data:`SUMMARY_OUTPUTS`:
    ``PzT`` (nz, npr) and ``PuT`` (m, npr) are their matrices over ``zb`` and
    the inputs, transposed, so that all rows accumulate at once along
    contiguous memory. Each row's sum runs over the columns in order, as over
    its nonzero entries (a zero entry adds an exact zero: the sum starts at
    +0.0 and the states are finite).
    """
    for i in range(n):
        zb[i] = x[i]
    for c in range(ng):
        zb[n + c] = g[c]
    for e in range(el_aux.shape[0]):
        if el_aux[e] >= 0:
            zb[el_aux[e]] = dR[e] + el_par[e, 2]
    npr = PzT.shape[1]
    nz = PzT.shape[0]
    for q in range(npr):
        yp[q] = 0.0
    _add_rows(yp, PzT, zb, nz, npr)
    for c in range(PuT.shape[0]):
        uc = uu[c]
        for q in range(npr):
            yp[q] += PuT[c, q] * uc
    nc = pcoef.shape[0]
    for j in range(nc):
        i = yp[j]
        v = yp[nc + j]
        vd = yp[3 * nc + j]
        i2 = i * i
        ai = abs(i)
        ri, hr, vb, hc, dv = pcoef[j, 0], pcoef[j, 1], pcoef[j, 2], pcoef[j, 3], pcoef[j, 4]
        ca, cd, ci, drag, cs, cv = pcoef[j, 5], pcoef[j, 6], pcoef[j, 7], pcoef[j, 8], pcoef[j, 9], pcoef[j, 10]
        kst, cb, cr, has_stop = pcoef[j, 11], pcoef[j, 12], pcoef[j, 13], pcoef[j, 14]
        p[j] = hr * i2 + vb * ai + hc * yp[10 * nc + j] * i2
        p[nc + j] = vb * ai
        p[2 * nc + j] = ri * i2
        p[3 * nc + j] = dv * ai
        p[4 * nc + j] = ca * yp[2 * nc + j] * v + cd * yp[4 * nc + j] * vd + ci * i * vd
        dm = v - vd
        dp = vd + v
        p[5 * nc + j] = cs * (dm * dm)
        p[6 * nc + j] = cv * (v * v)
        p[7 * nc + j] = drag * (dm * dm + dp * dp)
        if has_stop != 0.0:
            s = yp[6 * nc + j]
            db = max(-s - cb, 0.0)
            dr = max(s - cr, 0.0)
            p[8 * nc + j] = (yp[9 * nc + j] - kst * (dr - db)) * v
        else:
            p[8 * nc + j] = 0.0
        p[9 * nc + j] = yp[5 * nc + j] * v


@numba.njit(cache=True, nogil=True, boundscheck=False, inline="always")
def _row(ptr, idx, val, q, x, g, n):
    """Row ``q`` of a CSR table over the augmented state ``[x, g]`` (no entries on the aux part)."""
    acc = 0.0
    for t in range(ptr[q], ptr[q + 1]):
        c = idx[t]
        acc += val[t] * (x[c] if c < n else g[c - n])
    return acc


@numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})
def integrate(PhiT, G0T, G1T, W0T, WendT, foh, sx_ptr, sx_idx, sx_val, su_ptr, su_idx, su_val, Gy, u, x0,
              g0, mode0, el_kind, el_ch, el_y, el_par, el_aux, out, modes, stats, nsub, rect_bit, pz_ptr, pz_idx,
              pz_val, pu_ptr, pu_idx, pu_val, pcoef, dt, weight, sr_ptr, sr_idx, sr_val, sim_corner,
              ctrl_unit, el_sub, mom, mom_el, mom_par, mom_au):
    """Propagate the nonlinear model over ``u`` (N, m) from ``x0``.

    ``PhiT`` is the step matrix transposed and ``W0T``, ``WendT`` the channel
    matrices transposed (one contiguous row per state or channel, so that every
    product runs along contiguous memory); the measurement rows ``Sx``, ``Su``
    come as CSR (``*_ptr``, ``*_idx``, ``*_val``): most hold one or two entries.

    ``x0``, ``g0`` and ``mode0`` are the states, the channels' values and the
    elements' modes at the first sample (a run continues where another
    stopped from one sample of it). ``out`` (N, n + ng + naux) receives the
    states, the channels' end values
    and each controlled load's resistance at that sample;
    ``modes`` (N, ne) int8 the elements' modes; ``stats`` (4,) int64: steps
    whose active set did not converge, total active-set iterations, steps
    where a mode changed, steps redone in sub-steps.

    A step in which an element flagged in ``el_sub`` switches (a mode at its end differs from the
    one at its start; for a bridge, one with a threshold) is redone from its start as ``nsub``
    sub-steps of ``dt / nsub`` (tables ``*s``: the same discretization at
    the sub-step), the inputs linear between the samples, each sub-step with
    its own active-set solve; the sample at the step's end is the
    sub-stepped result. With ``nsub == 1`` no step is redone. Over each
    redone step the power terms of :data:`SUMMARY_TERMS` (output rows CSR
    ``pz_*`` over the augmented state and ``pu_*`` over the inputs, the
    rows of :data:`SUMMARY_OUTPUTS` of :func:`summary_pass`, constants
    ``pcoef``) are integrated by the trapezoid on the sub-steps.

    A bridge blocked at both ends of a (sub-)step is blocked throughout: the
    step uses the tables of the reference with that bridge's current held
    at zero (``PhiT`` etc. are stacked, (3T, ...): index ``mask`` for the
    step, ``T + mask`` for the sub-step and ``2T + mask`` for the half step,
    bit ``rect_bit[e]`` of ``mask`` set for such a bridge), and its channel
    reads the open-circuit voltage (measurement ``el_y[e, 1]``).

    Likewise a controlled load whose resistance sits at the same bound at
    both ends of a (sub-)step (``r_min`` or ``r_max``: the clipped laws of
    skyhook type spend most of the time there) keeps it throughout: the step
    uses the tables of the reference with that corner's resistance at the
    bound (digit 1 for ``r_min``, 2 for ``r_max`` of the table index, in
    place value ``ctrl_unit[e]`` above the bridges' bits; 0 for a load
    without range), its channel absorbed in them; after the step the channel
    takes the value ``(R_e - R_ref) i`` of the end state, the next step's
    start value. A step whose choice of tables does not settle in ten
    active-set iterations falls back to the reference's.

    Over a step not redone in which a bridge with a threshold conducts, the
    power terms that follow the current (``harvested``, ``battery_stored``,
    ``copper_loss``, ``diode_loss``, the ``(k_f - k_e) i v_d`` part of
    ``mechanical_loss``) at the corners ``sim_corner`` are integrated by
    Simpson's rule: the midpoint state from the half-step tables, the
    channels as the step holds them, and from it the rows ``sr_*`` (the
    current, then the drive velocity, per corner).

    Over a (sub-)step in which a controlled load with inductance (``mom_el[e]``
    its row block, ``mom_par[e]`` its inductance, EMF constant and corner) is
    not at one bound throughout, its circuit's dissipation comes from the
    circuit's energy balance, ``k_e int v_d i - L (i1^2 - i0^2) / 2``: the
    current's moments ``int (t/h)^k i dt``, k = 0..3, exact from the tables
    ``mom`` (per table, rows ``4 q + k`` over ``[x0, u0, u1, g0, g1]``), the
    drive velocity the cubic through its end values and slopes (the slopes
    from the rows ``sr_*`` ``2 nc + j`` and the input rows ``mom_au``). The
    winding's share stays the samples' trapezoid of ``R_i i^2``, the load
    gets the rest, and the ``(k_f - k_e) i v_d`` part of ``mechanical_loss``
    comes from the same ``int v_d i``.

    Returns ``corr_all``, ``corr_mov`` (nt * nc,), J (row ``t * nc + j``):
    these integrals minus the samples' trapezoid over the same steps, summed
    over all steps and weighted by the step's ``weight`` (the mean of its
    two samples': 1 moving, 0 not).
    """
    N, m = u.shape
    n = PhiT.shape[1]
    ng = W0T.shape[1]
    T = PhiT.shape[0] // 3  # tables by the mask of blocked bridges: step (0..T-1), sub-step (T..), half step (2T..)
    P_ = PhiT[0]
    W0_ = W0T[0]
    We_ = WendT[0]
    Gy_ = Gy[0]
    tix = 0
    kinv_tix = -1
    ny = sx_ptr.shape[0] - 1
    ne = el_kind.shape[0]
    x = x0.copy()
    xh = np.empty(n)
    g = g0.copy()  # end values of the last step (the channels' values at the current sample)
    gs = np.zeros(ng)  # start values of the coming step (first-order-held channels)
    known = np.zeros(ng, dtype=np.bool_)
    y = np.empty(ny)
    yh = np.empty(ny)
    F = np.empty((BLOCK, n))
    F1 = np.empty((BLOCK, n))
    K = np.empty((ng, ng))
    Kinv = np.empty((ng, ng))
    kinv_mode = np.zeros(ne, dtype=np.int64)
    kinv_ok = False
    has_ctrl = False
    for e in range(ne):
        if el_kind[e] == CTRL or el_kind[e] == CTRL0:
            has_ctrl = True
    # controlled loads: the table digit of the resistance at the current sample (cdig; at the step's start
    # cdig_st), at the (sub-)step's start (sdig), of the latest iterate (idig); absorbed: at one bound over
    # the step, in its tables
    cdig = np.zeros(ne, dtype=np.int64)
    cdig_st = np.zeros(ne, dtype=np.int64)
    sdig = np.zeros(ne, dtype=np.int64)
    idig = np.zeros(ne, dtype=np.int64)
    absorbed = np.zeros(ne, dtype=np.bool_)
    rhs = np.empty(ng)
    eq_ch = np.empty(ng, dtype=np.int64)
    eq_y = np.empty((ng, 2), dtype=np.int64)
    eq_a = np.empty((ng, 2))
    eq_b = np.empty(ng)
    eq_r = np.empty(ng)
    mode = np.zeros(ne, dtype=np.int64)
    for e in range(ne):
        mode[e] = mode0[e]
    dR = np.zeros(ne)  # controlled loads: R_e - R_ref over the coming step
    # sub-stepping: the step's start, the sub-steps' inputs, the power terms at the sub-step points
    x_st = np.empty(n)
    g_st = np.empty(ng)
    md_st = np.zeros(ne, dtype=np.int64)
    dR_st = np.zeros(ne)
    fo = np.empty(n)
    ua = np.empty(m)
    ub = np.empty(m)
    nz = out.shape[1]
    zb = np.zeros(nz)
    nc = pcoef.shape[0]
    nt = 10
    npr = pz_ptr.shape[0] - 1
    yp = np.zeros(npr)
    PzT = np.zeros((nz, npr))  # the power terms' output rows, dense and transposed (see _power_terms)
    PuT = np.zeros((m, npr))
    for q in range(npr):
        for t in range(pz_ptr[q], pz_ptr[q + 1]):
            PzT[pz_idx[t], q] = pz_val[t]
        for t in range(pu_ptr[q], pu_ptr[q + 1]):
            PuT[pu_idx[t], q] = pu_val[t]
    p_st = np.zeros(nt * nc)
    p_a = np.zeros(nt * nc)
    p_b = np.zeros(nt * nc)
    fine_int = np.zeros(nt * nc)
    corr_all = np.zeros(nt * nc)
    corr_mov = np.zeros(nt * nc)
    xm = np.empty(n)
    gm = np.empty(ng)
    has_rect = False
    for e in range(ne):
        if rect_bit[e] != 0 and el_par[e, 0] > 0.0:
            has_rect = True
    h_s = dt / nsub
    has_mom = False
    for e in range(ne):
        if mom_el[e] >= 0:
            has_mom = True
    xs0 = np.empty(n)  # the (sub-)step's start: state, channels, controlled loads' R_e - R_ref
    gsub0 = np.empty(ng)
    dRs0 = np.zeros(ne)
    mu = np.zeros(4)
    pend = np.zeros(nt * nc)  # the step's exact-minus-trapezoid terms, booked once it is not redone
    # measurements at the first sample
    for q in range(ny):
        acc = 0.0
        for t in range(sx_ptr[q], sx_ptr[q + 1]):
            acc += sx_val[t] * x[sx_idx[t]]
        for t in range(su_ptr[q], su_ptr[q + 1]):
            acc += su_val[t] * u[0, su_idx[t]]
        y[q] = acc
    for s in range(n):
        out[0, s] = x[s]
    for c in range(ng):
        out[0, n + c] = g[c]
    for e in range(ne):
        modes[0, e] = mode[e]
        if el_aux[e] >= 0:  # the controller's resistance at the first sample
            out[0, el_aux[e]] = controlled_resistance(int(el_par[e, 7]), el_par[e, 5], el_par[e, 6], el_par[e, 0],
                                                      el_par[e, 1], el_par[e, 3], el_par[e, 4],
                                                      y[el_y[e, 1]], y[el_y[e, 2]])
            dR[e] = out[0, el_aux[e]] - el_par[e, 2]
            if ctrl_unit[e] != 0:
                cdig[e] = bound_digit(out[0, el_aux[e]], el_par[e, 0], el_par[e, 1])
    for k0 in range(0, N - 1, BLOCK):
        k1 = min(N - 1, k0 + BLOCK)
        nb = k1 - k0
        # input forcing of the block's steps: Gamma0 u[k] + Gamma1 u[k+1]
        np.dot(u[k0:k1], G0T[0], F[:nb])
        np.dot(u[k0 + 1 : k1 + 1], G1T[0], F1[:nb])
        for kk in range(nb):  # element by element: an array assignment makes numba compile its shape-error text
            for i in range(n):
                F[kk, i] += F1[kk, i]
        for kk in range(nb):
            k = k0 + kk
            for i in range(n):
                x_st[i] = x[i]
            for c in range(ng):
                g_st[c] = g[c]
            for e in range(ne):
                md_st[e] = mode[e]
                dR_st[e] = dR[e]
                cdig_st[e] = cdig[e]
            fine = False
            while True:
                nstep = nsub if fine else 1
                if fine:  # the power terms at the step's start (its sample)
                    _power_terms(x, g, dR, el_aux, el_par, u[k], n, ng, zb, PzT, PuT, yp, pcoef, p_st)
                    for rr in range(nt * nc):
                        p_a[rr] = p_st[rr]
                        fine_int[rr] = 0.0
                for jsub in range(nstep):
                    if fine:  # the sub-step's inputs, linear between the samples, and its forcing
                        a0 = jsub / nstep
                        a1 = (jsub + 1) / nstep
                        for c in range(m):
                            du = u[k + 1, c] - u[k, c]
                            ua[c] = u[k, c] + a0 * du
                            ub[c] = u[k + 1, c] if jsub == nstep - 1 else u[k, c] + a1 * du
                    else:
                        for c in range(m):
                            ua[c] = u[k, c]
                            ub[c] = u[k + 1, c]
                    # -- start values: a first-order-held channel starts from its value at the sample
                    for c in range(ng):
                        gs[c] = g[c] if foh[c] else 0.0
                    if has_mom:
                        for i in range(n):
                            xs0[i] = x[i]
                        for c in range(ng):
                            gsub0[c] = g[c]
                        for e in range(ne):
                            dRs0[e] = dR[e]
                    # -- the bridges blocked at the (sub-)step's start: while they stay blocked, the step is the
                    # reference's with their current held at zero (tables by the mask of such bridges)
                    smask = 0
                    for e in range(ne):
                        if rect_bit[e] != 0 and mode[e] == 0:
                            smask += rect_bit[e]
                        sdig[e] = cdig[e]  # a controlled load at a bound: first guess, it stays there
                        idig[e] = cdig[e]
                    pmask = -1
                    converged = False
                    changed_any = False
                    for it in range(MAX_ITER):
                        stats[1] += 1
                        cmask = 0
                        for e in range(ne):
                            if rect_bit[e] != 0 and mode[e] == 0 and (smask & rect_bit[e]) != 0:
                                cmask += rect_bit[e]
                        force_ref = it >= 10  # the tables' choice did not settle: the reference's
                        for e in range(ne):
                            absorbed[e] = ctrl_unit[e] != 0 and not force_ref and sdig[e] != 0 and idig[e] == sdig[e]
                            if absorbed[e]:
                                cmask += sdig[e] * ctrl_unit[e]
                        if cmask != pmask:  # -- prediction: the linear step plus the start values
                            pmask = cmask
                            tix = cmask + (T if fine else 0)
                            P_ = PhiT[tix]
                            W0_ = W0T[tix]
                            We_ = WendT[tix]
                            Gy_ = Gy[tix]
                            if tix == 0:
                                for i in range(n):
                                    xh[i] = F[kk, i]
                            else:
                                G0_ = G0T[tix]
                                G1_ = G1T[tix]
                                for i in range(n):
                                    xh[i] = 0.0
                                for c in range(m):
                                    uac = ua[c]
                                    ubc = ub[c]
                                    for i in range(n):
                                        xh[i] += G0_[c, i] * uac + G1_[c, i] * ubc
                            _add_rows(xh, P_, x, n, n)
                            for c in range(ng):
                                gc = gs[c]
                                if gc != 0.0:
                                    for i in range(n):
                                        xh[i] += W0_[c, i] * gc
                            for q in range(ny):
                                acc = 0.0
                                for t in range(sx_ptr[q], sx_ptr[q + 1]):
                                    acc += sx_val[t] * xh[sx_idx[t]]
                                for t in range(su_ptr[q], su_ptr[q + 1]):
                                    acc += su_val[t] * ub[su_idx[t]]
                                yh[q] = acc
                            if has_ctrl and it == 0:  # the controllers' first iterate: with the last end values
                                for q in range(ny):
                                    y[q] = yh[q]
                                for c in range(ng):
                                    gc = g[c]
                                    if gc != 0.0:
                                        for q in range(ny):
                                            y[q] += Gy_[q, c] * gc
                        na = 0
                        for e in range(ne):
                            kind = el_kind[e]
                            md = mode[e]
                            c0 = el_ch[e, 0]
                            c1 = el_ch[e, 1]
                            if kind == RECT:
                                if md == 0 and (smask & rect_bit[e]) != 0:  # blocked throughout: no channel
                                    known[c0] = True
                                    g[c0] = 0.0
                                elif md == 0:  # blocked at the end: i = 0 there, g a multiplier
                                    known[c0] = False
                                    eq_ch[na] = c0
                                    eq_y[na, 0] = el_y[e, 0]
                                    eq_a[na, 0] = 1.0
                                    eq_y[na, 1] = -1
                                    eq_b[na] = 0.0
                                    eq_r[na] = 0.0
                                    na += 1
                                else:
                                    known[c0] = True
                                    g[c0] = md * el_par[e, 0]
                            elif kind == RECT0:
                                if md == 0 and (smask & rect_bit[e]) != 0:  # blocked throughout: no channel
                                    known[c0] = True
                                    g[c0] = 0.0
                                elif md == 0:  # g = e
                                    known[c0] = False
                                    eq_ch[na] = c0
                                    eq_y[na, 0] = el_y[e, 0]
                                    eq_a[na, 0] = -1.0
                                    eq_y[na, 1] = -1
                                    eq_b[na] = 1.0
                                    eq_r[na] = 0.0
                                    na += 1
                                else:
                                    known[c0] = True
                                    g[c0] = md * el_par[e, 0]
                            elif kind == CTRL or kind == CTRL0:
                                # the controller's resistance at the step's end, from this iterate's measurements
                                r_e = controlled_resistance(int(el_par[e, 7]), el_par[e, 5], el_par[e, 6], el_par[e, 0], el_par[e, 1], el_par[e, 3], el_par[e, 4],
                                                            y[el_y[e, 1]], y[el_y[e, 2]])
                                dR[e] = r_e - el_par[e, 2]
                                if absorbed[e]:  # at its bound throughout: in the tables
                                    known[c0] = True
                                    g[c0] = 0.0
                                else:
                                    known[c0] = False
                                    eq_ch[na] = c0
                                    eq_y[na, 0] = el_y[e, 0]
                                    eq_a[na, 0] = (-dR[e] if kind == CTRL
                                                   else -dR[e] / (el_par[e, 3] + el_par[e, 2] + dR[e]))
                                    eq_y[na, 1] = -1
                                    eq_b[na] = 1.0
                                    eq_r[na] = 0.0
                                    na += 1
                            elif kind == CLUTCH:
                                known[c0] = True
                                known[c1] = True
                                g[c0] = 0.0
                                g[c1] = 0.0
                                if md != 0:  # engaged: w = +v (extension clutch) or w = -v (compression)
                                    ce = c0 if md == 1 else c1
                                    known[ce] = False
                                    eq_ch[na] = ce
                                    eq_y[na, 0] = el_y[e, 1]
                                    eq_a[na, 0] = 1.0
                                    eq_y[na, 1] = el_y[e, 0]
                                    eq_a[na, 1] = -1.0 if md == 1 else 1.0
                                    eq_b[na] = 0.0
                                    eq_r[na] = 0.0
                                    na += 1
                            elif kind == TYRE:
                                if md == 0:
                                    known[c0] = True
                                    g[c0] = 0.0
                                else:  # airborne: g = -k_t (delta + delta_s)
                                    known[c0] = False
                                    eq_ch[na] = c0
                                    eq_y[na, 0] = el_y[e, 0]
                                    eq_a[na, 0] = el_par[e, 0]
                                    eq_y[na, 1] = -1
                                    eq_b[na] = 1.0
                                    eq_r[na] = -el_par[e, 0] * el_par[e, 1]
                                    na += 1
                            else:  # STOP
                                if md == 0:
                                    known[c0] = True
                                    g[c0] = 0.0
                                else:  # g = k s + c ds/dt + k c_b (bump, md=-1) or - k c_r (rebound, md=1)
                                    known[c0] = False
                                    eq_ch[na] = c0
                                    eq_y[na, 0] = el_y[e, 0]
                                    eq_a[na, 0] = -el_par[e, 0]
                                    eq_y[na, 1] = el_y[e, 1]
                                    eq_a[na, 1] = -el_par[e, 1]
                                    eq_b[na] = 1.0
                                    eq_r[na] = el_par[e, 0] * el_par[e, 2] if md == -1 else -el_par[e, 0] * el_par[e, 3]
                                    na += 1
                        # measurements with the known channels
                        for q in range(ny):
                            y[q] = yh[q]
                        for c in range(ng):
                            if known[c]:
                                gc = g[c]
                                if gc != 0.0:
                                    for q in range(ny):
                                        y[q] += Gy_[q, c] * gc
                        if na > 0:
                            for a in range(na):
                                r = eq_r[a]
                                for t in range(2):
                                    q = eq_y[a, t]
                                    if q >= 0:
                                        r -= eq_a[a, t] * y[q]
                                rhs[a] = r
                            # the equations' matrix depends on the modes only (and on the controlled loads'
                            # resistances): keep its inverse while they stay
                            valid = kinv_ok and not has_ctrl and kinv_tix == tix
                            if valid:
                                for e in range(ne):
                                    if kinv_mode[e] != mode[e]:
                                        valid = False
                                        break
                            if not valid:
                                for a in range(na):
                                    for b in range(na):
                                        v = eq_b[a] if a == b else 0.0
                                        cb = eq_ch[b]
                                        for t in range(2):
                                            q = eq_y[a, t]
                                            if q >= 0:
                                                v += eq_a[a, t] * Gy_[q, cb]
                                        K[a, b] = v
                                if not _invert(K, Kinv, na):
                                    break
                                kinv_ok = True
                                kinv_tix = tix
                                for e in range(ne):
                                    kinv_mode[e] = mode[e]
                            for a in range(na):
                                acc = 0.0
                                for b in range(na):
                                    acc += Kinv[a, b] * rhs[b]
                                c = eq_ch[a]
                                g[c] = acc
                                for q in range(ny):
                                    y[q] += Gy_[q, c] * acc
                        # consistency of every element's mode
                        changed = False
                        changed_mode = False
                        for e in range(ne):
                            kind = el_kind[e]
                            md = mode[e]
                            c0 = el_ch[e, 0]
                            c1 = el_ch[e, 1]
                            new = md
                            if kind == RECT:
                                if md == 0:
                                    # the voltage that keeps the current at zero: the multiplier, or with the
                                    # current held at zero the open-circuit voltage e - R i
                                    gv = y[el_y[e, 1]] if (smask & rect_bit[e]) != 0 else g[c0]
                                    if gv > el_par[e, 0] * (1.0 + 1e-10):
                                        new = 1
                                    elif gv < -el_par[e, 0] * (1.0 + 1e-10):
                                        new = -1
                                elif md * y[el_y[e, 0]] < 0.0:
                                    new = 0
                            elif kind == RECT0:
                                ye = y[el_y[e, 0]]
                                if md == 0:
                                    if ye > el_par[e, 0] * (1.0 + 1e-10):
                                        new = 1
                                    elif ye < -el_par[e, 0] * (1.0 + 1e-10):
                                        new = -1
                                elif md * ye < el_par[e, 0]:
                                    new = 0
                            elif kind == CLUTCH:
                                v = y[el_y[e, 0]]
                                w = y[el_y[e, 1]]
                                if md == 0:
                                    ge = w - v
                                    gc = w + v
                                    if ge < 0.0 or gc < 0.0:
                                        new = 1 if ge < gc else -1
                                elif md == 1:
                                    if g[c0] < 0.0:
                                        new = 0
                                    elif w + v < 0.0:
                                        new = -1
                                else:
                                    if g[c1] < 0.0:
                                        new = 0
                                    elif w - v < 0.0:
                                        new = 1
                            elif kind == CTRL or kind == CTRL0:
                                r_e = controlled_resistance(int(el_par[e, 7]), el_par[e, 5], el_par[e, 6], el_par[e, 0], el_par[e, 1], el_par[e, 3], el_par[e, 4],
                                                            y[el_y[e, 1]], y[el_y[e, 2]])
                                if abs(r_e - el_par[e, 2] - dR[e]) > 1e-12 * (el_par[e, 1] + el_par[e, 3]):
                                    changed = True
                                if ctrl_unit[e] != 0:  # the tables this end resistance asks for
                                    d2 = bound_digit(r_e, el_par[e, 0], el_par[e, 1])
                                    if absorbed[e] != (not force_ref and sdig[e] != 0 and d2 == sdig[e]):
                                        changed = True
                                    idig[e] = d2
                            elif kind == TYRE:
                                d = y[el_y[e, 0]] + el_par[e, 1]
                                if md == 0 and d < 0.0:
                                    new = 1
                                elif md == 1 and d >= 0.0:
                                    new = 0
                            elif kind == STOP:
                                s = y[el_y[e, 0]]
                                sd = y[el_y[e, 1]]
                                if md == 0:
                                    if s < -el_par[e, 2] and el_par[e, 0] * (s + el_par[e, 2]) + el_par[e, 1] * sd < 0.0:
                                        new = -1
                                    elif s > el_par[e, 3] and el_par[e, 0] * (s - el_par[e, 3]) + el_par[e, 1] * sd > 0.0:
                                        new = 1
                                elif md == -1:
                                    if not (s < -el_par[e, 2] and g[c0] < 0.0):
                                        new = 0
                                else:
                                    if not (s > el_par[e, 3] and g[c0] > 0.0):
                                        new = 0
                            if new != md:
                                mode[e] = new
                                changed = True
                                changed_mode = True
                        if not changed:
                            converged = True
                            break
                        if changed_mode:
                            changed_any = True
                    if not converged:
                        stats[0] += 1
                    if changed_any and not fine:
                        stats[2] += 1
                    for e in range(ne):  # a bridge blocked throughout: its channel reads the open-circuit voltage
                        if rect_bit[e] != 0 and mode[e] == 0 and (smask & rect_bit[e]) != 0:
                            g[el_ch[e, 0]] = y[el_y[e, 1]]
                        if ctrl_unit[e] != 0:
                            if absorbed[e]:  # a controlled load at its bound: the channel's value at the end
                                ye = y[el_y[e, 0]]
                                g[el_ch[e, 0]] = (dR[e] * ye if el_kind[e] == CTRL
                                                  else dR[e] / (el_par[e, 3] + el_par[e, 2] + dR[e]) * ye)
                            cdig[e] = idig[e]
                    # -- the state at the step's end
                    for i in range(n):
                        x[i] = xh[i]
                    for c in range(ng):
                        gc = g[c]
                        if gc != 0.0:
                            for i in range(n):
                                x[i] += We_[c, i] * gc
                    for e in range(ne):  # a blocked bridge carries no current: exactly, not to rounding
                        if el_kind[e] == RECT and mode[e] == 0:
                            x[sx_idx[sx_ptr[el_y[e, 0]]]] = 0.0
                    if has_mom:
                        # a controlled load with inductance whose channel the (sub-)step holds linear (not at one
                        # bound throughout): its circuit's dissipation from the circuit's energy balance,
                        # L di/dt = k_e v_d - (R_i + R_ref) i - g  =>  int (R_i + R_ref) i^2 + g i =
                        # k_e int v_d i - L (i1^2 - i0^2) / 2, with the current's moments mu_k = int (t/h)^k i dt
                        # (exact, tables mom) and v_d the cubic through its end values and slopes. The winding's
                        # share stays the samples' trapezoid of R_i i^2, the load gets the rest (at a jump between
                        # the bounds the current gives up L i^2 / 2 within microseconds, which the samples do not
                        # see); the (k_f - k_e) i v_d part of the mechanical loss from the same int v_d i.
                        hh = h_s if fine else dt
                        for e in range(ne):
                            qq = mom_el[e]
                            if qq < 0 or absorbed[e]:
                                continue
                            j = int(mom_par[e, 2])
                            # mu_k = int (t/h)^k i dt, k = 0..3
                            for kq in range(4):
                                row = 4 * qq + kq
                                acc = 0.0
                                for s in range(n):
                                    acc += mom[tix, row, s] * xs0[s]
                                for c in range(m):
                                    acc += mom[tix, row, n + c] * ua[c] + mom[tix, row, n + m + c] * ub[c]
                                for c in range(ng):
                                    gw = gs[c] if foh[c] else g[c]
                                    acc += mom[tix, row, n + 2 * m + c] * gw + mom[tix, row, n + 2 * m + ng + c] * g[c]
                                mu[kq] = acc
                            for c in range(ng):  # the channels as the step holds them, at its start
                                gm[c] = gs[c] if foh[c] else g[c]
                            i0 = _row(sr_ptr, sr_idx, sr_val, j, xs0, gsub0, n)
                            i1 = _row(sr_ptr, sr_idx, sr_val, j, x, g, n)
                            v0 = _row(sr_ptr, sr_idx, sr_val, nc + j, xs0, gsub0, n)
                            v1 = _row(sr_ptr, sr_idx, sr_val, nc + j, x, g, n)
                            d0 = _row(sr_ptr, sr_idx, sr_val, 2 * nc + j, xs0, gm, n)
                            d1 = _row(sr_ptr, sr_idx, sr_val, 2 * nc + j, x, g, n)
                            for c in range(m):
                                d0 += mom_au[j, c] * ua[c]
                                d1 += mom_au[j, c] * ub[c]
                            # int v_d i with v_d the cubic through its values and slopes at the ends
                            jv = (v0 * (mu[0] - 3.0 * mu[2] + 2.0 * mu[3]) + hh * d0 * (mu[1] - 2.0 * mu[2] + mu[3])
                                  + v1 * (3.0 * mu[2] - 2.0 * mu[3]) + hh * d1 * (mu[3] - mu[2]))
                            r_e0 = dRs0[e] + el_par[e, 2]  # the load's resistance at the (sub-)step's ends
                            r_e1 = dR[e] + el_par[e, 2]
                            r_i = el_par[e, 3]
                            ci = pcoef[j, 7]
                            # the circuit's dissipation minus the samples' trapezoid of it, to the load
                            dh = (mom_par[e, 1] * jv - 0.5 * mom_par[e, 0] * (i1 * i1 - i0 * i0)
                                  - 0.5 * hh * ((r_e0 + r_i) * i0 * i0 + (r_e1 + r_i) * i1 * i1))
                            dmk = ci * (jv - 0.5 * hh * (i0 * v0 + i1 * v1))
                            if fine:
                                fine_int[j] += dh
                                fine_int[4 * nc + j] += dmk
                            else:  # booked once the step is not redone
                                pend[j] += dh
                                pend[4 * nc + j] += dmk
                    if fine:  # the trapezoid of the power terms over the sub-step
                        _power_terms(x, g, dR, el_aux, el_par, ub, n, ng, zb, PzT, PuT, yp, pcoef, p_b)
                        for rr in range(nt * nc):
                            fine_int[rr] += 0.5 * h_s * (p_a[rr] + p_b[rr])
                            p_a[rr] = p_b[rr]
                if fine:
                    wk = 0.5 * (weight[k] + weight[k + 1])
                    for rr in range(nt * nc):
                        cr = fine_int[rr] - 0.5 * dt * (p_st[rr] + p_b[rr])
                        corr_all[rr] += cr
                        corr_mov[rr] += wk * cr
                    stats[3] += 1
                    break
                # an element switched within the step: redo it in sub-steps from its start
                switched = False
                if nsub > 1:
                    for e in range(ne):
                        if not el_sub[e]:
                            continue
                        if mode[e] != md_st[e]:
                            # (a bridge without threshold is its resistor: its switches change nothing)
                            if not (rect_bit[e] != 0 and el_par[e, 0] == 0.0):
                                switched = True
                        if cdig[e] != cdig_st[e]:  # a controlled load reached or left a bound
                            switched = True
                if not switched:
                    if has_mom:
                        wk = 0.5 * (weight[k] + weight[k + 1])
                        for rr in range(nt * nc):
                            if pend[rr] != 0.0:
                                corr_all[rr] += pend[rr]
                                corr_mov[rr] += wk * pend[rr]
                                pend[rr] = 0.0
                    if has_rect:
                        # Simpson's rule instead of the trapezoid for the electrical power terms over a step in which a bridge
                        # with a threshold conducts (see the docstring's last paragraph)
                            need = False
                            for e in range(rect_bit.shape[0]):
                                if rect_bit[e] != 0 and (md_st[e] != 0 or mode[e] != 0) and el_par[e, 0] > 0.0:
                                    need = True
                            if need:
                                for c in range(m):
                                    ua[c] = 0.5 * (u[k, c] + u[k + 1, c])
                                for c in range(ng):
                                    gm[c] = 0.5 * (gs[c] + g[c]) if foh[c] else g[c]
                                Ps = PhiT[tix + 2 * T]
                                G0s = G0T[tix + 2 * T]
                                G1s = G1T[tix + 2 * T]
                                W0s = W0T[tix + 2 * T]
                                Wes = WendT[tix + 2 * T]
                                # along the states, as the step's prediction (every state: vectorized, this is
                                # cheaper than the few that the rows read)
                                for i in range(n):
                                    xm[i] = 0.0
                                for c in range(m):
                                    uk = u[k, c]
                                    uac = ua[c]
                                    for i in range(n):
                                        xm[i] += G0s[c, i] * uk + G1s[c, i] * uac
                                _add_rows(xm, Ps, x_st, n, n)
                                for c in range(ng):
                                    gsc = gs[c]
                                    gmc = gm[c]
                                    for i in range(n):
                                        xm[i] += W0s[c, i] * gsc + Wes[c, i] * gmc
                                for e in range(rect_bit.shape[0]):  # a bridge blocked throughout reads its open-circuit voltage
                                    if rect_bit[e] != 0 and mode[e] == 0 and (smask & rect_bit[e]) != 0:
                                        q = el_y[e, 1]
                                        acc = 0.0
                                        for t in range(sx_ptr[q], sx_ptr[q + 1]):
                                            acc += sx_val[t] * xm[sx_idx[t]]
                                        for t in range(su_ptr[q], su_ptr[q + 1]):
                                            acc += su_val[t] * ua[su_idx[t]]
                                        gm[el_ch[e, 0]] = acc
                                wk = 0.5 * (weight[k] + weight[k + 1])
                                for j in range(nc):
                                    if sim_corner[j] == 0:
                                        continue
                                    ri, hr, vb, dv, ci = pcoef[j, 0], pcoef[j, 1], pcoef[j, 2], pcoef[j, 4], pcoef[j, 7]
                                    i0 = _row(sr_ptr, sr_idx, sr_val, j, x_st, g_st, n)
                                    i1 = _row(sr_ptr, sr_idx, sr_val, j, x, g, n)
                                    im = _row(sr_ptr, sr_idx, sr_val, j, xm, gm, n)
                                    v0 = _row(sr_ptr, sr_idx, sr_val, nc + j, x_st, g_st, n)
                                    v1 = _row(sr_ptr, sr_idx, sr_val, nc + j, x, g, n)
                                    vm = _row(sr_ptr, sr_idx, sr_val, nc + j, xm, gm, n)
                                    f = 2.0 * dt / 3.0
                                    d2 = im * im - 0.5 * (i0 * i0 + i1 * i1)
                                    d1 = abs(im) - 0.5 * (abs(i0) + abs(i1))
                                    dm = im * vm - 0.5 * (i0 * v0 + i1 * v1)
                                    cr0 = f * (hr * d2 + vb * d1)
                                    cr1 = f * vb * d1
                                    cr2 = f * ri * d2
                                    cr3 = f * dv * d1
                                    cr4 = f * ci * dm
                                    corr_all[j] += cr0
                                    corr_mov[j] += wk * cr0
                                    corr_all[nc + j] += cr1
                                    corr_mov[nc + j] += wk * cr1
                                    corr_all[2 * nc + j] += cr2
                                    corr_mov[2 * nc + j] += wk * cr2
                                    corr_all[3 * nc + j] += cr3
                                    corr_mov[3 * nc + j] += wk * cr3
                                    corr_all[4 * nc + j] += cr4
                                    corr_mov[4 * nc + j] += wk * cr4
                    break
                for i in range(n):
                    x[i] = x_st[i]
                for c in range(ng):
                    g[c] = g_st[c]
                for e in range(ne):
                    mode[e] = md_st[e]
                    dR[e] = dR_st[e]
                    cdig[e] = cdig_st[e]
                if has_mom:
                    for rr in range(nt * nc):
                        pend[rr] = 0.0
                fine = True
            for s in range(n):
                out[k + 1, s] = x[s]
            for c in range(ng):
                out[k + 1, n + c] = g[c]
            for e in range(ne):
                modes[k + 1, e] = mode[e]
                if el_aux[e] >= 0:
                    out[k + 1, el_aux[e]] = dR[e] + el_par[e, 2]
    return corr_all, corr_mov

# -- the summaries of a run in one compiled pass ----------------------------------------------------------------

# The linear pass's block outputs, W_k filter and reduction of the partial sums, the same Python functions
# compiled inline into the summary pass (see controlled_resistance: its bits must not depend on what was
# compiled before).
block_outputs = numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True,
                           inline="always")(getattr(_block_outputs, "py_func", _block_outputs))
weighted_block = numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True,
                            inline="always")(getattr(_weighted_block, "py_func", _weighted_block))
reduce_lanes = numba.njit(cache=True, boundscheck=False, nogil=True,
                          inline="always")(getattr(_reduce, "py_func", _reduce))

#: Quantities per corner the summary pass reads (rows ``q * nc + j`` of its output rows), in this order.
SUMMARY_OUTPUTS = ("current", "strut_velocity", "strut_acceleration", "drive_velocity", "drive_acceleration",
                   "device_force", "strut_displacement", "tire_force", "wheel_velocity", "stop_force",
                   "load_resistance")
#: The power terms the pass sums, in the order of :data:`ehsa.nonlinear.POWER_TERMS`.
SUMMARY_TERMS = ("harvested", "battery_stored", "copper_loss", "diode_loss", "mechanical_loss", "cable_loss",
                 "viscous_loss", "clutch_loss", "stop_loss", "dissipated")
#: Per-corner constants of the power terms (columns of ``coef``).
SUMMARY_COEFFICIENTS = ("internal_resistance", "harvest_i2", "bus_voltage", "controlled", "diode_drops",
                        "input_mass_loss", "drive_mass_loss", "force_constant_loss", "clutch_drag",
                        "series_damping", "viscous_damping", "stop_stiffness", "bump_clearance",
                        "rebound_clearance", "has_stops")
#: Entries of the pass's integer layout: corners, acceleration channels, pitch-velocity row (-1: none),
#: first acceleration-channel row (3 rows per channel: acceleration, rate, feedthrough), column of the
#: longitudinal acceleration in the inputs (-1: none).
SUMMARY_LAYOUT = ("nc", "nacc", "row_pitch_velocity", "row_acceleration", "col_accel_x")


@numba.njit(cache=True, boundscheck=False, fastmath={"contract"}, nogil=True)
def summary_pass(z, u, modes, weight, xp, xi, xv, up, ui, uv, lay, coef, tyre_col, s0, dt, acoef, kt, wl, ws, wo,
                 wf, wc, wr):
    """Every summary of a nonlinear run in one pass over its augmented states ``z`` (N, nz).

    Rows (CSR ``xp, xi, xv`` over ``z``, ``up, ui, uv`` over ``u``): quantity
    ``q`` of :data:`SUMMARY_OUTPUTS` at corner ``j`` in row ``q * nc + j``,
    then the pitch velocity, then three rows per acceleration channel (as
    ``ehsa._kernels_simulation.accumulate``: the acceleration, its rate, its
    feedthrough), in the layout :data:`SUMMARY_LAYOUT` says. The output rows
    of a block come from ``ehsa._kernels_simulation.block_outputs``, the
    W_k weighting from its ``weighted_block`` and the partial sums' totals
    from its ``_reduce``: the linear pass's machinery.
    ``coef`` (nc, len(SUMMARY_COEFFICIENTS)); ``tyre_col`` (nc,) the column
    of each corner's tyre element in ``modes`` (-1: no lift-off); ``s0``
    (nc,) the strut displacements at the start.

    Returns ``sums`` (2 * nt * nc,): the power terms of
    :data:`SUMMARY_TERMS` summed over all samples (row ``t * nc + j``) then
    over the moving ones (``weight``); ``ends`` (2, nt * nc) their first and
    last values; ``ride`` (3, nc): the sums of the squared tyre force and of
    the squared travel about ``s0``, the largest |travel|; ``channels``
    (nacc, 4) the sums of a², a_w², a_w⁴ and the largest |a|; ``audit``
    (nc + 3,): the road's work on each tyre (trapezoid with the
    Euler-Maclaurin end correction while the tyre is on the road), the sum of
    the pitch moment's power and its first and last values. Each sum is kept
    as ``LANES`` partial sums in sample order, added at the end.
    """
    N, nz = z.shape
    m = u.shape[1]
    nc = lay[0]
    nacc = lay[1]
    rpv = lay[2]
    racc = lay[3]
    acol = lay[4]
    nt = 10
    B = _LANES
    nrow = xp.shape[0] - 1
    nw = wc.shape[0]
    xt = np.zeros((nz, B))
    ut = np.zeros((m, B))
    y = np.zeros((nrow, B))
    part = np.zeros((2 * nt * nc, B))
    pt = np.zeros((nt, B))
    ends = np.zeros((2, nt * nc))
    ride = np.zeros((2 * nc, B))
    peak = np.zeros((nc, B))
    chan = np.zeros((nacc, 3, B))
    chanpk = np.zeros((nacc, B))
    road = np.zeros((nc, B))
    accin = np.zeros(B)
    acc_ends = np.zeros(2)
    wst = np.zeros((nacc, nw))
    carry = np.zeros((nacc, 3))
    carry_t = np.zeros((nc, 4))
    q = np.zeros((4, B))
    wb = np.zeros((nw, B))
    aw = np.zeros(B)
    on = np.ones(B)
    mov = nt * nc
    c12 = dt / 12.0
    for k0 in range(0, N, B):
        L = min(B, N - k0)
        block_outputs(z, k0, L, u, k0, xp, xi, xv, up, ui, uv, xt, ut, y)
        w = weight[k0 : k0 + L]
        for j in range(nc):
            yi, yv, ya_s = y[j], y[nc + j], y[2 * nc + j]
            yvd, yad, yf = y[3 * nc + j], y[4 * nc + j], y[5 * nc + j]
            ys, ytf, ywv = y[6 * nc + j], y[7 * nc + j], y[8 * nc + j]
            yst, yre = y[9 * nc + j], y[10 * nc + j]
            ri, hr, vb, hc, dv = coef[j, 0], coef[j, 1], coef[j, 2], coef[j, 3], coef[j, 4]
            ca, cd, ci, drag, cs, cv = coef[j, 5], coef[j, 6], coef[j, 7], coef[j, 8], coef[j, 9], coef[j, 10]
            kst, cb, cr, has_stop = coef[j, 11], coef[j, 12], coef[j, 13], coef[j, 14]
            for kk in range(L):
                i = yi[kk]
                v = yv[kk]
                vd = yvd[kk]
                i2 = i * i
                ai = abs(i)
                pt[0, kk] = hr * i2 + vb * ai + hc * yre[kk] * i2
                pt[1, kk] = vb * ai
                pt[2, kk] = ri * i2
                pt[3, kk] = dv * ai
                pt[4, kk] = ca * ya_s[kk] * v + cd * yad[kk] * vd + ci * i * vd
                dm = v - vd
                dp = vd + v
                pt[5, kk] = cs * (dm * dm)
                pt[6, kk] = cv * (v * v)
                pt[7, kk] = drag * (dm * dm + dp * dp)
                if has_stop != 0.0:
                    s = ys[kk]
                    db = max(-s - cb, 0.0)
                    dr = max(s - cr, 0.0)
                    pt[8, kk] = (yst[kk] - kst * (dr - db)) * v
                else:
                    pt[8, kk] = 0.0
                pt[9, kk] = yf[kk] * v
            for t in range(nt):
                r = t * nc + j
                a = part[r]
                am = part[mov + r]
                p = pt[t]
                for kk in range(L):
                    a[kk] += p[kk]
                    am[kk] += w[kk] * p[kk]
                if k0 == 0:
                    ends[0, r] = p[0]
                if k0 + L == N:
                    ends[1, r] = p[L - 1]
            # ride: tyre force and travel
            tt = ride[j]
            ss = ride[nc + j]
            pk = peak[j]
            sj = s0[j]
            for kk in range(L):
                tf = ytf[kk]
                tt[kk] += tf * tf
                d = ys[kk] - sj
                ss[kk] += d * d
                pk[kk] = max(pk[kk], abs(d))
            # audit: the road's work on the tyre, step k-1 -> k in lane (k - 1) mod LANES
            tc = tyre_col[j]
            for kk in range(L):
                on[kk] = 1.0 if tc < 0 else (1.0 if modes[k0 + kk, tc] == 0 else 0.0)
            uj = ut[j]
            rd = road[j]
            ktj = kt[j]
            for kk in range(1, L):
                du = uj[kk] - uj[kk - 1]
                rdot = du / dt
                slope0 = on[kk - 1] * ktj * (rdot - ywv[kk - 1])
                slope1 = on[kk] * ktj * (rdot - ywv[kk])
                rd[kk - 1] += du * (0.5 * (ytf[kk - 1] + ytf[kk]) - c12 * (slope1 - slope0))
            if k0 > 0:
                du = uj[0] - carry_t[j, 2]
                rdot = du / dt
                slope0 = carry_t[j, 3] * ktj * (rdot - carry_t[j, 1])
                slope1 = on[0] * ktj * (rdot - ywv[0])
                rd[B - 1] += du * (0.5 * (carry_t[j, 0] + ytf[0]) - c12 * (slope1 - slope0))
            carry_t[j, 0] = ytf[L - 1]
            carry_t[j, 1] = ywv[L - 1]
            carry_t[j, 2] = uj[L - 1]
            carry_t[j, 3] = on[L - 1]
        # acceleration channels: the linear pass's weighting of a cubic Hermite input
        for ch in range(nacc):
            ya = y[racc + 3 * ch]
            a2 = chan[ch, 0]
            apk = chanpk[ch]
            for kk in range(L):
                a = ya[kk]
                a2[kk] += a * a
                apk[kk] = max(apk[kk], abs(a))
            weighted_block(ya, y[racc + 3 * ch + 1], y[racc + 3 * ch + 2], L, k0, dt, wl, ws, wo, wf, wc, wr,
                           wst[ch], carry[ch], q, wb, aw)
            w2 = chan[ch, 1]
            w4 = chan[ch, 2]
            for kk in range(L):
                t2 = aw[kk] * aw[kk]
                w2[kk] += t2
                w4[kk] += t2 * t2
        if rpv >= 0:
            ypv = y[rpv]
            ua = ut[acol]
            for kk in range(L):
                p = acoef * ua[kk] * ypv[kk]
                accin[kk] += p
                if k0 + kk == 0:
                    acc_ends[0] = p
                if k0 + kk == N - 1:
                    acc_ends[1] = p
    sums, peaks, channels, work = reduce_lanes(part, peak, chan, chanpk, road, accin)
    rides = np.zeros((3, nc))
    for j in range(nc):
        t = 0.0
        t2 = 0.0
        for kk in range(B):
            t += ride[j, kk]
            t2 += ride[nc + j, kk]
        rides[0, j] = t
        rides[1, j] = t2
        rides[2, j] = peaks[j]
    audit = np.zeros(nc + 3)
    for j in range(nc + 1):
        audit[j] = work[j]
    audit[nc + 1] = acc_ends[0]
    audit[nc + 2] = acc_ends[1]
    return sums, ends, rides, channels, audit
