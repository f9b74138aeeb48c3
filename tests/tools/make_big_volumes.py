#!/usr/bin/env python3
"""Writes the volumes whose peak read memory docs/reliability.md reports, from data/headsq_quarter.raw.gz tiled
TILES times along z (int16 little-endian, 64 x 64 x 93*TILES): a gzip NRRD, a raw NRRD, a NIfTI .nii.gz and a
NIfTI .nii.gz with scl_slope (read as float32). Usage: make_big_volumes.py OUT_DIR [TILES=350]"""
import gzip, os, struct, sys, zlib

out = sys.argv[1]
tiles = int(sys.argv[2]) if len(sys.argv) > 2 else 350
here = os.path.dirname(os.path.abspath(__file__))
slab = gzip.open(os.path.join(here, "..", "..", "data", "headsq_quarter.raw.gz")).read()
nz = 93 * tiles
nrrd = ("NRRD0004\ntype: short\ndimension: 3\nsizes: 64 64 %d\nspacings: 3.2 3.2 1.5\nendian: little\n"
        "encoding: %s\ndata file: %s\n")
with open(os.path.join(out, "big_gzip.nhdr"), "w") as f:
    f.write(nrrd % (nz, "gzip", "big.raw.gz"))
with open(os.path.join(out, "big_raw.nhdr"), "w") as f:
    f.write(nrrd % (nz, "raw", "big.raw"))

def nifti_header(slope):
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, 64, 64, nz, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 4, 16)
    struct.pack_into("<8f", h, 76, 1.0, 3.2, 3.2, 1.5, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352.0, slope, 0.0)
    h[344:348] = b"n+1\0"
    return bytes(h) + b"\0" * 4

def deflate_to(path, head):
    z = zlib.compressobj(1, zlib.DEFLATED, 31)  # gzip wrapper, fastest level
    with open(path, "wb") as f:
        f.write(z.compress(head))
        for _ in range(tiles):
            f.write(z.compress(slab))
        f.write(z.flush())

deflate_to(os.path.join(out, "big.raw.gz"), b"")
with open(os.path.join(out, "big.raw"), "wb") as f:
    for _ in range(tiles):
        f.write(slab)
deflate_to(os.path.join(out, "big.nii.gz"), nifti_header(0.0))
deflate_to(os.path.join(out, "big_scaled.nii.gz"), nifti_header(0.5))
print(64 * 64 * nz * 2)
