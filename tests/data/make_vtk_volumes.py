#!/usr/bin/python3
"""Writes tests/data/tools/vtk_*: small .vti (ascii, inline base64, appended raw, zlib) and legacy .vtk
(binary, ascii) volumes written by VTK itself (python3-vtk9, VTK 9.1), plus what VTK's own readers report about each
file (*.ref.txt: shape = dimensions, zooms = spacing, values x fastest), which tests/io/tool_volumes_test.cpp
checks our reading against. Needs python3-vtk9 only to regenerate: the files are committed.
Usage: /usr/bin/python3 tests/data/make_vtk_volumes.py"""
import os
import numpy as np
import vtk
from vtk.util import numpy_support

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tools")
os.makedirs(out, exist_ok=True)
nx, ny, nz = 5, 4, 3
k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
base = (i + 10 * j + 100 * k).ravel()  # voxel (i, j, k), i fastest, as VTK stores point data


def image(values, vtk_type, spacing):
    img = vtk.vtkImageData()
    img.SetDimensions(nx, ny, nz)
    img.SetSpacing(*spacing)
    arr = numpy_support.numpy_to_vtk(values, deep=True, array_type=vtk_type)
    arr.SetName("values")
    img.GetPointData().SetScalars(arr)
    return img


def report(name, data):
    """What VTK itself reads back from the file it wrote."""
    values = numpy_support.vtk_to_numpy(data.GetPointData().GetScalars()).ravel()
    with open(os.path.join(out, name.rsplit(".", 1)[0] + ".ref.txt"), "w") as f:
        f.write(f"# VTK {vtk.vtkVersion.GetVTKVersion()}: {data.GetClassName()} read back from {name}\n")
        f.write("shape " + " ".join(str(d) for d in data.GetDimensions()) + "\n")
        f.write("zooms " + " ".join(repr(float(s)) for s in data.GetSpacing()) + "\n")
        f.write("dtype " + data.GetPointData().GetScalars().GetDataTypeAsString() + "\n")
        f.write("values " + " ".join(repr(float(v)) for v in values) + "\n")


def write_vti(name, img, mode, zlib):
    w = vtk.vtkXMLImageDataWriter()
    w.SetFileName(os.path.join(out, name))
    w.SetInputData(img)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    if mode == "appended":
        w.EncodeAppendedDataOff()  # raw bytes after the underscore
    w.SetCompressorTypeToZLib() if zlib else w.SetCompressorTypeToNone()
    assert w.Write() == 1
    report_read_back(name, vtk.vtkXMLImageDataReader())


def report_read_back(name, reader):
    """VTK's own report of the file it just wrote, read back with its reader."""
    reader.SetFileName(os.path.join(out, name))
    reader.Update()
    report(name, reader.GetOutput())


def write_legacy(name, img, binary):
    w = vtk.vtkStructuredPointsWriter()
    w.SetFileName(os.path.join(out, name))
    w.SetInputData(img)
    w.SetFileTypeToBinary() if binary else w.SetFileTypeToASCII()
    assert w.Write() == 1
    report_read_back(name, vtk.vtkStructuredPointsReader())


short = image((base - 200).astype(np.int16), vtk.VTK_SHORT, (0.75, 1.25, 2.5))
floats = image((base * 0.5 - 3.25).astype(np.float32), vtk.VTK_FLOAT, (1.0, 0.5, 3.0))
uchar = image((base % 256).astype(np.uint8), vtk.VTK_UNSIGNED_CHAR, (1.0, 1.0, 1.0))
write_vti("vtk_ascii_int16.vti", short, "ascii", False)
write_vti("vtk_base64_float32.vti", floats, "binary", False)
write_vti("vtk_base64_zlib_int16.vti", short, "binary", True)
write_vti("vtk_appended_raw_uint8.vti", uchar, "appended", False)
write_vti("vtk_appended_zlib_float32.vti", floats, "appended", True)
write_legacy("vtk_legacy_binary_int16.vtk", short, True)
write_legacy("vtk_legacy_ascii_float32.vtk", floats, False)
