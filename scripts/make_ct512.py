#!/usr/bin/python3
"""A 512 x 512 x 400 int16 CT (a routine clinical size) synthesised from lidc2_chest_ct of the datasets folder, for the
adaptive-march measurements of docs/performance.md. Not committed (210 MB): run

    python3 scripts/make_ct512.py ../shared/data/lidc2_chest_ct/LIDC2.nhdr /tmp/ct512

which writes /tmp/ct512.nhdr and /tmp/ct512.raw. The uint8 volume is resampled trilinearly to 512 x 512 x 400 over
the same physical extent, mapped to Hounsfield-like units (0 -> -1024, 255 -> 2000) and given seeded Gaussian noise
(sigma 12 HU, as a scanner's), so air is not one exact value."""
import sys
from pathlib import Path

import numpy as np


def read_nrrd_raw(header_path):
    header = Path(header_path)
    fields = {}
    for line in header.read_text().splitlines():
        if ": " in line and not line.startswith("#"):
            key, value = line.split(": ", 1)
            fields[key] = value
    sizes = [int(s) for s in fields["sizes"].split()]
    spacings = [float(s) for s in fields["spacings"].split()]
    data = np.fromfile(header.parent / fields["data file"], dtype=np.uint8).reshape(sizes[2], sizes[1], sizes[0])
    return data, spacings


def resample_axis(data, axis, n_out):
    n_in = data.shape[axis]
    # centres of the output voxels in input voxel coordinates (same extent), clamped to the edge
    c = np.clip((np.arange(n_out) + 0.5) * n_in / n_out - 0.5, 0, n_in - 1)
    i0 = np.minimum(np.floor(c).astype(np.int64), max(n_in - 2, 0))
    w = (c - i0).astype(np.float32)
    a = np.take(data, i0, axis=axis)
    b = np.take(data, np.minimum(i0 + 1, n_in - 1), axis=axis)
    shape = [1, 1, 1]
    shape[axis] = n_out
    w = w.reshape(shape)
    return a + w * (b - a)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: make_ct512.py LIDC2.nhdr OUT_PREFIX")
    data, spacings = read_nrrd_raw(sys.argv[1])
    out_dims = (512, 512, 400)  # x, y, z
    volume = data.astype(np.float32)
    for axis, n in ((2, out_dims[0]), (1, out_dims[1]), (0, out_dims[2])):
        volume = resample_axis(volume, axis, n)
    hu = volume * (3024.0 / 255.0) - 1024.0
    rng = np.random.default_rng(11)
    hu += rng.normal(0.0, 12.0, size=hu.shape).astype(np.float32)
    out = np.clip(np.rint(hu), -1024, 3071).astype("<i2")
    extent = [256 * spacings[0], 256 * spacings[1], 133 * spacings[2]]
    spacing = [extent[a] / out_dims[a] for a in range(3)]
    prefix = Path(sys.argv[2])
    out.tofile(prefix.with_suffix(".raw"))
    prefix.with_suffix(".nhdr").write_text(
        "NRRD0004\n# synthesised by scripts/make_ct512.py from lidc2_chest_ct (resampled, HU-like, seeded noise)\n"
        "type: short\ndimension: 3\nsizes: 512 512 400\n"
        f"spacings: {spacing[0]:.6f} {spacing[1]:.6f} {spacing[2]:.6f}\n"
        f"endian: little\nencoding: raw\ndata file: {prefix.with_suffix('.raw').name}\n")


if __name__ == "__main__":
    main()
