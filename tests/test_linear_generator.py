"""Linear electromagnetic EHSA: the tubular machine's constants, its circuit, its masses, bad input."""

import math
from dataclasses import replace

import numpy as np
import pytest

from ehsa.linear_generator import (
    COPPER_RESISTIVITY,
    TUBULAR_GEOMETRY,
    LinearElectromagnetic,
    TubularGeometry,
    wheeler_inductance,
)
from ehsa.model import assemble
from ehsa.sizing import size_to_damping
from ehsa.vehicle import TWIZY_45, QuarterCar

G = TUBULAR_GEOMETRY


def test_wheeler_formula_in_inches():
    # Wheeler (1928): L = 0.8 a^2 N^2 / (6a + 9b + 10c) microhenry, lengths in inches:
    # a = 1 in, b = 1 in, c = 0.5 in, N = 100 gives 0.8 * 1e4 / 20 = 400 uH
    inch = 0.0254
    assert wheeler_inductance(inch, inch, 0.5 * inch, 100) == pytest.approx(400e-6, rel=1e-12)


def test_geometry_constants_by_hand():
    # defaults: B = 0.4 T, coils 19.5-30 mm, 4 coils of 10 mm per 40 mm period, 50 turns each, fill 0.6
    a = 0.5 * (19.5e-3 + 30e-3)
    turns_per_m = 50 / 10e-3
    assert G.turns_per_length == pytest.approx(turns_per_m)
    assert G.force_constant_per_length == pytest.approx(0.4 * turns_per_m * 2 * math.pi * a, rel=1e-12)
    wire_area = 0.6 * 10.5e-3 * 10e-3 / 50
    r_per_m = COPPER_RESISTIVITY * turns_per_m * 2 * math.pi * a / wire_area
    assert G.resistance_per_length == pytest.approx(r_per_m, rel=1e-12)
    assert COPPER_RESISTIVITY == pytest.approx(1.7241e-8, rel=1e-4)  # IACS, 1/58 ohm mm^2/m
    # short-circuit damping per metre: B^2 k_f pi (ro^2 - ri^2) / rho, whatever the turns
    dens = 0.4**2 * 0.6 * math.pi * (30e-3**2 - 19.5e-3**2) / COPPER_RESISTIVITY
    assert G.damping_per_length == pytest.approx(dens, rel=1e-12)
    assert replace(G, turns_per_coil=17.0).damping_per_length == pytest.approx(dens, rel=1e-12)
    assert G.inductance_per_length == pytest.approx(wheeler_inductance(a, 10e-3, 10.5e-3, 50) / 10e-3, rel=1e-12)
    # masses per metre: magnets (half the pitch) and spacers on a steel rod; copper and a 4 mm steel tube
    ring = math.pi * (18e-3**2 - 5e-3**2)
    assert G.mover_mass_per_length == pytest.approx(
        ring * (0.5 * 7500 + 0.5 * 7850) + math.pi * 5e-3**2 * 7850, rel=1e-12)
    assert G.stator_mass_per_length == pytest.approx(
        0.6 * math.pi * (30e-3**2 - 19.5e-3**2) * 8890 + math.pi * (34e-3**2 - 30e-3**2) * 7850, rel=1e-12)
    assert G.outer_diameter == pytest.approx(0.068)


@pytest.fixture(scope="module")
def machine():
    return G.harvester(active_length=0.32, load_resistance=3.3, stroke=0.15)


def test_circuit_scales_with_active_length(machine):
    h = machine
    assert h.force_constant == pytest.approx(0.32 * G.force_constant_per_length, rel=1e-14)
    assert h.emf_constant == h.force_constant  # a lossless machine: N/A = V s/m
    assert h.internal_resistance == pytest.approx(0.32 * G.resistance_per_length, rel=1e-14)
    assert h.inductance == pytest.approx(0.32 * G.inductance_per_length, rel=1e-14)
    assert h.total_resistance == pytest.approx(h.internal_resistance + 3.3)
    longer = replace(h, active_length=0.64)
    for attr in ("force_constant", "internal_resistance", "inductance", "stator_mass"):
        assert getattr(longer, attr) == pytest.approx(2 * getattr(h, attr), rel=1e-14), attr
    assert longer.mover_mass == pytest.approx(G.mover_mass_per_length * (0.64 + 0.15), rel=1e-14)


def test_damping_and_stiffness_by_hand(machine):
    h = machine
    k, r, ind = h.force_constant, h.total_resistance, h.inductance
    assert h.damping() == pytest.approx(k**2 / r, rel=1e-14)
    # c(0) = l^2 K'^2 / (l R' + Re)
    assert h.damping() == pytest.approx(
        0.32**2 * G.force_constant_per_length**2 / (0.32 * G.resistance_per_length + 3.3), rel=1e-12)
    w = 2 * np.pi * np.logspace(-1, 3, 50)
    z = 1j * w * k**2 / (r + 1j * w * ind)  # F/s of F = K i, L di/dt = K v - R i
    np.testing.assert_allclose(h.damping(w), z.imag / w, rtol=1e-12)
    np.testing.assert_allclose(h.stiffness(w), z.real, rtol=1e-12)
    np.testing.assert_allclose(h.dynamic_stiffness(w), z, rtol=1e-12)
    assert h.stiffness(0.0) == 0.0
    # the damping halves at the electrical corner R/L
    assert h.damping(1.0 / h.electrical_time_constant) == pytest.approx(0.5 * h.damping(), rel=1e-12)


def test_masses(machine):
    h = machine
    assert h.reflected_mass == h.ideal_mass == 0.0  # nothing rotates: no inertance
    assert h.mover_mass == pytest.approx(G.mover_mass_per_length * 0.47, rel=1e-14)
    assert h.stator_mass == pytest.approx(G.stator_mass_per_length * 0.32, rel=1e-14)
    assert h.device_mass == pytest.approx(h.mover_mass + h.stator_mass)
    assert h.length == pytest.approx(0.47)
    assert (h.added_unsprung_mass, h.added_sprung_mass) == (h.mover_mass, h.stator_mass)
    up = replace(h, mover_side="sprung")
    assert (up.added_unsprung_mass, up.added_sprung_mass) == (h.stator_mass, h.mover_mass)


def test_model_carries_the_machine_on_the_wheel_and_the_body(machine):
    bare = assemble(TWIZY_45, replace(machine, mover_mass_per_length=1e-12, stator_mass_per_length=1e-12))
    m = assemble(TWIZY_45, machine)
    dm = m.mass - bare.mass
    nb = 3
    jac = TWIZY_45.body_jacobian()
    want = np.zeros_like(dm)  # the stator as a point mass at each strut's top, the mover on each wheel
    want[:nb, :nb] = machine.stator_mass * jac.T @ jac
    want[np.arange(nb, nb + 4), np.arange(nb, nb + 4)] = machine.mover_mass
    np.testing.assert_allclose(dm, want, rtol=1e-9, atol=1e-9)
    assert len(m.dof_labels) == 7  # no drive degree of freedom
    # a quarter car: wheel-hop of the wheel plus mover on spring + tyre, body fixed (hand calc)
    q = QuarterCar(1e7, 24.0, 10286.0, 106111.0)  # (the body's motion shifts the hop by ~2e-7)
    # nearly open circuit, ~1 N·s/m: the hop's damping ratio ~3e-4 shifts its frequency by ~4e-8, and every
    # mode stays clearly stable (an open circuit leaves the hop undamped, its eigenvalue's real part at the
    # rounding of eig, and the heavy body's mode within the stability check's margin)
    shorted = replace(machine, load_resistance=1e4)
    ev = assemble(q, shorted).eigenvalues()
    hop = math.sqrt((10286.0 + 106111.0) / (24.0 + machine.mover_mass))
    assert np.min(np.abs(np.abs(ev.imag) - hop)) < 1e-6 * hop


def test_sized_by_active_length(machine):
    sized = size_to_damping(machine, "active_length", 1500.0)
    assert sized.damping() == pytest.approx(1500.0, rel=1e-9)
    # l^2 K'^2 - c R' l - c Re = 0
    kp, rp, c, re = G.force_constant_per_length, G.resistance_per_length, 1500.0, 3.3
    ell = (c * rp + math.sqrt((c * rp) ** 2 + 4 * kp**2 * c * re)) / (2 * kp**2)
    assert sized.active_length == pytest.approx(ell, rel=1e-9)


def test_parameters_and_defaults(machine):
    h = LinearElectromagnetic(active_length=0.3)
    assert h.force_constant_per_length == G.force_constant_per_length  # the defaults are TUBULAR_GEOMETRY's
    assert h.stator_mass_per_length == G.stator_mass_per_length
    params = LinearElectromagnetic.numeric_parameters()
    assert params[0] == "active_length" and "mover_side" not in params
    assert machine.to_dict()["technology"] == "linear_electromagnetic"
    assert machine.to_dict()["mover_side"] == "unsprung"
    with pytest.raises(AttributeError, match="no transmission ratio"):
        machine.transmission_ratio


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(active_length=0.0), "active_length must be positive, got 0.0"),
        (dict(active_length=-0.3), "active_length must be positive, got -0.3"),
        (dict(active_length=0.3, load_resistance=-1.0), "load_resistance must be non-negative, got -1.0"),
        (dict(active_length=0.3, force_constant_per_length=0.0), "force_constant_per_length must be positive"),
        (dict(active_length=0.3, resistance_per_length=-2.0), "resistance_per_length must be positive, got -2.0"),
        (dict(active_length=0.3, inductance_per_length=-1e-3), "inductance_per_length must be non-negative"),
        (dict(active_length=0.3, mover_mass_per_length=0.0), "mover_mass_per_length must be positive, got 0.0"),
        (dict(active_length=0.3, stator_mass_per_length=-1.0), "stator_mass_per_length must be positive"),
        (dict(active_length=0.3, stroke=0.0), "stroke must be positive, got 0.0"),
        (dict(active_length=0.3, mover_side="left"), "unknown mover_side 'left'; valid values are: unsprung"),
        (dict(active_length="long"), "active_length must be a real number"),
    ],
)
def test_bad_machine_parameters_name_the_field(kw, match):
    with pytest.raises(ValueError, match=match):
        LinearElectromagnetic(**kw)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(gap_flux_density=0.0), "gap_flux_density must be positive, got 0.0"),
        (dict(fill_factor=1.2), r"fill_factor must lie in \(0, 1\], got 1.2"),
        (dict(magnet_fraction=0.0), r"magnet_fraction must lie in \(0, 1\], got 0.0"),
        (dict(turns_per_coil=-5.0), "turns_per_coil must be positive, got -5.0"),
        (dict(pole_pitch=0.0), "pole_pitch must be positive"),
        (dict(resistivity=0.0), "resistivity must be positive"),
        (dict(phases=0), "phases must be a positive integer, got 0"),
        (dict(phases=2.5), "phases must be a positive integer, got 2.5"),
        (dict(coil_inner_radius=17e-3), r"magnet_radius \(0.018\) must be smaller than coil_inner_radius"),
        (dict(coil_outer_radius=19e-3), "coil_inner_radius .* must be smaller than coil_outer_radius"),
    ],
)
def test_bad_geometry_names_the_field(kw, match):
    with pytest.raises(ValueError, match=match):
        TubularGeometry(**kw)


def test_bad_wheeler_input():
    with pytest.raises(ValueError, match="turns must be positive, got 0"):
        wheeler_inductance(0.02, 0.01, 0.01, 0)
