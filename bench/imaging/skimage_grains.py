#!/usr/bin/python3
"""The grain labelling of `pavetwin grains --core none --no-trim --method otsu2 --envelope off` done
independently with SciPy and scikit-image (Debian's python3-scipy, python3-skimage): Otsu on the
volume, the solid mask, the exact Euclidean distance transform, markers from its h-maxima (h = 1
voxel, 6-connected reconstruction), a marker-controlled watershed on the negated distance (6-connected), and, for the
labelling-only path, 3D connected components. Prints JSON: grains and seconds per step.

Usage: skimage_grains.py FOLDER_OF_TIFF_SLICES"""
import glob
import json
import sys
import time

import numpy as np
import tifffile
from scipy import ndimage as ndi
from skimage.filters import threshold_otsu
from skimage.measure import label
from skimage.morphology import h_maxima
from skimage.segmentation import watershed

t = {}
start = time.perf_counter()
vol = np.stack([tifffile.imread(f) for f in sorted(glob.glob(f"{sys.argv[1]}/slice_*.tif"))])
t["read"] = time.perf_counter() - start
s = time.perf_counter()
solid = vol > threshold_otsu(vol)
t["threshold"] = time.perf_counter() - s
s = time.perf_counter()
dist = ndi.distance_transform_edt(solid)
t["distance"] = time.perf_counter() - s
s = time.perf_counter()
six = ndi.generate_binary_structure(3, 1)  # 6-connected, as pavetwin
markers = label(h_maxima(dist, 1.0, footprint=six), connectivity=1)
t["markers"] = time.perf_counter() - s
s = time.perf_counter()
grains = watershed(-dist, markers, mask=solid, connectivity=1)
t["watershed"] = time.perf_counter() - s
s = time.perf_counter()
components = label(solid, connectivity=1)
t["components"] = time.perf_counter() - s
print(json.dumps({"grains": int(grains.max()), "components": int(components.max()), "seconds": t,
                  "distance_markers_watershed": t["distance"] + t["markers"] + t["watershed"],
                  "total": time.perf_counter() - start - t["components"]}))
