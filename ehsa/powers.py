"""The power terms of a corner: one definition for the time domain, the compiled pass and the spectral estimate.

Every power a device takes out of the suspension or delivers to its load is
a linear combination of a few *products* of the corner's outputs (the current
:math:`i`, the strut velocity :math:`v`, the device force :math:`f`, the
drivetrain velocity :math:`v_d` and acceleration :math:`a_d`):

.. math::

   P_t = \\sum_p T_{tp}\\, \\pi_p, \\qquad
   \\pi = (i^2,\\; v^2,\\; f v,\\; i v_d,\\; (v - v_d)^2,\\; a_d v_d),

with the coefficients :math:`T` of :func:`coefficients` (Ω, N·s/m, kg, N/A,
from the corner's :class:`~ehsa.model.CornerInfo`). The same matrix gives

* the instantaneous powers from the products of each sample
  (:meth:`ehsa.simulation.SimulationResult.power_series`);
* the mean powers and energies from the sums of the products over a run, as
  the compiled pass of :class:`~ehsa.simulation.SimulationResult` accumulates
  them (:func:`block_matrix`);
* the expected powers from the covariance of the outputs
  (:func:`expected_products`, used by :mod:`ehsa.spectral`).

To add a loss term, add its name to :data:`ENERGY_SINKS` and its coefficients
to :func:`coefficients`; a term that needs a new product adds it to
:data:`PRODUCTS` (and to the compiled pass, which sums the products in this
order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ENERGY_SINKS", "POWER_TERMS", "POWER_COLUMNS", "Product", "PRODUCTS", "coefficients", "block_matrix",
           "products_of_series", "product_pairs", "expected_products"]

#: Where the power taken out of the suspension goes, W: the load resistor
#: (:math:`R_e i^2`), the generator's winding (:math:`R_i i^2`), the
#: transmission's efficiency losses, the damping of a series element (the
#: cable drive's cable, the hydraulic EHSA's oil: :math:`c_s (v - v_d)^2`) and
#: a viscous damper (:math:`c v^2`).
ENERGY_SINKS = ("harvested", "copper_loss", "mechanical_loss", "cable_loss", "viscous_loss")

#: Columns of every power table: the sinks and ``dissipated``, force × velocity
#: at the strut (the sinks plus the rate of change of the device's stored energy).
POWER_TERMS = (*ENERGY_SINKS, "dissipated")

#: Columns per corner of :meth:`ehsa.simulation.SimulationResult.mean_powers`:
#: the power terms (W, means) and the energy delivered to the load (Wh, and Wh per km).
POWER_COLUMNS = (*POWER_TERMS, "energy_Wh", "Wh_per_km")


@dataclass(frozen=True)
class Product:
    """A product of two linear combinations of a corner's outputs.

    Attributes
    ----------
    name : str
    left, right : tuple of (str, float)
        ``(output stem, weight)`` pairs: the corner's output
        ``<stem>_<corner>`` of :class:`~ehsa.model.Model` times the weight.
    stationary_zero : bool
        The product's expectation vanishes for a stationary process
        (:math:`E[a v] = \\tfrac12\\, d E[v^2]/dt = 0`).
    """

    name: str
    left: tuple
    right: tuple
    stationary_zero: bool = False

    @property
    def outputs(self) -> tuple:
        """The output stems the product reads."""
        return tuple(dict.fromkeys(stem for stem, _ in (*self.left, *self.right)))


def _one(stem: str) -> tuple:
    return ((stem, 1.0),)


#: The products the power terms are made of, in the order of the columns of :func:`coefficients`.
PRODUCTS = (
    Product("i^2", _one("current"), _one("current")),
    Product("v^2", _one("strut_velocity"), _one("strut_velocity")),
    Product("f v", _one("device_force"), _one("strut_velocity")),
    Product("i v_d", _one("current"), _one("drive_velocity")),
    Product("(v - v_d)^2", (("strut_velocity", 1.0), ("drive_velocity", -1.0)),
            (("strut_velocity", 1.0), ("drive_velocity", -1.0))),
    Product("a_d v_d", _one("drive_acceleration"), _one("drive_velocity"), stationary_zero=True),
)


def coefficients(info) -> np.ndarray:
    """The power terms of one corner as combinations of its products, ``(len(POWER_TERMS), len(PRODUCTS))``.

    Parameters
    ----------
    info : CornerInfo
        The corner's constants (:attr:`ehsa.model.Model.corner_info`).

    Notes
    -----
    * ``harvested`` :math:`= R_e i^2` and ``copper_loss`` :math:`= R_i i^2`;
    * ``mechanical_loss`` :math:`= (m_{eq} - m_{ideal})\\, a_d v_d + (n k_i/\\eta - n k_e)\\, i v_d`:
      the power at the strut minus that of the ideal drivetrain (zero when
      every efficiency is 1, see :mod:`ehsa.harvesters`);
    * ``cable_loss`` :math:`= c_s (v - v_d)^2`, the damping of the element in
      series with the drivetrain (the cable drive's cable, the hydraulic
      EHSA's oil); ``viscous_loss`` :math:`= c v^2`;
    * ``dissipated`` :math:`= f v`.
    """
    T = np.zeros((len(POWER_TERMS), len(PRODUCTS)))
    term = POWER_TERMS.index
    product = [p.name for p in PRODUCTS].index
    T[term("harvested"), product("i^2")] = info.load_resistance
    T[term("copper_loss"), product("i^2")] = info.internal_resistance
    T[term("mechanical_loss"), product("a_d v_d")] = info.reflected_mass - info.ideal_mass
    T[term("mechanical_loss"), product("i v_d")] = info.force_constant - info.emf_constant
    T[term("cable_loss"), product("(v - v_d)^2")] = info.series_damping
    T[term("viscous_loss"), product("v^2")] = info.viscous_damping
    T[term("dissipated"), product("f v")] = 1.0
    return T


def block_matrix(infos) -> np.ndarray:
    """:func:`coefficients` of every corner in one matrix, for quantities stacked corner by corner.

    Row ``t * nc + j`` is power term ``t`` at corner ``j``, column
    ``p * nc + j`` product ``p`` at corner ``j``; ``terms = block_matrix(infos)
    @ products`` for sums, means or energies alike (the map is linear).
    """
    nc = len(infos)
    T = np.zeros((len(POWER_TERMS) * nc, len(PRODUCTS) * nc))
    for j, info in enumerate(infos):
        T[j::nc, j::nc] = coefficients(info)
    return T


def needed_products(infos) -> np.ndarray:
    """Boolean ``(len(PRODUCTS),)``: the products with a nonzero coefficient at some corner."""
    return np.any([np.any(coefficients(info) != 0.0, axis=0) for info in infos], axis=0)


def products_of_series(series, corner: str) -> np.ndarray:
    """The products of one corner at every sample, ``(N, len(PRODUCTS))``.

    ``series(label)`` returns the output ``label`` as a 1-D array (e.g.
    ``result.__getitem__``).
    """
    cols = []
    for p in PRODUCTS:
        left = sum(w * series(f"{stem}_{corner}") for stem, w in p.left)
        right = sum(w * series(f"{stem}_{corner}") for stem, w in p.right)
        cols.append(left * right)
    return np.column_stack(cols)


def product_pairs(corner: str) -> list[list[tuple[str, str, float]]]:
    """Each product of :data:`PRODUCTS` at ``corner`` as a weighted sum of products of two outputs.

    ``E[product k] = sum(w * E[y_a y_b] for a, b, w in product_pairs(corner)[k])``
    (the list is empty for a product flagged ``stationary_zero``, whose
    expectation is 0): the expansion of its ``left`` and ``right`` sides.
    """
    out = []
    for p in PRODUCTS:
        if p.stationary_zero:
            out.append([])
            continue
        out.append([(f"{a}_{corner}", f"{b}_{corner}", wa * wb) for a, wa in p.left for b, wb in p.right])
    return out


def expected_products(cov, corner: str) -> np.ndarray:
    """The expectations of one corner's products from the covariance of its outputs, ``(len(PRODUCTS),)``.

    Parameters
    ----------
    cov : DataFrame
        :math:`E[y_a y_b]` indexed and labelled by output (zero-mean
        stationary outputs, as :meth:`ehsa.spectral.SpectralModel.covariance`
        returns them); products flagged ``stationary_zero`` are 0 and need
        no entry.
    corner : str
        The corner's label, the suffix of its outputs' labels:
        ``"FL"``, ``"FR"``, ``"RL"`` or ``"RR"`` (``current_FL``), ``"Q"``
        for a quarter car.

    Raises
    ------
    KeyError
        An output that a product needs is not in ``cov``.
    ValueError
        ``cov``'s index or columns repeat a label.
    """
    if not (cov.index.is_unique and cov.columns.is_unique):
        raise ValueError("cov: its index and columns must not repeat a label")
    # the entries by position (each E[y_a y_b] the float cov.loc[a, b] gives, without pandas' indexing per entry)
    values = cov.to_numpy()
    row = {label: i for i, label in enumerate(cov.index)}
    col = {label: j for j, label in enumerate(cov.columns)}
    out = np.zeros(len(PRODUCTS))
    for k, pairs in enumerate(product_pairs(corner)):
        if pairs:
            out[k] = sum(w * values[row[a], col[b]] for a, b, w in pairs)
    return out
