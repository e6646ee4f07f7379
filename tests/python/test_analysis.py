"""A small analysis from Python: four Kew leaves of two species."""
import csv
import os

import numpy as np
import pytest

import fdaqc
from conftest import KEW, ROOT

IDS = ["Acer_Palmatum_27", "Acer_Palmatum_118", "Betula_Pendula_339", "Betula_Pendula_415"]


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("analysis")
    with open(KEW, newline="") as f:
        rows = list(csv.DictReader(f))
    body = {r["id"]: r for r in rows}
    images = os.path.join(ROOT, "data", "kew_leaves")
    manifest = tmp / "manifest.csv"
    with open(manifest, "w", newline="") as f:
        out = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        out.writeheader()
        for i in IDS:
            row = dict(body[i])
            row["outline"] = os.path.join(images, row["outline"])
            out.writerow(row)
    config = {"dataset": {"manifest": str(manifest), "n_samples": 64,
                          "loading": {"image": {"open_radius": 3}}},
              "analysis": {"permutations": 99, "figures": False, "beta_steps": 10}}
    return config, tmp


def test_analysis_matrices(small):
    config, tmp = small
    an = fdaqc.analyze(config, out=tmp / "run", threads=2)
    d_fda, d_qc = an.matrices["d_fda_directed"], an.matrices["d_qc_directed"]
    assert d_fda.ids == IDS and d_qc.values.shape == (4, 4)
    assert np.all(np.diag(d_fda.values) == 0) and np.all(np.diag(d_qc.values) == 0)
    off = ~np.eye(4, dtype=bool)
    assert np.all(d_fda.values[off] > 0) and np.all((d_qc.values[off] > 0) &
                                                    (d_qc.values[off] < 1))
    # matrices/d_qc.csv is the symmetrised (D + D^T) / 2 of the directed matrix.
    np.testing.assert_allclose(an.matrices["d_qc"].values, (d_qc.values + d_qc.values.T) / 2,
                               rtol=0, atol=1e-15)
    # An entry i -> j (i < j, manifest order) of the directed D_FDA and D_QC is the registration
    # distance and the map's d_QC of that ordered pair (row = source); j -> i is mapped with
    # the inverse of that registration (registration.once_per_pair), so D_FDA is symmetric.
    leaves = fdaqc.load_dataset(config["dataset"]["manifest"], config=config)
    assert [s.id for s in leaves] == IDS
    assert d_fda["Acer_Palmatum_27", "Betula_Pendula_339"] == \
        fdaqc.register(leaves[0], leaves[2], config=config).distance
    assert d_qc["Acer_Palmatum_118", "Betula_Pendula_415"] == \
        fdaqc.map(leaves[1], leaves[3], config=config).d_qc
    np.testing.assert_array_equal(d_fda.values, d_fda.values.T)
    pairs = an.pairs
    assert len(pairs) == 12 and {"source", "target", "d_fda", "d_qc"} <= set(pairs[0])
    assert len(an.beta_sweep) == 11
    # The same run single-threaded gives the same matrices.
    an1 = fdaqc.analyze(config, out=tmp / "run1", threads=1)
    np.testing.assert_array_equal(an1.matrices["d_qc_directed"].values, d_qc.values)

    # The clustering stage on the matrices from Python reproduces the run's clusters.
    labels = [i.rsplit("_", 1)[0] for i in IDS]
    flagged = [(IDS.index(p["source"]), IDS.index(p["target"])) for p in pairs
               if p["flipped_faces"] > 0]
    again = fdaqc.cluster(d_fda, d_qc, labels=labels, out=tmp / "cluster", config=config,
                          non_bijective=flagged, threads=1)
    assert again.table("clusters") == an.table("clusters")
    assert again.beta_sweep == an.beta_sweep


def test_analysis_bad_config_writes_nothing(tmp_path, small):
    config, _ = small
    with pytest.raises(fdaqc.ConfigError, match="permutations"):
        fdaqc.analyze(config, out=tmp_path / "bad", analysis={"permutations": -1})
    assert not (tmp_path / "bad").exists()
