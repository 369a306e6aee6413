# Shared set-up of the workflow: config validation and the helpers that map
# the config onto file names. Functions only (rules live in the other .smk).

import glob
import math
import os
import re
import sys
from pathlib import Path
from types import SimpleNamespace

import yaml

from snakemake.utils import min_version, validate

min_version("9.0")


validate(config, schema="../schemas/config.schema.yaml")


# Wildcards only ever take the values the config allows.
wildcard_constraints:
    cycle=r"[A-Za-z0-9_]+",
    technology="|".join(list(config["designs"]) + ["baseline"]),
    road_class="[A-H]",
    seed=r"\d+",
    wheel_input="physical|paper",
    notebook=r"[a-z0-9_]+",
    variant="config|published_wheelbase",


CYCLES = [c["name"] for c in config["cycles"]]
# The technologies the study runs: config['technologies'], else every one of `designs`;
# in the schema's order whatever the order of the config's keys (a --configfile
# merged over config/config.yaml reorders them), so that no rule's params move.
# (libyaml's parser where PyYAML has it, about 9 times faster over the 50 kB schema than the pure-Python
# one: every Snakemake start reads it, the jobs' own included)
_SCHEMA_TECHNOLOGIES = list(
    yaml.load(Path(workflow.source_path("../schemas/config.schema.yaml")).read_text(encoding="utf-8"),
              Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))["properties"]["designs"]["properties"]
)
_SELECTED = [t for t in _SCHEMA_TECHNOLOGIES if t in (config.get("technologies") or config["designs"])]
# The case study is the paper's three: its comparison tables, its chapters and the paper's numbers.
PAPER_TECHNOLOGIES = ["ball_screw", "rack_pinion", "cable_drive"]
TECHNOLOGIES = [t for t in _SELECTED if t in PAPER_TECHNOLOGIES]
# The families beyond them (linear electromagnetic, hydraulic) run through the same per-technology
# rules (parameters, DOE, sizing, simulations, trade-off curve); the families rules gather them with
# the paper's three for the chapter "Beyond the paper's three" (workflow/rules/families.smk).
FAMILY_TECHNOLOGIES = [t for t in _SELECTED if t not in PAPER_TECHNOLOGIES]
ALL_TECHNOLOGIES = TECHNOLOGIES + FAMILY_TECHNOLOGIES
ROAD_CLASSES = config["road"]["classes"]
SEEDS = config["road"]["seeds"]
WHEEL_INPUTS = config["road"]["wheel_inputs"]
# The simulations add a viscous damper of the target damping ("baseline"),
# run on the same roads, as the reference for comfort and road holding.
SIM_TECHNOLOGIES = TECHNOLOGIES + ["baseline"]
ALL_SIM_TECHNOLOGIES = ALL_TECHNOLOGIES + ["baseline"]
# Tables of ehsa.compare.Comparison.to_tables written by the aggregate rule.
COMPARISON_TABLES = ["per_corner", "ride", "totals", "summary", "per_wheel_summary", "ride_ratios", "paper_table"]
# Tables of the same comparison with every family (the families_aggregate rule).
FAMILY_TABLES = ["summary", "ride_ratios", "overview"]
# Damping targets, N·s/m, at which the families_properties rule sizes every family through its scalable
# parameter (the mass and size each needs), the case study's target among them.
FAMILY_SIZE_TARGETS = sorted({500.0, 750.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0, float(config["target_damping"])})


def build_design(technology, params, generator):
    """The device of a config design: its class's parameters, with the shared generator where it has one."""
    from ehsa.designs import harvester_from_dict

    return harvester_from_dict({"technology": technology, **params}, generator)



# -- DOE and sizing: parse-time checks (issue 10) ---------------------------------------------
# Kept in this one function, apart from the general cross-field checks, so that either can
# change without the other. Each error names the config key; a design space that cannot reach
# the target gives the damping range it can reach.
def check_doe_and_sizing(config):
    """Stop before any job when the DOE or the sizing of some technology cannot run."""
    import math
    import warnings

    from ehsa.doe import Factor, analyze, damping_response, run_doe, select_factors
    from ehsa.generator import DCGenerator
    from ehsa.sizing import damping_range

    doe, sizing, target = config["doe"], config["sizing"], config["target_damping"]
    omega = 2.0 * math.pi * sizing["frequency_hz"]
    if doe["power_method"] == "spectral" and doe["replicates"] != 1:
        raise ValueError(
            f"config: doe.replicates = {doe['replicates']} needs doe.power_method: time (the spectral power "
            "has no road seed to replicate); set doe.replicates: 1 or doe.power_method: time"
        )
    generator = DCGenerator(**config["generator"])
    k, by, pinned = doe["select"]["k"], doe["select"]["by"], doe["select"]["pinned"]

    def fmt_range(lo, hi):
        return f"{lo:.6g} to {hi:.6g} N·s/m"

    for tech in ALL_TECHNOLOGIES:
        key = f"doe.factors.{tech}"
        if tech not in doe["factors"]:
            raise ValueError(f"config: design {tech!r} has no entry in doe.factors (its DOE factors and levels)")
        base = build_design(tech, config["designs"][tech], generator)
        levels = doe["factors"][tech]
        for name, level in levels.items():
            if not level["low"] < level["high"]:
                raise ValueError(
                    f"config: {key}.{name} must have low < high, got low={level['low']!r}, high={level['high']!r}"
                )
            for end in ("low", "high"):
                try:
                    build_design(tech, {**config["designs"][tech], name: level[end]}, generator)
                except ValueError as error:
                    raise ValueError(f"config: {key}.{name}.{end} = {level[end]!r} is not a valid design: {error}") from None
        box = {name: (level["low"], level["high"]) for name, level in levels.items()}
        c_min, c_max = damping_range(base, box, omega)
        if not c_min <= target <= c_max:
            raise ValueError(
                f"config: the design space of {key} cannot reach target_damping = {target:g} N·s/m "
                f"(at sizing.frequency_hz = {sizing['frequency_hz']:g}): reachable range {fmt_range(c_min, c_max)}"
            )
        if tech in pinned:
            chosen = pinned[tech]
            outside = [p for p in chosen if p not in levels]
            if outside:
                raise ValueError(
                    f"config: doe.select.pinned.{tech} names {outside}, not factors of {key} "
                    f"({', '.join(levels)}); add their levels there"
                )
            where = f"doe.select.pinned.{tech}"
        else:
            if k > len(levels):
                raise ValueError(
                    f"config: doe.select.k = {k} is larger than the number of factors of {key} "
                    f"({len(levels)}: {', '.join(levels)})"
                )
            if by != "damping":
                continue  # the power's ranking is known only once the DOE has run
            # the damping's ranking is the model's, known now: its DOE is cheap and deterministic
            factors = [Factor(name, lo, hi) for name, (lo, hi) in box.items()]
            runs = run_doe(base, factors, damping_response(omega), center_points=doe["center_points"])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                chosen = select_factors(analyze(runs, runs["damping_Nspm"], doe["alpha"]), k).attrs["selected"]
            where = f"doe.select.k = {k} (the DOE selects {', '.join(chosen)})"
        c_min, c_max = damping_range(base, {p: box[p] for p in chosen}, omega)
        if not c_min <= target <= c_max:
            raise ValueError(
                f"config: {where}: over {', '.join(chosen)} within their levels, the other parameters of {tech} "
                f"as configured, target_damping = {target:g} N·s/m is out of reach: reachable range "
                f"{fmt_range(c_min, c_max)}"
            )
        for name, axis in sizing["technologies"].get(tech, {}).get("surface", {}).items():
            if not axis["low"] < axis["high"]:
                raise ValueError(
                    f"config: sizing.technologies.{tech}.surface.{name} must have low < high, "
                    f"got low={axis['low']!r}, high={axis['high']!r}"
                )


# -- end of the DOE and sizing checks (called after the general checks below) -------------------

# The convention of the example time series in the book: the paper's when it is run.
EXAMPLE_WHEEL_INPUT = "paper" if "paper" in WHEEL_INPUTS else WHEEL_INPUTS[0]

# Chapters of the book that are notebooks (notebooks/<name>.md), in book order.
NOTEBOOKS = ["findings", "methodology", "models", "parameters", "cycle", "road", "doe", "sizing", "results",
             "paper_numbers", "comfort"] + (["families"] if FAMILY_TECHNOLOGIES else []) + ["loads"]


if len(set(CYCLES)) != len(CYCLES):
    raise ValueError(f"config['cycles'] names a cycle twice: {CYCLES}")


# -- parse-time checks across fields (cycles, road, models, sampling, memory) ------------------
# The schema checks each value on its own; these check values against each other
# and against the library, so that `snakemake -n` stops before any job, naming
# the key. (The DOE and sizing ranges have their own block.)


class ConfigError(ValueError):
    """A config value the run cannot use; the message starts with its key."""


def _library_check(key, build):
    """``build()``, with a library ValueError re-raised as a ConfigError naming ``key``."""
    try:
        return build()
    except (TypeError, ValueError) as error:
        raise ConfigError(f"{key}: {error}") from None


def check_cycles(config):
    """Name -> the driving cycle of each config['cycles'] entry, cut to its window; errors name the entry."""
    from ehsa.cycles import MOVING_SPEED, load_cycle

    cycles = {}
    for i, entry in enumerate(config["cycles"]):
        key = f"cycles[{i}]"
        whole = _library_check(f"{key}.name", lambda: load_cycle(entry["name"]))
        t_start, t_end = entry.get("t_start"), entry.get("t_end")
        start = 0.0 if t_start is None else float(t_start)
        end = whole.duration if t_end is None else float(t_end)
        if start >= whole.duration:
            raise ConfigError(f"{key}.t_start: {start:g} s is not before the end of {entry['name']} ({whole.duration:g} s)")
        if end > whole.duration:
            raise ConfigError(f"{key}.t_end: {end:g} s is past the end of {entry['name']} ({whole.duration:g} s)")
        if start >= end:
            raise ConfigError(f"{key}.t_start: {start:g} s is not before t_end ({end:g} s)")
        cycle = whole if (start, end) == (0.0, whole.duration) else whole.slice(start, end)
        if cycle.max_speed <= MOVING_SPEED:
            raise ConfigError(
                f"{key}: the car stands still from {start:g} to {end:g} s of {entry['name']}: there is no road "
                f"under the wheels and nothing to harvest; choose a window where it drives (t_start/t_end)"
            )
        cycles[entry["name"]] = cycle
    return cycles


def check_models(config):
    """The vehicle and the devices of the study (every technology and the baseline), built by the library."""
    from ehsa.generator import DCGenerator
    from ehsa.harvesters import ViscousDamper
    from ehsa.vehicle import FullCar

    unknown = [t for t in ALL_TECHNOLOGIES if t not in config["designs"]]
    if unknown:
        raise ConfigError(f"technologies: {unknown} have no entry in designs ({list(config['designs'])})")
    if not TECHNOLOGIES:
        raise ConfigError(
            f"technologies: {ALL_TECHNOLOGIES} has none of the paper's three ({', '.join(PAPER_TECHNOLOGIES)}): the "
            "case study compares them, and the other families beside them; add at least one"
        )
    vehicle = _library_check("vehicle", lambda: FullCar(**config["vehicle"]))
    generator = _library_check("generator", lambda: DCGenerator(**config["generator"]))
    devices = {
        tech: _library_check(f"designs.{tech}", lambda: build_design(tech, config["designs"][tech], generator))
        for tech in ALL_TECHNOLOGIES
    }
    devices["baseline"] = ViscousDamper(config["target_damping"])
    return vehicle, devices


def check_sampling_config(config, cycles, vehicle, devices, wheel_inputs):
    """simulation.sample_rate resolves every run and every job fits in memory (ehsa.sampling)."""
    from ehsa.sampling import available_memory, check_sampling

    rate = SAMPLE_RATE
    band = STUDY_BAND
    have = available_memory()
    for name, cycle in cycles.items():
        for tech, device in devices.items():
            model = study_model(tech)
            for wheel_input in wheel_inputs:
                _library_check("simulation.sample_rate",
                               lambda: check_sampling(model, cycle, rate, wheel_input, band=band, where="sample_rate"))
                need = job_memory(model, cycle, rate, wheel_input, band)
                if have is not None and need > have:
                    raise ConfigError(
                        f"simulation.sample_rate: {rate:g} Hz over the {cycle.duration:g} s of {name} takes about "
                        f"{need / 1e9:.3g} GB per simulation job ({tech}, {wheel_input}) and {have / 1e9:.3g} GB "
                        f"is available; lower the rate or simulate a window of the cycle (cycles[].t_start/t_end)"
                    )


def job_memory(model, cycle, rate, wheel_input, band, keep_states=True, superposed=False):
    """Bytes a job that simulates one design at a time (the metrics included) needs, from ehsa.sampling's estimate.

    With ``keep_states`` one result is kept while the next is computed; a
    streaming job (``keep_states=False``: ehsa.sweep.run_batch) keeps only
    summaries; a sweep job's classes are superposed (``superposed``). The
    process itself (Python, numba, pandas) takes about 400 MB; a quarter on
    top for safety.
    """
    from ehsa.sampling import memory_estimate

    one = memory_estimate(model, cycle, rate, wheel_input, band=band, metrics=True, keep_states=keep_states,
                          superposed=superposed)
    kept = memory_estimate(model, cycle, rate, wheel_input, band=band, road_given=True) if keep_states else 0
    return int(400e6 + 1.25 * (one + kept))


def study_model(technology):
    """The assembled model of one technology's config design (or the baseline) on the study's vehicle."""
    from ehsa.model import assemble

    if technology not in _MODELS:
        _MODELS[technology] = assemble(STUDY_VEHICLE, STUDY_DEVICES[technology],
                                       pitch_from_acceleration=config["simulation"]["pitch_from_acceleration"])
    return _MODELS[technology]


def get_mem_mb(wildcards):
    """Memory of a job that simulates (resources: mem_mb), MB, from the config: ehsa.sampling's estimate.

    For the job's cycle, technology and wheel-input convention where the rule
    has those wildcards, else the largest over the study's; for a job whose
    runs keep their states.
    """
    return _mem_mb(wildcards, keep_states=True)


def get_streaming_mem_mb(wildcards):
    """:func:`get_mem_mb` of a job whose simulations stream (no state history kept: ehsa.sweep.run_batch, the DOE)."""
    return _mem_mb(wildcards, keep_states=False)


def get_sweep_mem_mb(wildcards):
    """:func:`get_mem_mb` of a sweep batch: streaming, the road classes of each seed superposed."""
    return _mem_mb(wildcards, keep_states=False, superposed=True)


def _mem_mb(wildcards, keep_states, superposed=False):
    from ehsa.cycles import load_cycle

    names = wildcards.keys()
    cycle_name = wildcards.cycle if "cycle" in names else CYCLES[0]
    cycle = STUDY_CYCLES.get(cycle_name) or load_cycle(cycle_name)
    techs = [wildcards.technology] if "technology" in names else list(STUDY_DEVICES)
    conventions = [wildcards.wheel_input] if "wheel_input" in names else ["physical", "paper"]
    need = max(job_memory(study_model(t), cycle, SAMPLE_RATE, w, STUDY_BAND, keep_states, superposed)
               for t in techs for w in conventions)
    return int(math.ceil(need / 1e6))


from ehsa.road import RoadBand
from ehsa.simulation import DEFAULT_SAMPLE_RATE

_MODELS = {}
SAMPLE_RATE = float(DEFAULT_SAMPLE_RATE if config["simulation"]["sample_rate"] is None else config["simulation"]["sample_rate"])
STUDY_BAND = _library_check("road.n_min", lambda: RoadBand(config["road"]["n_min"], config["road"]["n_max"]))
STUDY_CYCLES = check_cycles(config)
STUDY_VEHICLE, STUDY_DEVICES = check_models(config)
check_sampling_config(config, STUDY_CYCLES, STUDY_VEHICLE, STUDY_DEVICES, WHEEL_INPUTS)
# The DOE and sizing checks, once, where the user runs Snakemake (the jobs' own processes re-read
# this file), after the general ones (a technology without a design is named as such first).
if workflow.is_main_process:
    check_doe_and_sizing(config)


# -- real loads and control (issue 15; the chapter "Real loads and control") -------------------
# The loads section of the config, checked against the library at parse time (each error names
# its key), and what the chapter reads: [technology] of each table, the designs, the passive curves.
def check_loads(config):
    """Stop before any job when a load, clutch or controller of config['loads'] cannot be built."""
    from ehsa.clutch import MotionRectifier
    from ehsa.loads import ControlledLoad, RectifierBattery

    loads = config["loads"]
    unknown = [t for t in loads["technologies"] or [] if t not in ALL_TECHNOLOGIES]
    if unknown:
        raise ConfigError(f"loads.technologies: {unknown} are not technologies of the study ({ALL_TECHNOLOGIES})")
    rs = loads["series_resistance"]
    for i, v in enumerate(loads["bus_voltages"]):
        _library_check(f"loads.bus_voltages[{i}]", lambda: RectifierBattery(v, loads["diode_drop"], rs or 0.0))
    _library_check("loads.motion_rectifier.drag", lambda: MotionRectifier(loads["motion_rectifier"]["drag"]))
    control = loads["control"]
    if control["r_min"] > control["r_max"]:
        raise ConfigError(f"loads.control.r_min: {control['r_min']:g} Ω is above loads.control.r_max "
                          f"({control['r_max']:g} Ω): the range of realisable resistances is empty")
    for i, gain in enumerate(control["gains"]):
        for c in control["controllers"]:
            _library_check(f"loads.control.gains[{i}]", lambda: ControlledLoad(
                c, r_min=control["r_min"], r_max=control["r_max"], gain=gain, weight=control["weight"]))
    without = [t for t in LOADS_TECHNOLOGIES if "load" not in getattr(STUDY_DEVICES[t], "__dataclass_fields__", {})]
    if without:
        raise ConfigError(f"loads.technologies: {without} have no generator load to replace")


def get_loads_notebook_inputs():
    """INPUT of the chapter "Real loads and control" (notebooks/loads.md)."""
    return {
        "survival": _by("results/loads/survival/{technology}.csv", technology=LOADS_TECHNOLOGIES),  # [technology]
        "variants": _by("results/loads/variants/{technology}.csv", technology=LOADS_TECHNOLOGIES),  # [technology]
        "designs": _by("results/sizing/{technology}/design.json", technology=LOADS_TECHNOLOGIES),  # [technology]
        "tradeoff": "results/tradeoff/tradeoff.csv",
    }


# in the study's order; by default the paper's three (the other families on request: each adds two jobs)
LOADS_TECHNOLOGIES = [t for t in ALL_TECHNOLOGIES if t in (config["loads"]["technologies"] or TECHNOLOGIES)]
check_loads(config)
# -- end of the real loads block ------------------------------------------------------------------


# -- the sweep beyond the case study (config/sweep.yaml; absent from the case study) ---------
SWEEP = config.get("sweep")
SWEEP_TABLES = ["runs", "summary", "rankings", "agreement", "designs"]
# Its chapter, inserted into the book's table of contents by the book_toc rule.
SWEEP_TOC_PART = {"caption": "Beyond the case study", "chapters": [{"file": "generated/sweep"}]}
if SWEEP:
    from ehsa.cycles import list_cycles, load_cycle

    SWEEP.setdefault("variants", ["config"])
    SWEEP.setdefault("spectral_speeds", 24)
    SWEEP.setdefault("families", False)
    # the paper's three; with sweep.families (config/sweep_families.yaml) the other families too
    SWEEP_TECHNOLOGIES = TECHNOLOGIES + (FAMILY_TECHNOLOGIES if SWEEP["families"] else [])
    SWEEP_CYCLES = list_cycles() if SWEEP["cycles"] == "all" else list(SWEEP["cycles"])
    _unknown = sorted(set(SWEEP_CYCLES) - set(list_cycles()))
    if _unknown:
        raise ValueError(f"config: sweep.cycles names {_unknown}, not cycles of ehsa.cycles.list_cycles() {list_cycles()}")
    check_sampling_config(
        config, {name: load_cycle(name) for name in SWEEP_CYCLES}, STUDY_VEHICLE, STUDY_DEVICES,
        SWEEP["wheel_inputs"],
    )
    NOTEBOOKS.append("sweep")
else:
    SWEEP_CYCLES = []
    SWEEP_TECHNOLOGIES = []

# The book's table of contents: book/_toc.yml, which has the chapter "Beyond the paper's three"; the
# book_toc rule writes the one of a study with a sweep (its part added) or without the other families
# (that chapter left out).
BOOK_TOC_CHANGES = {
    "part": SWEEP_TOC_PART if SWEEP else None,
    "drop": [] if FAMILY_TECHNOLOGIES else ["generated/families"],
}
BOOK_TOC = "results/book/_toc.yml" if BOOK_TOC_CHANGES["part"] or BOOK_TOC_CHANGES["drop"] else "book/_toc.yml"


# Every simulation allocates and frees arrays of a few hundred MB; glibc's
# default returns each to the system and faults its pages in again on the next
# (a sixth of a sweep job's time, measured). Jobs keep freed memory instead
# (they inherit the environment; a user's own setting wins).
for _name, _value in {
    "MALLOC_MMAP_THRESHOLD_": "2147483647",
    "MALLOC_TRIM_THRESHOLD_": "17179869184",
    "MALLOC_TOP_PAD_": "536870912",
}.items():
    os.environ.setdefault(_name, _value)


# The tools of the environment Snakemake runs from (snakemake, jupyter-book),
# for shell rules run by `.venv/bin/snakemake` without an activated venv.
ENV_BIN = str(Path(sys.executable).parent)


def get_config_sections(*sections):
    """The config sections a rule's script reads, as a param, so that a change re-runs the rule."""
    return {section: config[section] for section in sections}


def get_cycle(wildcards):
    """The config entry of the cycle named by the wildcard."""
    for c in config["cycles"]:
        if c["name"] == wildcards.cycle:
            return c
    raise ValueError(f"cycle {wildcards.cycle!r} is not in config['cycles']")


def get_design(wildcards):
    """The design parameters (SI) of the technology named by the wildcard."""
    return config["designs"][wildcards.technology]


def get_doe(wildcards):
    """DOE settings of one technology: its factors and pinned selection, and the sizing frequency."""
    tech = wildcards.technology
    settings = {k: v for k, v in config["doe"].items() if k not in ("factors", "select")}
    select = config["doe"]["select"]
    return {
        **settings,
        "factors": config["doe"]["factors"][tech],
        "select": {"by": select["by"], "k": select["k"], "pinned": select["pinned"].get(tech)},
        "frequency_hz": config["sizing"]["frequency_hz"],
    }


def get_doe_cycle(wildcards):
    """The DOE runs on the first configured cycle."""
    return config["cycles"][0]


def get_sizing(wildcards):
    """Sizing settings of one technology, with the target, the grid size and the DOE's levels."""
    tech = wildcards.technology
    return {
        "simulate": "chosen",
        "surface": {},
        **config["sizing"]["technologies"].get(tech, {}),
        "points": config["sizing"]["points"],
        "frequency_hz": config["sizing"]["frequency_hz"],
        "tolerance": config["sizing"]["tolerance"],
        "target": config["target_damping"],
        "levels": config["doe"]["factors"][tech],
    }


def road_file(cycle, road_class, wheel_input, seed):
    return f"results/roads/{cycle}/{road_class}/{wheel_input}/seed{seed}.parquet"


def get_simulate_inputs(wildcards):
    """For a harvester, the design to simulate (the job generates its roads from their seeds)."""
    if wildcards.technology == "baseline":
        return {}
    return {"design": f"results/sizing/{wildcards.technology}/design.json"}


def get_road_band():
    """The road's band (road.n_min, road.n_max), as a param of the rules that generate roads."""
    return {key: config["road"][key] for key in ("n_min", "n_max")}


def get_timeseries_inputs(wildcards):
    """The design of the example's body-motion run (none for the viscous baseline)."""
    if wildcards.technology == "baseline":
        return {}
    return {"design": f"results/sizing/{wildcards.technology}/design.json"}


def get_aggregate_inputs(wildcards):
    """Every simulation of one cycle, road class and convention, and the designs simulated."""
    where = dict(cycle=wildcards.cycle, road_class=wildcards.road_class, wheel_input=wildcards.wheel_input)
    return {
        "powers": expand(
            "results/simulate/{cycle}/{road_class}/{wheel_input}/{technology}/powers.csv",
            technology=SIM_TECHNOLOGIES,
            **where,
        ),
        "ride": expand(
            "results/simulate/{cycle}/{road_class}/{wheel_input}/{technology}/ride.csv",
            technology=SIM_TECHNOLOGIES,
            **where,
        ),
        "designs": expand("results/sizing/{technology}/design.json", technology=TECHNOLOGIES),
    }


def get_sweep_aggregate_inputs(wildcards):
    """Every batch and spectral table of the sweep."""
    batches = "results/sweep/batches/{cycle}/{wheel_input}/{table}.parquet"
    return {
        table: expand(batches, cycle=SWEEP_CYCLES, wheel_input=SWEEP["wheel_inputs"], table=table)
        for table in ("per_corner", "ride")
    } | {
        "spectral": expand("results/sweep/spectral/{cycle}.parquet", cycle=SWEEP_CYCLES),
        "variants": expand("results/sizing/{technology}/variants.json", technology=SWEEP_TECHNOLOGIES),
    }


def get_families_aggregate_inputs(wildcards):
    """Every simulation of one cycle, road class and convention, the other families' included, and their designs."""
    where = dict(cycle=wildcards.cycle, road_class=wildcards.road_class, wheel_input=wildcards.wheel_input)
    simulated = "results/simulate/{cycle}/{road_class}/{wheel_input}/{technology}/{table}.csv"
    return {
        table: expand(simulated, technology=ALL_SIM_TECHNOLOGIES, table=table, **where) for table in ("powers", "ride")
    } | {"designs": expand("results/sizing/{technology}/design.json", technology=ALL_TECHNOLOGIES)}


def get_sweep_reference(wildcards):
    """The condition whose ranking the sweep's others are compared with: the case study's, where swept."""
    reference = {
        "cycle": CYCLES[0],
        "road_class": ROAD_CLASSES[0],
        "wheel_input": EXAMPLE_WHEEL_INPUT,
    }
    swept = {"cycle": SWEEP_CYCLES, "road_class": SWEEP["road_classes"], "wheel_input": SWEEP["wheel_inputs"]}
    return {k: v if v in swept[k] else swept[k][0] for k, v in reference.items()}


def _by(pattern, **axes):
    """Nested mapping of ``pattern`` formatted over the axes, one level per axis in order (the notebooks' INPUT)."""
    (name, values), *rest = axes.items()

    def fill(value):
        path = pattern.replace(f"{{{name}}}", str(value))
        return _by(path, **dict(rest)) if rest else path

    return {value: fill(value) for value in values}


def get_notebook_inputs(wildcards):
    """The results/ files each notebook reads, as a nested mapping by key (the notebook sees it as INPUT).

    Leaves are paths relative to the repository root; a level per axis named
    in the key's comment (e.g. INPUT["per_corner"][wheel_input]), so that no
    notebook parses a path. get_notebook_files flattens it into the rule's inputs.
    """
    cycle, road_class, seed = CYCLES[0], ROAD_CLASSES[0], SEEDS[0]
    aggregate = {  # [table][wheel_input]
        table: _by(f"results/aggregate/{cycle}/{road_class}/{{wheel_input}}/{table}.parquet", wheel_input=WHEEL_INPUTS)
        for table in COMPARISON_TABLES
    }
    per_technology = lambda kind: _by(f"results/{kind}", technology=TECHNOLOGIES)
    inputs = {
        "methodology": {
            "rulegraph": "results/workflow/rulegraph.svg",
            "selected": per_technology("doe/{technology}/selected_factors.csv"),  # [technology]
        },
        "parameters": {
            "vehicle": "results/parameters/vehicle.csv",
            "generator": "results/parameters/generator.csv",
            "designs": "results/parameters/designs.csv",
        },
        "cycle": {  # [cycle]
            "tables": _by("results/cycles/{cycle}.parquet", cycle=CYCLES),
            "summaries": _by("results/cycles/{cycle}_summary.csv", cycle=CYCLES),
        },
        "road": {
            # [cycle][road_class][seed]
            "psd": _by("results/roads/{cycle}/{road_class}/psd_seed{seed}.csv", cycle=CYCLES,
                       road_class=ROAD_CLASSES, seed=SEEDS),
            "psd_fit": _by("results/roads/{cycle}/{road_class}/psd_seed{seed}_fit.csv", cycle=CYCLES,
                           road_class=ROAD_CLASSES, seed=SEEDS),
            # [cycle][road_class][wheel_input][seed]
            "summaries": _by("results/roads/{cycle}/{road_class}/{wheel_input}/seed{seed}_summary.csv",
                             cycle=CYCLES, road_class=ROAD_CLASSES, wheel_input=WHEEL_INPUTS, seed=SEEDS),
            # [wheel_input]: the example cycle, class and seed
            "example": _by(f"results/roads/{cycle}/{road_class}/{{wheel_input}}/seed{seed}.parquet",
                           wheel_input=WHEEL_INPUTS),
        },
        # [technology]
        "doe": {
            kind: per_technology(f"doe/{{technology}}/{kind}.csv")
            for kind in ("runs", "pareto", "summary", "selected_factors", "check")
        },
        "sizing": {
            **{kind: per_technology(f"sizing/{{technology}}/{kind}.csv")
               for kind in ("surface", "target_curve", "summary", "parameters", "snapped")},
            "selected": per_technology("doe/{technology}/selected_factors.csv"),
        },
        "results": {
            **aggregate,
            # [kind][design]: the example's body motion (window, rms, psd), example convention and seed
            "motion": {
                kind: _by(f"results/timeseries/{cycle}/{road_class}/{EXAMPLE_WHEEL_INPUT}/seed{seed}/{{technology}}/"
                          + name, technology=SIM_TECHNOLOGIES)
                for kind, name in (("window", "window.parquet"), ("rms", "rms.csv"), ("psd", "psd.csv"))
            },
        },
        "comfort": {**aggregate, "tradeoff": "results/tradeoff/tradeoff.csv"},
    }
    # The book's analyses: [variant][table] of the model check, the readings and the road's bound.
    checks = {
        variant: {table: f"results/analysis/model_check/{variant}/{table}.{'parquet' if table == 'response' else 'csv'}"
                  for table in ("modes", "uncoupled", "powers", "response")}
        for variant in ("config", "published_wheelbase")
    }
    analysis = {"readings": "results/analysis/readings.csv", "bound": "results/analysis/bound.csv"}
    inputs["findings"] = {**aggregate, **analysis, "modes": checks["config"]["modes"],
                          "designs": "results/parameters/designs.csv",
                          # the two chapters beyond the paper, summarised: [technology] and [wheel_input]
                          "loads_survival": get_loads_notebook_inputs()["survival"]}
    inputs["models"] = {"check": checks, "vehicle": "results/parameters/vehicle.csv",
                        "designs": "results/parameters/designs.csv", "generator": "results/parameters/generator.csv"}
    inputs["paper_numbers"] = {**aggregate, **analysis}
    inputs["loads"] = get_loads_notebook_inputs()
    if FAMILY_TECHNOLOGIES:
        per_family = lambda kind: _by(f"results/{kind}", technology=FAMILY_TECHNOLOGIES)  # [technology]
        inputs["families"] = {
            # [table][wheel_input]: the comparison of every family on the case study's roads
            **{table: _by(f"results/families/{cycle}/{road_class}/{{wheel_input}}/{table}.parquet",
                          wheel_input=WHEEL_INPUTS) for table in FAMILY_TABLES},
            "doe": {kind: per_family(f"doe/{{technology}}/{kind}.csv")
                    for kind in ("runs", "pareto", "summary", "selected_factors", "check")},
            "sizing": {kind: per_family(f"sizing/{{technology}}/{kind}.csv")
                       for kind in ("surface", "target_curve", "summary", "parameters", "snapped")},
            "parameters": per_family("parameters/designs/{technology}.csv"),
            "tradeoff": "results/families/tradeoff.csv",
            "sizes": "results/families/sizes.csv",
            "modes": "results/families/modes.csv",
        }
        inputs["findings"]["families_overview"] = inputs["families"]["overview"]
    if SWEEP:
        inputs["sweep"] = {table: f"results/sweep/tables/{table}.parquet" for table in SWEEP_TABLES}
    return inputs[wildcards.notebook]


def _leaves(tree):
    return [leaf for value in tree.values() for leaf in (_leaves(value) if isinstance(value, dict) else [value])]


def get_notebook_files(wildcards):
    """The files of get_notebook_inputs as the notebook rule's named inputs (one list per top-level key)."""
    return {key: _leaves(value) if isinstance(value, dict) else value
            for key, value in get_notebook_inputs(wildcards).items()}


def get_notebook_params(wildcards):
    """Config values a notebook shows (the notebook sees them as PARAMS)."""
    return {
        "target_damping": config["target_damping"],
        "technologies": TECHNOLOGIES,
        "cycles": config["cycles"],
        "road": config["road"],
        "vehicle": config["vehicle"],
        "example": {
            "cycle": CYCLES[0],
            "road_class": ROAD_CLASSES[0],
            "seed": SEEDS[0],
            "wheel_input": EXAMPLE_WHEEL_INPUT,
        },
        "wheel_inputs": WHEEL_INPUTS,
        "seeds": SEEDS,
        "tradeoff_wheel_input": config["tradeoff"]["wheel_input"],
    } | (get_sweep_notebook_params() if wildcards.notebook == "sweep" else {}) | (
        get_doe_notebook_params(wildcards.notebook) if wildcards.notebook in ("doe", "sizing", "families") else {}
    ) | (get_families_notebook_params() if wildcards.notebook == "families" else {}) | (
        {"loads": config["loads"], "generator": config["generator"], "loads_seeds": get_tradeoff_seeds()}
        if wildcards.notebook == "loads" else {})


def get_families_notebook_params():
    """What the chapter "Beyond the paper's three" shows of the config (only that chapter gets it)."""
    return {
        "family_technologies": FAMILY_TECHNOLOGIES,
        "all_technologies": ALL_TECHNOLOGIES,
        "designs": {t: config["designs"][t] for t in FAMILY_TECHNOLOGIES},
        "doe_factors": {t: config["doe"]["factors"][t] for t in FAMILY_TECHNOLOGIES},
        "sample_rate": SAMPLE_RATE,
        "size_targets": FAMILY_SIZE_TARGETS,
    }


def get_doe_notebook_params(notebook="doe"):
    """The DOE and sizing settings their chapters show (only those chapters get them)."""
    return {
        "doe": {k: v for k, v in config["doe"].items() if k != "factors"},
        "sizing": {k: v for k, v in config["sizing"].items() if k != "technologies"},
        "simulate": {t: config["sizing"]["technologies"].get(t, {}).get("simulate", "chosen")
                     for t in (ALL_TECHNOLOGIES if notebook == "families" else TECHNOLOGIES)},
        "generator": config["generator"],
    }


def get_sweep_notebook_params():
    """What the sweep's chapter shows of its config (only that chapter gets it, so a sweep re-runs no other)."""
    return {
        "sweep": SWEEP,
        "sweep_cycles": SWEEP_CYCLES,
        "sweep_reference": get_sweep_reference(None),
        "sample_rate": config["simulation"]["sample_rate"],
    }


def get_book_inputs(wildcards):
    """Everything the book is built from: its sources and the executed notebooks."""
    sources = {
        "config": "book/_config.yml",
        "toc": BOOK_TOC,
        "sources": ["book/references.bib", "book/_ext/ehsa_book_guard.py"] + sorted(glob.glob("book/*.md"))
        + sorted(glob.glob("book/api/*.md")) + sorted(glob.glob("book/_static/*")),
        # the API reference is generated from the library's docstrings
        "library": sorted(glob.glob("ehsa/*.py")),
    }
    return sources | {"notebooks": expand("book/generated/{notebook}.ipynb", notebook=NOTEBOOKS)}


def get_tradeoff_range(wildcards):
    """(low, high) of the technology's scalable parameter (ehsa.designs.SIZING_PARAMETERS: lead, pinion or
    pulley radius, active length, motor displacement), along which the trade-off solves the load resistance.

    The range of that parameter in sizing.technologies.<t>.surface, else its DOE levels.
    """
    from ehsa.designs import SIZING_PARAMETERS

    tech = wildcards.technology
    surface = config["sizing"]["technologies"].get(tech, {}).get("surface", {})
    axis = SIZING_PARAMETERS[tech]
    levels = surface.get(axis) or config["doe"]["factors"][tech].get(axis)
    if levels is None:
        raise ValueError(
            f"config: the tradeoff needs a range of {axis} for {tech}: give "
            f"sizing.technologies.{tech}.surface.{axis} or doe.factors.{tech}.{axis}"
        )
    return [levels["low"], levels["high"]]


def get_tradeoff_seeds():
    """Road seeds of the trade-off runs: config['tradeoff']['seeds'], else the first road seed."""
    seeds = config["tradeoff"].get("seeds")
    return list(seeds) if seeds else SEEDS[:1]


def get_kept_outputs():
    """Every file the study keeps in results/ (as targets of `all`, a deleted one is rebuilt on the next run).

    The outputs of every rule but the temporary example roads, and what the
    book's chapters read.
    """
    study = dict(cycle=CYCLES, road_class=ROAD_CLASSES, wheel_input=WHEEL_INPUTS)
    kept = (
        expand("results/cycles/{cycle}{ext}", cycle=CYCLES, ext=[".csv", ".parquet", "_summary.csv"])
        + expand("results/roads/{cycle}/{road_class}/{wheel_input}/seed{seed}_summary.csv", seed=SEEDS, **study)
        + expand("results/roads/{cycle}/{road_class}/psd_seed{seed}{kind}.csv", cycle=CYCLES,
                 road_class=ROAD_CLASSES, seed=SEEDS, kind=["", "_fit"])
        + expand("results/simulate/{cycle}/{road_class}/{wheel_input}/{technology}/{table}.csv",
                 technology=ALL_SIM_TECHNOLOGIES, table=["powers", "ride"], **study)
        + expand("results/aggregate/{cycle}/{road_class}/{wheel_input}/{table}.{ext}", table=COMPARISON_TABLES,
                 ext=["csv", "parquet"], **study)
        + expand("results/doe/{technology}/{kind}.csv", technology=ALL_TECHNOLOGIES,
                 kind=["runs", "effects", "pareto", "summary"])
        + expand("results/sizing/{technology}/{kind}", technology=ALL_TECHNOLOGIES,
                 kind=["surface.csv", "target_curve.csv", "summary.csv", "design.json", "variants.json"])
        + ["results/parameters/vehicle.csv", "results/parameters/generator.csv", "results/parameters/designs.csv"]
        + expand("results/parameters/designs/{technology}.csv", technology=ALL_TECHNOLOGIES)
        + expand("results/tradeoff/curves/{technology}.csv", technology=ALL_TECHNOLOGIES)
        + ["results/tradeoff/tradeoff.csv", "results/workflow/rulegraph.dot", "results/workflow/rulegraph.svg"]
    )
    if FAMILY_TECHNOLOGIES:
        kept += expand("results/families/{cycle}/{road_class}/{wheel_input}/{table}.{ext}", table=FAMILY_TABLES,
                       ext=["csv", "parquet"], **study)
        kept += ["results/families/tradeoff.csv", "results/families/sizes.csv", "results/families/modes.csv"]
    for notebook in NOTEBOOKS:
        kept += _leaves(get_notebook_inputs(SimpleNamespace(notebook=notebook)))
    if SWEEP:
        kept += expand("results/sweep/batches/{cycle}/{wheel_input}/{table}.parquet", cycle=SWEEP_CYCLES,
                       wheel_input=SWEEP["wheel_inputs"], table=["per_corner", "ride"])
        kept += expand("results/sweep/spectral/{cycle}.parquet", cycle=SWEEP_CYCLES)
        kept += expand("results/sweep/tables/{table}.{ext}", table=SWEEP_TABLES, ext=["csv", "parquet"])
    temporary = re.compile(r"results/roads/.*/seed\d+\.parquet")
    return [path for path in dict.fromkeys(kept) if not temporary.fullmatch(path)]


def get_final_outputs():
    """The final targets: every file the study keeps and the built book."""
    return get_kept_outputs() + ["book/_build"]


# -- damaged results: files changed after the job that wrote them -----------------------------
# Snakemake records, for each output, the modification time it had when its job
# finished (.snakemake/metadata). A file of results/ modified since (truncated,
# overwritten, half-copied back) no longer is what its job wrote, and no rule
# would notice: a real run deletes it, with a warning naming it, so that it is
# rebuilt as a missing target of `all`; a dry run only names it.


def _metadata_record(path):
    """Snakemake's metadata record of ``path`` (its file-system persistence layout), or None."""
    import base64
    import json

    name = base64.urlsafe_b64encode(path.encode()).decode()
    parts = [name[i : i + 254] for i in range(0, len(name), 254)]
    record = Path(".snakemake", "metadata", *[f"@{p}" for p in parts[:-1]], parts[-1])
    try:
        return json.loads(record.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def find_damaged_results(root="results"):
    """Files under ``root`` whose modification time is later than the end of the job that wrote them."""
    damaged = []
    for path in sorted(str(p) for p in Path(root).rglob("*") if p.is_file()):
        record = _metadata_record(path)
        if not record or record.get("incomplete") or record.get("endtime") is None:
            continue  # not written by this workflow here, or being written (a job's incomplete output)
        if os.stat(path).st_mtime > float(record["endtime"]) + 1e-3:
            damaged.append(path)
    return damaged


# Command-line flags of a Snakemake run that executes no job (or must not touch results/).
_NO_RUN_FLAGS = {
    "-n", "--dry-run", "--dryrun", "--lint", "-t", "--touch", "--nolock", "--unlock", "-l", "--list",
    "--list-rules", "--list-target-rules", "--lt", "-S", "--summary", "-D", "--detailed-summary", "--dag",
    "--rulegraph", "--filegraph", "--d3dag", "--report", "--list-changes", "--lc", "--cleanup-metadata",
    "--cleanup-shadow", "--delete-all-output", "--delete-temp-output", "--archive", "--containerize",
    "--print-compilation", "--export-cwl", "--generate-unit-tests", "--list-conda-envs", "--conda-create-envs-only",
}


def _executes_jobs():
    """Whether this process is a `snakemake` command that will run jobs (Snakemake tells a Snakefile nothing of it)."""
    argv = sys.argv
    if not argv or "snakemake" not in argv[0]:
        return False  # the API, or a tool parsing the Snakefile: do not delete anything
    flags = {a.split("=", 1)[0] for a in argv[1:] if a.startswith("-")}
    short = {f"-{c}" for a in argv[1:] if a.startswith("-") and not a.startswith("--") for c in a[1:]}
    return not (flags | short) & _NO_RUN_FLAGS


def repair_damaged_results():
    """Delete the damaged results in a run that will rebuild them (only name them otherwise)."""
    if not workflow.is_main_process:
        return  # a job's own process (cluster, subprocess)
    damaged = find_damaged_results()
    running = _executes_jobs()
    for path in damaged:
        if running:
            os.remove(path)
        print(
            f"warning: {path} was changed after the job that wrote it: "
            + ("deleted, to be rebuilt" if running else "a run rebuilds it"),
            file=sys.stderr,
        )


repair_damaged_results()


def warm_up_processes():
    """How many warm-up groups at a time: the run's cores, at most this machine's (a cluster's head node)."""
    from snakemake.exceptions import WorkflowError

    try:
        cores = int(workflow.cores)
    except WorkflowError:  # a cluster run given --jobs only: the jobs run elsewhere
        cores = os.cpu_count() or 1
    return max(1, min(cores, os.cpu_count() or 1))


# Before the first job, in this process: the simulators' kernels compiled once, their groups side by side
# on the run's cores (ehsa.warmup), instead of by each of the first jobs that need them (on an empty numba
# cache those each spend one to two minutes compiling the same kernels). With the cache warm it loads them,
# a few seconds. The sweep's superposed pass only when the config has a sweep. Snakemake runs this hook
# only when there are jobs to run (not for --dry-run or --lint); --no-hooks skips it.
onstart:
    from ehsa.warmup import KERNEL_GROUPS, warm_up_all

    print("Compiling the simulators' kernels (or loading them from numba's cache): logs/warmup/", flush=True)
    groups = [group for group in KERNEL_GROUPS if group != "sweep" or SWEEP]
    for group, status in warm_up_all(warm_up_processes(), groups, log_dir="logs/warmup").items():
        if status != 0:
            print(f"warning: the kernels' warm-up {group} failed (exit {status}): logs/warmup/{group}.log; "
                  "the jobs compile their own", file=sys.stderr, flush=True)
