"""vishist: visibility histograms for direct volume rendering, computed with OpenCL.

    import numpy as np, vishist
    session = vishist.Session(vishist.volume(np.load("ct.npy"), spacing=(1, 1, 2)))
    h = session.histogram({"opacity": [[0, 0], [1, 1]]}, views=72, bins=32, run_cache=True)
    h.visibility        # views x bins numpy array; h.visibility_sum, h.count, h.settings (dict)

See the README's "Use from Python" section.
"""
import json as _json

import numpy as _np

from ._vishist import (HISTOGRAM_SETTINGS, Cancelled, Device, Error, Histogram, HistogramSettings, OptimizeRequest,
                       Precision, RenderSettings, TransferFunction, View, Volume, devices, distance, goal, save_png,
                       view_sweep)
from . import _vishist

__all__ = ["Error", "Cancelled", "Volume", "TransferFunction", "View", "Device", "Session", "HistogramResult",
           "devices", "volume", "transfer_function", "distance", "goal", "save_png", "view_sweep", "HISTOGRAM_SETTINGS"]

_RENDER_KEYS = ("step", "ray_spacing", "tf_entries", "interpolation", "range", "background", "shading", "precision")


def volume(source, spacing=(1.0, 1.0, 1.0), order="zyx", name=None, copy=False, **raw):
    """A Volume from a file path (raw files take dims=, type=, spacing=, big_endian=, byte_skip=) or a 3D numpy
    array of uint8/uint16/int16/float32 indexed [z, y, x] (order="xyz" for [x, y, z] arrays such as nibabel's).
    A C-contiguous array is used in place, without a copy (the Volume keeps a reference to it; do not write to the
    array while the Volume or a Session over it lives, or pass copy=True); any other layout is gathered into a copy."""
    if isinstance(source, Volume):
        return source
    if isinstance(source, str):
        if raw:
            return Volume.load(source, dims=raw.get("dims"), type=raw.get("type", "uint8"), spacing=spacing,
                               big_endian=raw.get("big_endian", False), byte_skip=raw.get("byte_skip", 0))
        return Volume.load(source)
    if raw:
        raise Error("dims/type/big_endian/byte_skip are for raw files, not arrays")
    array = _np.asarray(source)
    if array.dtype.byteorder not in ("=", "|") and array.dtype.newbyteorder("=") != array.dtype:
        raise Error("volume arrays must be in native byte order (got %s); convert with .astype(%r)"
                    % (array.dtype.str, array.dtype.newbyteorder("=").str))
    return Volume.from_array(array, spacing=tuple(float(s) for s in spacing), order=order,
                             name=name or "<array>", copy=bool(copy))


def transfer_function(tf=None):
    """A TransferFunction from: None (the ramp alpha = x), a TF file path, a dict like the TF file
    ({"opacity": [[x, a], ...], "color": [[x, r, g, b], ...], "space": "normalized" | "data"}), an (x, alpha) pair
    of sequences, an N x 2 array of (x, alpha) rows, or a TransferFunction."""
    if tf is None:
        return TransferFunction.ramp()
    if isinstance(tf, TransferFunction):
        return tf
    if isinstance(tf, str):
        return TransferFunction.load(tf)
    out = TransferFunction()
    if isinstance(tf, dict):
        unknown = set(tf) - {"opacity", "color", "space", "source"}
        if unknown:
            raise Error("transfer function dict: unknown key(s) %s (known: opacity, color, space, source)"
                        % ", ".join(sorted(unknown)))
        if "opacity" not in tf:
            raise Error("transfer function dict needs \"opacity\": [[x, alpha], ...]")
        out.opacity = [tuple(float(v) for v in p) for p in tf["opacity"]]
        if "color" in tf:
            out.color = [tuple(float(v) for v in p) for p in tf["color"]]
        space = tf.get("space", "normalized")
        if space not in ("normalized", "data"):
            raise Error("transfer function dict: \"space\" must be \"normalized\" or \"data\" (got %r)" % (space,))
        out.data_space = space == "data"
        out.source = tf.get("source", "<dict>")
    else:
        if isinstance(tf, tuple) and len(tf) == 2:
            x, alpha = (_np.asarray(v, dtype=float).ravel() for v in tf)
        else:
            rows = _np.asarray(tf, dtype=float)
            if rows.ndim != 2 or rows.shape[1] != 2:
                raise Error("a transfer function array must be N x 2 (x, alpha) rows (got shape %s)" % (rows.shape,))
            x, alpha = rows[:, 0], rows[:, 1]
        if x.shape != alpha.shape:
            raise Error("transfer function: x and alpha differ in length (%d and %d)" % (x.size, alpha.size))
        out.opacity = list(zip(x.tolist(), alpha.tolist()))
        out.source = "<array>"
    out.validate()
    return out


def _settings(cls, keys, settings, overrides):
    merged = dict(settings or {})
    merged.update(overrides)
    out = cls()
    for key, value in merged.items():
        if key not in keys:
            raise Error("unknown setting %r (known: %s)" % (key, ", ".join(keys)))
        if key == "precision":
            if value not in ("double", "float"):
                raise Error("precision must be \"double\" or \"float\" (got %r)" % (value,))
            value = Precision.double if value == "double" else Precision.float
        elif key == "range" and value is not None:
            value = (float(value[0]), float(value[1]))
        elif key == "background":
            value = tuple(float(v) for v in value)
        setattr(out, key, value)
    return out


def _histogram_settings(settings, overrides):
    """HistogramSettings from a dict and keywords: the names of HISTOGRAM_SETTINGS (the CLI's options)."""
    merged = dict(settings or {})
    merged.update(overrides)
    return HistogramSettings(merged)


def _views(views, yaw, pitch):
    if views is None:
        return [View(yaw, pitch)]
    if isinstance(views, int):
        return view_sweep(views, pitch)
    out = []
    for v in views:
        out.append(v if isinstance(v, View) else View(*v))
    return out


class HistogramResult:
    """Histograms of one or more views: visibility, visibility_sum (views x bins, float64), count (uint64),
    views (list of (yaw, pitch)), settings (the histogram file's "settings", "volume" and "device" as a dict)."""

    def __init__(self, result):
        self._result = result
        per_view = result.views
        self.views = [(h.view.yaw, h.view.pitch) for h in per_view]
        self.visibility = _np.array([h.visibility for h in per_view])
        self.visibility_sum = _np.array([h.visibility_sum for h in per_view])
        self.count = _np.array([h.count for h in per_view], dtype=_np.uint64)
        self.ray_opacity_sum = _np.array([h.ray_opacity_sum for h in per_view])
        self.terminated_rays = _np.array([h.terminated_rays for h in per_view], dtype=_np.uint64)
        self.compute_ms = result.compute_ms
        doc = _json.loads(result.to_json())
        self.settings = dict(result.settings.to_dict(), **doc["settings"])
        self.settings.update(volume=doc["volume"], device=doc["device"])

    def to_json(self):
        """The histogram file `vishist histogram --json` writes (without timing)."""
        return self._result.to_json()

    def save_json(self, path):
        self._result.save_json(path)


class Session:
    """One volume on one OpenCL device. Keeps the device volume, compiled kernels, and per-view run caches (with
    run_cache=True), so repeated histograms of new TFs are fast. Calls release the GIL during device work."""

    def __init__(self, source, device=None, **volume_options):
        self._session = _vishist.Session(volume(source, **volume_options), device)

    @property
    def volume(self):
        return self._session.volume

    @property
    def device(self):
        return self._session.device

    @property
    def cached_views(self):
        return self._session.cached_views

    def histogram(self, tf=None, views=None, settings=None, yaw=0.0, pitch=0.0, progress=None, **overrides):
        """Visibility histograms of `views` (None: the view (yaw, pitch); an int V: the sweep of V yaws at pitch;
        or a list of (yaw, pitch)). Settings as a dict and/or keywords, the names of vishist.HISTOGRAM_SETTINGS with
        the CLI's defaults and checks (docs/cli.md): bins, tf_entries, step, ray_spacing, ert, interpolation, range,
        precision ("double"/"float"), run_cache, ... progress(done, total) may return False to cancel (raises
        vishist.Cancelled)."""
        s = _histogram_settings(settings, overrides)
        return HistogramResult(self._session.histogram(transfer_function(tf), _views(views, yaw, pitch), s, progress))

    def histograms(self, tfs, view=(0.0, 0.0), settings=None, **overrides):
        """Histograms (visibility, views x bins array) of many TFs at one view, in one batch."""
        s = _histogram_settings(settings, overrides)
        v = view if isinstance(view, View) else View(*view)
        hs = self._session.histograms([transfer_function(tf) for tf in tfs], v, s)
        return _np.array([h.visibility for h in hs]).reshape(len(hs), s.bins)

    def render(self, tf=None, view=(0.0, 0.0), size=None, settings=None, **overrides):
        """An H x W x 4 float32 image: RGB as `vishist render` composites it over the background, A = 1 - T."""
        s = _settings(RenderSettings, _RENDER_KEYS, settings, overrides)
        v = view if isinstance(view, View) else View(*view)
        return self._session.render(transfer_function(tf), v, None if size is None else tuple(size), s)

    def optimize(self, tf=None, goal=None, interval=(0.0, 1.0), scale=None, add=None, method="ga", view=(0.0, 0.0),
                 settings=None, progress=None, **options):
        """The TF search of docs/search.md. Options: metric, population, generations, excluded, elite, intervals,
        p_c, p_m, random_share, seed, factor (heuristic), and histogram settings. Returns an OptimizeResult
        (table, start/goal/result histograms, distances, evaluations, report_json, save_tf(path))."""
        r = OptimizeRequest()
        r.method = method
        r.start = transfer_function(tf)
        if goal is not None:
            r.goal = [float(g) for g in _np.asarray(goal, dtype=float).ravel()]
        r.interval = tuple(float(x) for x in interval)
        r.scale = scale
        r.add = add
        r.view = view if isinstance(view, View) else View(*view)
        search_keys = ("metric", "population", "generations", "excluded", "elite", "intervals", "p_c", "p_m",
                       "random_share", "seed", "factor")
        histogram_overrides = {}
        for key, value in options.items():
            if key in search_keys:
                setattr(r, key, value)
            else:
                histogram_overrides[key] = value
        r.settings = _histogram_settings(settings, histogram_overrides)
        return self._session.optimize(r, progress)
