"""The exact solver from Python: exact rational targets, settings, the polish, CLI parity."""

import json
from fractions import Fraction

import numpy as np
import pytest

import formbench as fb


def rect_instance(robots, com=None, spacing=None):
    f = fb.Footprint.from_rectangles([[0, 0, 0.6, 0.3], [0.3, 0, 0.6, 0.6]])
    return fb.Instance(f, robots, com=com, spacing=spacing)


def test_single_robot_goes_to_the_com():
    # N = 1: the only balanced formation is the CoM itself; cost = L1 distance to it.
    inst = rect_instance([[0.1, 0.1]], com=(0.45, 0.2))
    r = fb.closest_balanced_formation(inst)
    assert r.status == "optimal" and r.certified
    assert r.objective == pytest.approx(0.35 + 0.1, abs=1e-12)
    assert r.exact_targets[0] == (Fraction(0.45), Fraction(0.2))


def test_exact_targets_are_fractions_and_balanced():
    scene = fb.generate_scene("table4", 5, 11)
    inst = scene.to_instance()
    r = fb.closest_balanced_formation(inst)
    assert r.status == "optimal" and r.certified and r.exact_feasible
    xs = [x for x, _ in r.exact_targets]
    ys = [y for _, y in r.exact_targets]
    assert all(isinstance(v, Fraction) for v in xs + ys)
    # The centroid equals the CoM exactly (the CoM's doubles are exact rationals).
    assert sum(xs) / 5 == Fraction(inst.com[0]) and sum(ys) / 5 == Fraction(inst.com[1])
    assert fb.exact_feasibility_violation(inst, r.exact_targets) == ""
    # Moving one target breaks exact feasibility, and the check says so.
    broken = list(r.exact_targets)
    broken[0] = (broken[0][0] + Fraction(1, 10**6), broken[0][1])
    assert "centroid" in fb.exact_feasibility_violation(inst, broken)
    np.testing.assert_allclose(r.targets, [[float(x), float(y)] for x, y in r.exact_targets])


def test_optimal_matches_cli(cli, tmp_path):
    for env, n, seed, extra in [("table4", 5, 2, {}), ("table4", 10, 3, {"spacing_facets": 8}),
                                ("E4", 3, 1, {"node_limit": 50})]:
        scene = fb.generate_scene(env, n, seed)
        path = tmp_path / "scene.json"
        cli.run("scene", "--env", env, "--n", n, "--seed", seed, "--out", path)
        args = []
        for k, v in extra.items():
            args += ["--" + k.replace("_", "-"), v]
        c = cli.json("optimal", "--instance", path, *args)
        p = fb.closest_balanced_formation(scene.to_instance(), **extra).to_dict()
        for k in ("status", "objective", "bound", "gap", "nodes", "lp_iterations", "certified",
                  "exact_feasible", "safe_bound", "n", "spacing", "s_load"):
            assert p.get(k) == c.get(k), k
        assert p["targets"].tolist() == c["targets"]
        assert [list(t) for t in p["exact_targets"]] == c["exact_targets"]


def test_no_certify_and_euclidean_match_cli(cli, tmp_path):
    scene = fb.generate_scene("table4", 3, 5)
    path = tmp_path / "scene.json"
    cli.run("scene", "--env", "table4", "--n", 3, "--seed", 5, "--out", path)
    c = cli.json("optimal", "--instance", path, "--no-certify", "--euclidean",
                 "--spacing-facets", 8)
    r = fb.closest_balanced_formation(scene.to_instance(), certify=False, euclidean=True,
                                      spacing_facets=8)
    assert not r.certified and r.certified == c["certified"]
    e = r.euclidean
    assert e["status"] == c["euclidean"]["status"] == "polished"
    assert e["objective"] == c["euclidean"]["objective"]
    assert e["lower_bound"] <= e["objective"] + 1e-9
    assert fb.euclidean_feasibility_problem(scene.to_instance(), e["targets"]) == ""


def test_settings_errors_are_the_clis(cli, tmp_path):
    scene = fb.generate_scene("table4", 3, 5)
    path = tmp_path / "scene.json"
    cli.run("scene", "--env", "table4", "--n", 3, "--seed", 5, "--out", path)
    for cli_opt, kw in [("--time-limit", {"time_limit": -1}),
                        ("--spacing-facets", {"spacing_facets": 4.5})]:
        message = cli.error("optimal", "--instance", path, cli_opt, list(kw.values())[0])
        with pytest.raises(ValueError) as e:
            fb.closest_balanced_formation(scene.to_instance(), **kw)
        assert str(e.value) == message
    with pytest.raises(ValueError, match="unknown solver setting 'time_limt'"):
        fb.closest_balanced_formation(scene.to_instance(), time_limt=3)
    names = [s["name"] for s in fb.milp_settings_table()]
    assert {"time_limit", "node_limit", "spacing_facets", "strong_branching"} <= set(names)


def test_node_limit_reports_incumbent_and_bound():
    scene = fb.generate_scene("table4", 10, 9)
    r = fb.closest_balanced_formation(scene.to_instance(), node_limit=1)
    assert r.status in ("node_limit", "optimal")
    if r.status == "node_limit":
        assert r.bound <= (r.objective if r.objective is not None else np.inf)


def test_lp_export_is_text():
    inst = rect_instance([[0.1, 0.1], [0.5, 0.5]])
    lp = fb.export_lp(inst)
    assert "Minimize" in lp or "minimize" in lp.lower()
    assert "ROWS" in fb.export_mps(inst)


def test_to_dict_is_json_serialisable():
    inst = rect_instance([[0.1, 0.1], [0.5, 0.5]])
    d = fb.closest_balanced_formation(inst).to_dict()
    d["targets"] = d["targets"].tolist()
    json.dumps(d)


def test_parallel_search_is_the_same_with_any_threads():
    # A scene with a tree (scene N = 15 seed 4 of bench-milp: E4, 2261 nodes sequentially).
    inst = fb.generate_scene("E4", 15, 4).to_instance()
    one = fb.closest_balanced_formation(inst, parallel_nodes=2, threads=1)
    two = fb.closest_balanced_formation(inst, parallel_nodes=2, threads=2)
    assert one.status == two.status == "optimal" and one.certified and two.certified
    assert (one.nodes, one.objective, one.safe_bound) == (two.nodes, two.objective, two.safe_bound)
    assert one.nodes > 100
    seq = fb.closest_balanced_formation(inst)
    assert abs(seq.objective - one.objective) <= 1e-8 * (1 + seq.objective)
    with pytest.raises(ValueError, match="threads"):
        fb.closest_balanced_formation(inst, threads=0)
