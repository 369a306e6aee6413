"""Two-level factorial design of experiments (DOE) and its Minitab-style analysis.

The paper (Figs. 11, 13 and 15) ranks the design parameters of each harvester
technology with a two-level factorial experiment and shows a "Pareto chart of
the Standardized Effects (response is Power; alpha = 0.05)". This module
provides the reusable pieces:

* :class:`Factor` and :func:`factorial_design` -- full or fractional two-level
  designs (generated with :mod:`pyDOE3`), optional centre points, replicates;
* :func:`build_runs` -- one harvester (frozen dataclass) per run;
* :func:`run_doe` -- evaluate a response callable (the simulator) per run, one
  road seed per replicate;
* :func:`analyze` -- effects by OLS on coded factors (:mod:`statsmodels`),
  standardized effects (t values), Pareto table and reference lines, Lenth's
  pseudo standard error (PSE, ME, SME) for unreplicated designs, curvature
  test with centre points, alias structure for fractional designs;
* :func:`select_factors` -- the ``k`` most influential factors (or the
  user's pinned ones), which the sizing then works over (the paper's flow,
  its Figs. 1 and 10);
* responses for :func:`run_doe`: :func:`damping_response` (the equivalent
  damping, deterministic) and :func:`simulation_response` (the mean harvested
  power, from full-cycle simulations or the spectral estimate), and
  :func:`replicate_spread`, the road-to-road spread beside which the effects
  of a simulated response are read;
* :func:`screen` -- the DOE stage of the study in one call: both responses
  run, analysed and ranked, and the factors selected (:class:`Screening`).

What significance means depends on the response. A deterministic response
(the damping; the spectral expected power) has no experimental error: its
design is unreplicated and Lenth's PSE, the pseudo standard error estimated
from the bulk of the small effects, stands in for it, so an effect is
"significant" when it stands out from the design's own small effects
(mostly the higher-order interactions). A simulated response replicated on
independent roads has an error, but with the replicates as blocks (every run
of a replicate on the same road) that error is the tiny residual left after
the common road is removed, and nearly every term is significant; read its
effects beside :func:`replicate_spread` instead.

The paper does not state its factor ranges, number of replicates nor how it
obtained an error estimate; these are inputs here (see the book's deviations
chapter).
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
import numbers
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
import pyDOE3
# the OLS class itself, not statsmodels.api, which imports all of statsmodels: the workflow's main process
# imports this module for its DOE check on every Snakemake run
from statsmodels.regression.linear_model import OLS
from statsmodels.tools.sm_exceptions import SingularMatrixWarning
from scipy import stats

from ehsa._validation import require_finite

__all__ = [
    "Factor",
    "DOEResult",
    "factorial_design",
    "build_runs",
    "road_seeds",
    "run_doe",
    "analyze",
    "lenth_pse",
    "select_factors",
    "PAPER_DOE",
    "damping_response",
    "simulation_response",
    "replicate_spread",
    "RESPONSES",
    "Screening",
    "screen",
]

#: Columns that :func:`factorial_design` adds besides the factor columns.
_RESERVED = ("replicate", "run", "center")
_LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
#: Largest number of factors for which all 2^k - 1 words are searched for aliases.
_ALIAS_MAX_K = 10


@dataclass(frozen=True)
class Factor:
    """One two-level factor of a DOE.

    Parameters
    ----------
    name : str
        Name of a numeric constructor field of the dataclass being varied
        (e.g. ``"lead"`` of a ball-screw harvester); checked by
        :func:`build_runs`. SI units, like the field itself.
    low, high : float
        Natural values at coded level -1 and +1; ``low < high``.

    Examples
    --------
    >>> Factor("load_resistance", 1.0, 10.0)
    Factor(name='load_resistance', low=1.0, high=10.0)
    """

    name: str
    low: float
    high: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ValueError(f"Factor name must be a valid identifier string, got {self.name!r}")
        low = require_finite(f"{self.name}.low", self.low)
        high = require_finite(f"{self.name}.high", self.high)
        if low >= high:
            raise ValueError(
                f"factor {self.name!r}: low must be < high, got low={self.low!r}, high={self.high!r}"
            )
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)

    @property
    def center(self) -> float:
        """Natural value at coded level 0, the midpoint ``(low + high) / 2``."""
        return 0.5 * (self.low + self.high)

    def to_natural(self, coded: Any) -> np.ndarray:
        """Map coded levels (-1, 0, +1 or anything in between) to natural values.

        The levels -1 and +1 map exactly (bit for bit) to ``low`` and ``high``.
        """
        c = np.asarray(coded, dtype=float)
        nat = self.center + 0.5 * (self.high - self.low) * c
        return np.where(c == -1.0, self.low, np.where(c == 1.0, self.high, nat))


def _require_int(name: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return int(value)


def _check_factors(factors: Sequence[Factor]) -> list[Factor]:
    factors = list(factors)
    if not factors:
        raise ValueError("factors must contain at least one Factor")
    if len(factors) > len(_LETTERS):
        raise ValueError(f"at most {len(_LETTERS)} factors are supported, got {len(factors)}")
    for f in factors:
        if not isinstance(f, Factor):
            raise ValueError(f"factors must be Factor instances, got {f!r}")
    names = [f.name for f in factors]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"factor names must be unique; repeated: {', '.join(dup)}")
    clash = [n for n in names if n in _RESERVED or n in _LETTERS[: len(factors)]]
    if clash:
        raise ValueError(
            f"factor name(s) {', '.join(clash)} clash with design columns "
            f"({', '.join(_RESERVED)} and the coded letters)"
        )
    return factors


def _coded_matrix(k: int, fraction: str | int | None) -> np.ndarray:
    if fraction is None:
        return pyDOE3.ff2n(k)
    if isinstance(fraction, str):
        words = fraction.split()
        if len(words) != k:
            raise ValueError(
                f"fraction generator {fraction!r} has {len(words)} words but there are "
                f"{k} factors; give one word per factor, e.g. 'a b c abc' for 4 factors"
            )
        try:
            H = pyDOE3.fracfact(fraction)
        except Exception as exc:  # pyDOE3 raises assorted errors for bad generators
            raise ValueError(f"invalid fraction generator {fraction!r}: {exc}") from None
    elif isinstance(fraction, numbers.Integral) and not isinstance(fraction, bool):
        if fraction < 3:
            raise ValueError(f"fraction resolution must be >= 3, got {fraction!r}")
        try:
            H = pyDOE3.fracfact_by_res(k, int(fraction))
        except ValueError as exc:
            raise ValueError(
                f"no two-level fraction of resolution {fraction} exists for {k} factors: {exc}"
            ) from None
    else:
        raise ValueError(
            f"fraction must be None, a generator string or an integer resolution, got {fraction!r}"
        )
    H = np.asarray(H, dtype=float)
    if H.ndim != 2 or H.shape[1] != k:
        raise ValueError(f"fraction {fraction!r} produced {H.shape[1]} columns for {k} factors")
    return H


def factorial_design(
    factors: Sequence[Factor],
    *,
    fraction: str | int | None = None,
    center_points: int = 0,
    replicates: int = 1,
    seed: int = 0,
    randomize: bool = False,
) -> pd.DataFrame:
    """Two-level full or fractional factorial design.

    Parameters
    ----------
    factors : sequence of Factor
        The factors, in order; they get the coded letters ``A, B, C, ...``.
    fraction : str or int, optional
        ``None`` (default) for the full 2^k design (:func:`pyDOE3.ff2n`); a
        :func:`pyDOE3.fracfact` generator string with one word per factor
        (e.g. ``"a b c abc"`` for the 2^(4-1) design with D = ABC, ``"-abc"``
        for the other half); or an integer resolution passed to
        :func:`pyDOE3.fracfact_by_res` (smallest fraction of that resolution).
    center_points : int, default 0
        Centre points (all coded factors 0) added to each replicate.
    replicates : int, default 1
        Number of complete replicates.
    seed : int, default 0
        Seed of the :class:`numpy.random.Generator` used when ``randomize``.
    randomize : bool, default False
        Shuffle the run order within each replicate.

    Returns
    -------
    pandas.DataFrame
        One row per run, in run order, with the coded columns ``A, B, ...``
        (-1/0/+1), the natural-unit columns named by ``factor.name``,
        ``replicate`` (0..r-1), ``run`` (0..N-1, the run order) and ``center``
        (bool). ``df.attrs`` holds ``coded_columns``, ``factor_names`` (letter
        -> factor name), ``fraction`` and ``generator_matrix`` metadata used by
        :func:`analyze`.

    Notes
    -----
    Rows within a replicate follow pyDOE3's order (the first factor changes
    slowest); the analysis does not depend on the row order. Coded +/-1 map
    bit-for-bit to ``high``/``low``; centre points to the midpoint.

    Examples
    --------
    >>> d = factorial_design([Factor("x", 1.0, 2.0), Factor("y", 0.0, 4.0)], center_points=1)
    >>> d[["A", "B", "x", "y", "center"]].to_numpy().tolist()[-1]
    [0.0, 0.0, 1.5, 2.0, True]
    """
    factors = _check_factors(factors)
    center_points = _require_int("center_points", center_points, 0)
    replicates = _require_int("replicates", replicates, 1)
    if not isinstance(randomize, bool):
        raise ValueError(f"randomize must be True or False, got {randomize!r}")
    k = len(factors)
    letters = list(_LETTERS[:k])
    H = _coded_matrix(k, fraction)
    block = np.vstack([H, np.zeros((center_points, k))]) if center_points else H
    is_center = np.r_[np.zeros(len(H), bool), np.ones(center_points, bool)]
    rng = np.random.default_rng(seed) if randomize else None

    parts = []
    for r in range(replicates):
        order = rng.permutation(len(block)) if rng is not None else np.arange(len(block))
        part = pd.DataFrame(block[order], columns=letters)
        for letter, f in zip(letters, factors):
            part[f.name] = f.to_natural(part[letter].to_numpy())
        part["replicate"] = r
        part["center"] = is_center[order]
        parts.append(part)
    df = pd.concat(parts, ignore_index=True)
    df["run"] = np.arange(len(df))
    df = df[letters + [f.name for f in factors] + ["replicate", "run", "center"]]
    df.attrs["coded_columns"] = letters
    df.attrs["factor_names"] = {lt: f.name for lt, f in zip(letters, factors)}
    df.attrs["fraction"] = fraction
    return df


def _numeric_fields(base: Any) -> list[str]:
    out = []
    for f in dataclasses.fields(base):
        v = getattr(base, f.name, None)
        if isinstance(v, numbers.Real) and not isinstance(v, bool):
            out.append(f.name)
    return out


def build_runs(base: Any, design: pd.DataFrame, factors: Sequence[Factor]) -> list:
    """One copy of ``base`` per design row, with the factors set to their natural values.

    Parameters
    ----------
    base : dataclass instance
        The reference object (e.g. a harvester); its other fields are kept.
    design : pandas.DataFrame
        A design from :func:`factorial_design` (natural-unit columns named by
        ``factor.name``).
    factors : sequence of Factor
        The factors to set.

    Returns
    -------
    list
        ``dataclasses.replace(base, **{factor.name: value, ...})`` for each row,
        in row order. The dataclass's own ``__post_init__`` validation runs for
        each. A value is passed as ``int`` when the base field is an ``int`` and
        the value is integral, else as ``float``.

    Raises
    ------
    ValueError
        If ``base`` is not a dataclass instance, a factor is not one of its
        numeric fields (the message names it and lists the valid fields) or
        the design lacks a factor column.
    """
    if not dataclasses.is_dataclass(base) or isinstance(base, type):
        raise ValueError(f"base must be a dataclass instance, got {type(base).__name__}")
    factors = _check_factors(factors)
    valid = _numeric_fields(base)
    for f in factors:
        if f.name not in valid:
            raise ValueError(
                f"factor {f.name!r} is not a numeric field of {type(base).__name__}; "
                f"valid numeric fields: {', '.join(valid) or '(none)'}"
            )
        if f.name not in design.columns:
            raise ValueError(f"design has no column {f.name!r} (natural values of factor {f.name!r})")
    runs = []
    for _, row in design.iterrows():
        changes = {}
        for f in factors:
            value = float(row[f.name])
            if isinstance(getattr(base, f.name), numbers.Integral) and value.is_integer():
                changes[f.name] = int(value)
            else:
                changes[f.name] = value
        runs.append(dataclasses.replace(base, **changes))
    return runs


def road_seeds(seed: int, replicates: int) -> list[int]:
    """The road seed used for each replicate by :func:`run_doe`.

    Replicate ``r`` uses ``SeedSequence(seed).spawn(replicates)[r]
    .generate_state(1)[0]`` (a 32-bit integer). A child of ``spawn`` depends
    only on ``seed`` and its index, so adding replicates leaves the seeds of
    the existing ones unchanged.
    """
    replicates = _require_int("replicates", replicates, 1)
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    children = np.random.SeedSequence(int(seed)).spawn(replicates)
    return [int(c.generate_state(1)[0]) for c in children]


def run_doe(
    base: Any,
    factors: Sequence[Factor],
    response: Callable[[Any, int], Mapping[str, float]],
    *,
    fraction: str | int | None = None,
    center_points: int = 0,
    replicates: int = 1,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Run a two-level factorial experiment on a response function.

    Parameters
    ----------
    base : dataclass instance
        Reference object (a harvester); see :func:`build_runs`.
    factors : sequence of Factor
        Factors and their levels.
    response : callable
        ``response(obj, road_seed) -> {name: value}``; called once per run. It
        must be deterministic given its arguments (the simulator is).
    fraction, center_points, replicates
        As in :func:`factorial_design`. ``center_points`` may be 0 or 1: with
        a deterministic response, further centre points in one replicate would
        repeat the same computation and fake a zero pure error; use
        ``replicates`` (independent roads) for error degrees of freedom.
    seed : int, default 0
        Root seed; replicate ``r`` uses road seed ``road_seeds(seed, replicates)[r]``
        for all its runs (common random numbers within a replicate, independent
        roads across replicates).
    progress : callable, optional
        ``progress(done, total)`` called after each run.

    Returns
    -------
    pandas.DataFrame
        The design (standard order, not randomized: a simulation needs no
        randomization), a ``road_seed`` column and one column per response key.
        ``attrs["response_columns"]`` lists the response keys.

    Raises
    ------
    ValueError
        On bad design arguments, or when a response is not a mapping of the
        same keys for every run with finite real values (the message names the
        run and key).
    """
    center_points = _require_int("center_points", center_points, 0)
    if center_points > 1:
        raise ValueError(
            f"center_points must be 0 or 1 for a deterministic response, got {center_points}: "
            "extra centre points in one replicate would be exact duplicates; use replicates "
            "(independent road seeds) for error degrees of freedom"
        )
    if progress is not None and not callable(progress):
        raise ValueError(f"progress must be callable or None, got {progress!r}")
    if not callable(response):
        raise ValueError(f"response must be callable, got {response!r}")
    design = factorial_design(
        factors, fraction=fraction, center_points=center_points, replicates=replicates
    )
    runs = build_runs(base, design, factors)
    seeds = road_seeds(seed, replicates)
    run_seeds = [seeds[r] for r in design["replicate"]]
    keys: list[str] | None = None
    values: list[list[float]] = []
    for i, (obj, s) in enumerate(zip(runs, run_seeds)):
        out = response(obj, s)
        if not isinstance(out, Mapping):
            raise ValueError(f"response for run {i} must return a mapping, got {type(out).__name__}")
        if keys is None:
            keys = [str(k) for k in out]
            if not keys:
                raise ValueError("response returned an empty mapping for run 0")
            clash = [k for k in keys if k in design.columns or k == "road_seed"]
            if clash:
                raise ValueError(f"response keys clash with design columns: {', '.join(clash)}")
        elif set(map(str, out)) != set(keys):
            raise ValueError(
                f"response for run {i} returned keys {sorted(map(str, out))}, "
                f"expected {sorted(keys)} as in run 0"
            )
        row = []
        for k in keys:
            v = out[k]
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"response {k!r} of run {i} is not a real number: {v!r}") from None
            if not math.isfinite(x):
                raise ValueError(f"response {k!r} of run {i} is not finite: {v!r}")
            row.append(x)
        values.append(row)
        if progress is not None:
            progress(i + 1, len(runs))
    result = design.copy()
    result["road_seed"] = run_seeds
    for j, k in enumerate(keys or []):
        result[k] = [row[j] for row in values]
    result.attrs = dict(design.attrs)
    result.attrs["response_columns"] = list(keys or [])
    return result


# --------------------------------------------------------------------------- analysis


def _term_name(cols: tuple[str, ...]) -> str:
    return ":".join(cols)


@dataclass(frozen=True)
class DOEResult:
    """Result of :func:`analyze`.

    Attributes
    ----------
    effects : pandas.DataFrame
        Indexed by term (``A``, ``B``, ``A:B``, ...; hierarchical order), with
        columns ``coef`` (coded regression coefficient), ``effect`` (classic
        high-minus-low effect, ``2 * coef``), ``se_effect`` (standard error of
        the effect; Lenth's PSE when unreplicated), ``t`` (standardized
        effect), ``p_value`` and ``significant`` (``|t| > t_critical``).
    t_critical : float
        Reference line of the Pareto chart, in standardized units:
        ``t(1 - alpha/2, df_error)``, or ``t(1 - alpha/2, m/3)`` with Lenth.
    method : str
        ``"ols"`` (error degrees of freedom > 0) or ``"lenth"``.
    alpha : float
        Significance level.
    df_error : float
        Error degrees of freedom (``m/3`` for Lenth).
    pse, me, sme : float or None
        Lenth's pseudo standard error, margin of error ``t_critical * pse`` and
        simultaneous margin of error ``t_simultaneous * pse``, in effect units;
        ``None`` with OLS.
    t_simultaneous : float or None
        Lenth's simultaneous reference line in standardized units,
        ``t(gamma, m/3)`` with ``gamma = (1 + (1 - alpha)^(1/m)) / 2`` (so
        ``SME = t_simultaneous * pse``); ``None`` with OLS.
    significant : list of str
        Terms whose ``|t|`` exceeds ``t_critical``, largest first.
    coded_model : statsmodels RegressionResults
        The OLS fit on coded columns (``const``, the terms, ``CtPt`` with
        centre points, block dummies).
    curvature : dict or None
        With centre points: ``estimate`` (mean of factorial points minus mean
        of centre points), ``ss``, ``se`` (standard error of the estimate),
        ``t``, ``F``, ``p_value``, ``df_error``, ``significant``
        (``|t| > t_critical``) and ``method`` (``"ols"`` or ``"lenth"``: with
        no error degrees of freedom the estimate is standardized by the error
        that Lenth's PSE implies, see :func:`analyze`).
    aliases : dict
        Term -> list of terms aliased with it (``"-A:B:C"`` for a negative
        alias); empty for a full factorial.
    defining_relation : list of str
        Words aliased with the intercept (``I = ...``).
    dropped : list of str
        Requested terms not estimated (aliased or linearly dependent).
    labels : dict
        Term -> readable label using factor names when known.
    """

    effects: pd.DataFrame
    t_critical: float
    method: str
    alpha: float
    df_error: float
    pse: float | None
    me: float | None
    sme: float | None
    significant: list[str]
    coded_model: Any = field(repr=False)
    curvature: dict | None
    aliases: dict
    defining_relation: list[str]
    dropped: list[str]
    labels: dict = field(repr=False)
    t_simultaneous: float | None = None

    @property
    def reference_lines(self) -> dict[str, float]:
        """The Pareto chart's reference lines in standardized units, by name.

        Lenth: ``{"ME": t_critical, "SME": t_simultaneous}`` (``ME/PSE`` and
        ``SME/PSE``); OLS: ``{"t": t_critical}``.
        """
        if self.method == "lenth":
            return {"ME": self.t_critical, "SME": float(self.t_simultaneous)}
        return {"t": self.t_critical}

    def pareto(self) -> pd.DataFrame:
        """Pareto table: terms sorted by ``|t|`` descending.

        Columns ``label``, ``effect``, ``t``, ``abs_t``, ``significant``;
        ``attrs["reference"]`` is :attr:`t_critical`, ``attrs["lines"]`` is
        :attr:`reference_lines`.
        """
        eff = self.effects
        table = pd.DataFrame(
            {
                "label": [self.labels.get(t, t) for t in eff.index],
                "effect": eff["effect"],
                "t": eff["t"],
                "abs_t": eff["t"].abs(),
                "significant": eff["significant"],
            },
            index=eff.index,
        )
        table = table.sort_values("abs_t", ascending=False, kind="stable")
        table.index.name = "term"
        table.attrs["reference"] = self.t_critical
        table.attrs["lines"] = self.reference_lines
        return table

    def to_pandas(self) -> pd.DataFrame:
        """The effects table, with the scalar results in ``attrs``."""
        out = self.effects.copy()
        out.attrs = {
            "method": self.method,
            "alpha": self.alpha,
            "t_critical": self.t_critical,
            "df_error": self.df_error,
            "pse": self.pse,
            "me": self.me,
            "sme": self.sme,
            "t_simultaneous": self.t_simultaneous,
            "curvature": self.curvature,
            "aliases": self.aliases,
            "defining_relation": self.defining_relation,
        }
        return out


def lenth_pse(effects: Any) -> float:
    """Lenth's (1989) pseudo standard error of a set of effects.

    ``s0 = 1.5 median|c|``; ``PSE = 1.5 median{|c| : |c| < 2.5 s0}``.
    """
    c = np.abs(np.asarray(effects, dtype=float))
    if c.ndim != 1 or c.size < 2:
        raise ValueError(f"effects must be a 1-D array of at least 2 values, got shape {c.shape}")
    s0 = 1.5 * np.median(c)
    trimmed = c[c < 2.5 * s0]
    if trimmed.size == 0:
        return 0.0
    return float(1.5 * np.median(trimmed))


def _validate_design(design: pd.DataFrame, columns: Sequence[str]) -> np.ndarray:
    X = np.empty((len(design), len(columns)))
    for j, col in enumerate(columns):
        if col not in design.columns:
            raise ValueError(f"design has no column {col!r}")
        try:
            x = design[col].to_numpy(dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"design column {col!r} must be numeric coded levels (-1, 0, +1)") from None
        bad = ~np.isin(x, (-1.0, 0.0, 1.0))
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"design column {col!r} must hold coded levels -1, 0 or +1; row {i} is {x[i]!r} "
                "(pass only the coded columns, e.g. design[['A', 'B']])"
            )
        X[:, j] = x
    zero = X == 0.0
    partial = zero.any(axis=1) & ~zero.all(axis=1)
    if partial.any():
        i = int(np.flatnonzero(partial)[0])
        raise ValueError(
            f"design row {i} mixes 0 with +/-1; only centre points (all factors 0) are supported"
        )
    return X


def analyze(
    design: pd.DataFrame,
    response: Any,
    alpha: float = 0.05,
    *,
    max_order: int | None = None,
    block: Any = None,
    names: Mapping[str, str] | None = None,
) -> DOEResult:
    """Effects, standardized effects and Pareto table of a two-level factorial.

    Parameters
    ----------
    design : pandas.DataFrame
        Coded factor columns (-1/+1; rows of all 0 are centre points). If
        ``design.attrs["coded_columns"]`` exists (designs from
        :func:`factorial_design` / :func:`run_doe`) only those columns are
        used, else every column.
    response : sequence of float
        One finite response per row.
    alpha : float, default 0.05
        Significance level of the reference line.
    max_order : int, optional
        Highest interaction order in the model; default all orders
        (``len(columns)``). Terms aliased with a lower-order term (fractional
        designs) are dropped and reported in :attr:`DOEResult.aliases`.
    block : sequence, optional
        Block label per row (e.g. the ``replicate`` column when each replicate
        used its own road); fitted as fixed block effects (treatment coding),
        which removes block-to-block variation from the error.
    names : mapping, optional
        Letter -> factor name for readable labels; default
        ``design.attrs["factor_names"]`` if present.

    Returns
    -------
    DOEResult

    Notes
    -----
    The model is OLS on coded columns: intercept, the estimable terms, a
    centre-point indicator ``CtPt`` when there are both centre and factorial
    points (its coefficient is ``mean(centre) - mean(factorial)``, and its t
    test is the usual single-degree-of-freedom curvature test, Montgomery,
    *Design and Analysis of Experiments*, Sec. 6.8), and block dummies.

    * Error degrees of freedom > 0: ``t = coef / se(coef)`` from OLS and the
      reference line is ``t(1 - alpha/2, df_resid)`` (Minitab's "Pareto Chart
      of the Standardized Effects").
    * No error degrees of freedom (unreplicated, saturated): Lenth's method
      (Lenth 1989, Technometrics 31(4), 469-473) on the ``m`` effects:
      ``t = effect / PSE``, reference ``t(1 - alpha/2, m/3)`` (so
      ``ME = t_critical * PSE``), ``SME = t(gamma, m/3) * PSE`` with
      ``gamma = (1 + (1 - alpha)^(1/m)) / 2``; ``p_value`` uses the same t
      distribution with ``m/3`` degrees of freedom (as Minitab). Lenth's
      method assumes independent effects of equal variance, i.e. a regular
      (full or fractional) two-level design; for non-regular designs
      (Plackett-Burman) with partially aliased terms it is only indicative.
    * Curvature without error degrees of freedom (an unreplicated design
      with centre points, e.g. a deterministic response): the contrast
      ``ybar_F - ybar_C`` is standardized by the error that Lenth's PSE
      implies. An effect of a 2^k design with ``n_F`` factorial runs has
      standard error ``2 sigma / sqrt(n_F)``, so ``sigma = PSE sqrt(n_F) / 2``
      and ``se = sigma sqrt(1/n_F + 1/n_C)``; ``t = estimate / se`` is
      compared with the same reference ``t(1 - alpha/2, m/3)``. (An
      extension of Lenth's method to the single curvature contrast, ours.)
    * A zero error estimate (noise-free response) gives infinite ``t`` for
      non-zero effects and a :class:`RuntimeWarning`.
    """
    if not isinstance(design, pd.DataFrame):
        raise ValueError(f"design must be a pandas DataFrame, got {type(design).__name__}")
    a = require_finite("alpha", alpha)
    if not 0.0 < a < 1.0:
        raise ValueError(f"alpha must lie in (0, 1), got {alpha!r}")
    coded = [c for c in design.attrs.get("coded_columns") or [] if c in design.columns]
    columns = coded or list(design.columns)
    if not columns:
        raise ValueError("design has no factor columns")
    for c in columns:
        if not isinstance(c, str) or ":" in c or c in ("const", "CtPt"):
            raise ValueError(f"design column name {c!r} is not usable as a term name")
    X = _validate_design(design, columns)
    y = np.asarray(response, dtype=float).ravel()
    if y.shape[0] != X.shape[0]:
        raise ValueError(f"response has {y.shape[0]} values but design has {X.shape[0]} rows")
    if not np.all(np.isfinite(y)):
        i = int(np.flatnonzero(~np.isfinite(y))[0])
        raise ValueError(f"response must be finite; response[{i}] is {y[i]!r}")
    k = len(columns)
    if max_order is None:
        max_order = k
    max_order = _require_int("max_order", max_order, 1)
    max_order = min(max_order, k)
    if names is None:
        names = design.attrs.get("factor_names") or {}

    center = np.all(X == 0.0, axis=1)
    fact = ~center
    if fact.sum() < 2:
        raise ValueError("design needs at least two factorial (non-centre) runs")
    for j, c in enumerate(columns):
        if np.unique(X[fact, j]).size < 2:
            raise ValueError(f"design column {c!r} does not vary over the factorial runs")

    # --- estimable terms, aliases (computed on the factorial runs) ---------------
    # Terms are taken in hierarchical order; a term whose contrast equals +/- that
    # of an earlier kept term (or of the intercept) is its alias; one that is
    # otherwise linearly dependent on the kept terms (non-regular designs) is
    # dropped. Aliases are searched up to order k for k <= _ALIAS_MAX_K factors,
    # else only up to max_order (2^k words would be too many).
    Xf = X[fact]
    n_f = Xf.shape[0]
    ones = np.ones(n_f)
    kept: list[tuple[str, ...]] = []
    seen: dict[bytes, tuple[str | None, str]] = {ones.tobytes(): (None, ""), (-ones).tobytes(): (None, "-")}
    basis = np.empty((n_f, n_f))  # orthonormal basis of the kept columns, first p used
    basis[:, 0] = ones / np.sqrt(n_f)
    p = 1
    aliases: dict[str, list[str]] = {}
    defining: list[str] = []
    dropped: list[str] = []
    search_order = k if k <= _ALIAS_MAX_K else max_order
    for order in range(1, search_order + 1):
        for combo in itertools.combinations(columns, order):
            contrast = np.prod(Xf[:, [columns.index(c) for c in combo]], axis=1)
            name = _term_name(combo)
            match = seen.get(contrast.tobytes())
            if match is not None:
                ref, sign = match
                if ref is None:
                    defining.append(sign + name)
                else:
                    aliases.setdefault(ref, []).append(sign + name)
                if order <= max_order:
                    dropped.append(name)
                continue
            if order > max_order or p == n_f:
                if order <= max_order:
                    dropped.append(name)
                continue
            Q = basis[:, :p]
            resid = contrast - Q @ (Q.T @ contrast)
            resid -= Q @ (Q.T @ resid)  # second pass for round-off
            norm = float(np.linalg.norm(resid))
            if norm <= 1e-9 * float(np.linalg.norm(contrast)):
                dropped.append(name)
                continue
            basis[:, p] = resid / norm
            p += 1
            kept.append(combo)
            seen[contrast.tobytes()] = (name, "")
            seen[(-contrast).tobytes()] = (name, "-")
    if not kept:
        raise ValueError("no estimable term in this design")
    terms = [_term_name(c) for c in kept]
    aliases = {t: aliases[t] for t in terms if t in aliases}

    # --- model matrix ---------------------------------------------------------
    cols: dict[str, np.ndarray] = {"const": np.ones(len(y))}
    for combo, name in zip(kept, terms):
        cols[name] = np.prod(X[:, [columns.index(c) for c in combo]], axis=1)
    has_ctpt = bool(center.any())
    if has_ctpt:
        cols["CtPt"] = center.astype(float)
    if block is not None:
        b = np.asarray(block).ravel()
        if len(b) != len(y):
            raise ValueError(f"block has {len(b)} values but design has {len(y)} rows")
        for lev in list(pd.unique(b))[1:]:
            cols[f"block[{lev}]"] = (b == lev).astype(float)
    M = pd.DataFrame(cols, index=design.index)
    with warnings.catch_warnings():
        # rank deficiency is reported below as an error naming the likely cause
        warnings.simplefilter("ignore", SingularMatrixWarning)
        model = OLS(pd.Series(y, index=design.index), M).fit()
    if model.model.rank < M.shape[1]:
        raise ValueError(
            "model matrix is rank deficient (blocks confounded with terms?); "
            "lower max_order or check the block labels"
        )
    df_resid = float(model.df_resid)
    coef = model.params[terms].to_numpy()
    effect = 2.0 * coef
    m = len(terms)
    # an error estimate this small relative to the response is round-off
    tiny = 1e-10 * float(np.abs(y).max())

    pse = me = sme = t_sim = None
    if df_resid > 0:
        method = "ols"
        df_err = df_resid
        scale_zero = math.sqrt(float(model.ssr) / df_resid) <= tiny
        with np.errstate(divide="ignore", invalid="ignore"):
            se_coef = model.bse[terms].to_numpy()
            t = coef / se_coef
        t_crit = float(stats.t.ppf(1.0 - a / 2.0, df_err))
        se_effect = 2.0 * se_coef
    else:
        method = "lenth"
        if m < 2:
            raise ValueError("Lenth's method needs at least 2 effects; add replicates or terms")
        df_err = m / 3.0
        pse = lenth_pse(effect)
        scale_zero = pse <= tiny
        with np.errstate(divide="ignore", invalid="ignore"):
            t = effect / pse
        t_crit = float(stats.t.ppf(1.0 - a / 2.0, df_err))
        gamma = 0.5 * (1.0 + (1.0 - a) ** (1.0 / m))
        me = t_crit * pse
        t_sim = float(stats.t.ppf(gamma, df_err))
        sme = t_sim * pse
        se_effect = np.full(m, pse)
    if scale_zero:
        warnings.warn(
            "error estimate is zero (noise-free response?): non-zero effects get infinite t",
            RuntimeWarning,
            stacklevel=2,
        )
        t = np.where(np.abs(effect) <= tiny, 0.0, np.copysign(np.inf, effect))
    p = 2.0 * stats.t.sf(np.abs(t), df_err)
    sig = np.abs(t) > t_crit

    effects = pd.DataFrame(
        {
            "coef": coef,
            "effect": effect,
            "se_effect": se_effect,
            "t": t,
            "p_value": p,
            "significant": sig,
        },
        index=pd.Index(terms, name="term"),
    )
    order_idx = np.argsort(-np.abs(t), kind="stable")
    significant = [terms[i] for i in order_idx if sig[i]]

    curvature = None
    if has_ctpt:
        n_f, n_c = int(fact.sum()), int(center.sum())
        est = float(y[fact].mean() - y[center].mean())
        ss = n_f * n_c * est**2 / (n_f + n_c)
        if df_resid > 0 and not scale_zero:
            curv_method = "ols"
            se_c = float(model.bse["CtPt"])
            t_c = float(-model.params["CtPt"] / se_c)
            p_c = float(2.0 * stats.t.sf(abs(t_c), df_resid))
        elif method == "lenth" and not scale_zero:
            curv_method = "lenth"
            sigma = pse * math.sqrt(n_f) / 2.0
            se_c = sigma * math.sqrt(1.0 / n_f + 1.0 / n_c)
            t_c = est / se_c
            p_c = float(2.0 * stats.t.sf(abs(t_c), df_err))
        else:
            curv_method = method
            se_c = t_c = p_c = float("nan")
        curvature = {
            "estimate": est,
            "ss": float(ss),
            "se": float(se_c),
            "t": t_c,
            "F": t_c**2,
            "p_value": p_c,
            "df_error": df_resid if curv_method == "ols" else float(df_err),
            "significant": bool(abs(t_c) > t_crit) if math.isfinite(t_c) else False,
            "method": curv_method,
        }

    labels = {
        term: " × ".join(names.get(c, c) for c in term.split(":")) for term in terms
    }
    return DOEResult(
        effects=effects,
        t_critical=t_crit,
        method=method,
        alpha=a,
        df_error=float(df_err),
        pse=None if pse is None else float(pse),
        me=None if me is None else float(me),
        sme=None if sme is None else float(sme),
        significant=significant,
        coded_model=model,
        curvature=curvature,
        aliases=aliases,
        defining_relation=defining,
        dropped=dropped,
        labels=labels,
        t_simultaneous=t_sim,
    )


# --------------------------------------------------------------------------- selection


#: What the paper reports of its DOEs (the Pareto charts themselves are not in
#: its text): the figure, the factors its text names as influential, and the
#: two parameters its sizing surface is drawn over (Figs. 12, 14, 16; the same
#: as :data:`ehsa.sizing.FIGURE_AXES`). ``None``: the text names none.
PAPER_DOE: dict[str, dict] = {
    "ball_screw": {
        "figure": "Fig. 11",
        "influential": ("lead", "gear_ratio", "load_resistance"),
        "quote": "the relative influence of the screw lead, the speed ratio of the gearbox and the "
        "external resistance (Section 3.1)",
        "surface": ("load_resistance", "lead"),
    },
    "rack_pinion": {
        "figure": "Fig. 13",
        "influential": ("pinion_radius", "load_resistance"),
        "quote": "very sensitive to changes in the radius of the pinion and the external resistance (Section 4)",
        "surface": ("load_resistance", "pinion_radius"),
    },
    "cable_drive": {
        "figure": "Fig. 15",
        "influential": None,
        "quote": "depends on several parameters (Section 3.3; the text names none)",
        "surface": ("load_resistance", "pulley_radius"),
    },
}

#: Relative tolerance under which two factors' main effects count as tied.
_TIE_RTOL = 1e-9


def select_factors(result: DOEResult, k: int = 2, *, pinned: Sequence[str] | None = None) -> pd.DataFrame:
    """Rank the factors of an analysed DOE and select the ``k`` most influential.

    Parameters
    ----------
    result : DOEResult
        From :func:`analyze`; its main-effect terms (``A``, ``B``, ...) are the
        factors, named by ``result.labels`` (the factor names of the design).
    k : int, default 2
        Number of factors to select, ``1 <= k <=`` number of factors.
    pinned : sequence of str, optional
        Factor names chosen by the user instead of the ranking (then ``k`` is
        not used): each must be a factor of the design, none repeated. The
        ranking is still computed and reported.

    Returns
    -------
    pandas.DataFrame
        One row per factor in rank order, indexed by factor name, with columns
        ``term`` (coded letter), ``effect``, ``abs_effect``, ``t``,
        ``p_value``, ``significant``, ``interactions`` (sum of ``|effect|``
        of the interaction terms that contain the factor), ``rank`` (1 =
        most influential), ``tied`` (its ``|effect|`` equals another
        factor's), ``selected`` (bool) and ``source`` (``"doe"`` or
        ``"pinned"`` for the selected factors, ``""`` otherwise).
        ``attrs``: ``k`` (number selected), ``pinned`` (bool), ``selected``
        (names in rank order, or in the pinned order), ``ties`` (groups of
        tied factors, each a list of names) and ``tie_decided`` (whether a
        tie straddled the cut, so that the tie-break chose).

    Raises
    ------
    ValueError
        ``k`` not an integer in ``[1, number of factors]`` (the message gives
        the number and the names); a pinned name that is not a factor (the
        message lists the factors), a repeated or empty ``pinned``.

    Notes
    -----
    Factors are ranked by the size of their main effect, ``|effect|``. In a
    two-level design all effects have the same standard error, so this is
    also the order of the standardized effects ``|t|`` of the Pareto chart,
    and it stays defined when the error estimate is zero (``|t|`` infinite).
    Two factors whose ``|effect|`` agree to a relative 1e-9 are tied; a tie
    is broken by the larger ``interactions`` (the factor that also acts
    through more interaction), then by the order of the factors in the
    design. Selecting by rank does not require significance: the book says
    when a selected factor is not significant.

    Examples
    --------
    >>> d = pd.DataFrame({"A": [-1, 1, -1, 1], "B": [-1, -1, 1, 1]}, dtype=float)
    >>> r = analyze(d, [1.0, 5.0, 2.0, 6.2], names={"A": "radius", "B": "resistance"})
    >>> select_factors(r, k=1).attrs["selected"]
    ['radius']
    """
    if not isinstance(result, DOEResult):
        raise ValueError(f"result must be a DOEResult from analyze(), got {type(result).__name__}")
    eff = result.effects
    main = [t for t in eff.index if ":" not in t]
    names = [result.labels.get(t, t) for t in main]
    n = len(main)
    effect = eff.loc[main, "effect"].to_numpy(dtype=float)
    abs_eff = np.abs(effect)
    inter = np.array(
        [sum(abs(float(eff.loc[u, "effect"])) for u in eff.index if ":" in u and t in u.split(":")) for t in main]
    )
    scale = float(abs_eff.max()) if n else 0.0
    tol = _TIE_RTOL * scale
    # groups of equal |effect| (within tol), largest first
    by_size = sorted(range(n), key=lambda i: -abs_eff[i])
    groups: list[list[int]] = []
    for i in by_size:
        if groups and abs(abs_eff[groups[-1][0]] - abs_eff[i]) <= tol:
            groups[-1].append(i)
        else:
            groups.append([i])
    inter_tol = _TIE_RTOL * max(float(inter.max()) if n else 0.0, scale)

    def tie_break(i: int, j: int) -> int:
        if abs(inter[i] - inter[j]) > inter_tol:
            return -1 if inter[i] > inter[j] else 1
        return -1 if i < j else (1 if i > j else 0)

    groups = [sorted(g, key=functools.cmp_to_key(tie_break)) for g in groups]
    order = [i for g in groups for i in g]
    ties = [[names[i] for i in g] for g in groups if len(g) > 1]

    if pinned is None:
        if isinstance(k, bool) or not isinstance(k, numbers.Integral):
            raise ValueError(f"k must be an integer, got {k!r}")
        if not 1 <= k <= n:
            raise ValueError(
                f"k = {k} must be between 1 and the number of factors ({n}: {', '.join(names)})"
            )
        chosen = [names[i] for i in order[: int(k)]]
        source = "doe"
        position = 0
        tie_decided = False
        for g in groups:
            if position < k < position + len(g):
                tie_decided = True
            position += len(g)
    else:
        if isinstance(pinned, str):
            pinned = [pinned]
        chosen = [str(p) for p in pinned]
        if not chosen:
            raise ValueError("pinned must name at least one factor")
        unknown = [p for p in chosen if p not in names]
        if unknown:
            raise ValueError(
                f"pinned factor(s) {', '.join(map(repr, unknown))} are not factors of this DOE; "
                f"factors: {', '.join(names)}"
            )
        repeated = sorted({p for p in chosen if chosen.count(p) > 1})
        if repeated:
            raise ValueError(f"pinned names a factor twice: {', '.join(repeated)}")
        source = "pinned"
        tie_decided = False

    rank = {i: r + 1 for r, i in enumerate(order)}
    tied_names = {name for g in ties for name in g}
    rows = []
    for i in order:
        t = main[i]
        rows.append(
            {
                "factor": names[i],
                "term": t,
                "effect": effect[i],
                "abs_effect": abs_eff[i],
                "t": float(eff.loc[t, "t"]),
                "p_value": float(eff.loc[t, "p_value"]),
                "significant": bool(eff.loc[t, "significant"]),
                "interactions": float(inter[i]),
                "rank": rank[i],
                "tied": names[i] in tied_names,
                "selected": names[i] in chosen,
                "source": source if names[i] in chosen else "",
            }
        )
    table = pd.DataFrame(rows).set_index("factor")
    table.attrs.update(
        k=len(chosen), pinned=pinned is not None, selected=chosen, ties=ties, tie_decided=tie_decided
    )
    return table


# --------------------------------------------------------------------------- responses


def damping_response(omega: float = 0.0) -> Callable[[Any, int], dict]:
    """A deterministic DOE response: the equivalent damping of each run's design.

    Parameters
    ----------
    omega : float, default 0
        Angular frequency at which the damping is evaluated, rad/s (>= 0):
        the frequency the sizing meets its target at (0, quasi-static, in the
        case study; see :mod:`ehsa.sizing`).

    Returns
    -------
    callable
        ``response(harvester, road_seed) -> {"damping_Nspm": c}`` with
        ``c = harvester.damping(omega)`` (Eqs. 17, 25, 39/42), N·s/m. The road
        seed is ignored: the response has no noise, so a DOE on it is
        unreplicated and analysed with Lenth's method (:func:`analyze`).

    Examples
    --------
    >>> from ehsa.harvesters import PAPER_DESIGNS
    >>> round(damping_response()(PAPER_DESIGNS["ball_screw"], 0)["damping_Nspm"], 2)
    1523.38
    """
    w = require_finite("omega", omega)
    if w < 0.0:
        raise ValueError(f"omega must be >= 0, got {omega!r}")

    def response(harvester, road_seed: int) -> dict:
        return {"damping_Nspm": float(harvester.damping(w))}

    return response


def simulation_response(vehicle, cycle, *, road_class: str = "C", wheel_input: str = "physical",
                        sample_rate: float | None = None, band=None, pitch_from_acceleration: bool = True,
                        seat: tuple[float, float] | None = None, ride: bool = False,
                        method: str = "time", omega: float = 0.0,
                        n_speeds: int = 24) -> Callable[[object, int], dict]:
    """The harvested-power DOE response: ``response(harvester, road_seed) -> dict``.

    Parameters
    ----------
    vehicle, cycle
        As in :func:`ehsa.simulation.simulate`.
    road_class, wheel_input, sample_rate, band, pitch_from_acceleration
        As in :func:`ehsa.simulation.simulate` (``sample_rate`` None: its
        default). With ``method="spectral"``, ``wheel_input`` is the
        convention of :func:`ehsa.spectral.cycle_mean_powers`.
    method : {"time", "spectral"}
        ``"time"``: a full-cycle time-domain simulation on the road of
        ``road_seed`` (as in the paper); a random response, so replicate the
        DOE on independent roads to test its effects. ``"spectral"``: the
        quasi-stationary spectral estimate over the cycle
        (:func:`ehsa.spectral.cycle_mean_powers`), the expected power over
        the ensemble of roads of the class: deterministic (no seed), fast, no
        ride metrics, without the transients and the pitch moment of the
        accelerations.
    seat : (x, y), optional
        Seat position of the seat comfort metric, with ``ride``.
    ride : bool
        Also return the ride metrics of :meth:`~ehsa.simulation.SimulationResult.ride_metrics`
        (time domain only).
    omega : float, default 0
        Frequency of the ``damping_Nspm`` entry, rad/s.
    n_speeds : int, default 24
        Speeds of the spectral estimate (``cycle_mean_powers``).

    Returns
    -------
    callable
        Its dict has ``power_W`` (total mean harvested power over moving
        time, sum of the four corners), ``dissipated_W``, ``damping_Nspm``
        (equivalent damping at ``omega``) and, with ``ride``, the ride metrics.

    Raises
    ------
    ValueError
        An unknown ``method``; ``ride`` with the spectral method.
    """
    from .simulation import DEFAULT_SAMPLE_RATE, simulate
    from .spectral import cycle_mean_powers

    if method not in ("time", "spectral"):
        raise ValueError(f"unknown method {method!r}; valid: time, spectral")
    if method == "spectral" and ride:
        raise ValueError("ride metrics need the time domain (method='time')")
    damping = damping_response(omega)
    rate = DEFAULT_SAMPLE_RATE if sample_rate is None else sample_rate
    n_speeds = _require_int("n_speeds", n_speeds, 2)

    def response(harvester, road_seed: int) -> dict:
        if method == "spectral":
            mp = cycle_mean_powers(vehicle, harvester, cycle, road_class=road_class, wheel_input=wheel_input,
                                   band=band, n_speeds=n_speeds)
            out = {"power_W": float(mp["harvested"].sum()), "dissipated_W": float(mp["dissipated"].sum())}
        else:
            # a response needs the run's summaries only: a streaming simulation, no state history kept
            r = simulate(vehicle, harvester, cycle, road_class=road_class, seed=road_seed, sample_rate=rate,
                         wheel_input=wheel_input, band=band, pitch_from_acceleration=pitch_from_acceleration,
                         keep_states=False, seats=() if seat is None else (seat,))
            mp = r.mean_powers()
            out = {"power_W": float(mp["harvested"].sum()), "dissipated_W": float(mp["dissipated"].sum())}
            if ride:
                out.update({k: float(v) for k, v in r.ride_metrics(seat=seat).items()})
        out.update(damping(harvester, road_seed))
        return out

    return response


def replicate_spread(runs: pd.DataFrame, column: str) -> dict:
    """Road-to-road (replicate-to-replicate) spread of a response at fixed design points.

    Parameters
    ----------
    runs : pandas.DataFrame
        From :func:`run_doe` with ``replicates >= 2`` (coded columns in
        ``attrs["coded_columns"]`` and a ``replicate`` column).
    column : str
        The response column.

    Returns
    -------
    dict
        ``sd``: pooled standard deviation of the response across replicates
        at the same design point, :math:`\\sqrt{\\overline{s_i^2}}` (what a
        single run would move by on another road); ``df``: its degrees of
        freedom, ``points * (replicates - 1)``; ``min_sd``, ``max_sd`` over
        the design points; ``points`` and ``replicates``.

    Raises
    ------
    ValueError
        Fewer than two replicates, an unknown column, or unequal replicate
        counts between design points.
    """
    if column not in runs.columns:
        raise ValueError(f"runs has no column {column!r}")
    coded = [c for c in runs.attrs.get("coded_columns") or [] if c in runs.columns]
    if not coded or "replicate" not in runs.columns:
        raise ValueError("runs must come from run_doe (coded columns and a 'replicate' column)")
    replicates = int(runs["replicate"].nunique())
    if replicates < 2:
        raise ValueError(f"the spread across replicates needs at least 2 replicates, got {replicates}")
    groups = runs.groupby(coded)[column]
    counts = groups.size()
    if counts.nunique() != 1:
        raise ValueError("every design point must have the same number of replicates")
    var = groups.var(ddof=1)
    return {
        "sd": float(math.sqrt(var.mean())),
        "df": int(len(var) * (int(counts.iloc[0]) - 1)),
        "min_sd": float(math.sqrt(var.min())),
        "max_sd": float(math.sqrt(var.max())),
        "points": int(len(var)),
        "replicates": replicates,
    }


# --------------------------------------------------------------------------- the DOE stage of the study

#: The two responses of the study's DOE: name -> (column of the runs, unit).
RESPONSES = {"damping": ("damping_Nspm", "N·s/m"), "power": ("power_W", "W")}


@dataclass(frozen=True)
class Screening:
    """Result of :func:`screen`: the runs, both analyses and the selection.

    Attributes
    ----------
    runs : pandas.DataFrame
        :func:`run_doe`'s table (both response columns).
    analyses : dict
        ``"damping"`` and ``"power"`` -> :class:`DOEResult`.
    selection : pandas.DataFrame
        :func:`select_factors` on the response ``by``.
    ranking : dict
        Response -> :func:`select_factors` table of that response (for the
        comparison of the two rankings).
    spread : dict or None
        :func:`replicate_spread` of the power when it is replicated.
    by : str
        The response whose ranking selected.
    factors : list of Factor
    """

    runs: pd.DataFrame
    analyses: dict
    selection: pd.DataFrame
    ranking: dict
    spread: dict | None
    by: str
    factors: list

    def to_tables(self) -> dict[str, pd.DataFrame]:
        """``effects``, ``pareto``, ``summary`` and ``selected_factors`` as tidy tables.

        ``summary`` has one row per response: the method (``lenth`` or
        ``ols``), ``alpha``, the reference lines (``t_critical``,
        ``t_simultaneous``), ``df_error``, ``pse``, ``me``, ``sme``,
        ``se_effect`` (the common standard error of the effects), the
        curvature test (``curvature_*``), the significant terms, and for a
        replicated power the road-to-road spread (``spread_*``).
        ``selected_factors`` has one row per factor: its levels, whether and
        in which order it is selected (``position``), ``source``, and its
        rank, effect, ``t`` and significance under each response.
        """
        effects, pareto, summary = [], [], []
        for name, result in self.analyses.items():
            column, unit = RESPONSES[name]
            e = result.effects.reset_index()
            e.insert(1, "label", [result.labels.get(t, t) for t in e["term"]])
            e.insert(0, "response", name)
            effects.append(e)
            p = result.pareto().reset_index()
            p.insert(0, "response", name)
            pareto.append(p)
            c = result.curvature or {}
            spread = self.spread if (name == "power" and self.spread) else {}
            summary.append(
                {
                    "response": name,
                    "column": column,
                    "unit": unit,
                    "method": result.method,
                    "alpha": result.alpha,
                    "t_critical": result.t_critical,
                    "t_simultaneous": result.t_simultaneous,
                    "df_error": result.df_error,
                    "pse": result.pse,
                    "me": result.me,
                    "sme": result.sme,
                    "se_effect": float(result.effects["se_effect"].iloc[0]),
                    "curvature_estimate": c.get("estimate"),
                    "curvature_se": c.get("se"),
                    "curvature_t": c.get("t"),
                    "curvature_p_value": c.get("p_value"),
                    "curvature_significant": c.get("significant"),
                    "curvature_method": c.get("method"),
                    "significant": ";".join(result.labels.get(t, t) for t in result.significant),
                    "n_significant": len(result.significant),
                    "n_terms": len(result.effects),
                    "runs": int(result.coded_model.nobs),
                    "replicates": int(self.runs["replicate"].nunique()),
                    "spread_sd": spread.get("sd"),
                    "spread_df": spread.get("df"),
                    "spread_min_sd": spread.get("min_sd"),
                    "spread_max_sd": spread.get("max_sd"),
                    "selects": name == self.by,
                }
            )
        levels = {f.name: f for f in self.factors}
        sel = self.selection
        chosen = sel.attrs["selected"]
        rows = []
        for name in sel.index:
            row = {
                "factor": name,
                "low": levels[name].low,
                "high": levels[name].high,
                "selected": bool(sel.loc[name, "selected"]),
                "position": chosen.index(name) + 1 if name in chosen else None,
                "source": sel.loc[name, "source"],
                "by": self.by,
                "tie_decided": bool(sel.attrs["tie_decided"]),
            }
            for response, table in self.ranking.items():
                for col in ("rank", "effect", "t", "significant", "tied"):
                    row[f"{col}_{response}"] = table.loc[name, col]
            rows.append(row)
        selected = pd.DataFrame(rows)
        selected["position"] = selected["position"].astype("Int64")
        return {
            "effects": pd.concat(effects, ignore_index=True),
            "pareto": pd.concat(pareto, ignore_index=True),
            "summary": pd.DataFrame(summary),
            "selected_factors": selected,
        }


def screen(base: Any, factors: Sequence[Factor], response: Callable[[Any, int], Mapping[str, float]], *,
           alpha: float = 0.05, center_points: int = 1, replicates: int = 1, seed: int = 0,
           by: str = "damping", k: int = 2, pinned: Sequence[str] | None = None,
           progress: Callable[[int, int], None] | None = None) -> Screening:
    """The DOE stage of the paper's flow: run, analyse both responses, select the factors to size over.

    Parameters
    ----------
    base : dataclass instance
        The configured design; see :func:`build_runs`.
    factors : sequence of Factor
        Factors and levels.
    response : callable
        ``response(obj, road_seed)`` returning at least ``damping_Nspm`` and
        ``power_W`` (:func:`simulation_response`).
    alpha : float
        Significance level of both analyses.
    center_points, replicates, seed, progress
        As in :func:`run_doe`.
    by : {"damping", "power"}
        The response whose ranking selects.
    k, pinned
        As in :func:`select_factors`.

    Returns
    -------
    Screening

    Notes
    -----
    The damping is deterministic: it is analysed on the first replicate only,
    an unreplicated design, with Lenth's method. The power is analysed on all
    replicates with each replicate (one road) as a block when there are
    several (its error is then what remains after the common road, see
    :func:`replicate_spread`), else unreplicated with Lenth's method (the
    right analysis for the spectral power, which is deterministic too).
    """
    if by not in RESPONSES:
        raise ValueError(f"by must be one of {', '.join(RESPONSES)}, got {by!r}")
    runs = run_doe(base, factors, response, center_points=center_points, replicates=replicates, seed=seed,
                   progress=progress)
    missing = [col for col, _ in RESPONSES.values() if col not in runs.columns]
    if missing:
        raise ValueError(f"response must return {', '.join(missing)} (see simulation_response)")
    first = runs[runs["replicate"] == 0]
    first.attrs = dict(runs.attrs)
    analyses = {"damping": analyze(first, first[RESPONSES["damping"][0]], alpha)}
    if replicates > 1:
        analyses["power"] = analyze(runs, runs[RESPONSES["power"][0]], alpha, block=runs["replicate"])
        spread = replicate_spread(runs, RESPONSES["power"][0])
    else:
        analyses["power"] = analyze(first, first[RESPONSES["power"][0]], alpha)
        spread = None
    n = len(list(factors))
    ranking = {name: select_factors(result, n) for name, result in analyses.items()}
    selection = select_factors(analyses[by], k, pinned=pinned)
    return Screening(runs, analyses, selection, ranking, spread, by, list(factors))
