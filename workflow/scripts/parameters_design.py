"""Tables 4–6: one technology's design of the config, as the library builds it, with derived quantities."""

from _parameters import parameter_rows, schema_properties
from _study import build_harvester, log_to

log = log_to(snakemake)

import pandas as pd

from ehsa.designs import derived_quantities

schema = schema_properties(snakemake.input.schema)

cfg = snakemake.config
technology = snakemake.wildcards.technology
harvester = build_harvester(cfg, technology)
annotations = schema["designs"]["properties"][technology]["properties"]
values = {k: v for k, v in harvester.to_dict().items() if k != "technology"}
rows = parameter_rows(annotations, values, snakemake.params.design, technology=technology, label=harvester.label)
for row in derived_quantities(harvester):  # the transmission, masses and damping of its family
    rows.append({"technology": technology, "label": harvester.label, **row, "paper_unit": "", "source": "derived"})
pd.DataFrame(rows).to_csv(snakemake.output[0], index=False)
log.info("wrote %s", snakemake.output[0])
