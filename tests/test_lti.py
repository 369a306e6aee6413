"""Exact FOH propagation: against scipy.signal.lsim, against closed-form continuous solutions, and input checks."""

import numba
import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from ehsa import lti
from ehsa.lti import (
    DiscreteFOH,
    discretize_foh,
    max_relative_deviation,
    propagate,
    require_stable,
    simulate_lti,
    validate_state_space,
)

METHODS = ["auto", "modal", "loop"]


def _rot(sigma, omega):
    return np.array([[sigma, omega], [-omega, sigma]])


def random_stable_system(n, m, p, seed, *, stiff=True, light_zeta=0.02, with_light=True):
    """Random stable (A, B, C, D) with prescribed modes, hidden by a random similarity.

    Modes: an electrical pole at -7400 rad/s (``stiff``), one lightly damped
    pair (zeta = ``light_zeta``) at 1-3 Hz, the others pairs between 1 and 25 Hz
    with zeta in [0.05, 0.5], and real poles between -1 and -50 rad/s to fill up.
    """
    rng = np.random.default_rng(seed)
    blocks, k = [], 0
    if stiff:
        blocks.append(np.array([[-7400.0]]))
        k += 1
    first = with_light
    while k + 2 <= n - 1 or (k + 2 <= n and not stiff):
        if first:
            f, z = rng.uniform(1.0, 3.0), light_zeta
            first = False
        else:
            f, z = rng.uniform(1.0, 25.0), rng.uniform(0.05, 0.5)
        w = 2 * np.pi * f
        blocks.append(_rot(-z * w, w * np.sqrt(1 - z * z)))
        k += 2
    while k < n:
        blocks.append(np.array([[-rng.uniform(1.0, 50.0)]]))
        k += 1
    return _hidden_modes(blocks, m, p, rng)


def _hidden_modes(blocks, m, p, rng):
    """(A, B, C, D) with A the block-diagonal ``blocks`` under a random similarity; dense B, C, D."""
    n = sum(b.shape[0] for b in blocks)
    S = rng.standard_normal((n, n)) + 3.0 * np.eye(n)
    A = S @ scipy.linalg.block_diag(*blocks) @ np.linalg.inv(S)
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    D = 0.1 * rng.standard_normal((p, m))
    return A, B, C, D


def road_like_input(N, m, seed, scale=1e-2):
    """Random-walk samples (the FOH input is their piecewise-linear interpolation)."""
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.standard_normal((N, m)), axis=0) * scale


def lsim_ref(A, B, C, D, t, u, x0):
    _, y, x = scipy.signal.lsim((A, B, C, D), u, t, X0=x0, interp=True)
    return y.reshape(t.size, -1), x.reshape(t.size, -1)


# --------------------------------------------------------------------------- against lsim


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    "n, m, p, N, dt, seed",
    [
        (22, 5, 40, 20000, 1e-3, 1),
        (18, 5, 30, 5000, 2e-3, 2),
        (26, 5, 60, 2000, 1e-3, 3),
        (20, 5, 35, 70001, 1e-3, 4),  # several chunks: superposition across chunk boundaries
    ],
)
def test_matches_lsim_foh(n, m, p, N, dt, seed, method):
    A, B, C, D = random_stable_system(n, m, p, seed)
    t = np.arange(N) * dt
    u = road_like_input(N, m, seed + 100)
    x0 = np.random.default_rng(seed + 200).standard_normal(n)
    y_ref, x_ref = lsim_ref(A, B, C, D, t, u, x0)
    disc = discretize_foh(A, B, C, D, dt)
    y, x = propagate(disc, u, x0, method=method, return_states=True)
    assert y.shape == (N, p) and x.shape == (N, n)
    assert max_relative_deviation(y, y_ref) < 1e-9
    assert max_relative_deviation(x, x_ref) < 1e-9
    # without states, same outputs bit for bit
    assert np.array_equal(propagate(disc, u, x0, method=method), y)


def fast_decaying_system(n, m, p, seed):
    """Random stable system whose slowest mode decays at 20 1/s (no lightly damped pair)."""
    rng = np.random.default_rng(seed)
    blocks, k = [np.array([[-7400.0]])], 1
    while k + 2 <= n:
        blocks.append(_rot(-rng.uniform(20.0, 60.0), 2 * np.pi * rng.uniform(1.0, 25.0)))
        k += 2
    while k < n:
        blocks.append(np.array([[-rng.uniform(20.0, 100.0)]]))
        k += 1
    return _hidden_modes(blocks, m, p, rng)


def test_one_pass_scheme_matches_lsim_and_the_two_pass_scheme():
    """Chunks from zero states plus the free response of their true start states (module notes (c))."""
    n, m, p, N, dt = 17, 5, 12, 60001, 2e-3
    A, B, C, D = fast_decaying_system(n, m, p, 8)
    disc = discretize_foh(A, B, C, D, dt)
    # the record is long enough for the one-pass scheme with this system
    assert lti._decay_horizon(disc.modal) * lti._ONE_PASS_MIN_RATIO <= -(-N // lti._ONE_PASS_CHUNKS)
    t = np.arange(N) * dt
    u = road_like_input(N, m, 9)
    x0 = np.random.default_rng(10).standard_normal(n)
    y_ref, x_ref = lsim_ref(A, B, C, D, t, u, x0)
    y, x, xf = propagate(disc, u, x0, method="modal", return_states=True, return_final_state=True)
    assert max_relative_deviation(y, y_ref) < 1e-9
    assert max_relative_deviation(x, x_ref) < 1e-9
    np.testing.assert_allclose(xf, x_ref[-1], rtol=1e-9, atol=1e-12 * np.abs(x_ref).max())
    # the full-state two-pass recursion gives the same, within rounding
    y_loop = propagate(disc, u, x0, method="loop")
    assert max_relative_deviation(y, y_loop) < 1e-11
    # and the chunk boundaries leave no trace: the step from row k to k+1 is the recursion's
    L = -(-N // lti._ONE_PASS_CHUNKS)
    k = np.arange(L, N, L)
    step = x[k - 1] @ disc.Phi.T + u[k - 1] @ disc.Gamma0.T + u[k] @ disc.Gamma1.T
    np.testing.assert_allclose(x[k], step, rtol=0, atol=1e-11 * np.abs(x).max())
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        y1 = propagate(disc, u, x0, method="modal")
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(y1, y)


def test_the_test_systems_have_the_intended_modes():
    A, *_ = random_stable_system(22, 5, 40, 1)
    lam = np.linalg.eigvals(A)
    assert np.min(lam.real) == pytest.approx(-7400.0, rel=1e-9)
    zeta = -lam.real / np.abs(lam)
    assert np.min(zeta[np.abs(lam.imag) > 0]) == pytest.approx(0.02, rel=1e-6)


def test_discretization_is_lsims_and_consistent_with_zoh():
    A, B, C, D = random_stable_system(12, 3, 4, 7)
    dt = 1e-3
    disc = discretize_foh(A, B, C, D, dt)
    np.testing.assert_allclose(disc.Phi, scipy.linalg.expm(A * dt), rtol=1e-12, atol=1e-14)
    # a constant input is linear too: Gamma0 + Gamma1 is the ZOH input matrix
    Ad, Bd, *_ = scipy.signal.cont2discrete((A, B, C, D), dt, method="zoh")
    np.testing.assert_allclose(disc.Gamma0 + disc.Gamma1, Bd, rtol=1e-10, atol=1e-15)
    np.testing.assert_array_equal(disc.C, C)
    assert disc.dt == dt and (disc.n, disc.m, disc.p) == (12, 3, 4)


def test_simulate_lti_matches_lsim_and_takes_x0_at_first_sample():
    A, B, C, D = random_stable_system(10, 2, 3, 11)
    t = np.arange(3000) * 1e-3
    u = road_like_input(t.size, 2, 12)
    x0 = np.linspace(-1.0, 1.0, 10)
    y_ref, x_ref = lsim_ref(A, B, C, D, t, u, x0)
    y, x = simulate_lti(A, B, C, D, t, u, x0)
    assert max_relative_deviation(y, y_ref) < 1e-9
    # shifting the time origin changes nothing: x0 is the state at t[0]
    y2, _ = simulate_lti(A, B, C, D, t + 5.0, u, x0)
    assert max_relative_deviation(y2, y) < 1e-9  # dt from t + 5 differs in the last bits
    np.testing.assert_array_equal(x[0], x0)


# --------------------------------------------------------------------------- against closed-form solutions


@pytest.mark.parametrize("method", ["modal", "loop"])
@pytest.mark.parametrize("a", [-3.0, -7400.0])
def test_scalar_system_piecewise_linear_input_is_exact(a, method):
    # dx/dt = a x + b u with u linear on every [t_k, t_k+1]: over one step of length h,
    # x(t_k + h) = e^{ah} x_k + b [u_k (e^{ah} - 1)/a + s (e^{ah} - 1 - a h)/a^2], s = slope
    b, c, d = 2.5, 1.5, 0.3
    dt, N = 1e-3, 4000
    rng = np.random.default_rng(21)
    u = rng.uniform(-1.0, 1.0, N)
    x0 = 0.7
    ea = np.exp(a * dt)
    x = np.empty(N)
    x[0] = x0
    for k in range(N - 1):
        s = (u[k + 1] - u[k]) / dt
        x[k + 1] = ea * x[k] + b * (u[k] * np.expm1(a * dt) / a + s * (np.expm1(a * dt) - a * dt) / a**2)
    y_exact = c * x + d * u
    disc = discretize_foh([[a]], [[b]], [[c]], [[d]], dt)
    y = propagate(disc, u, [x0], method=method)
    np.testing.assert_allclose(y[:, 0], y_exact, rtol=1e-11, atol=1e-13 * np.max(np.abs(y_exact)))


def _ramp_response(t, zeta, w):
    """Unit-ramp response (from rest) of w^2/(s^2 + 2 zeta w s + w^2), by partial fractions."""
    t = np.maximum(t, 0.0)
    wd = w * np.sqrt(1.0 - zeta**2)
    decay = np.exp(-zeta * w * t)
    return t - 2 * zeta / w + decay * (2 * zeta / w * np.cos(wd * t) + (2 * zeta**2 - 1) / wd * np.sin(wd * t))


@pytest.mark.parametrize("method", ["modal", "loop"])
@pytest.mark.parametrize("zeta, f_hz", [(0.02, 1.5), (0.3, 12.0)])
def test_second_order_ramp_hold_ramp_is_exact(zeta, f_hz, method):
    # u: ramp up (slope r1) until T1, hold until T2, ramp down (slope r2) afterwards --
    # piecewise linear with kinks on samples, so the FOH solution must be exact there.
    w = 2 * np.pi * f_hz
    A = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    B = np.array([[0.0], [w**2]])
    C = np.array([[1.0, 0.0]])
    D = np.zeros((1, 1))
    dt, N = 1e-3, 8000
    t = np.arange(N) * dt
    T1, T2, r1, r2 = 0.5, 2.0, 0.04, -0.03
    u = r1 * t - r1 * np.maximum(t - T1, 0) + r2 * np.maximum(t - T2, 0)
    exact = (
        r1 * _ramp_response(t, zeta, w)
        - r1 * _ramp_response(t - T1, zeta, w) * (t >= T1)
        + r2 * _ramp_response(t - T2, zeta, w) * (t >= T2)
    )
    y, _ = simulate_lti(A, B, C, D, t, u[:, None], method=method)
    np.testing.assert_allclose(y[:, 0], exact, rtol=0, atol=1e-11 * np.max(np.abs(exact)))


@pytest.mark.parametrize("method", ["modal", "loop"])
def test_step_reaches_dc_gain(method):
    A, B, C, D = random_stable_system(22, 5, 40, 31, with_light=False)
    assert np.max(np.linalg.eigvals(A).real) < -0.5  # slowest mode settles within 100 s
    dt, N = 5e-3, 40000  # 200 s
    u_step = np.array([0.01, -0.02, 0.015, 0.0, 1.2])
    u = np.tile(u_step, (N, 1))
    y, x = simulate_lti(A, B, C, D, np.arange(N) * dt, u, method=method)
    y_dc = (-C @ np.linalg.solve(A, B) + D) @ u_step
    np.testing.assert_allclose(y[-1], y_dc, rtol=1e-9, atol=1e-12 * np.max(np.abs(y_dc)))
    np.testing.assert_allclose(x[-1], -np.linalg.solve(A, B) @ u_step, rtol=1e-9, atol=1e-12)


# --------------------------------------------------------------------------- method choice and conditioning


def _nearly_defective_system(delta):
    # two pairs at (almost) the same frequency, coupled: eigenvector matrix cond ~ 1/delta
    w, z = 2 * np.pi * 3.0, 0.05
    J = np.block(
        [
            [_rot(-z * w, w), 10.0 * np.eye(2)],
            [np.zeros((2, 2)), _rot(-z * w * (1 + delta), w * (1 + delta))],
        ]
    )
    Ad = scipy.linalg.block_diag(J, [[-7400.0]], _rot(-5.0, 60.0), [[-3.0]])
    rng = np.random.default_rng(41)
    S = rng.standard_normal((8, 8)) + 3 * np.eye(8)
    A = S @ Ad @ np.linalg.inv(S)
    return A, rng.standard_normal((8, 2)), rng.standard_normal((5, 8)), np.zeros((5, 2))


def test_ill_conditioned_modal_form_is_refused_and_auto_falls_back():
    A, B, C, D = _nearly_defective_system(1e-9)
    dt, N = 1e-3, 5000
    disc = discretize_foh(A, B, C, D, dt)
    assert disc.modal.cond > lti.DEFAULT_MAX_COND
    u = road_like_input(N, 2, 42)
    with pytest.raises(ValueError, match="condition number"):
        propagate(disc, u, method="modal")
    y_ref, _ = lsim_ref(A, B, C, D, np.arange(N) * dt, u, np.zeros(8))
    y_auto = propagate(disc, u, method="auto")
    np.testing.assert_array_equal(y_auto, propagate(disc, u, method="loop"))
    assert max_relative_deviation(y_auto, y_ref) < 1e-9


def test_well_conditioned_modal_form_reconstructs_phi():
    A, B, C, D = random_stable_system(22, 5, 40, 1)
    mf = discretize_foh(A, B, C, D, 1e-3).modal
    Phi = scipy.linalg.expm(A * 1e-3)
    assert mf.cond < 1e4
    np.testing.assert_allclose(mf.T @ mf.Lambda @ mf.T_inv, Phi, atol=1e-12)
    assert np.all(mf.omega > 0)


def test_defective_jordan_block_has_no_usable_modal_form():
    A = np.array([[-2.0, 1.0, 0.0], [0.0, -2.0, 1.0], [0.0, 0.0, -2.0]])
    disc = discretize_foh(A, np.ones((3, 1)), np.eye(3), np.zeros((3, 1)), 1e-2)
    u = np.linspace(0.0, 1.0, 500)
    y_ref, _ = lsim_ref(A, np.ones((3, 1)), np.eye(3), np.zeros((3, 1)), np.arange(500) * 1e-2, u, np.zeros(3))
    assert max_relative_deviation(propagate(disc, u), y_ref) < 1e-9
    with pytest.raises(ValueError, match="modal"):
        propagate(disc, u, method="modal")


def test_result_does_not_depend_on_thread_count():
    A, B, C, D = random_stable_system(22, 5, 40, 5)
    disc = discretize_foh(A, B, C, D, 1e-3)
    u = road_like_input(70000, 5, 6)
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        y1 = propagate(disc, u, np.ones(22))
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        y2 = propagate(disc, u, np.ones(22))
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(y1, y2)


# --------------------------------------------------------------------------- shapes and edge cases


@pytest.mark.parametrize("method", ["modal", "loop"])
def test_final_state_and_continuation_in_pieces(method):
    A, B, C, D = random_stable_system(14, 3, 6, 51)
    disc = discretize_foh(A, B, C, D, 1e-3)
    u = road_like_input(40000, 3, 52)
    x0 = np.full(14, 0.1)
    y, x, xf = propagate(disc, u, x0, method=method, return_states=True, return_final_state=True)
    np.testing.assert_allclose(xf, x[-1], rtol=1e-13, atol=1e-15)
    y_a, xa_f = propagate(disc, u[:25001], x0, method=method, return_final_state=True)
    y_b = propagate(disc, u[25000:], xa_f, method=method)
    assert max_relative_deviation(np.vstack([y_a, y_b[1:]]), y) < 1e-12


def test_single_input_vector_and_single_sample():
    A, B, C, D = np.array([[-1.0]]), np.array([[1.0]]), np.array([[2.0]]), np.array([[0.5]])
    disc = discretize_foh(A, B, C, D, 0.1)
    y = propagate(disc, np.array([1.0]), x0=[3.0])
    np.testing.assert_allclose(y, [[2.0 * 3.0 + 0.5]])
    y2 = propagate(disc, np.ones(5))
    assert y2.shape == (5, 1)


def test_discrete_foh_is_frozen_and_read_only():
    disc = discretize_foh([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.01)
    with pytest.raises(AttributeError):
        disc.dt = 0.02
    with pytest.raises(ValueError):
        disc.Phi[0, 0] = 1.0


# --------------------------------------------------------------------------- validation


def _ok(n=18, m=4, p=3):
    return np.eye(n) * -1.0, np.ones((n, m)), np.ones((p, n)), np.zeros((p, m))


@pytest.mark.parametrize(
    "which, value, match",
    [
        ("A", np.ones((18, 17)), "A must be square"),
        ("A", np.ones(18), "A must be 2-D"),
        ("B", np.ones((4, 4)), "B has 4 rows but A is 18x18"),
        ("C", np.ones((3, 17)), "C has 17 columns but A is 18x18"),
        ("D", np.zeros((3, 5)), "D is 3x5"),
        ("D", np.zeros((2, 4)), "D is 2x4"),
        ("B", np.full((18, 4), np.nan), r"B must be finite, but B\[0, 0\]"),
        ("C", np.full((3, 18), np.inf), "C must be finite"),
    ],
)
def test_validate_state_space_names_the_matrix(which, value, match):
    mats = dict(zip("ABCD", _ok()))
    mats[which] = value
    with pytest.raises(ValueError, match=match):
        validate_state_space(*mats.values())
    with pytest.raises(ValueError, match=which):
        discretize_foh(*mats.values(), 1e-3)


def test_validate_state_space_accepts_consistent_model():
    validate_state_space(*_ok())


def test_discrete_foh_checks_its_fields():
    A, B, C, D = _ok()
    with pytest.raises(ValueError, match="dt must be positive"):
        discretize_foh(A, B, C, D, 0.0)
    with pytest.raises(ValueError, match="Gamma1"):
        DiscreteFOH(Phi=A, Gamma0=B, Gamma1=B[:, :2], dt=0.1, C=C, D=D)


@pytest.mark.parametrize(
    "A, bad",
    [
        (np.array([[0.5, 0.0], [0.0, -1.0]]), "0.5"),  # unstable real pole
        (np.array([[0.1, 5.0], [-5.0, 0.1]]), "0.1"),  # unstable oscillation
        (np.array([[0.0, 1.0], [-4.0, 0.0]]), "j"),  # undamped oscillator: Re = 0
        (np.array([[0.0, 1.0], [0.0, -2.0]]), "0"),  # integrator (free rigid-body mode)
        (np.array([[0.0, 1.0], [0.0, 0.0]]), "0"),  # double integrator (Jordan block)
    ],
)
def test_unstable_or_marginal_a_is_refused(A, bad):
    with pytest.raises(ValueError, match=f"A is not asymptotically stable: eigenvalue.*{bad}"):
        require_stable(A)
    with pytest.raises(ValueError, match="not asymptotically stable"):
        simulate_lti(A, np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), np.arange(10) * 0.01, np.ones((10, 1)))


def test_require_stable_names_the_matrix_and_accepts_stiff_stable():
    with pytest.raises(ValueError, match="A_vehicle is not asymptotically stable"):
        require_stable(np.array([[1.0]]), "A_vehicle")
    A, *_ = random_stable_system(22, 5, 40, 1)
    lam = require_stable(A)
    assert lam.size == 22


def test_unstable_a_may_be_propagated_on_request():
    A = np.array([[0.5]])
    y, _ = simulate_lti(A, [[0.0]], [[1.0]], [[0.0]], np.arange(11) * 0.1, np.zeros((11, 1)), [1.0], check_stable=False)
    np.testing.assert_allclose(y[:, 0], np.exp(0.5 * np.arange(11) * 0.1), rtol=1e-13)


def test_time_and_input_checks():
    A, B, C, D = _ok(3, 1, 1)
    t = np.arange(10) * 0.1
    with pytest.raises(ValueError, match="not uniformly spaced"):
        simulate_lti(A, B, C, D, np.r_[t[:5], t[5:] + 1e-3], np.ones((10, 1)))
    with pytest.raises(ValueError, match="u has 9 rows but t has 10 samples"):
        simulate_lti(A, B, C, D, t, np.ones((9, 1)))
    disc = discretize_foh(A, B, C, D, 0.1)
    with pytest.raises(ValueError, match=r"u must have shape \(N, 1\)"):
        propagate(disc, np.ones((10, 2)))
    with pytest.raises(ValueError, match="u must be finite"):
        propagate(disc, np.r_[np.ones(3), np.nan][:, None])
    with pytest.raises(ValueError, match="x0 must have 3 elements"):
        propagate(disc, np.ones((10, 1)), x0=np.ones(2))
    with pytest.raises(ValueError, match="unknown method"):
        propagate(disc, np.ones((10, 1)), method="rk4")


def test_max_relative_deviation_is_per_channel():
    ref = np.array([[1.0, 100.0], [-2.0, 0.0]])
    assert max_relative_deviation(ref + [[0.0, 1.0], [0.0, 0.0]], ref) == pytest.approx(0.01)
    assert max_relative_deviation(ref + [[0.02, 0.0], [0.0, 0.0]], ref) == pytest.approx(0.01)
    zero = np.zeros((3, 2))
    assert max_relative_deviation(zero, zero) == 0.0


def test_out_receives_the_outputs():
    A, B, C, D = random_stable_system(8, 2, 3, 61)
    disc = discretize_foh(A, B, C, D, 1e-3)
    u = road_like_input(1000, 2, 62)
    big = np.zeros((1500, 3))
    y = propagate(disc, u, out=big[200:1200])
    assert np.shares_memory(y, big)
    np.testing.assert_array_equal(big[200:1200], propagate(disc, u))
    assert np.all(big[:200] == 0) and np.all(big[1200:] == 0)
    with pytest.raises(ValueError, match="out must be a float64 array of shape"):
        propagate(disc, u, out=np.zeros((999, 3)))
    with pytest.raises(ValueError, match="C-contiguous"):
        propagate(disc, u, out=np.zeros((3, 1000)).T)
