"""fdaqc from Python: planar morphometry with FDA-QC (docs/python.md).

Elastic (SRVF) boundary registration, quasi-conformal interior maps (Linear Beltrami Solver),
morphing and clustering, computed by the same C++ code as the ``fdaqc`` command line: the same
plugins, the same strict configs and the same numbers. Results are dicts whose keys are the
field names of ``--json`` / ``summary.json``, with numpy arrays for the geometry.

Options are given as a config (a YAML file path or a dict with the layout of a run config) and
as keywords named after the config's top-level keys, e.g.::

    fdaqc.map(a, b, registrar={"type": "full_dp"}, dataset={"n_samples": 100})
    fdaqc.register(a, b, registrar="shift_sparse_dp", params={"max_step": 4})

They are read exactly like the CLI's ``--set key.path=value`` overrides, so an unknown key, a
wrong type or an unknown plugin raises ``ValueError`` (``fdaqc.ConfigError``) with the message
the CLI prints.
"""

import csv as _csv
import json as _json
import os as _os
import re as _re
import tempfile as _tempfile

import numpy as _np

from . import _fdaqc
from ._fdaqc import ConfigError, Error, FileError, InputError, SolverError

__version__ = _fdaqc.__version__

__all__ = [
    "Specimen", "load", "load_dataset", "register", "map", "morph", "run", "analyze", "cluster",
    "plugins", "resolved_config", "read_matrix", "Record", "Matrix", "Analysis", "Error",
    "ConfigError", "InputError", "FileError", "SolverError",
]

# The plugin slots of a run config: a keyword `registrar="full_dp"` means registrar.type.
_SLOTS = ("registrar", "mesher", "beltrami_solver", "overlap_corrector", "clusterer")
_YAML_WORDS = {"true", "false", "yes", "no", "on", "off", "null", "~", "y", "n"}


def _yaml_value(value):
    """The YAML text of one override value (flow style; JSON is YAML)."""
    if isinstance(value, _np.generic):
        value = value.item()
    if isinstance(value, str):
        if _re.fullmatch(r"[A-Za-z_][A-Za-z0-9_./#+-]*", value) and \
                value.lower() not in _YAML_WORDS:
            return value
        return _json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(_json.dumps(str(k)) + ": " + _yaml_value(v)
                               for k, v in value.items()) + "}"
    if isinstance(value, _os.PathLike):
        return _yaml_value(_os.fspath(value))
    if isinstance(value, (bool, int, float)) or value is None:
        return _json.dumps(value)
    raise TypeError("fdaqc: option value %r of type %s is not a YAML value"
                    % (value, type(value).__name__))


def _overrides(options, prefix=""):
    """Nested option dicts as the CLI's `--set key.path=value` overrides, leaf by leaf."""
    out = []
    for key, value in options.items():
        if not isinstance(key, str):
            raise TypeError("fdaqc: option keys must be strings, got %r" % (key,))
        path = prefix + key
        if not prefix and key in _SLOTS and isinstance(value, str):
            out.append(path + ".type=" + _yaml_value(value))
        elif isinstance(value, dict) and value:
            out.extend(_overrides(value, path + "."))
        else:
            out.append(path + "=" + _yaml_value(value))
    return out


def _config(config=None, set=None, **options):
    """A ConfigRequest: a YAML file, or a dict / keywords turned into overrides."""
    overrides = []
    path = ""
    name = "<command line>"
    if config is None:
        pass
    elif isinstance(config, (str, _os.PathLike)):
        path = _os.fspath(config)
    elif isinstance(config, dict):
        overrides += _overrides(config)
    else:
        raise TypeError("fdaqc: config must be a YAML file path or a dict, got %s"
                        % type(config).__name__)
    overrides += _overrides(options)
    if set is not None:
        if isinstance(set, str):
            set = [set]
        overrides += [str(s) for s in set]
    return _fdaqc.ConfigRequest(path, overrides, name)


class Record(dict):
    """A result record: a dict (keys are the `--json` field names) with attribute access."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __dir__(self):
        return list(self.keys()) + list(super().__dir__())

    def __repr__(self):
        scalars = ", ".join("%s=%r" % (k, v) for k, v in self.items()
                            if isinstance(v, (int, float, str, bool)) or v is None)
        return "%s(%s)" % (type(self).__name__, scalars)


class Registration(Record):
    """`fdaqc register --json`: distance (d_FDA), shift, rotation_deg, correspondence arrays
    (t, u, source, target), gamma (γ at the N+1 grid points i/N)."""


class Map(Record):
    """`fdaqc map --json` (summary.json) plus vertices, faces, mapped, mu (complex, per face),
    boundary_loop, landmark_vertices, correspondence, gamma, corrector_log."""


class Morph(Record):
    """The summary.json of `fdaqc morph` (frames, transitions records) plus frame_arrays
    (tau, vertices, boundary, mu per frame) and transition_arrays (area_change,
    rotation_change per face)."""


Specimen = _fdaqc.Specimen


def _specimen(spec, request):
    if isinstance(spec, Specimen):
        return spec
    if isinstance(spec, (str, _os.PathLike)):
        return _fdaqc.load_specimen(_os.fspath(spec), request)
    raise TypeError("fdaqc: a specimen is an fdaqc.Specimen or a file / manifest.csv#id, got %s"
                    % type(spec).__name__)


def load(spec, config=None, set=None, **options):
    """One specimen from an outline file, an image or ``manifest.csv#id`` (as the CLI's SOURCE),
    read with the config's dataset.loading options."""
    return _fdaqc.load_specimen(_os.fspath(spec), _config(config, set, **options))


def load_dataset(manifest, config=None, set=None, **options):
    """Every specimen of a manifest CSV, in manifest order."""
    return _fdaqc.load_dataset(_os.fspath(manifest), _config(config, set, **options))


def register(source, target, registrar=None, params=None, config=None, set=None, **options):
    """Elastic registration of two outlines, as ``fdaqc register SOURCE TARGET --json``.

    `registrar` names the plugin (default: the config's, shift_sparse_dp), `params` its options.
    """
    if registrar is not None or params is not None:
        slot = dict(options.get("registrar", {}))
        if registrar is not None:
            slot["type"] = registrar
        if params is not None:
            slot["params"] = params
        options["registrar"] = slot
    request = _config(config, set, **options)
    return Registration(_fdaqc.register_pair(_specimen(source, request),
                                             _specimen(target, request), request))


def map(source, target, config=None, set=None, out=None, **options):
    """The FDA-QC map source → target, as ``fdaqc map SOURCE TARGET --json``; with `out`, also
    the run folder of ``fdaqc map --out DIR`` (meshes, mu.csv, figures, summary.json)."""
    request = _config(config, set, **options)
    return Map(_fdaqc.map_pair(_specimen(source, request), _specimen(target, request), request,
                               "" if out is None else _os.fspath(out)))


def morph(source, target, steps=None, config=None, set=None, out=None, **options):
    """The FDA-QC morph source → target in `steps` steps (config morph.steps, default 5), as
    ``fdaqc morph``; with `out`, its run folder is kept (else a temporary one is used and no
    figures are drawn)."""
    if steps is not None:
        options.setdefault("morph", {})["steps"] = steps
    if out is None:
        options.setdefault("morph", {}).setdefault("figures", False)
        request = _config(config, set, **options)
        a, b = _specimen(source, request), _specimen(target, request)
        with _tempfile.TemporaryDirectory(prefix="fdaqc-morph-") as tmp:
            return Morph(_fdaqc.morph_pair(a, b, request, tmp))
    request = _config(config, set, **options)
    return Morph(_fdaqc.morph_pair(_specimen(source, request), _specimen(target, request), request,
                                   _os.fspath(out)))


def run(config, out, set=None, threads=None, **options):
    """Runs the task of a config (``fdaqc run CONFIG --out DIR``); returns the run folder.
    `threads` overrides the config's threads (0 = all cores)."""
    return _fdaqc.run(_config(config, set, **options), _os.fspath(out),
                      -1 if threads is None else int(threads))


def analyze(config, out, set=None, threads=None, **options):
    """The analyze task (``fdaqc analyze CONFIG --out DIR``): every ordered pair of the dataset,
    the metric matrices, β sweep, clusters, scores, PERMANOVA, MDS. Returns an Analysis."""
    options["task"] = "analyze"
    return Analysis(run(config, out, set=set, threads=threads, **options))


def cluster(boundary, interior=None, ids=None, labels=None, out=None, boundary_name="d_fda",
            interior_name="d_qc", non_bijective=None, config=None, set=None, threads=None,
            **options):
    """The clustering stage on given matrices (``fdaqc cluster``): `boundary` is the β = 1 term,
    `interior` the β = 0 term (n by n arrays, or Matrix objects), `ids` and `labels` one per row.
    `non_bijective`: (source, target) index pairs whose map kept flipped faces, or None when
    unknown. Returns an Analysis of the run folder `out`."""
    if out is None:
        raise TypeError("fdaqc.cluster: out (the run folder) is required")
    if isinstance(boundary, Matrix):
        ids = boundary.ids if ids is None else ids
        boundary = boundary.values
    if isinstance(interior, Matrix):
        if ids is not None and list(interior.ids) != list(ids):
            interior = interior.reorder(ids)
        interior = interior.values
    if ids is None or labels is None:
        raise TypeError("fdaqc.cluster: ids and labels are required")
    pairs = [] if non_bijective is None else [(int(s), int(t)) for s, t in non_bijective]
    _fdaqc.cluster(boundary, interior, [str(i) for i in ids], [str(l) for l in labels],
                   boundary_name, interior_name, pairs, non_bijective is not None,
                   _config(config, set, **options), _os.fspath(out),
                   -1 if threads is None else int(threads))
    return Analysis(out)


def plugins():
    """Every plugin family, plugin and option with its default (``fdaqc plugins --json``)."""
    return _fdaqc.plugins()


def resolved_config(config=None, set=None, **options):
    """The config with every default filled in (config.resolved.yaml), as YAML text."""
    return _fdaqc.resolved_config(_config(config, set, **options))


class Matrix:
    """A labelled square matrix of a run folder (matrices/*.csv): ids and an n by n array."""

    def __init__(self, ids, values):
        self.ids = list(ids)
        self.values = _np.asarray(values, dtype=float)

    def index(self, specimen_id):
        return self.ids.index(specimen_id)

    def __getitem__(self, pair):
        """m["a", "b"]: the entry of row a, column b."""
        i, j = pair
        return self.values[self.index(i), self.index(j)]

    def reorder(self, ids):
        at = [self.index(i) for i in ids]
        return Matrix(ids, self.values[_np.ix_(at, at)])

    def __repr__(self):
        return "Matrix(%d by %d)" % self.values.shape


def read_matrix(path):
    """A matrix CSV written by fdaqc (header id,<ids>); missing entries are NaN."""
    m = _fdaqc.read_matrix_csv(_os.fspath(path))
    return Matrix(m["ids"], m["values"])


def _read_table(path):
    """A CSV of a run folder as a list of dicts (numbers as float, others as text)."""
    def value(text):
        try:
            return float(text) if text != "" else float("nan")
        except ValueError:
            return text
    with open(path, newline="") as f:
        return [Record({k: value(v) for k, v in row.items()}) for row in _csv.DictReader(f)]


class Analysis:
    """The results of an analysis run folder: matrices (name → Matrix, from matrices/*.csv),
    and the tables pairs, beta_sweep, clusters, scores, permanova, mds (lists of records) when
    the run wrote them."""

    def __init__(self, folder):
        self.folder = _os.fspath(folder)
        self.matrices = {}
        mdir = _os.path.join(self.folder, "matrices")
        if _os.path.isdir(mdir):
            for name in sorted(_os.listdir(mdir)):
                if name.endswith(".csv"):
                    self.matrices[name[:-4]] = read_matrix(_os.path.join(mdir, name))

    def table(self, name):
        """Rows of <folder>/<name>.csv as records (FileNotFoundError if the run wrote none)."""
        return _read_table(_os.path.join(self.folder, name + ".csv"))

    def __getattr__(self, name):
        if name in ("pairs", "beta_sweep", "clusters", "scores", "permanova", "mds"):
            return self.table(name)
        raise AttributeError(name)

    def __repr__(self):
        return "Analysis(%r, matrices=%s)" % (self.folder, sorted(self.matrices))
