"""The workflow's DOE → sizing flow: the rule graph, and the bad DOE/sizing inputs stopping the run.

Each bad configuration must stop ``snakemake --dry-run`` before any job,
naming the key, and an unreachable target must give the reachable damping
range (checked here against the closed form c = (2π k/l)² k_i k_e / (η (R_i + R_e))
of the ball screw, paper Eq. 17 at ω = 0). The workflow is parsed in this
process (``test_workflow.parse_error``); one case runs the command itself.
"""

from __future__ import annotations

import math
import re

import pytest

from test_workflow import CONFIG, TEST_CONFIG, _copy_workflow, _merge, load, parse_error, snakemake

KK, RI = 0.137 * 0.137, 6.6


def c_ball_screw(lead, resistance=1.0, gear=1.0, efficiency=1.0):
    return (2 * math.pi * gear / lead) ** 2 * KK / (efficiency * (RI + resistance))


def fmt(lo, hi):
    return f"reachable range {lo:.6g} to {hi:.6g} N·s/m"


BS = load(CONFIG)["doe"]["factors"]["ball_screw"]


BAD = [
    # (change to the case-study config, texts the message must contain)
    ({"doe": {"select": {"k": 5}}}, ["doe.select.k = 5", "doe.factors.ball_screw", "(4: lead, load_resistance"]),
    ({"doe": {"select": {"pinned": {"ball_screw": ["pinion_radius"]}}}}, ["pinned", "pinion_radius"]),
    ({"doe": {"select": {"pinned": {"ball_screw": ["screw_inertia"]}}}},
     ["doe.select.pinned.ball_screw", "screw_inertia", "not factors of doe.factors.ball_screw"]),
    ({"doe": {"factors": {"ball_screw": {**BS, "lead": {"low": 0.012, "high": 0.006}}}}},
     ["doe.factors.ball_screw.lead must have low < high", "low=0.012"]),
    ({"doe": {"factors": {"rack_pinion": {**load(CONFIG)["doe"]["factors"]["rack_pinion"],
                                          "pinion_radius": {"low": -0.01, "high": 0.01}}}}},
     ["doe.factors.rack_pinion.pinion_radius.low", "pinion_radius must be positive"]),
    ({"doe": {"factors": {"ball_screw": {**BS, "lead": {"low": 0.02, "high": 0.04}}}}},
     ["design space of doe.factors.ball_screw cannot reach target_damping = 1500",
      fmt(c_ball_screw(0.04, 4.7, 1.0, 1.0), c_ball_screw(0.02, 1.0, 1.5, 0.9))]),
    ({"doe": {"select": {"pinned": {"ball_screw": ["efficiency"]}}}},
     ["doe.select.pinned.ball_screw", "over efficiency", fmt(c_ball_screw(0.008), c_ball_screw(0.008, efficiency=0.9))]),
    # the full box reaches the target, the DOE's choice (the lead) alone does not
    ({"doe": {"select": {"k": 1}, "factors": {"ball_screw": {"lead": {"low": 0.0085, "high": 0.0095},
                                                             "load_resistance": {"low": 0.0, "high": 0.2}}}}},
     ["doe.select.k = 1 (the DOE selects lead)", fmt(c_ball_screw(0.0095), c_ball_screw(0.0085))]),
    ({"doe": {"replicates": 2}}, ["doe.replicates = 2", "doe.power_method: time"]),
    ({"sizing": {"technologies": {"cable_drive": {"surface": {"pulley_radius": {"low": 0.01, "high": 0.004}}}}}},
     ["sizing.technologies.cable_drive.surface.pulley_radius must have low < high"]),
]


def _replace_factors(base: dict, change: dict) -> dict:
    """_merge, except that a technology's doe.factors given in ``change`` replace the configured ones."""
    out = _merge(base, change)
    for tech, factors in change.get("doe", {}).get("factors", {}).items():
        out["doe"]["factors"][tech] = factors
    return out


def _workflow_with(tmp_path, change):
    """A copy of the workflow whose config/config.yaml is the case study's with ``change``."""
    return _copy_workflow(tmp_path, _replace_factors(load(CONFIG), change))


@pytest.mark.parametrize("change, texts", BAD, ids=[t[0] for _, t in BAD])
def test_bad_doe_or_sizing_config_stops_before_any_job(tmp_path, change, texts):
    message = parse_error(cwd=_workflow_with(tmp_path, change))
    for text in texts:
        assert text in message, (text, message[-2000:])


def test_an_unreachable_target_stops_the_command_naming_the_range(tmp_path):
    change, texts = BAD[5]  # the design space of doe.factors.ball_screw cannot reach target_damping
    result = snakemake("--dry-run", "--quiet", cwd=_workflow_with(tmp_path, change))
    message = result.stdout + result.stderr
    assert result.returncode != 0, message
    for text in texts:
        assert text in message, (text, message[-2000:])
    assert "Job stats" not in message


def _edges(dot: str) -> set[tuple[str, str]]:
    labels = dict(re.findall(r'(\d+)\[label = "(\w+)"', dot))
    return {(labels[a], labels[b]) for a, b in re.findall(r"(\d+) -> (\d+)", dot)}


@pytest.mark.parametrize("extra", [[], ["--configfile", str(TEST_CONFIG)]], ids=["case-study", "test"])
def test_rule_graph_has_the_papers_flow(extra):
    """Fig. 10 as rules: the DOE feeds the sizing, the sizing the simulations."""
    result = snakemake("--rulegraph", *extra)
    assert result.returncode == 0, result.stderr
    edges = _edges(result.stdout)
    assert ("doe", "sizing") in edges
    assert ("sizing", "simulate") in edges
