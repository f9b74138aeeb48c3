#!/usr/bin/env python3
"""Notebook-style example of the vishist module: a volume from numpy, histograms of several TFs timed in a loop,
a sweep, a render, a goal and a search; a histogram plot with matplotlib when it is installed.

Usage: python3 examples/histogram_plot.py [VOLUME] [--out DIR]   (from the build tree: PYTHONPATH=build/python)"""
import os
import sys
import time

import numpy as np

import vishist

here = os.path.dirname(os.path.abspath(__file__))
argv = sys.argv[1:]
out_dir = "."
if "--out" in argv:
    at = argv.index("--out")
    out_dir = argv[at + 1]
    del argv[at:at + 2]
path = argv[0] if argv else os.path.join(here, "..", "data", "neghip.nhdr")

# A volume as a numpy array indexed [z, y, x] (any of uint8, uint16, int16, float32); here read from a file first.
voxels = vishist.volume(path).to_array()
print("volume", voxels.shape, voxels.dtype, "on", [d.description for d in vishist.devices()])
session = vishist.Session(voxels, spacing=(1.0, 1.0, 1.0))

# Several TFs at one view, timed: the first call builds the view's run cache, later ones re-evaluate from it.
x = np.linspace(0.0, 1.0, 5)
for i, peak in enumerate([0.2, 0.4, 0.6, 0.8]):
    alpha = np.clip(1.0 - np.abs(x - peak) * 4.0, 0.0, 1.0) * 0.5
    t0 = time.perf_counter()
    h = session.histogram((x, alpha), views=[(30, 20)], bins=32, run_cache=True)
    print("TF %d (peak %.1f): %.1f ms, total visibility %.4f" % (i, peak, (time.perf_counter() - t0) * 1e3,
                                                               h.visibility_sum.sum()))

# A 72-view sweep with a TF given as a dict (the TF file's keys), and the settings it used.
tf = {"opacity": [[0.0, 0.0], [0.3, 0.0], [0.6, 0.3], [1.0, 0.9]]}
sweep = session.histogram(tf, views=72, pitch=15)
print("sweep", sweep.visibility.shape, "image", sweep.settings["image"], "samples/ray", sweep.settings["samples_per_ray"])

# A render (H x W x 4 floats: RGB over the background, A = opacity), a goal and a search towards it.
image = session.render(tf, view=(30, 20), size=(128, 128))
print("render", image.shape, "mean opacity %.3f" % image[..., 3].mean())
goal = vishist.goal(sweep.visibility[0], (0.6, 1.0), scale=2.0)
result = session.optimize(tf, goal=goal, interval=(0.6, 1.0), metric="l1", population=16, excluded=4,
                          generations=5, ray_spacing=2.0)
print("search: L1 distance %.4f -> %.4f, %d evaluations" % (result.start_distance, result.result_distance,
                                                           result.evaluations))

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot")
else:
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    bins = np.arange(sweep.visibility.shape[1])
    ax[0].bar(bins, sweep.visibility[0], label="view 0")
    ax[0].step(bins, goal, where="mid", color="k", label="goal")
    ax[0].set_xlabel("bin")
    ax[0].set_ylabel("visibility M_b")
    ax[0].legend()
    ax[1].imshow(image[..., :3])
    ax[1].set_axis_off()
    out = os.path.join(out_dir, "histogram_plot.png")
    fig.savefig(out, dpi=100)
    print("wrote", out)
