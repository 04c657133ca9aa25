"""The load model from Python: the paper's thresholds, the equal-load fact, CLI parity."""

import numpy as np
import pytest

import formbench as fb


def test_tau_s_reproduces_the_paper():
    paper = {3: 1.6049, 5: 1.2999, 10: 0.7954, 15: 0.5086, 20: 0.3374}
    for n, tau in paper.items():
        assert fb.success_threshold(n) == pytest.approx(tau, abs=5e-5)


def test_equal_loads_when_the_centroid_is_the_com():
    f = fb.Footprint.from_rectangles([[-1, -1, 1, 1]])
    robots = np.array([[0.5, 0.2], [-0.5, -0.2], [0.1, -0.6], [-0.1, 0.6]])
    com = robots.mean(axis=0)
    r = fb.evaluate_loads(f, com, robots)
    np.testing.assert_allclose(r["loads"], 0.25, atol=1e-12)
    assert r["success"] and r["strict_success"] and r["all_inside"]
    # Shift the CoM: loads become unequal (and still sum to ~1).
    r2 = fb.evaluate_loads(f, com + [0.2, 0.0], robots)
    assert r2["max_load_diff"] > 0.1
    assert r2["loads"].sum() == pytest.approx(1.0, abs=1e-6)


def test_no_robot_inside_gives_zero():
    f = fb.Footprint.from_rectangles([[0, 0, 1, 1]])
    r = fb.evaluate_loads(f, (0.5, 0.5), [[5, 5], [6, 6]])
    assert r["s_load"] == 0 and r["num_inside"] == 0 and not r["success"]


def test_loads_match_cli(cli, tmp_path):
    for env, n, seed in [("table4", 5, 3), ("E5", 10, 4)]:
        scene = fb.generate_scene(env, n, seed)
        path = tmp_path / "scene.json"
        cli.run("scene", "--env", env, "--n", n, "--seed", seed, "--out", path)
        c = cli.json("load", "--instance", path)
        p = fb.evaluate_loads(scene.footprint, scene.com, scene.starts)
        assert p["loads"].tolist() == c["loads"]
        assert p["inside"].tolist() == c["inside"]
        for k in ("s_load", "tau_s", "max_load_diff", "success", "strict_success", "num_inside"):
            assert p[k] == c[k], k
