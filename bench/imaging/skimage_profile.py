#!/usr/bin/python3
"""The same job as `pavetwin segment --core circle --method otsu3 --otsu-only --no-trim`, done
independently with NumPy and scikit-image (Debian's python3-skimage): read the slices (Pillow: the
slices are LZW TIFFs, which tifffile reads only with imagecodecs), the histogram
of the whole volume inside the core circle, 3-class multi-Otsu (skimage.filters.threshold_multiotsu
on 256 bins), the air void per slice and in total. Prints JSON: thresholds, total void, seconds,
voxels per second.

Usage: skimage_profile.py FOLDER CX CY R"""
import glob
import json
import sys
import time

import numpy as np
from PIL import Image
from skimage.filters import threshold_multiotsu

folder, cx, cy, r = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
start = time.perf_counter()
files = sorted(glob.glob(f"{folder}/slice_*.tif"))
def imread(f):
    return np.asarray(Image.open(f))


first = imread(files[0])
h, w = first.shape
yy, xx = np.mgrid[0:h, 0:w]
inside = (xx + 0.5 - cx) ** 2 + (yy + 0.5 - cy) ** 2 <= r * r
hist = np.zeros(256, dtype=np.int64)
for f in files:  # pass 1: the volume's histogram inside the core
    hist += np.bincount(imread(f)[inside].ravel(), minlength=256)
t0, t1 = threshold_multiotsu(hist=hist, classes=3)
voids = []
n_void = n_all = 0
for f in files:  # pass 2: classify and count
    v = imread(f)[inside]
    nv = int(np.count_nonzero(v <= t0))
    voids.append(nv / v.size)
    n_void += nv
    n_all += v.size
seconds = time.perf_counter() - start
print(json.dumps({"thresholds": [int(t0), int(t1)], "total_void": n_void / n_all, "seconds": seconds,
                  "voxels_per_s": len(files) * w * h / seconds, "slices": len(files)}))
