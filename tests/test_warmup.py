"""ehsa.warmup: each group compiles the kernels that the study's runs use, with the signatures they use."""

from dataclasses import replace
from pathlib import Path

import pytest

from ehsa import warmup
from ehsa.clutch import MotionRectifier
from ehsa.cycles import load_cycle
from ehsa.harvesters import PAPER_DESIGNS, ViscousDamper
from ehsa.loads import ControlledLoad, RectifierBattery
from ehsa.simulation import simulate
from ehsa.sweep import SweepPoint, run_batch, sweep_points
from ehsa.vehicle import TWIZY_45


def _signatures():
    return {name: set(d.signatures) for name, d in warmup._dispatchers().items()}


def _full_cycle_runs(group):
    """Runs as the workflow's jobs make them, on records other than the warm-up's own."""
    cycle = load_cycle("wltc_class3b")
    if group == "streaming":
        run_batch({"rp": PAPER_DESIGNS["rack_pinion"], "baseline": ViscousDamper(1500.0)}, TWIZY_45,
                  {"wltc": cycle}, [SweepPoint("wltc", "D", 3, "paper"), SweepPoint("wltc", "B", 4, "physical")],
                  metrics="full")
    elif group == "sweep":
        run_batch({"cd": PAPER_DESIGNS["cable_drive"], "baseline": ViscousDamper(1500.0)}, TWIZY_45,
                  {"wltc": cycle}, sweep_points(["wltc"], ["A", "D"], [3, 4], ["paper"]), superpose_classes=True)
    elif group == "states":
        for record in (cycle, cycle.slice(300.0, 310.0)):
            r = simulate(TWIZY_45, PAPER_DESIGNS["cable_drive"], record, road_class="D", seed=2, keep_states=True)
            r.mean_powers(), r.ride_metrics(), r.energy_audit()
    else:
        rp = PAPER_DESIGNS["rack_pinion"]
        for device in (replace(rp, load=RectifierBattery(48.0, 0.7, rp.load_resistance)),
                       replace(rp, load=ControlledLoad("skyhook", 0.0, 100.0)),
                       replace(PAPER_DESIGNS["ball_screw"], motion_rectifier=MotionRectifier())):
            r = simulate(TWIZY_45, device, cycle.slice(600.0, 640.0), seed=5)
            r.mean_powers(), r.ride_metrics(), r.energy_audit()


@pytest.mark.parametrize("group", warmup.KERNEL_GROUPS)
def test_after_a_warm_up_the_runs_it_stands_for_compile_nothing_new(group):
    """A signature the runs need and the warm-up did not make would be compiled by the first job that runs."""
    table = warmup.warm_up(group)
    assert table.attrs["seconds"] > 0.0
    assert set(table.columns) == {"kernel", "signatures", "compiled", "loaded"}
    warmed = _signatures()
    expected = {"streaming": "_kernels_simulation.streaming_pass", "states": "_kernels_lti.chunks",
                "nonlinear": "_kernels_nonlinear.integrate", "sweep": "_kernels_simulation.superposed_pass"}[group]
    assert warmed[expected], f"the {group} warm-up did not compile {expected}"
    _full_cycle_runs(group)
    new = {name: sigs - warmed[name] for name, sigs in _signatures().items() if sigs - warmed[name]}
    assert not new, f"signatures the {group} warm-up misses: {new}"


def test_an_unknown_group_is_refused_before_anything_runs(capsys):
    with pytest.raises(ValueError, match=r"group must be one of .*got 'linear'"):
        warmup.warm_up("linear")
    with pytest.raises(ValueError, match="group must be one of"):
        warmup.warm_up_all(1, ["streaming", "lineaire"])
    assert warmup.main(["nonlinear", "lineaire"]) == 2
    assert "unknown group 'lineaire'" in capsys.readouterr().err


@pytest.mark.parametrize("processes", [0, -2])
def test_at_least_one_process(processes):
    with pytest.raises(ValueError, match=f"processes must be at least 1, got {processes}"):
        warmup.warm_up_all(processes)


def test_a_failing_group_is_reported_not_raised(tmp_path, monkeypatch):
    """The workflow warns and goes on: a job that needs the kernels fails there with the simulator's message."""
    monkeypatch.chdir(tmp_path)  # `python -m` puts the working directory first on the path: an `ehsa` that fails
    (tmp_path / "ehsa").mkdir()
    (tmp_path / "ehsa" / "__init__.py").write_text("raise ImportError('broken on purpose')\n")
    status = warmup.warm_up_all(2, ["states", "nonlinear"], log_dir=tmp_path / "logs")
    assert status == {"states": 1, "nonlinear": 1}
    for group in ("states", "nonlinear"):
        assert "broken on purpose" in (tmp_path / "logs" / f"{group}.log").read_text()


def _literal_arguments(module):
    """``(caller, callee, argument)`` for each call in ``module``'s kernels that reaches a compiled callee with a
    literal: an int or bool constant, or a variable the caller assigns one (a counter ``g0 = 0``)."""
    import ast
    import inspect

    from numba.core.registry import CPUDispatcher

    compiled = {name for name, obj in vars(module).items()
                if isinstance(obj, CPUDispatcher) and obj.targetoptions.get("inline") != "always"}
    found = []
    for node in ast.parse(inspect.getsource(module)).body:
        if not (isinstance(node, ast.FunctionDef) and isinstance(vars(module).get(node.name), CPUDispatcher)):
            continue
        literal = {t.id for a in ast.walk(node) if isinstance(a, ast.Assign)
                   and isinstance(a.value, ast.Constant) and isinstance(a.value.value, (bool, int))
                   for t in a.targets if isinstance(t, ast.Name)}
        for call in ast.walk(node):
            if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id in compiled):
                continue
            for arg in (*call.args, *(k.value for k in call.keywords)):
                if ((isinstance(arg, ast.Constant) and isinstance(arg.value, (bool, int)))
                        or (isinstance(arg, ast.Name) and arg.id in literal)):
                    found.append((node.name, call.func.id, ast.unparse(arg)))
    return found


_KERNEL_MODULES = sorted(p.stem for p in (Path(__file__).resolve().parents[1] / "ehsa").glob("_kernels_*.py"))


@pytest.mark.parametrize("name", _KERNEL_MODULES)
def test_no_kernel_reaches_a_compiled_callee_with_a_literal(name):
    """numba compiles a callee once per signature, and a literal argument is a signature of its own
    (``Literal[int](0)``, even for a counter that starts at 0 and is int64 after): a second compile of the
    callee and of every callee the argument reaches (the note in ehsa/_kernels_simulation.py)."""
    import importlib

    found = _literal_arguments(importlib.import_module(f"ehsa.{name}"))
    assert not found, f"compiled callees reached with a literal (caller, callee, argument): {found}"
