#!/usr/bin/env python3
"""Writes the seed corpus of tests/fuzz/corpus/<target>/seed_*: small valid files of each format plus the hostile
inputs of issue 12 (numbers out of range, non-integral sizes). Re-run after changing a format; fuzzers add to it."""
import gzip, json, os, struct, sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")

def put(target, name, data):
    d = os.path.join(root, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "seed_" + name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())

voxels = bytes(range(0, 240, 30))  # 2x2x2 uint8
# NRRD: attached raw and gzip data, and broken headers
nrrd = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1.5 3.2000001\nencoding: {}\n\n"
put("nrrd", "raw", nrrd.format("raw").encode() + voxels)
put("nrrd", "gzip", nrrd.format("gzip").encode() + gzip.compress(voxels, mtime=0))
put("nrrd", "int16_big", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 1\nendian: big\nencoding: raw\n\n".encode()
    + struct.pack(">4h", -5, 0, 7, 32767))
put("nrrd", "float", "NRRD0004\ntype: float\ndimension: 3\nsizes: 1 1 2\nendian: little\nencoding: raw\n\n".encode()
    + struct.pack("<2f", 0.5, -1e30))
put("nrrd", "huge_sizes", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4294967296 4294967296 4\nencoding: raw\n\n")
put("nrrd", "skips", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nbyte skip: -1\nline skip: 1\nencoding: raw\n\nx\n".encode() + voxels)
# MetaImage
mha = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = 0.5 1 2\nElementType = MET_UCHAR\n{}ElementDataFile = LOCAL\n"
put("metaimage", "raw", mha.format("").encode() + voxels)
z = gzip.compress(voxels, mtime=0)[10:-8]  # raw deflate is not zlib: use zlib below
import zlib
cz = zlib.compress(voxels)
put("metaimage", "compressed", mha.format("CompressedData = True\nCompressedDataSize = %d\n" % len(cz)).encode() + cz)
put("metaimage", "short_msb", "ObjectType = Image\nNDims = 3\nDimSize = 1 2 2\nElementType = MET_SHORT\nBinaryDataByteOrderMSB = True\n"
    "HeaderSize = -1\nElementDataFile = LOCAL\n".encode() + struct.pack(">4h", 1, 2, 3, 4))
# NIfTI-1 single file
def nifti(dims, datatype, bitpix, pixdim, data, slope=0.0, inter=0.0, vox_offset=352.0):
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, dims[0], dims[1], dims[2], 1, 1, 1, 1)
    struct.pack_into("<h", h, 70, datatype)
    struct.pack_into("<h", h, 72, bitpix)
    struct.pack_into("<8f", h, 76, 1.0, pixdim[0], pixdim[1], pixdim[2], 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, vox_offset)
    struct.pack_into("<f", h, 112, slope)
    struct.pack_into("<f", h, 116, inter)
    h[344:348] = b"n+1\0"
    return bytes(h) + b"\0" * 4 + data
n1 = nifti((2, 2, 2), 2, 8, (3.2, 3.2, 1.5), voxels)
n2 = nifti((2, 2, 1), 4, 16, (1, 1, 1), struct.pack("<4h", -3, 0, 3, 300), slope=0.5, inter=10)
n3 = nifti((1, 1, 2), 16, 32, (0.987654, 1, 1), struct.pack("<2f", 1.5, 2.5))
n4 = nifti((2, 2, 2), 2, 8, (1, 1, 1), voxels, vox_offset=1e30)
for target in ("nifti", "nifti_gz"):
    put(target, "uint8", n1)
    put(target, "int16_scaled", n2)
    put(target, "float", n3)
    put(target, "vox_offset_huge", n4)
# Transfer functions
put("tf", "ours", json.dumps({"space": "normalized", "opacity": [[0, 0], [0.3, 0.05], [0.6, 0.8], [1, 1]],
                              "color": [[0, 0, 0, 0], [1, 1, 0.5, 0.2]]}))
put("tf", "data_space", json.dumps({"space": "data", "opacity": [[-1000, 0], [3000, 1]]}))
put("tf", "paraview", json.dumps([{"Name": "p", "Points": [0, 0, 0.5, 0, 1, 1, 0.5, 0], "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1]}]))
put("tf", "table", json.dumps({"table": {"entries": 256, "rows": 2, "rows_are": "view",
                                         "alpha": [[i / 255 for i in range(256)], [1 - i / 255 for i in range(256)]]}}))
put("tf", "table_entries_1e10", '{"table": {"entries": 1e10, "rows": 1, "rows_are": "single", "alpha": [[0.5]]}}')
put("tf", "table_rows_neg", '{"table": {"entries": 256, "rows": -1.5, "alpha": []}}')
put("tf", "alpha_1e300", '{"opacity": [[0, 1e300], [1, 0]]}')
# Histogram and goal files
view = {"yaw": 0, "pitch": 10, "visibility": [0.1, 0.2, 0, 0.4], "visibility_sum": [1, 4, 0, 2],
        "count": [10, 20, 0, 5], "ray_opacity_sum": 7, "visibility_total": 7, "terminated_rays": 0, "ert_bound": 0}
hist = {"volume": {"path": "v.nhdr", "dims": [2, 2, 2], "spacing": [1, 1, 3.2000001], "type": "uint8", "range": [0, 210]},
        "settings": {"bins": 4, "tf_entries": 256, "step": 0.987654, "ray_spacing": 1, "ert": 0,
                     "interpolation": "nearest", "image": [4, 4], "samples_per_ray": 6, "tf": "ramp"},
        "device": "cpu", "views": [view], "timing_ms": {}}
put("histogram", "valid", json.dumps(hist))
def bad(name, path, value):
    doc = json.loads(json.dumps(hist))
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    put("histogram", name, json.dumps(doc).replace('"__RAW__"', str(value)) if isinstance(value, str) else json.dumps(doc))
bad("bins_1e10", ["settings", "bins"], 1e10)
bad("tf_entries_1e10", ["settings", "tf_entries"], 1e10)
bad("image_1e10", ["settings", "image"], [1e10, 4])
bad("samples_per_ray_neg", ["settings", "samples_per_ray"], -1.5)
bad("dims_1e30", ["volume", "dims"], [1e30, 2, 2])
bad("count_1e300", ["views", 0, "count"], [1e300, 3, 0, 1])
bad("count_fraction", ["views", 0, "count"], [1.5, 3, 0, 1])
bad("terminated_neg", ["views", 0, "terminated_rays"], -1.5)
bad("terminated_1e20", ["views", 0, "terminated_rays"], 1e20)
bad("yaw_string", ["views", 0, "yaw"], "north")
goal = {"kind": "vishist-goal", "goal": [0.1, 0.3, 0.2, 0.4], "current": [0.1, 0.2, 0.3, 0.4], "interval": [0.25, 0.5],
        "scale": 1.5, "view": {"yaw": 0, "pitch": 10}, "source": "h.json", "settings": hist["settings"]}
put("histogram", "goal", json.dumps(goal))
g2 = dict(goal); g2["interval"] = [1e300, 2]
put("histogram", "goal_interval_1e300", json.dumps(g2))
g3 = dict(goal); del g3["scale"]; g3["add"] = "x"
put("histogram", "goal_add_string", json.dumps(g3))
print("seeds written under", root)
