"""Tables 1–2: the vehicle and the generator of the config, as the library builds them."""

from _parameters import parameter_rows, schema_properties
from _study import build_generator, build_vehicle, log_to

log = log_to(snakemake)

import pandas as pd

schema = schema_properties(snakemake.input.schema)


cfg = snakemake.config
vehicle = build_vehicle(cfg)
pd.DataFrame(parameter_rows(schema["vehicle"]["properties"], vehicle.to_dict(), cfg["vehicle"])).to_csv(
    snakemake.output.vehicle, index=False
)

generator = build_generator(cfg)
pd.DataFrame(parameter_rows(schema["generator"]["properties"], generator.to_dict(), cfg["generator"])).to_csv(
    snakemake.output.generator, index=False
)
log.info("wrote %s", ", ".join(snakemake.output))
