# The Python keywords are the settings table's (vishist/histogram_settings.def): the CLI's options, checked alike.
import pytest

import vishist
from conftest import NEGHIP, NEGHIP_TF, cli_histogram, run_cli


def test_every_setting_but_the_api_ones_is_a_cli_option():
    help_text = run_cli("histogram", "--help")[1]
    assert "bins" in vishist.HISTOGRAM_SETTINGS and "precision" in vishist.HISTOGRAM_SETTINGS
    for name in vishist.HISTOGRAM_SETTINGS:
        option = "--" + name.replace("_", "-") + " "
        assert (option in help_text) == (name != "run_cache"), name


def test_settings_from_a_dict_and_back():
    s = vishist.HistogramSettings({"bins": 7, "interpolation": "nearest", "range": [1, 5], "precision": "float"})
    assert (s.bins, s.interpolation, s.range, s.precision) == (7, "nearest", (1.0, 5.0), vishist.Precision.float)
    d = s.to_dict()
    assert list(d) == list(vishist.HISTOGRAM_SETTINGS)
    assert d["precision"] == "float" and d["step"] == 1.0 and d["run_cache"] is False
    assert vishist.HistogramSettings({"precision": vishist.Precision.float}).precision == vishist.Precision.float


def test_bad_keywords_name_the_setting():
    with pytest.raises(vishist.Error, match=r"unknown setting 'binz' \(known: bins, tf_entries, "):
        vishist.HistogramSettings({"binz": 3})
    with pytest.raises(vishist.Error, match="--precision must be double or float, not 'half'"):
        vishist.HistogramSettings({"precision": "half"})
    with pytest.raises(vishist.Error, match="setting bins cannot take 'x'"):
        vishist.HistogramSettings({"bins": "x"})
    with pytest.raises(vishist.Error, match=r"range takes \(lo, hi\)"):
        vishist.HistogramSettings({"range": (1, 2, 3)})


def test_result_settings_hold_every_setting(neghip_session, tmp_path):
    result = neghip_session.histogram(NEGHIP_TF, views=[(10, 5)], bins=24, precision="float")
    for name in vishist.HISTOGRAM_SETTINGS:
        assert name in result.settings, name
    assert result.settings["bins"] == 24 and result.settings["precision"] == "float"
    doc = cli_histogram([NEGHIP], tmp_path, "--tf", NEGHIP_TF, "--yaw", 10, "--pitch", 5, "--bins", 24,
                        "--precision", "float")
    assert result.visibility[0].tolist() == doc["views"][0]["visibility"]
