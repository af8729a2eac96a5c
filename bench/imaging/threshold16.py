#!/usr/bin/python3
"""Issue 10's threshold bench: a 512^3 16-bit volume of three grey populations (void, mortar,
aggregate; 12-bit range as scanners export) written as raw; scikit-image's threshold_multiotsu on
the volume (its default 256 bins, and 4096 bins), timed; the raw file's path and the thresholds as
JSON for run_threshold16.sh, which times pavetwin's search on the same file (summary.json:
threshold_search_s, 1024 bins)."""
import json
import sys
import time

import numpy as np
from skimage.filters import threshold_multiotsu

path = sys.argv[1]
rng = np.random.default_rng(3)
n = 512 ** 3
phase = rng.choice(3, size=n, p=[0.25, 0.35, 0.40]).astype(np.uint8)
means = np.array([800.0, 1900.0, 3100.0])
vol = np.clip(means[phase] + rng.normal(0.0, 150.0, n), 0, 4095).astype(np.uint16)
del phase
vol.tofile(path)
out = {"voxels": n}
for bins in (256, 4096):
    t0 = time.perf_counter()
    t = threshold_multiotsu(vol, classes=3, nbins=bins)
    out[f"skimage_{bins}_bins_s"] = time.perf_counter() - t0
    out[f"skimage_{bins}_bins_thresholds"] = [float(x) for x in t]
print(json.dumps(out))
