"""Spectrum of generated ISO 8608 profiles (every seed) against the standard (Welch estimate over distance).

The profile has the length the cycle's rear wheels travel plus one wheelbase
(what the physical wheel-input convention generates per track).
"""

from _study import build_band, build_cycle, build_vehicle, log_to

log = log_to(snakemake)

import pandas as pd
from scipy.signal import welch

from ehsa.road import ROAD_CLASSES, classify, fit_gd_n0, generate_profile, iso8608_psd

wc = snakemake.wildcards
cycle = build_cycle(snakemake.params.cycle)
band = build_band(snakemake.config)
length = cycle.total_distance + build_vehicle(snakemake.config).wheelbase
for seed, psd_path, fit_path in zip(snakemake.params.seeds, snakemake.output.psd, snakemake.output.fit):
    profile = generate_profile(length, wc.road_class, int(seed), band)

    # At most 2**15 samples per segment: 0.0007 cycles/m resolution at the default
    # 44 mm step, a sixteenth of the band's lowest frequency.
    nperseg = min(profile.height.size, 1 << 15)
    n, psd = welch(profile.height, fs=1.0 / profile.dx, nperseg=nperseg, detrend=False)
    keep = n > 0
    n, psd = n[keep], psd[keep]
    pd.DataFrame({"n_cpm": n, "psd_m3": psd, "iso_m3": iso8608_psd(n, wc.road_class)}).to_csv(psd_path, index=False)
    pd.DataFrame(
        [
            {
                "cycle": wc.cycle,
                "road_class": wc.road_class,
                "seed": int(seed),
                "length_m": profile.length,
                "dx_m": profile.dx,
                "gd_n0_fitted_m3": fit_gd_n0(n, psd, band),
                "gd_n0_iso_m3": ROAD_CLASSES[wc.road_class].gd_n0,
                "class_fitted": classify(n, psd, band),
                "welch_resolution_cpm": float(n[1] - n[0]) if n.size > 1 else float("nan"),
            }
        ]
    ).to_csv(fit_path, index=False)
    log.info("seed %s: profile %.0f m, %d samples", seed, profile.length, profile.height.size)
