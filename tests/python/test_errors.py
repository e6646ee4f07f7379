"""Bad input raises, with the CLI's one-line message where the CLI has one."""
import os

import numpy as np
import pytest

import fdaqc
from conftest import KEW, ROOT, SOURCE, TARGET, cli_error


def square(n=16, size=1.0):
    t = np.arange(n) / n
    # A square traced counter-clockwise with n points.
    side = np.minimum(np.floor(4 * t).astype(int), 3)
    s = 4 * t - side
    corners = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=float)
    return size * (corners[side] + s[:, None] * (corners[side + 1] - corners[side]))


def test_unknown_option_key_is_the_cli_message(cli, pair):
    expected = cli_error(cli, "register", SOURCE, TARGET, "--set", "registrar.params.max_stepp=4")
    with pytest.raises(ValueError) as e:
        fdaqc.register(*pair, params={"max_stepp": 4})
    assert isinstance(e.value, fdaqc.ConfigError)
    assert str(e.value) == expected
    assert "max_stepp" in expected


def test_unknown_plugin_is_the_cli_message(cli, pair):
    expected = cli_error(cli, "register", SOURCE, TARGET, "--registrar", "fulldp")
    with pytest.raises(ValueError) as e:
        fdaqc.register(*pair, registrar="fulldp")
    assert str(e.value) == expected and "valid choices" in expected


def test_wrong_type_and_out_of_range_are_the_cli_messages(cli, pair):
    expected = cli_error(cli, "map", SOURCE, TARGET, "--out", "/nonexistent/never-written",
                         "--set", "dataset.n_samples=3")
    with pytest.raises(ValueError) as e:
        fdaqc.map(*pair, dataset={"n_samples": 3})
    assert str(e.value) == expected
    expected = cli_error(cli, "map", SOURCE, TARGET, "--out", "/nonexistent/never-written",
                         "--set", "dataset.use_landmarks=maybe")
    with pytest.raises(ValueError) as e:
        fdaqc.map(*pair, config={"dataset": {"use_landmarks": "maybe"}})
    assert str(e.value) == expected


def test_unknown_top_level_key_raises(pair):
    with pytest.raises(fdaqc.ConfigError, match="bogus"):
        fdaqc.map(*pair, bogus=1)


def test_config_file_errors_name_the_file(tmp_path, pair):
    bad = tmp_path / "bad.yaml"
    bad.write_text("registrar: {type: fulldp}\n")
    with pytest.raises(ValueError, match=r"bad\.yaml:1:.*registrar\.type.*fulldp"):
        fdaqc.register(*pair, config=bad)
    with pytest.raises(OSError, match="cannot read"):
        fdaqc.register(*pair, config=tmp_path / "missing.yaml")
    with pytest.raises(TypeError):
        fdaqc.register(*pair, config=42)


def test_missing_files_and_ids():
    with pytest.raises(OSError, match="no-such-file.csv"):
        fdaqc.load(os.path.join(ROOT, "no-such-file.csv"))
    with pytest.raises(ValueError, match="Acer_Nonexistent"):
        fdaqc.load(KEW + "#Acer_Nonexistent")
    with pytest.raises(TypeError):
        fdaqc.register(3, 4)


@pytest.mark.parametrize("dtype", [np.float64, np.float32, np.int64, np.int32, np.uint16])
def test_real_dtypes_are_accepted(dtype):
    s = fdaqc.Specimen((square(32, 10)).astype(dtype), id="sq")
    assert s.outline.dtype == np.float64 and s.outline.shape == (32, 2)
    assert s.area == pytest.approx(100.0)


@pytest.mark.parametrize("array", [
    square().astype(complex), square().astype(bool), square().astype(str),
    np.array([[object(), object()]] * 16, dtype=object)])
def test_other_dtypes_are_type_errors(array):
    with pytest.raises(TypeError, match="outline"):
        fdaqc.Specimen(array, id="bad")


@pytest.mark.parametrize("shape", [(32,), (16, 3), (2, 16), (16, 2, 1), (0, 2)])
def test_wrong_shapes_are_value_errors(shape):
    with pytest.raises(ValueError, match="specimen 'bad'"):
        fdaqc.Specimen(np.zeros(shape), id="bad")


def test_outline_rules_of_the_loaders_apply():
    sq = square(32)
    nan = sq.copy()
    nan[5, 1] = np.nan
    with pytest.raises(ValueError, match="specimen 'x'.*point 5.*not finite"):
        fdaqc.Specimen(nan, id="x")
    with pytest.raises(ValueError, match="specimen 'x'"):
        fdaqc.Specimen(sq[:8], id="x")  # fewer than 16 points
    bowtie = sq.copy()
    bowtie[[8, 24]] = bowtie[[24, 8]]  # two crossing edges
    with pytest.raises(ValueError, match="specimen 'x'"):
        fdaqc.Specimen(bowtie, id="x")
    clockwise = fdaqc.Specimen(sq[::-1], id="cw")
    assert clockwise.outline_reversed and clockwise.area > 0
    with pytest.raises(ValueError, match="id"):
        fdaqc.Specimen(sq, id="")


def test_landmarks_are_checked():
    sq = square(32, 10)
    ok = fdaqc.Specimen(sq, landmarks=[[5.0, 5.0], [3, 6]], id="lm", landmark_names=["a", "b"])
    assert ok.landmarks.shape == (2, 2) and ok.landmark_names == ["a", "b"]
    with pytest.raises(ValueError, match="landmark"):
        fdaqc.Specimen(sq, landmarks=[[50.0, 5.0]], id="lm")  # outside
    with pytest.raises(ValueError, match="landmarks"):
        fdaqc.Specimen(sq, landmarks=[5.0, 5.0], id="lm")  # shape (2,)
    with pytest.raises(ValueError, match="landmark"):
        fdaqc.Specimen(sq, landmarks=[[np.nan, 5.0]], id="lm")  # missing
    with pytest.raises(ValueError, match="names"):
        fdaqc.Specimen(sq, landmarks=[[5.0, 5.0]], id="lm", landmark_names=["a", "b"])


def test_cluster_input_checks(tmp_path):
    with pytest.raises(ValueError, match="3 by 3"):
        fdaqc.cluster(np.zeros((2, 2)), ids=["a", "b", "c"], labels=["x", "x", "y"],
                      out=tmp_path / "c")
    with pytest.raises(TypeError, match="dtype"):
        fdaqc.cluster(np.zeros((2, 2), dtype=complex), ids=["a", "b"], labels=["x", "y"],
                      out=tmp_path / "c")
    with pytest.raises(ValueError, match="labels"):
        fdaqc.cluster(np.zeros((2, 2)), ids=["a", "b"], labels=["x"], out=tmp_path / "c")
