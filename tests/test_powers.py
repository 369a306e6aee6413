"""ehsa.powers: the expected products from a covariance against the products of samples."""

import numpy as np
import pandas as pd
import pytest

from ehsa.powers import PRODUCTS, expected_products, product_pairs, products_of_series

CORNER = "FL"


def _outputs(rng, n=4000):
    """Samples of every output the products read at ``CORNER`` (correlated: one random mixing of normals)."""
    stems = sorted({stem for p in PRODUCTS for stem in p.outputs})
    labels = [f"{stem}_{CORNER}" for stem in stems]
    y = rng.standard_normal((n, len(labels))) @ rng.standard_normal((len(labels), len(labels)))
    return pd.DataFrame(y, columns=labels)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_expected_products_are_the_means_of_the_products_of_samples(seed):
    # the expansion into pairs of outputs (the spectral estimate's) against each product formed sample by sample
    # (the time domain's): E[y_a y_b] of the samples gives each product's sample mean, to rounding
    y = _outputs(np.random.default_rng(seed))
    cov = pd.DataFrame(y.to_numpy().T @ y.to_numpy() / len(y), index=y.columns, columns=y.columns)
    expected = expected_products(cov, CORNER)
    sampled = products_of_series(lambda label: y[label].to_numpy(), CORNER).mean(axis=0)
    for k, product in enumerate(PRODUCTS):
        if product.stationary_zero:  # zero for stationary outputs: not formed
            assert expected[k] == 0.0 and product_pairs(CORNER)[k] == []
        else:
            assert expected[k] == pytest.approx(sampled[k], rel=1e-12, abs=1e-12 * np.abs(sampled).max())


def test_expected_products_read_the_entries_by_label():
    # the covariance's rows and columns in another order: the same expectations
    y = _outputs(np.random.default_rng(3), n=500)
    cov = pd.DataFrame(y.to_numpy().T @ y.to_numpy() / len(y), index=y.columns, columns=y.columns)
    shuffled = cov.iloc[::-1, [*range(1, cov.shape[1]), 0]]
    np.testing.assert_array_equal(expected_products(shuffled, CORNER), expected_products(cov, CORNER))


def test_a_missing_output_or_a_repeated_label_is_named():
    y = _outputs(np.random.default_rng(4), n=100)
    cov = pd.DataFrame(np.eye(y.shape[1]), index=y.columns, columns=y.columns)
    with pytest.raises(KeyError, match=f"current_{CORNER}"):
        expected_products(cov.drop(index=f"current_{CORNER}", columns=f"current_{CORNER}"), CORNER)
    repeated = cov.rename(index={cov.index[1]: cov.index[0]})
    with pytest.raises(ValueError, match="cov: .*repeat a label"):
        expected_products(repeated, CORNER)
