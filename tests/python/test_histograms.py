# The module's histograms against the CLI's JSON (bit for bit), for files and numpy arrays of every voxel type.
import json

import numpy as np
import pytest

import vishist
from conftest import NEGHIP, NEGHIP_TF, cli_histogram, shared


def assert_same_as_cli(result, doc):
    """Every number of every view equal to the CLI's (JSON doubles round-trip exactly), and the same settings."""
    assert len(result.views) == len(doc["views"])
    for v, view in enumerate(doc["views"]):
        assert result.views[v] == (view["yaw"], view["pitch"])
        assert result.visibility[v].tolist() == view["visibility"]
        assert result.visibility_sum[v].tolist() == view["visibility_sum"]
        assert result.count[v].tolist() == view["count"]
        assert result.ray_opacity_sum[v] == view["ray_opacity_sum"]
        assert int(result.terminated_rays[v]) == view["terminated_rays"]
    for key, value in doc["settings"].items():
        assert result.settings[key] == value, key
    assert result.settings["volume"]["range"] == doc["volume"]["range"]
    assert result.settings["device"] == doc["device"]
    mine = json.loads(result.to_json())
    doc.pop("timing_ms")
    mine.pop("timing_ms")
    assert mine == doc


def test_neghip_sweep_equals_cli(neghip_session, tmp_path):
    doc = cli_histogram([NEGHIP], tmp_path, "--tf", NEGHIP_TF, "--views", 8, "--pitch", 15)
    result = neghip_session.histogram(NEGHIP_TF, views=8, pitch=15)
    assert result.visibility.shape == (8, 32) and result.count.dtype == np.uint64
    assert_same_as_cli(result, doc)


@pytest.mark.parametrize("options", [
    dict(bins=48, interpolation="nearest", step=0.5),
    dict(bins=16, tf_entries=64, ert=0.05, ray_spacing=2.0, range=(10.0, 200.0)),
    dict(precision="float", bins=32),
])
def test_neghip_settings_equal_cli(neghip_session, tmp_path, options):
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        args += [flag, *value] if isinstance(value, tuple) else [flag, value]
    doc = cli_histogram([NEGHIP], tmp_path, "--tf", NEGHIP_TF, "--yaw", 33, "--pitch", -20, *args)
    result = neghip_session.histogram(NEGHIP_TF, views=[(33, -20)], **options)
    assert_same_as_cli(result, doc)


@pytest.mark.parametrize("relative", ["cthead/CThead.nhdr", "headsq_quarter_mri/headsq_quarter.nhdr"])
def test_shared_int16_volumes_equal_cli(tmp_path, relative):
    path = shared(relative)
    doc = cli_histogram([path], tmp_path, "--views", 3, "--ray-spacing", 4)
    result = vishist.Session(path).histogram(None, views=3, ray_spacing=4)
    assert_same_as_cli(result, doc)


def neghip_values():
    return vishist.volume(NEGHIP).to_array()


@pytest.mark.parametrize("dtype,transform", [
    (np.uint8, lambda v: v),
    (np.uint16, lambda v: v * 257),
    (np.int16, lambda v: v * 100 - 12000),
    (np.float32, lambda v: v * 0.37 - 5.0),
])
def test_numpy_voxel_types_equal_cli(tmp_path, dtype, transform):
    array = transform(neghip_values().astype(np.float64)).astype(dtype)
    raw = tmp_path / "volume.raw"
    array.tofile(raw)
    z, y, x = array.shape
    type_name = {np.uint8: "uint8", np.uint16: "uint16", np.int16: "int16", np.float32: "float32"}[dtype]
    doc = cli_histogram([raw, "--dims", x, y, z, "--type", type_name, "--spacing", 1, 1, 1.5], tmp_path,
                        "--tf", NEGHIP_TF, "--views", 2)
    session = vishist.Session(array, spacing=(1, 1, 1.5), name=str(raw))
    assert session.volume.type == type_name and session.volume.dims == [x, y, z]
    assert_same_as_cli(session.histogram(NEGHIP_TF, views=2), doc)


def test_non_contiguous_arrays_are_gathered():
    base = neghip_values()
    expected = vishist.Session(np.ascontiguousarray(base[::2, 1:, ::3])).histogram(NEGHIP_TF, views=2)
    strided = base[::2, 1:, ::3]
    assert not strided.flags.c_contiguous
    assert vishist.Session(strided).histogram(NEGHIP_TF, views=2).visibility.tolist() == expected.visibility.tolist()
    # A Fortran-ordered [x, y, z] array (nibabel's layout) is the same volume with order="xyz".
    xyz = np.asfortranarray(base.transpose(2, 1, 0))
    via_xyz = vishist.Session(xyz, order="xyz").histogram(NEGHIP_TF, views=2)
    full = vishist.Session(base).histogram(NEGHIP_TF, views=2)
    assert via_xyz.visibility.tolist() == full.visibility.tolist()
    # A byte-swapped array is rejected with the conversion to use.
    with pytest.raises(vishist.Error, match="native byte order"):
        vishist.volume(base.astype(">u2"))


def test_transfer_functions_from_dict_and_arrays(neghip_session):
    with open(NEGHIP_TF) as f:
        doc = json.load(f)
    from_file = neghip_session.histogram(NEGHIP_TF, views=[(10, 5)]).visibility
    from_dict = neghip_session.histogram(doc, views=[(10, 5)]).visibility
    assert from_dict.tolist() == from_file.tolist()
    x, alpha = zip(*doc["opacity"])
    from_pair = neghip_session.histogram((np.array(x), np.array(alpha)), views=[(10, 5)]).visibility
    from_rows = neghip_session.histogram(np.array(doc["opacity"]), views=[(10, 5)]).visibility
    assert from_pair.tolist() == from_file.tolist() and from_rows.tolist() == from_file.tolist()


def test_progress_blocks_equal_one_launch(neghip_session):
    seen = []
    blocks = neghip_session.histogram(NEGHIP_TF, views=20, progress=lambda done, total: seen.append((done, total)))
    one = neghip_session.histogram(NEGHIP_TF, views=20)
    assert seen[-1] == (20, 20) and len(seen) == 3
    assert blocks.visibility_sum.tolist() == one.visibility_sum.tolist()


def test_run_cache_within_stated_bound(neghip_session):
    tfs = [NEGHIP_TF, {"opacity": [[0, 0.3], [0.5, 0.0], [1, 1.0]]}, None]
    for tf in tfs:
        full = neghip_session.histogram(tf, views=4, pitch=10)
        cached = neghip_session.histogram(tf, views=4, pitch=10, run_cache=True)
        assert cached.count.tolist() == full.count.tolist()
        bound = 1e-12 * full.visibility_sum + 2.0 * full.count * 2.0 ** -43
        assert np.all(np.abs(cached.visibility_sum - full.visibility_sum) <= bound)
    assert neghip_session.cached_views >= 4
    many = neghip_session.histograms(tfs, view=(90, 10), run_cache=True)
    single = [neghip_session.histogram(tf, views=[(90, 10)], run_cache=True).visibility[0] for tf in tfs]
    assert many.shape == (3, 32)
    assert many.tolist() == [s.tolist() for s in single]


@pytest.mark.parametrize("dtype,transform", [
    (np.uint8, lambda v: v),
    (np.uint16, lambda v: v * 257),
    (np.int16, lambda v: v * 100 - 12000),
    (np.float32, lambda v: v * 0.37 - 5.0),
])
def test_contiguous_arrays_are_borrowed_not_copied(dtype, transform):
    array = np.ascontiguousarray(transform(neghip_values().astype(np.float64)).astype(dtype))
    borrowed = vishist.volume(array)
    copied = vishist.volume(array, copy=True)
    # No copy: the volume's voxels are the array's memory; the copying path has its own.
    assert borrowed.borrowed and borrowed.data_address == array.ctypes.data
    assert not copied.borrowed and copied.data_address != array.ctypes.data
    # The Volume keeps the array alive after the caller drops it.
    address = array.ctypes.data
    del array
    session = vishist.Session(borrowed)
    assert session.volume.data_address == address
    a = session.histogram(NEGHIP_TF, views=3, bins=32)
    b = vishist.Session(copied).histogram(NEGHIP_TF, views=3, bins=32)
    assert a.visibility_sum.tolist() == b.visibility_sum.tolist() and a.count.tolist() == b.count.tolist()
    assert a.ray_opacity_sum.tolist() == b.ray_opacity_sum.tolist()
    assert session.volume.to_array().tolist() == copied.to_array().tolist()


def test_borrowing_needs_x_fastest_memory():
    base = np.ascontiguousarray(neghip_values())
    assert not vishist.volume(base[:, ::2, :]).borrowed  # strided: gathered into a copy
    # A Fortran-ordered [x, y, z] array has the same memory layout (x fastest): borrowed too.
    xyz = np.asfortranarray(base.transpose(2, 1, 0))
    assert vishist.volume(xyz, order="xyz").borrowed and vishist.volume(xyz, order="xyz").data_address == xyz.ctypes.data
    assert not vishist.volume(xyz, order="zyx").borrowed
