"""ehsa: one test bench for Energy Harvesting Shock Absorbers.

Implements the methodology of "Methodology for Comprehensive Comparison of
Energy Harvesting Shock Absorber Systems" (see the book for the reference):
DC generator, ball-screw / rack-pinion / cable-drive harvesters, the linear
electromagnetic and hydraulic families (``ehsa.DESIGNS``), quarter and
7-DOF full car, ISO 8608 roads, official driving cycles, exact LTI
simulation, rectifier-and-battery and controlled loads, the motion
rectifier, tyre lift-off and bump stops with a fast nonlinear simulator,
spectral estimates, DOE with Pareto of standardized effects, sizing to a
target damping, the technology comparison, and the modal and
frequency-domain analysis of a car with its harvesters.

The modules are importable as ``ehsa.<module>``; the most used names are
re-exported here (``ehsa.simulate`` is :func:`ehsa.simulation.simulate`).
"""

import importlib

#: Public name -> module that defines it. Resolved on first access (PEP 562),
#: so ``import ehsa`` stays cheap and a workflow job imports only what it uses.
_EXPORTS = {
    "PAPER_RESULTS": "compare", "PAPER_TOTALS": "compare", "Comparison": "compare",
    "pareto_front": "compare", "run_comparison": "compare",
    "DESIGNS": "designs", "TECHNOLOGIES": "designs",
    "DrivingCycle": "cycles", "list_cycles": "cycles", "load_cycle": "cycles", "load_cycle_csv": "cycles",
    "MOVING_SPEED": "cycles", "time_grid": "cycles",
    "HydraulicHarvester": "hydraulic", "LinearElectromagnetic": "linear_generator",
    "TubularGeometry": "linear_generator",
    "Factor": "doe", "analyze": "doe", "factorial_design": "doe", "run_doe": "doe",
    "MAXON_218010": "generator", "DCGenerator": "generator",
    "MotionRectifier": "clutch", "BumpStops": "limits", "SuspensionLimits": "limits",
    "ControlledLoad": "loads", "RectifierBattery": "loads",
    "NonlinearSimulationResult": "simulation", "assemble_nonlinear": "nonlinear",
    "PAPER_DESIGNS": "harvesters", "BallScrew": "harvesters", "CableDrive": "harvesters",
    "RackPinion": "harvesters", "ViscousDamper": "harvesters",
    "make_harvester": "designs", "harvester_from_dict": "designs",
    "RideRecord": "metrics", "ride_metrics": "metrics", "weighted_rms": "metrics", "wk_weighting": "metrics",
    "CornerInfo": "model", "Model": "model", "assemble": "model", "state_space": "model",
    "POWER_COLUMNS": "powers", "POWER_TERMS": "powers",
    "ROAD_CLASSES": "road", "RoadBand": "road", "generate_profile": "road", "iso8608_psd": "road",
    "wheel_inputs": "road", "PAPER_DELAYS": "road",
    "DEFAULT_SAMPLE_RATE": "simulation", "SimulationResult": "simulation", "simulate": "simulation",
    "size_to_damping": "sizing",
    "SpectralModel": "spectral", "cycle_mean_powers": "spectral", "mean_powers_spectral": "spectral",
    "BASELINE": "sweep", "run_batch": "sweep", "summarize": "sweep", "sweep_points": "sweep",
    "tradeoff_study": "tradeoff",
    "CORNERS": "vehicle", "TWIZY_45": "vehicle", "TWIZY_45_TABLE3": "vehicle", "FullCar": "vehicle",
    "QuarterCar": "vehicle", "TWIZY_45_PUBLISHED_WHEELBASE": "vehicle",
    "modes": "analysis", "uncoupled_modes": "analysis", "frequency_response": "analysis",
    "FrequencyResponse": "analysis", "road_power_bound": "analysis", "comfort_scale": "analysis",
    "paper_readings": "analysis",
}
#: The public modules, in layer order (each imports only modules before it; see the book's developer chapter).
_MODULES = ("generator", "loads", "clutch", "harvesters", "linear_generator", "hydraulic", "designs", "vehicle",
            "limits", "model", "powers", "lti", "cycles", "road", "metrics", "nonlinear", "sampling", "simulation",
            "spectral", "analysis", "sweep", "compare", "doe", "sizing", "tradeoff", "load_study", "warmup")


def __getattr__(name):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _MODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ehsa' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | set(_MODULES))


__version__ = "0.1.0"

__all__ = sorted(_EXPORTS) + list(_MODULES)
