"""The parameter tables' rows: one per numeric parameter, with the schema's symbol, units and description."""

from ehsa.vehicle import CORNERS


def schema_properties(path) -> dict:
    """The ``properties`` of the config schema at ``path`` (libyaml's parser where PyYAML has it, about 9
    times faster than the pure-Python one over the 50 kB schema)."""
    import yaml

    with open(path, encoding="utf-8") as fh:
        return yaml.load(fh, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))["properties"]


def parameter_rows(annotations: dict, values: dict, given: dict, **extra) -> list[dict]:
    """One row per numeric parameter, with the schema's symbol, units and description.

    ``source`` says whether the value was set in the config or is the
    library's default.
    """
    out = []
    for name, value in values.items():
        if isinstance(value, str):
            continue
        note = annotations.get(name, {})
        base = {
            **extra,
            "parameter": name,
            "symbol": note.get("symbol", ""),
            "description": note.get("description", ""),
            "unit": note.get("unit", ""),
            "paper_unit": note.get("paper_unit", ""),
            "source": "config" if name in given else "default",
        }
        if isinstance(value, (list, tuple)) and len(set(value)) > 1:
            out += [{**base, "parameter": f"{name}[{c}]", "value": float(v)} for c, v in zip(CORNERS, value)]
        elif isinstance(value, (list, tuple)):
            out.append({**base, "value": float(value[0])})
        else:
            out.append({**base, "value": float(value)})
    return out


