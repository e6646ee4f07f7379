"""The module gives the CLI's numbers: the same inputs through `fdaqc ... --json` and through
Python must agree exactly (both print doubles with round-trip precision)."""
import csv
import json
import os

import numpy as np
import pytest

import fdaqc
from conftest import SOURCE, TARGET, cli_error, cli_json

TIMES = {"time_ms", "mesh_source_ms", "mesh_target_ms", "mesh_ms", "registration_ms",
         "lbs_prepare_ms", "map_ms"}


def test_register_matches_cli_json(cli, pair):
    ref = cli_json(cli, "register", SOURCE, TARGET, "--json")
    res = fdaqc.register(*pair)
    assert set(ref) == set(res) - {"gamma", "target_outline"}
    for key, value in ref.items():
        if key in TIMES or key == "correspondence":
            continue
        assert res[key] == value, key
    corr = ref["correspondence"]
    assert len(corr) == res.n_samples == 200
    np.testing.assert_array_equal(res.correspondence["t"], [c["t"] for c in corr])
    np.testing.assert_array_equal(res.correspondence["u"], [c["u"] for c in corr])
    np.testing.assert_array_equal(res.correspondence["source"], [c["source"] for c in corr])
    np.testing.assert_array_equal(res.correspondence["target"], [c["target"] for c in corr])
    # γ is a warp of [0, 1]: γ(0) = 0, γ(1) = 1, non-decreasing (docs/method.md §3.2).
    assert res.gamma[0] == 0.0 and res.gamma[-1] == 1.0
    assert np.all(np.diff(res.gamma) >= 0)


def test_register_with_plugin_options_matches_cli(cli, pair):
    ref = cli_json(cli, "register", SOURCE, TARGET, "--json", "--registrar", "full_dp",
                   "--set", "dataset.n_samples=64")
    res = fdaqc.register(*pair, registrar="full_dp", dataset={"n_samples": 64})
    assert res.registrar == "full_dp" and res.n_samples == 64
    assert res.distance == ref["distance"] and res.shift == ref["shift"]


def test_map_matches_cli_json_and_files(cli, pair, tmp_path):
    # Without figures (the slow part); meshes, mu.csv and summary.json are still written.
    ref = cli_json(cli, "map", SOURCE, TARGET, "--json", "--out", str(tmp_path / "cli"),
                   "--set", "map.figures=false")
    res = fdaqc.map(*pair, out=tmp_path / "py", map={"figures": False})
    assert not (tmp_path / "py" / "figures").exists()
    assert (tmp_path / "py" / "mapped_mesh.ply").exists()
    for key, value in ref.items():
        if key not in TIMES:
            assert res[key] == value, key
    with open(tmp_path / "py" / "summary.json") as f:
        written = json.load(f)
    assert {k: v for k, v in written.items() if k not in TIMES} == \
        {k: v for k, v in ref.items() if k not in TIMES}
    # μ per face: the CLI's mu.csv (shortest round-trip text) and the array agree exactly.
    with open(tmp_path / "cli" / "mu.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(res.mu) == res.n_faces == len(res.faces)
    np.testing.assert_array_equal(res.mu.real, [float(r["mu_re"]) for r in rows])
    np.testing.assert_array_equal(res.mu.imag, [float(r["mu_im"]) for r in rows])
    assert res.vertices.shape == res.mapped.shape == (res.n_vertices, 2)
    assert res.faces.min() == 0 and res.faces.max() == res.n_vertices - 1
    # d_QC is the mean |μ| of the final map (paper eq. dqc).
    assert res.d_qc == pytest.approx(np.mean(np.abs(res.mu)), rel=1e-12)
    # The map keeps the boundary correspondence: boundary vertex i goes to target point i.
    np.testing.assert_allclose(res.mapped[res.boundary_loop], res.correspondence["target"],
                               atol=1e-9)


def test_plugins_match_cli_json(cli):
    assert fdaqc.plugins() == cli_json(cli, "plugins", "--json")


def test_numpy_specimen_gives_the_loaded_specimens_numbers(pair):
    a, b = pair
    a2 = fdaqc.Specimen(a.outline, id=a.id)
    b2 = fdaqc.Specimen(b.outline.astype(np.float64), id=b.id)
    np.testing.assert_array_equal(a2.outline, a.outline)
    r1, r2 = fdaqc.register(a, b), fdaqc.register(a2, b2)
    assert r1.distance == r2.distance and r1.shift == r2.shift


def test_resolved_config_fills_defaults():
    text = fdaqc.resolved_config(registrar="full_dp")
    assert "full_dp" in text and "n_samples: 200" in text


def test_a_relative_manifest_keyword_is_read_from_the_current_folder(monkeypatch):
    # As the CLI's --set: a file path typed by the user is relative to where they are, not to
    # the config file (configs/experiments/data/... does not exist).
    from conftest import ROOT
    monkeypatch.chdir(ROOT)
    text = fdaqc.resolved_config("configs/experiments/tiny_map.yaml",
                                 dataset={"manifest": "data/mpeg7/manifest.csv"})
    wanted = os.path.join(ROOT, "data", "mpeg7", "manifest.csv")
    assert "manifest: " + wanted in text
    # Inside the config file the same path is relative to the file.
    text = fdaqc.resolved_config("configs/experiments/tiny_map.yaml")
    assert "manifest: " + wanted in text
