"""Maps and morphs with known answers, and thread safety of calls made without the GIL."""
import threading

import numpy as np
import pytest

import fdaqc


def ellipse(n=64):
    """A smooth star-shaped outline with no rotational symmetry (an ellipse would have one:
    its half-turn would be an equally good registration)."""
    t = 2 * np.pi * np.arange(n) / n
    r = 1 + 0.25 * np.cos(t) + 0.1 * np.sin(2 * t)
    return np.column_stack([2 * r * np.cos(t), r * np.sin(t)])


FAST = {"dataset": {"n_samples": 64}}


def test_registering_a_shape_to_a_scaled_rotated_copy_gives_distance_zero():
    a = fdaqc.Specimen(ellipse(), id="a")
    angle = np.deg2rad(30)
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    b = fdaqc.Specimen(3.0 * ellipse() @ rot.T + [5.0, -2.0], id="b")
    res = fdaqc.register(a, b, config=FAST)
    # d_FDA is invariant to translation, scale and rotation (docs/method.md §3).
    assert res.distance == pytest.approx(0.0, abs=1e-6)
    assert res.status == "success"


def test_map_onto_a_scaled_copy_is_conformal():
    a = fdaqc.Specimen(ellipse(), id="a")
    b = fdaqc.Specimen(2.0 * ellipse(), id="b")
    m = fdaqc.map(a, b, config=FAST)
    # f(z) = 2z is conformal: μ = 0 and every vertex goes to twice itself (linear functions are
    # discrete harmonic, so the LBS with μ = 0 reproduces them).
    assert m.d_fda == pytest.approx(0.0, abs=1e-6)
    assert m.max_abs_mu < 1e-6 and m.flipped_faces == 0 and m.bijective
    np.testing.assert_allclose(m.mapped, 2.0 * m.vertices, atol=1e-6)


def test_morph_onto_a_scaled_copy_grows_the_area_fourfold():
    a = fdaqc.Specimen(ellipse(), id="a")
    b = fdaqc.Specimen(2.0 * ellipse(), id="b")
    mo = fdaqc.morph(a, b, steps=4, config=FAST)
    assert [f["tau"] for f in mo.frames] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert len(mo.frame_arrays) == 5 and len(mo.transition_arrays) == 4
    first, last = mo.frame_arrays[0], mo.frame_arrays[-1]
    np.testing.assert_allclose(first["vertices"], mo.vertices, atol=1e-9)  # f_0 = identity
    np.testing.assert_allclose(last["vertices"], 2.0 * mo.vertices, atol=1e-6)  # f_1 = f
    ratio = np.prod([t["outline_area_ratio"] for t in mo.transitions])
    assert ratio == pytest.approx(4.0, rel=1e-6)
    for t in mo.transition_arrays:
        assert t["area_change"].shape == (len(mo.faces),)
        assert np.all(t["area_change"] > 1.0)  # every face grows at every step


def test_concurrent_calls_give_the_sequential_results(pair):
    sequential = [fdaqc.register(*pair).distance, fdaqc.register(pair[1], pair[0]).distance]
    got = [None, None]

    def work(k):
        a, b = pair if k == 0 else pair[::-1]
        got[k] = fdaqc.register(a, b).distance

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == sequential


def test_long_calls_release_the_gil(pair):
    """A Python thread keeps running while a map is computed: with the GIL held it could not
    take a single step until the call returned."""
    import time
    beats = []
    stop = threading.Event()

    def heartbeat():
        while not stop.is_set():
            beats.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=heartbeat)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    fdaqc.map(*pair, map={"figures": False})
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [b for b in beats if start < b < end]
    assert len(during) >= 5, "%d heartbeats in a %.2f s call" % (len(during), end - start)
