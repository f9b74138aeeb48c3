#!/usr/bin/env bash
# Writes tests/data/tools/: small NIfTI-2, NIfTI-1 (types, scaling, 4D, pairs), Analyze 7.5 and NRRD (bzip2, ascii, hex,
# int/double, axis mins/maxs + centers) volumes made by the real tools, nibabel and teem's unu, plus what each tool
# reports about its own file (*.ref.txt from nibabel's header and get_fdata(); *.head.txt from `unu head`,
# *.values.txt from `unu save -f text`), which tests/io/tool_volumes_test.cpp checks our reading against.
# Needs python3-nibabel and teem-apps (Debian 12), only to regenerate: the files are committed.
# Usage: tests/data/make_tool_volumes.sh  (from anywhere)
set -euo pipefail
out="$(cd "$(dirname "$0")" && pwd)/tools"
mkdir -p "$out"
cd "$out"
unu=$(command -v teem-unu || command -v unu)

# --- nibabel --------------------------------------------------------------------------------------------------------
/usr/bin/python3 - <<'PY'
import numpy as np, nibabel as nib
nx, ny, nz = 5, 4, 3
i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
base = (i + 10 * j + 100 * k)                      # voxel (i, j, k), i fastest in the file

def save(img, name, *files):
    nib.save(img, name)
    back = nib.load(name)                         # what nibabel itself reports about the file it wrote
    h = back.header
    data = back.get_fdata()
    with open(name.rsplit(".", 1)[0] + ".ref.txt", "w") as f:
        f.write(f"# nibabel {nib.__version__}: {type(back).__name__} {name}\n")
        f.write("shape " + " ".join(str(s) for s in data.shape) + "\n")
        f.write("zooms " + " ".join(repr(float(z)) for z in h.get_zooms()[:3]) + "\n")
        f.write("dtype " + str(h.get_data_dtype()) + "\n")
        # the scaling nibabel applies (the loaded header's copy is reset once get_fdata scales)
        f.write(f"slope_inter {getattr(back.dataobj, 'slope', 1.0)} {getattr(back.dataobj, 'inter', 0.0)}\n")
        vol = data if data.ndim == 3 else data[..., 0]
        f.write("values " + " ".join(repr(float(v)) for v in vol.ravel(order="F")) + "\n")
        if data.ndim == 4:
            f.write("values_volume1 " + " ".join(repr(float(v)) for v in data[..., 1].ravel(order="F")) + "\n")

aff = np.diag([0.5, 1.5, 3.0, 1.0])
save(nib.Nifti2Image(base.astype(np.int32) - 150, aff), "nifti2_int32.nii")
save(nib.Nifti2Image(base.astype(np.float64) * 0.25 - 3.5, np.diag([0.8, 0.8, 2.5, 1.0])), "nifti2_float64.nii")
save(nib.Nifti1Image((base % 256 - 128).astype(np.int8), aff), "nifti1_int8.nii")
save(nib.Nifti1Image(base.astype(np.uint32) * 1000, aff), "nifti1_uint32.nii")
scaled = nib.Nifti1Image(base.astype(np.int16), aff)
scaled.header.set_slope_inter(0.5, 10.0)            # stored raw i + 10j + 100k; values 0.5 raw + 10
save(scaled, "nifti1_int16_scaled.nii")
four = np.stack([base, base + 1000], axis=-1).astype(np.float32)
save(nib.Nifti1Image(four, aff), "nifti1_4d_float32.nii")
save(nib.Nifti1Pair(base.astype(np.uint8), np.diag([1.25, 1.25, 2.0, 1.0])), "nifti1_pair_uint8.hdr")
ana = nib.AnalyzeImage(base.astype(np.int16) - 7, None)
ana.header.set_zooms((0.9, 1.1, 3.3))
save(ana, "analyze_int16.hdr")
# Raw int32 values i + 10j + 100k for unu make
base.astype("<i4").ravel(order="F").tofile("unu_source.raw")
(base.astype("<f8") * 0.25 - 3.5).ravel(order="F").tofile("unu_source_double.raw")
PY

# --- teem unu -------------------------------------------------------------------------------------------------------
# unu make wraps the raw values (its -e names the input's encoding); unu save writes the encoding under test.
make() { local type=$1 enc=$2 in=$3 name=$4
  "$unu" make -i "$in" -t "$type" -s 5 4 3 -sp 0.5 1.5 3 -en little -e raw -o - | "$unu" save -f nrrd -e "$enc" -o "$name"; }
make int bzip2 unu_source.raw nrrd_int_bzip2.nrrd
make int ascii unu_source.raw nrrd_int_ascii.nrrd
make int hex unu_source.raw nrrd_int_hex.nrrd
make double raw unu_source_double.raw nrrd_double_raw.nrrd
# Spacing only through axis mins/maxs and centers (teem: cell (max-min)/N, node (max-min)/(N-1)).
"$unu" make -i unu_source.raw -t int -s 5 4 3 -en little -e raw -o - \
  | "$unu" axinfo -a 0 -mm 0 16 -c cell \
  | "$unu" axinfo -a 1 -mm 0 12.8 -c cell \
  | "$unu" axinfo -a 2 -mm 1 4 -c node -o nrrd_int_minmax.nrrd
for f in nrrd_*.nrrd; do
  "$unu" head "$f" > "${f%.nrrd}.head.txt"
  # text format holds 1D/2D arrays: 5 values per line, lines j + 4k.
  "$unu" reshape -i "$f" -s 5 12 | "$unu" save -f text -o "${f%.nrrd}.values.txt"
done
rm -f unu_source.raw unu_source_double.raw
ls -l
