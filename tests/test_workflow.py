"""The workflow's configuration contract: schema, validation messages, dry runs, lint.

These run Snakemake only in dry-run/lint mode (seconds), or a few single
rules; the end-to-end run on .test/config.yaml is in .ci/run.

A bad configuration is checked where Snakemake checks it: the schema's
messages through ``snakemake.utils.validate`` (the call at the top of
``workflow/rules/common.smk``), the checks of the parse through Snakemake's
API in this process (:func:`parse_error`). Each kind of check also has one
test that runs the command a user types and reads what it prints: starting
Python, Snakemake and the library once per bad key would cost ~4 s each.
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
import traceback
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
CONFIG = ROOT / "config" / "config.yaml"
TEST_CONFIG = ROOT / ".test" / "config.yaml"
SWEEP_CONFIG = ROOT / "config" / "sweep.yaml"
SWEEP_FAMILIES_CONFIG = ROOT / "config" / "sweep_families.yaml"
SLURM_PROFILE = ROOT / "workflow" / "profiles" / "slurm" / "config.yaml"


def snakemake(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """Run Snakemake in this interpreter's environment."""
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "--nolock", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


@functools.lru_cache(maxsize=None)
def planned(*args: str) -> subprocess.CompletedProcess:
    """:func:`snakemake` in ``ROOT``, once per argument list: the dry runs several tests read (they change no file)."""
    assert "--dry-run" in args
    return snakemake(*args)


def parse_error(*configfiles: Path, cwd: Path = ROOT) -> str:
    """What stops Snakemake reading the workflow in ``cwd`` with ``--configfile configfiles``; "" when nothing does.

    The workflow is parsed and its DAG built in this process through Snakemake's API, as ``snakemake --dry-run``
    does before it plans a job (so an error here is one before any job); the text is the whole exception chain.
    """
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, DAGSettings, OutputSettings, ResourceSettings

    here = os.getcwd()
    try:
        with SnakemakeApi(OutputSettings()) as api:
            workflow = api.workflow(resource_settings=ResourceSettings(cores=1),
                                    config_settings=ConfigSettings(configfiles=[Path(p) for p in configfiles]),
                                    snakefile=cwd / "Snakefile", workdir=cwd)
            workflow.dag(DAGSettings())
    except Exception as error:  # whatever Snakemake raises: the message is what the tests read
        return "".join(traceback.format_exception(error))
    finally:
        os.chdir(here)
    return ""


def load(path: Path) -> dict:
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


# -- the schema itself ----------------------------------------------------------------


def _walk(node, where="schema"):
    """Yield (where, subschema) for every schema object reachable from ``node``."""
    if isinstance(node, dict):
        yield where, node
        for key in ("properties", "$defs"):
            for name, sub in node.get(key, {}).items():
                yield from _walk(sub, f"{where}.{name}")
        if isinstance(node.get("items"), dict):
            yield from _walk(node["items"], f"{where}[]")
        for key in ("oneOf", "anyOf", "allOf"):
            for i, sub in enumerate(node.get(key, [])):
                yield from _walk(sub, f"{where}<{key}{i}>")


def test_every_object_in_the_schema_is_closed():
    schema = load(SCHEMA)
    objects = [(w, s) for w, s in _walk(schema) if s.get("type") == "object"]
    assert objects, "the schema defines no object"
    open_ = [w for w, s in objects if s.get("additionalProperties") is not False]
    assert not open_, f"objects without additionalProperties: false: {open_}"


def test_every_property_is_described():
    schema = load(SCHEMA)
    missing = []
    for where, node in _walk(schema):
        for name, sub in node.get("properties", {}).items():
            if not sub.get("description"):
                missing.append(f"{where}.{name}")
    assert not missing, f"properties without a description: {missing}"


def test_optional_scalar_settings_have_defaults():
    """Every optional leaf setting of the config sections has a default in the schema."""
    schema = load(SCHEMA)
    lacking = []
    for section in ("road", "simulation", "loads"):
        node = schema["properties"][section]
        for name, sub in node["properties"].items():
            if name not in node.get("required", []) and "default" not in sub:
                lacking.append(f"{section}.{name}")
    assert not lacking, f"optional settings without a default: {lacking}"


# -- validation messages ----------------------------------------------------------------

BAD_CONFIGS = [
    # (change to the case-study config, text the error must contain)
    ({"road": {"seedz": [0]}}, "seedz"),
    ({"road": {"seeds": [-1]}}, "seeds"),
    ({"road": {"classes": ["Z"]}}, "classes"),
    ({"road": {"wheel_inputs": ["delayed"]}}, "wheel_inputs"),
    ({"designs": {"ball_screw": {"lead": 0.008, "leed": 0.01}}}, "leed"),
    ({"designs": {"rack_pinion": {"pinion_radius": -0.01}}}, "pinion_radius"),
    ({"designs": {"cable_drive": {"pulley_radius": 0.008, "efficiency": 1.2}}}, "efficiency"),
    ({"designs": {"hydraulic": {"motor_displacement": -5.4e-6}}}, "motor_displacement"),
    ({"designs": {"hydraulic": {"motor_displacement": 5.4e-6, "volumetric_efficiency": 1.1}}}, "volumetric_efficiency"),
    ({"designs": {"linear_electromagnetic": {"active_length": 0.32, "mover_side": "left"}}}, "mover_side"),
    ({"vehicle": {"sprung_mass": 650.0, "unsprung_mass": [24.0, 24.0]}}, "unsprung_mass"),
    ({"simulation": {"sample_rate": 0}}, "sample_rate"),
    ({"target_dampng": 1500.0}, "target_dampng"),
    ({"doe": {"factors": {"ball_screw": {"leed": {"low": 0.004, "high": 0.012}}}}}, "leed"),
    ({"doe": {"alpha": 1.5}}, "alpha"),
    ({"sizing": {"technologies": {"rack_pinion": {"simulate": "best"}}}}, "simulate"),
    ({"sweep": {"cycles": "all", "road_classes": ["C"], "seeds": [0], "wheel_inputs": ["paper"],
                "variants": ["cheapest"]}}, "variants"),
    ({"sweep": {"cycles": "all", "road_classes": ["C"], "seeds": [0]}}, "wheel_inputs"),
    ({"sweep": {"cycles": "every", "road_classes": ["C"], "seeds": [0], "wheel_inputs": ["paper"]}}, "every"),
    ({"loads": {"bus_voltages": [-12.0]}}, "bus_voltages"),
    ({"loads": {"control": {"controllers": ["skyhok"]}}}, "skyhok"),
    ({"loads": {"control": {"r_mx": 10.0}}}, "r_mx"),
]


def _merge(base: dict, change: dict) -> dict:
    out = dict(base)
    for key, value in change.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict) and key != "designs":
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


@pytest.mark.parametrize("change, named", BAD_CONFIGS, ids=[n for _, n in BAD_CONFIGS])
def test_bad_config_is_refused_naming_the_key(change, named):
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    with pytest.raises(WorkflowError, match="Error validating config file") as refused:
        validate(_merge(load(CONFIG), change), schema=str(SCHEMA))
    assert named in "".join(traceback.format_exception(refused.value))


def test_the_schema_is_what_the_workflow_validates_its_config_with():
    common = (ROOT / "workflow" / "rules" / "common.smk").read_text(encoding="utf-8")
    first = next(line for line in common.splitlines() if line.startswith("validate("))
    assert first == 'validate(config, schema="../schemas/config.schema.yaml")'
    assert (ROOT / "workflow" / "rules" / "../schemas/config.schema.yaml").resolve() == SCHEMA.resolve()


def test_a_bad_config_stops_the_command_before_any_job_naming_the_key(tmp_path):
    # --configfile extends config/config.yaml, so run a copy of the workflow
    # whose default config is the bad one.
    work = _copy_workflow(tmp_path, _merge(load(CONFIG), {"target_dampng": 1500.0}))
    result = snakemake("--dry-run", "--quiet", cwd=work)
    assert result.returncode != 0
    message = result.stdout + result.stderr
    assert "Error validating config file" in message
    assert "target_dampng" in message
    assert "Job stats" not in message


# -- the configurations run ----------------------------------------------------------------


@pytest.mark.parametrize("extra", [[], ["--configfile", str(TEST_CONFIG)]], ids=["case-study", "test"])
def test_dry_run_plans_the_whole_study(extra):
    # --forceall: every job, whatever results/ this checkout holds (the case study's plan is the one that other
    # tests read, run once)
    result = planned("--dry-run", "--forceall", *extra)
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    assert jobs.get("book") == 1 and jobs.get("all") == 1, result.stdout[-3000:]


def test_lint_is_clean():
    result = snakemake("--lint")
    assert result.returncode == 0, result.stdout + result.stderr


# -- the case-study config is the paper's case study ---------------------------------------


def test_config_designs_are_the_paper_designs():
    """config/config.yaml builds exactly the library's Tables 4–6 designs, and ehsa.DESIGNS's other two."""
    from ehsa.designs import DESIGNS, harvester_from_dict
    from ehsa.generator import DCGenerator
    from ehsa.harvesters import PAPER_DESIGNS

    config = load(CONFIG)
    generator = DCGenerator(**config["generator"])
    assert set(config["designs"]) == set(DESIGNS) and set(PAPER_DESIGNS) < set(DESIGNS)
    for technology, params in config["designs"].items():
        ours = harvester_from_dict({"technology": technology, **params}, generator).to_dict()
        paper = DESIGNS[technology].to_dict()
        for key in ("generator", "technology"):
            assert ours.pop(key, None) == paper.pop(key, None), (technology, key)  # the LE-EHSA has no generator
        words = {k for k, v in paper.items() if isinstance(v, str)}  # the LE-EHSA's mover_side
        assert {k: ours.pop(k) for k in words} == {k: paper.pop(k) for k in words}, technology
        assert ours == pytest.approx(paper, rel=1e-12), technology


def test_config_generator_and_vehicle_are_the_paper_ones():
    from dataclasses import asdict

    from ehsa.generator import MAXON_218010, DCGenerator
    from ehsa.vehicle import TWIZY_45, FullCar

    config = load(CONFIG)
    gen = asdict(DCGenerator(**config["generator"]))
    ref = asdict(MAXON_218010)
    gen.pop("name"), ref.pop("name")
    assert gen == pytest.approx(ref, rel=1e-12)
    car = FullCar(**config["vehicle"]).to_dict()
    ref = TWIZY_45.to_dict()
    car.pop("name"), ref.pop("name")
    assert car == ref


# -- the sweep beyond the case study ------------------------------------------------------


def planned_jobs(output: str) -> dict[str, int]:
    """Rule -> job count of a dry run's job stats table."""
    lines = output[output.index("Job stats"):].splitlines()[3:]
    counts = {}
    for line in lines:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        counts[parts[0]] = int(parts[1])
    return counts


def test_sweep_config_is_the_issue_sweep():
    """Every shipped cycle, classes A-E, >= 5 seeds, both conventions, >= 1000 simulations."""
    from ehsa.cycles import list_cycles

    sweep = load(SWEEP_CONFIG)["sweep"]
    cycles = list_cycles() if sweep["cycles"] == "all" else sweep["cycles"]
    assert set(cycles) == set(list_cycles())
    assert set("ABCDE") <= set(sweep["road_classes"])
    assert len(sweep["seeds"]) >= 5
    assert set(sweep["wheel_inputs"]) == {"physical", "paper"}
    assert not sweep.get("families", False)  # the paper's three; config/sweep_families.yaml adds the others
    designs = 3 * len(sweep.get("variants", ["config"])) + 1  # and the baseline
    assert len(cycles) * len(sweep["road_classes"]) * len(sweep["seeds"]) * len(sweep["wheel_inputs"]) * designs >= 1000


def test_sweep_dry_run_batches_one_job_per_cycle_and_convention():
    from ehsa.cycles import list_cycles

    result = planned("--dry-run", "--forceall", "--configfile", str(SWEEP_CONFIG))
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    sweep = load(SWEEP_CONFIG)["sweep"]
    assert jobs["sweep_batch"] == len(list_cycles()) * len(sweep["wheel_inputs"])  # the classes superposed
    assert jobs["sweep_spectral"] == len(list_cycles())
    assert jobs["sweep_aggregate"] == 1 and jobs["book_toc"] == 1
    assert "generated/sweep" not in (ROOT / "book" / "_toc.yml").read_text(encoding="utf-8")


def test_case_study_plans_no_sweep_and_batches_its_simulations():
    result = planned("--dry-run", "--forceall")
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    assert not {"sweep_batch", "sweep_spectral", "sweep_aggregate", "book_toc"} & set(jobs)
    config = load(CONFIG)
    designs = len(config["designs"]) + 1
    conventions = len(config["road"]["wheel_inputs"])
    # one job per design and convention, whatever the number of seeds
    assert jobs["simulate"] == designs * conventions * len(config["road"]["classes"]) * len(config["cycles"])
    assert jobs["road_summary"] == conventions


def test_sweep_of_an_unknown_cycle_stops_naming_it(tmp_path):
    path = tmp_path / "sweep.yaml"
    sweep = {"cycles": ["us06", "ftp75x"], "road_classes": ["C"], "seeds": [0], "wheel_inputs": ["paper"]}
    path.write_text(yaml.safe_dump({"sweep": sweep}), encoding="utf-8")
    assert "ftp75x" in parse_error(path)


# -- the SLURM profile (run end to end on a one-node cluster by .ci/cluster) ---------------


def test_slurm_profile_names_only_rules_of_the_workflow():
    """A renamed rule would silently lose its resources or its group on the cluster."""
    result = snakemake("--list-rules")
    assert result.returncode == 0, result.stdout + result.stderr
    rules = set(result.stdout.split())
    profile = load(SLURM_PROFILE)
    named = {
        "set-resources": set(profile["set-resources"]),
        "groups": set(profile["groups"]),
    }
    for key, names in named.items():
        assert names, f"{key} names no rule"
        assert names <= rules, f"{key} names rules the workflow lacks: {sorted(names - rules)}"
    assert set(profile["groups"].values()) == set(profile["group-components"]), "every group needs its component count"
    # The sweep's batches are the work to spread over nodes: never grouped.
    assert "sweep_batch" not in profile["groups"]


# -- cross-field checks at parse time (issue 11): the dry run stops before any job, naming the key ---------

CROSS_FIELD = [
    ({"cycles": [{"name": "wltc_class4"}]}, "cycles[0].name: unknown cycle name 'wltc_class4'"),
    ({"cycles": [{"name": "wltc_class3b", "t_end": 2000.0}]}, "cycles[0].t_end: 2000 s is past the end"),
    ({"cycles": [{"name": "wltc_class3b", "t_start": 900.0, "t_end": 600.0}]}, "cycles[0].t_start: 900 s is not before"),
    ({"cycles": [{"name": "wltc_class3b", "t_start": 0.0, "t_end": 10.0}]}, "cycles[0]: the car stands still"),
    ({"road": {"n_min": 5.0}}, "road.n_min: need n_min < n_max"),
    ({"simulation": {"sample_rate": 10}}, "simulation.sample_rate: sample_rate=10 Hz is too low"),
    ({"simulation": {"sample_rate": 1e6}}, "simulation.sample_rate: sample_rate=1e+06 Hz over the 1800 s"),
    ({"technologies": ["ball_screw"], "designs": {"ball_screw": {"lead": 0.008, "gear_ratio": 0.0}}},
     "gear_ratio"),
    ({"loads": {"control": {"r_min": 50.0, "r_max": 10.0}}}, "loads.control.r_min: 50 Ω is above loads.control.r_max"),
    ({"loads": {"technologies": ["ball_screws"]}}, "loads.technologies: ['ball_screws'] are not technologies"),
]


@pytest.mark.parametrize("change, named", CROSS_FIELD, ids=[n.split(":")[0] for _, n in CROSS_FIELD])
def test_cross_field_errors_stop_the_dry_run_naming_the_key(tmp_path, change, named):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(change), encoding="utf-8")
    message = parse_error(path)
    assert named in message, message[-2000:]


def test_a_cross_field_error_stops_the_command_before_any_job_naming_the_key(tmp_path):
    change, named = CROSS_FIELD[4]  # road.n_min
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(change), encoding="utf-8")
    result = snakemake("--dry-run", "--quiet", "--configfile", str(path))
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert named in message, message[-2000:]
    assert "Job stats" not in message


def test_a_technology_not_in_designs_is_named(tmp_path):
    work = _copy_workflow(tmp_path, {**load(CONFIG), "technologies": ["cable_drive"],
                                     "designs": {"ball_screw": load(CONFIG)["designs"]["ball_screw"]}})
    assert "technologies: ['cable_drive'] have no entry in designs" in parse_error(cwd=work)


def test_a_user_config_runs_the_technologies_it_lists(tmp_path):
    # --configfile is merged over config/config.yaml: it cannot remove a design, `technologies` selects them
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump({"technologies": ["cable_drive", "ball_screw"]}), encoding="utf-8")
    result = snakemake("--dry-run", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    assert jobs["doe"] == jobs["sizing"] == jobs["tradeoff_curve"] == jobs["parameters_design"] == 2
    assert "rack_pinion" not in result.stdout


def test_memory_of_the_simulating_jobs_comes_from_the_config(tmp_path):
    path = tmp_path / "fine.yaml"
    path.write_text(yaml.safe_dump({"simulation": {"sample_rate": 2000.0}}), encoding="utf-8")
    mem = {}
    for name, extra in (("default", []), ("fine", ["--configfile", str(path)])):
        result = (planned if name == "default" else snakemake)("--dry-run", "--forceall", *extra)
        assert result.returncode == 0, result.stdout + result.stderr
        blocks = result.stdout.split("rule simulate:")[1:]
        mem[name] = max(int(b.split("mem_mb=")[1].split(",")[0]) for b in blocks)
    assert 600 < mem["default"] < 3000  # ~0.85 GB for a streaming job at 500 Hz over WLTC class 3b
    process = 400  # MB, the process itself (workflow/rules/common.smk's job_memory); the rest grows with the rate
    assert mem["fine"] - process > 3 * (mem["default"] - process)


# -- re-run scope: one job per technology ------------------------------------------------------


def test_trade_off_and_parameter_tables_are_one_job_per_technology():
    result = planned("--dry-run", "--forceall")
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    technologies = load(CONFIG)["designs"]
    assert jobs["tradeoff_curve"] == jobs["parameters_design"] == len(technologies)
    assert jobs["tradeoff"] == jobs["parameters_designs"] == jobs["parameters"] == 1
    for block in result.stdout.split("rule tradeoff_curve:")[1:]:
        block = block.split("\n\n")[0]
        own = block.split("technology=")[1].split()[0]
        assert f"tradeoff/curves/{own}.csv" in block


def test_the_loads_chapter_runs_one_job_per_listed_technology(tmp_path):
    # the case study: the paper's three; loads.technologies: any of the study's, in the study's order
    jobs = planned_jobs(planned("--dry-run", "--forceall").stdout)
    paper = [t for t in load(CONFIG)["designs"] if t in ("ball_screw", "rack_pinion", "cable_drive")]
    assert jobs["loads_survival"] == jobs["loads_variants"] == len(paper) == 3
    path = tmp_path / "loads.yaml"
    path.write_text(yaml.safe_dump({"loads": {"technologies": ["hydraulic", "rack_pinion"]}}), encoding="utf-8")
    result = snakemake("--dry-run", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    assert jobs["loads_survival"] == jobs["loads_variants"] == 2
    assert "results/loads/survival/cable_drive.csv" not in result.stdout
    assert "results/loads/variants/rack_pinion.csv" in result.stdout
    assert "results/loads/survival/hydraulic.csv" in result.stdout


def _copy_workflow(tmp_path, config=None):
    """A copy of the workflow (its default profile included) whose config/config.yaml is ``config``."""
    work = tmp_path / "wf"
    shutil.copytree(ROOT / "workflow", work / "workflow")
    shutil.copytree(ROOT / "profiles", work / "profiles")
    shutil.copy(ROOT / "Snakefile", work / "Snakefile")
    (work / "config").mkdir()
    if config is None:
        shutil.copy(CONFIG, work / "config" / "config.yaml")
    else:
        (work / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False), encoding="utf-8")
    return work


def run(work, *args, timeout=300):
    # --no-hooks: without the kernels' warm-up before the first job (common.smk's onstart), which these checks of
    # the rules do not need; the jobs load the kernels from numba's cache, or compile the few they call
    return subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--no-hooks", *args], cwd=work,
                          capture_output=True, text=True, timeout=timeout)


def test_changing_one_design_reruns_only_its_parameter_table(tmp_path):
    work = _copy_workflow(tmp_path)
    done = run(work, "results/parameters/designs.csv")
    assert done.returncode == 0, done.stderr[-3000:]
    config = load(CONFIG)
    config["designs"]["rack_pinion"]["load_resistance"] = 7.0
    (work / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False), encoding="utf-8")
    plan = run(work, "--dry-run", "results/parameters/designs.csv")
    jobs = planned_jobs(plan.stdout)
    assert jobs == {"parameters_design": 1, "parameters_designs": 1, "total": 2}, plan.stdout[-3000:]
    assert "technology=rack_pinion" in plan.stdout


# -- runs that recover -------------------------------------------------------------------------


def test_every_kept_output_is_a_target_so_a_deleted_one_is_rebuilt():
    """Every output of every job but the temporary example roads is an input of `all` (was: intermediates)."""
    result = planned("--dry-run", "--forceall")
    assert result.returncode == 0, result.stdout + result.stderr
    blocks = result.stdout.split("\nrule ")[1:]
    targets = next(b for b in blocks if b.startswith("all:")).split("input:")[1].split("\n")[0]
    targets = {t.strip() for t in targets.split(",")}
    outputs = set()
    for block in blocks:
        if block.startswith("all:") or "output:" not in block:
            continue
        outputs |= {o.strip() for o in block.split("output:")[1].split("\n")[0].split(",")}
    temporary = {o for o in outputs if o.startswith("results/roads/") and o.endswith(".parquet")}
    assert temporary, "the example roads are temporary outputs"
    missing = sorted(o for o in outputs - temporary - targets if o.startswith("results/"))
    assert not missing, f"outputs that `all` does not ask for (a deleted one would not be rebuilt): {missing}"


def test_a_damaged_result_is_rebuilt_and_a_dry_run_names_it(tmp_path):
    work = _copy_workflow(tmp_path)
    target = "results/cycles/wltc_class3b_summary.csv"
    assert run(work, target).returncode == 0
    original = (work / target).read_bytes()
    with open(work / target, "r+b") as fh:  # truncated after its job, e.g. by a full disk or a bad copy
        fh.truncate(len(original) // 2)
    plan = run(work, "--dry-run", target)
    assert f"warning: {target} was changed after the job that wrote it: a run rebuilds it" in plan.stderr
    rebuilt = run(work, target)
    assert rebuilt.returncode == 0, rebuilt.stderr[-3000:]
    assert f"{target} was changed after the job that wrote it: deleted, to be rebuilt" in rebuilt.stderr
    assert (work / target).read_bytes() == original
    assert "warning" not in run(work, "--dry-run", target).stderr


def test_a_plain_rerun_resumes_an_interrupted_run(tmp_path):
    """Ctrl-C during a job: the next plain command re-runs it (was: IncompleteFilesException)."""
    import signal
    import time

    work = _copy_workflow(tmp_path, _merged_test_config())
    target = "results/doe/ball_screw/pareto.csv"
    # Ctrl-C's handler set first: a process started in the background of a non-interactive shell inherits SIGINT
    # ignored, and Python then installs none (the signal would be lost, the job would run to its end)
    snakemake_ctrl_c = ("import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
                        "sys.argv[0] = 'snakemake'; runpy.run_module('snakemake', run_name='__main__')")
    proc = subprocess.Popen([sys.executable, "-c", snakemake_ctrl_c, "--cores", "1", "--no-hooks", target], cwd=work,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Snakemake marks a running job's output in .snakemake/incomplete/<urlsafe base64 of its path>: wait for the
    # DOE job's own marker (the jobs before it are short, and one that ends between any marker's appearance and
    # the signal takes its marker with it)
    from base64 import urlsafe_b64encode

    marker = work / ".snakemake" / "incomplete" / urlsafe_b64encode(target.encode()).decode()
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not marker.exists() and proc.poll() is None:
        time.sleep(0.05)
    assert marker.exists(), "the DOE job never started (or Snakemake's marker format changed)"
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=120)
    assert marker.exists(), "the interrupted job left no incomplete marker"
    plan = run(work, "--dry-run", target)
    assert plan.returncode == 0, plan.stdout[-3000:] + plan.stderr[-3000:]
    assert "IncompleteFilesException" not in plan.stdout + plan.stderr
    assert planned_jobs(plan.stdout).get("doe") == 1


def _merged_test_config():
    """config/config.yaml with .test/config.yaml merged over it (as --configfile does)."""
    return _merge(load(CONFIG), load(TEST_CONFIG))


def test_the_rule_graph_needs_no_graphviz_and_is_reproducible(tmp_path):
    work = _copy_workflow(tmp_path)
    for name in ("notebooks", "book"):  # the rule graph is that of the whole study, its book included
        shutil.copytree(ROOT / name, work / name, ignore=shutil.ignore_patterns("_build", "generated"))
    shim = tmp_path / "bin"
    shim.mkdir()
    (shim / "dot").write_text('#!/bin/sh\necho "dot: not found" >&2\nexit 127\n')
    (shim / "dot").chmod(0o755)
    import os

    env = {**os.environ, "PATH": f"{shim}{os.pathsep}{os.environ['PATH']}"}
    result = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--no-hooks",
                             "results/workflow/rulegraph.svg"],
                            cwd=work, capture_output=True, text=True, timeout=300, env=env)
    assert result.returncode == 0, result.stderr[-3000:]
    dot = (work / "results/workflow/rulegraph.dot").read_text()
    edges = [line.strip() for line in dot.splitlines() if "->" in line]
    assert edges == sorted(edges) and '"simulate" -> "aggregate";' in edges
    svg = (work / "results/workflow/rulegraph.svg").read_text()
    assert "<dc:date>" not in svg and "simulate" in svg
    for path in (ROOT / "workflow").rglob("*"):
        if path.is_file() and path.suffix in (".smk", ".py", ".yaml", ".sh"):
            assert "dot -T" not in path.read_text(encoding="utf-8"), path


# -- beyond the paper's three ------------------------------------------------------------------------


def _sweep_batch_inputs(stdout: str) -> str:
    return stdout.split("rule sweep_batch:")[1].split("input:")[1].split("\n")[0]


def test_the_default_sweep_is_the_paper_three_and_the_families_one_is_opt_in():
    default = planned("--dry-run", "--forceall", "--configfile", str(SWEEP_CONFIG))
    assert default.returncode == 0, default.stdout + default.stderr
    assert "linear_electromagnetic" not in _sweep_batch_inputs(default.stdout)
    both = snakemake("--dry-run", "--forceall", "--configfile", str(SWEEP_CONFIG), str(SWEEP_FAMILIES_CONFIG))
    assert both.returncode == 0, both.stdout + both.stderr
    inputs = _sweep_batch_inputs(both.stdout)
    assert "sizing/linear_electromagnetic/variants.json" in inputs and "sizing/hydraulic/variants.json" in inputs
    assert planned_jobs(both.stdout)["sweep_batch"] == planned_jobs(default.stdout)["sweep_batch"]
    assert load(SWEEP_FAMILIES_CONFIG) == {"sweep": {"families": True}}


def test_the_case_study_tables_compare_the_paper_three_and_the_families_rules_all_five():
    result = planned("--dry-run", "--forceall")
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    conventions = len(load(CONFIG)["road"]["wheel_inputs"])
    assert jobs["aggregate"] == jobs["families_aggregate"] == conventions
    assert jobs["families_tradeoff"] == jobs["families_properties"] == 1
    # the chapters "Beyond the paper's three" and "Real loads and control" included
    assert jobs["notebook"] == 13 and "book_toc" not in jobs
    for block in result.stdout.split("\nrule ")[1:]:
        name, inputs = block.split(":")[0], block.split("input:")[1].split("\n")[0] if "input:" in block else ""
        if name in ("aggregate", "tradeoff", "parameters_designs", "model_check", "readings"):
            assert "linear_electromagnetic" not in inputs and "hydraulic" not in inputs, name
        if name in ("families_aggregate", "families_tradeoff", "families_properties"):
            assert "linear_electromagnetic" in inputs and "hydraulic" in inputs and "cable_drive" in inputs, name


def test_a_study_of_the_paper_three_leaves_the_families_chapter_out(tmp_path):
    path = tmp_path / "three.yaml"
    path.write_text(yaml.safe_dump({"technologies": ["ball_screw", "rack_pinion", "cable_drive"]}), encoding="utf-8")
    result = snakemake("--dry-run", "--forceall", "--configfile", str(path))
    assert result.returncode == 0, result.stdout + result.stderr
    jobs = planned_jobs(result.stdout)
    assert not {"families_aggregate", "families_tradeoff", "families_properties"} & set(jobs)
    assert jobs["book_toc"] == 1 and jobs["notebook"] == 12  # "Real loads and control" stays
    assert "/hydraulic/" not in result.stdout and "/linear_electromagnetic/" not in result.stdout  # no job of theirs


def test_a_study_without_the_paper_three_is_refused(tmp_path):
    path = tmp_path / "others.yaml"
    path.write_text(yaml.safe_dump({"technologies": ["hydraulic"]}), encoding="utf-8")
    assert "has none of the paper's three" in parse_error(path)
