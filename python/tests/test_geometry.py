"""Geometry, scenes and SVG from Python, against independent oracles and the CLI."""

import json

import numpy as np
import pytest

import formbench as fb


def test_rectangle_union_area_and_containment():
    # Two overlapping rectangles: inclusion-exclusion gives the area independently.
    f = fb.Footprint.from_rectangles([[0, 0, 2, 1], [1, 0, 3, 2]])
    assert f.is_rectangle_union
    assert f.area == pytest.approx(2 + 4 - 1, abs=1e-12)
    inside = f.contains(np.array([[0.5, 0.5], [2.5, 1.5], [0.5, 1.5], [3.0, 2.0]]))
    assert inside.tolist() == [True, True, False, True]  # boundary counts as inside
    assert f.rectangles.shape == (2, 4)


def test_polygon_with_hole():
    outer = [[0, 0], [4, 0], [4, 4], [0, 4]]
    hole = [[1, 1], [2, 1], [2, 2], [1, 2]]
    f = fb.Footprint(outer, [hole])
    assert f.area == pytest.approx(16 - 1)
    assert not f.contains((1.5, 1.5))
    assert f.contains((3, 3))
    # The centroid of the square minus the hole, by moments: (16*2 - 1*1.5) / 15.
    cx, cy = f.centroid
    assert cx == pytest.approx((32 - 1.5) / 15) and cy == pytest.approx((32 - 1.5) / 15)
    assert f.distance((5, 2)) == pytest.approx(1.0)
    assert f.ray_cast((3, 3), (1, 0), 10) == pytest.approx(1.0)
    assert f.ray_cast((3, 3), (1, 0), 0.5) is None
    assert sum(fb.Footprint(p).area for p in f.convex_decomposition()) == pytest.approx(15)


def test_invalid_footprint_raises_value_error():
    with pytest.raises(ValueError, match="not simple|self-intersect"):
        fb.Footprint([[0, 0], [1, 1], [1, 0], [0, 1]])  # a bow tie
    with pytest.raises(fb.InputError):
        fb.Footprint([[0, 0], [1, 0], [1, 1]], [[[5, 5], [6, 5], [6, 6]]])  # hole outside


def test_scene_matches_cli(cli, tmp_path):
    for env, n, seed in [("E5", 5, 1), ("table4", 10, 7), ("E3", 3, 0)]:
        scene = fb.generate_scene(env, n, seed)
        out = tmp_path / f"{env}.json"
        cli.run("scene", "--env", env, "--n", n, "--seed", seed, "--out", out)
        assert scene.to_dict() == json.loads(out.read_text())
        again = fb.Scene.read(str(out))
        assert again.to_dict() == scene.to_dict()
        assert again.starts.shape == (n, 2)


def test_scene_svg_and_instance():
    scene = fb.generate_scene("E5", 5, 2)
    svg = scene.svg(title="E5")
    assert svg.lstrip().startswith("<svg") and svg.rstrip().endswith("</svg>")
    inst = scene.to_instance()
    assert inst.n == 5 and inst.spacing == pytest.approx(2 * scene.agent_radius)
    assert len(scene.footprint.holes) >= 1  # E5 has cavities


def test_instance_error_message_is_the_clis(cli, write_json):
    bad = {"footprint": {"rectangles": [[0, 0, 1, 1]]}, "robots": []}
    path = write_json("bad.json", bad)
    message = cli.error("load", "--instance", path)
    with pytest.raises(ValueError) as e:
        fb.Instance.from_dict(bad, source=path)
    assert str(e.value) == message
    with pytest.raises(ValueError) as e:
        fb.Instance.read(path)
    assert str(e.value) == message


def test_bad_env_message_is_the_clis(cli):
    message = cli.error("scene", "--env", "E9", "--n", "3")
    with pytest.raises(ValueError) as e:
        fb.generate_scene("E9", 3, 0)
    assert str(e.value) == message
