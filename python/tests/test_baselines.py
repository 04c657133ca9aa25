"""Baselines and the harness's scorer from Python, against the CLI and a table4 study."""

import csv
import os

import numpy as np
import pytest

import formbench as fb


@pytest.mark.parametrize("method", ["random", "dud_em", "ccvt"])
def test_formation_matches_cli(cli, tmp_path, method):
    scene = fb.generate_scene("table4", 5, 4)
    path = tmp_path / "scene.json"
    cli.run("scene", "--env", "table4", "--n", 5, "--seed", 4, "--out", path)
    c = cli.json("formation", "--method", method, "--instance", path, "--seed", 9)
    p = fb.baseline_formation(method, fb.Instance.read(str(path)), seed=9)
    assert p["targets"].tolist() == c["targets"]
    assert p["s_load"] == c["s_load"] and p["success"] == c["success"]
    assert p["diagnostics"] == c["diagnostics"]
    assert fb.Footprint.contains(scene.footprint, p["targets"]).all()


def test_unknown_method_message_is_the_clis(cli, tmp_path):
    path = tmp_path / "scene.json"
    cli.run("scene", "--env", "table4", "--n", 3, "--seed", 1, "--out", path)
    message = cli.error("formation", "--method", "cvt", "--instance", path)
    with pytest.raises(ValueError) as e:
        fb.baseline_formation("cvt", fb.Instance.read(str(path)))
    assert str(e.value) == message


def test_scorer_and_seeds_match_a_table4_study(cli, tmp_path):
    out = tmp_path / "t4"
    cli.run("table4", "--methods", "random,ccvt", "--n", "3,5", "--runs", 2, "--seed", 3,
            "--out", out)
    with open(os.path.join(out, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8
    for row in rows:
        n, run = int(row["n"]), int(row["run"])
        seed = fb.derive_scene_seed(3, "table4", n, run)
        assert str(seed) == row["scene_seed"]
        scene = fb.generate_scene("table4", n, seed)
        method_seed = fb.derive_method_seed(seed, row["method"])
        formation = fb.baseline_formation(row["method"], scene, seed=method_seed)["targets"]
        s = fb.score_formation(scene, formation)
        assert s["status"] == row["solver_status"]
        assert repr(s["l1_cost"]) == row["l1_cost"] or float(row["l1_cost"]) == s["l1_cost"]
        assert float(row["s_load"]) == s["s_load"]
        assert (row["success"] == "1") == s["success"]


def test_score_refuses_wrong_robot_count():
    scene = fb.generate_scene("table4", 5, 1)
    with pytest.raises(ValueError, match="4 positions for a scene of N = 5"):
        fb.score_formation(scene, np.zeros((4, 2)))
