#!/usr/bin/env python3
"""Writes the small DICOM and VTK test files of tests/data (run from this folder: /usr/bin/python3 make_test_data.py).

DICOM series are written with pydicom (python3-pydicom 2.3); the JPEG-lossless copy is made by GDCM's own
converter (`gdcmconv --jpeg`, libgdcm-tools). VTK files are written byte by byte following VTK's file-format
documentation ("VTK File Formats", vtk.org), as no VTK is installed here. Neither tool is a runtime dependency.
The values are closed forms so tests state what each file must read as:
  voxel (i, j, k) stored value = i + 10*j + 100*k   (i fastest = columns, j = rows, k = slice in position order)
"""
import base64
import os
import shutil
import struct
import subprocess
import zlib

import numpy as np
import pydicom
from pydicom.dataset import Dataset, FileMetaDataset
from pydicom.uid import ExplicitVRLittleEndian, generate_uid

HERE = os.path.dirname(os.path.abspath(__file__))
COLS, ROWS = 8, 6


def stored(k, dtype=np.int16):
    j, i = np.mgrid[0:ROWS, 0:COLS]
    return (i + 10 * j + 100 * k).astype(dtype)


def write_slice(path, series_uid, position, pixels, slope=1.0, intercept=-1024.0, spacing=(0.7, 0.5),
                orientation=(1, 0, 0, 0, 1, 0), description="vishist test", instance=1, study_uid="1.2.3.4"):
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.2"  # CT Image Storage
    meta.MediaStorageSOPInstanceUID = generate_uid(entropy_srcs=[path])
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = meta
    ds.is_little_endian = True
    ds.is_implicit_VR = False
    ds.SOPClassUID = meta.MediaStorageSOPClassUID
    ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
    ds.Modality = "CT"
    ds.PatientName = "Test^Vishist"
    ds.PatientID = "0"
    ds.StudyInstanceUID = study_uid
    ds.SeriesInstanceUID = series_uid
    ds.SeriesDescription = description
    ds.InstanceNumber = instance
    ds.ImagePositionPatient = [f"{v:g}" for v in position]
    ds.ImageOrientationPatient = [f"{v:g}" for v in orientation]
    ds.PixelSpacing = [f"{v:g}" for v in spacing]
    ds.SliceThickness = "2.5"
    ds.Rows, ds.Columns = pixels.shape
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    ds.BitsAllocated = 8 * pixels.dtype.itemsize
    ds.BitsStored = 8 * pixels.dtype.itemsize
    ds.HighBit = ds.BitsStored - 1
    ds.PixelRepresentation = 1 if pixels.dtype.kind == "i" else 0
    ds.RescaleSlope = f"{slope:g}"
    ds.RescaleIntercept = f"{intercept:g}"
    ds.PixelData = pixels.tobytes()
    ds.save_as(path, write_like_original=False)


def series(folder, uid, positions, order=None, dtype=np.int16, **kw):
    os.makedirs(folder, exist_ok=True)
    order = order or list(range(len(positions)))
    for n, k in enumerate(order):  # file names do not follow the slice order: the reader must sort
        write_slice(os.path.join(folder, f"im{n:03d}.dcm"), uid, positions[k], stored(k, dtype), instance=n + 1, **kw)


def make_dicom():
    root = os.path.join(HERE, "dicom")
    shutil.rmtree(root, ignore_errors=True)
    # 4 axial slices 2.5 apart, CT rescale (1, -1024), written in the order 2, 0, 3, 1.
    series(os.path.join(root, "ct"), "1.2.3.4.1", [(-2, -3, 10 + 2.5 * k) for k in range(4)], order=[2, 0, 3, 1])
    # fractional slope: float32
    series(os.path.join(root, "mr_slope"), "1.2.3.4.2", [(0, 0, 1.5 * k) for k in range(3)], slope=0.5, intercept=0,
           dtype=np.uint16)
    # uneven gaps 0, 1, 3
    series(os.path.join(root, "uneven"), "1.2.3.4.3", [(0, 0, z) for z in (0, 1, 3)])
    # gantry tilt: each slice shifts 0.5 in y while stepping 2 in z
    series(os.path.join(root, "tilt"), "1.2.3.4.4", [(0, 0.5 * k, 2 * k) for k in range(3)])
    # two series in one folder
    multi = os.path.join(root, "two_series")
    os.makedirs(multi)
    for k in range(3):
        write_slice(os.path.join(multi, f"a{k}.dcm"), "1.2.3.4.5", (0, 0, k), stored(k), description="first")
    for k in range(2):
        write_slice(os.path.join(multi, f"b{k}.dcm"), "1.2.3.4.6", (0, 0, 2 * k), stored(k), description="second")
    # JPEG lossless (process 14, selection value 1) made by GDCM from the CT series.
    jpeg = os.path.join(root, "ct_jpeg")
    os.makedirs(jpeg)
    for name in sorted(os.listdir(os.path.join(root, "ct"))):
        subprocess.run(["gdcmconv", "--jpeg", os.path.join(root, "ct", name), os.path.join(jpeg, name)], check=True)


def vti(name, fmt, compress=False, appended=False, big=False, extra_array=False):
    dims = (4, 3, 2)
    values = np.array([i + 10 * j + 100 * k for k in range(dims[2]) for j in range(dims[1]) for i in range(dims[0])],
                      dtype=(">i2" if big else "<i2"))
    order = "BigEndian" if big else "LittleEndian"
    hdr = ">I" if big else "<I"
    raw = values.tobytes()
    comp_attr = ' compressor="vtkZLibDataCompressor"' if compress else ""

    def blob():
        if not compress:
            return struct.pack(hdr, len(raw)), raw
        c = zlib.compress(raw)
        return struct.pack(hdr[0] + "4I", 1, len(raw), len(raw), len(c)), c

    extra = ""
    if extra_array:
        extra = ('        <DataArray type="Float32" Name="other" format="ascii">' +
                 " ".join("0.5" for _ in range(values.size)) + "</DataArray>\n")
    head = (f'<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="{order}" '
            f'header_type="UInt32"{comp_attr}>\n'
            f'  <ImageData WholeExtent="0 3 0 2 0 1" Origin="0 0 0" Spacing="0.5 0.25 2">\n'
            f'    <Piece Extent="0 3 0 2 0 1">\n      <PointData{"" if extra_array else chr(32) + "Scalars=" + chr(34) + "density" + chr(34)}>\n')
    if fmt == "ascii":
        body = ('        <DataArray type="Int16" Name="density" format="ascii">' + " ".join(map(str, values.tolist())) +
                "</DataArray>\n")
        tail = "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n"
        data = (head + body + extra + tail).encode()
    elif fmt == "binary":
        h, d = blob()
        text = base64.b64encode(h).decode() + base64.b64encode(d).decode()
        body = f'        <DataArray type="Int16" Name="density" format="binary">\n          {text}\n        </DataArray>\n'
        tail = "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n"
        data = (head + body + extra + tail).encode()
    else:  # appended raw
        h, d = blob()
        body = '        <DataArray type="Int16" Name="density" format="appended" offset="0"/>\n'
        tail = ("      </PointData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _")
        data = (head + body + extra + tail).encode() + h + d + b"\n  </AppendedData>\n</VTKFile>\n"
    with open(os.path.join(HERE, "vtk", name), "wb") as f:
        f.write(data)


def legacy(name, binary):
    dims = (4, 3, 2)
    values = [i + 10 * j + 100 * k for k in range(dims[2]) for j in range(dims[1]) for i in range(dims[0])]
    head = ("# vtk DataFile Version 3.0\nvishist test volume\n" + ("BINARY" if binary else "ASCII") +
            "\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 0.5 0.25 2\nORIGIN 0 0 0\nPOINT_DATA 24\n"
            "SCALARS density short 1\nLOOKUP_TABLE default\n")
    with open(os.path.join(HERE, "vtk", name), "wb") as f:
        f.write(head.encode())
        if binary:
            f.write(struct.pack(">24h", *values) + b"\n")
        else:
            f.write((" ".join(map(str, values)) + "\n").encode())


def make_vtk():
    os.makedirs(os.path.join(HERE, "vtk"), exist_ok=True)
    vti("ascii.vti", "ascii")
    vti("base64.vti", "binary")
    vti("base64_zlib.vti", "binary", compress=True)
    vti("appended_raw.vti", "appended")
    vti("appended_zlib_be.vti", "appended", compress=True, big=True)
    vti("two_arrays.vti", "ascii", extra_array=True)
    legacy("legacy_binary.vtk", True)
    legacy("legacy_ascii.vtk", False)


if __name__ == "__main__":
    make_dicom()
    make_vtk()
