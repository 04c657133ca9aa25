#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets into fuzz/corpus/TARGET/ (run from the repository
root: /usr/bin/python3 fuzz/make_corpus.py). Seeds are valid files taken from the repository
(results/, tests/policy/fixtures/, bench/ci/) or written here in the same formats, plus a few
edge cases; findings of scripts/fuzz.sh are added by hand as fuzz/corpus/TARGET/finding-*.
Files already there are kept. Standard library only.

The run_record seeds are run files of two small studies (not written by this script):
  formbench table4 --methods random,dud_em --n 3 --runs 1 --out T4
  formbench table3 --policy scripted:load-feedback --envs E1 --n 3 --runs 2 --max-steps 30 --out T3
  cp T4/runs/00000000.json fuzz/corpus/run_record/table4_random.json   (and so on)"""
import json
import os
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "fuzz", "corpus")


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, (dict, list)):
        data = json.dumps(data)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def copy(target, name, src):
    with open(os.path.join(ROOT, src), "rb") as f:
        put(target, name, f.read())


def safetensors(tensors, metadata, dtype="F32", pad=True):
    """tensors: name -> (shape, list of floats); always stored little-endian as dtype."""
    fmt = {"F32": ("<f", 4), "F64": ("<d", 8), "F16": ("<e", 2)}
    header, data = {}, b""
    for name in sorted(tensors):
        shape, values = tensors[name]
        code, width = fmt.get(dtype, ("<f", 4))
        if dtype == "BF16":
            raw = b"".join(struct.pack("<f", v)[2:] for v in values)
        else:
            raw = b"".join(struct.pack(code, v) for v in values)
        header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [len(data), len(data) + len(raw)]}
        data += raw
    if metadata is not None:
        header["__metadata__"] = metadata
    h = json.dumps(header).encode()
    if pad:
        h += b" " * ((8 - len(h) % 8) % 8)
    return struct.pack("<Q", len(h)) + h + data


def tiny_policy_metadata(layout, n=2, hidden=None, activation="relu", physics=None):
    md = {"format": "formbench-policy/1", "n_agents": str(n), "activation": activation,
          "u_range": "1.0", "hidden_sizes": json.dumps(hidden or []), "obs_layout": json.dumps(layout)}
    if physics is not None:
        md["physics"] = json.dumps(physics)
    return md


SMALL_LAYOUT = {"fields": [{"field": "self_pos", "frame": "world"}, {"field": "s_load"}]}  # dim 3
PAPER_LAYOUT = {"fields": [
    {"field": "self_pos", "frame": "world"}, {"field": "self_vel", "frame": "local"},
    {"field": "self_load"}, {"field": "others", "frame": "local", "items": ["dpos", "load"]},
    {"field": "lidar", "rays": 12, "range": 0.35}, {"field": "footprint_rays", "rays": 12, "range": 1.4},
    {"field": "s_load"}]}
RICH_LAYOUT = {"fields": [
    {"field": "self_heading"}, {"field": "self_heading_vec"}, {"field": "self_ang_vel"},
    {"field": "self_inside"}, {"field": "com_rel", "frame": "local"},
    {"field": "others", "frame": "world", "items": ["dpos", "load", "dvel", "dist"]},
    {"field": "lidar", "rays": 3, "range": 0.5}, {"field": "footprint_rays", "rays": 1, "range": 2}]}
PHYSICS = {"dt": 0.1, "substeps": 2, "drag": 0.25, "collision_force": 100.0, "contact_margin": 0.001,
           "line_min_dist": 0.0004, "min_dist": 1e-06, "agent_mass": 1.0, "u_range": 0.5,
           "arena_half_size": 1.0, "rk4": False}


def main():
    # Instances (SPEC §3) and scenes.
    put("instance", "rects.json", {"footprint": {"rectangles": [[0, 0, 2, 1], [1, 0, 2, 3]]},
                                   "robots": [[0.5, 0.5], [1.5, 2.0], [1.5, 0.5]]})
    put("instance", "polygon_holes.json", {
        "footprint": {"polygon": {"outer": [[0, 0], [4, 0], [4, 4], [0, 4]],
                                  "holes": [[[1, 1], [2, 1], [2, 2], [1, 2]]]}},
        "com": [2.5, 2.5], "robots": [[0.5, 0.5], [3.5, 3.5], [3, 1], [0.5, 3]], "spacing": 0.1})
    put("instance", "closed_ring.json", {"footprint": {"polygon": {"outer": [[0, 0], [1, 0], [0, 1], [0, 0]]}},
                                         "robots": [[0.2, 0.2]]})
    put("instance", "outside_robot.json", {"footprint": {"rectangles": [[-1, -1, 1, 1]]},
                                           "com": [0.1, -0.1], "robots": [[5, 5], [0, 0]]})
    put("instance", "self_intersecting.json", {"footprint": {"polygon": {"outer": [[0, 0], [1, 1], [1, 0], [0, 1]]}},
                                               "robots": [[0.5, 0.2]]})
    put("instance", "big.json", {"footprint": {"rectangles": [[-1e9, -1e9, 1e9, 1e9]]}, "robots": [[1e9, -1e9]]})
    put("instance", "empty.json", "")
    put("instance", "dup_key.json", '{"robots": [[0,0]], "robots": [], "footprint": {"rectangles": [[0,0,1,1]]}}')
    for e in ("E1", "E5"):
        copy("instance", e + ".json", "results/scenes/%s.json" % e)
    for e in ("E1", "E2", "E3", "E4", "E5"):
        copy("scene", e + ".json", "results/scenes/%s.json" % e)
    put("scene", "obstacles.json", {
        "footprint": {"rectangles": [[-0.2, -0.2, 0.2, 0.2]]}, "robots": [[0.5, 0.5], [-0.5, 0.5]],
        "obstacles": [{"circle": {"center": [0.8, 0.8], "radius": 0.1}},
                      {"box": {"center": [-0.7, -0.7], "width": 0.2, "height": 0.1, "angle": 0.5}},
                      {"box": {"center": [0.5, 0.52], "width": 0.2, "height": 0.2}}],
        "env": "E3", "seed": 1, "agent_radius": 0.05, "headings": [0, 1]})

    # Safetensors weights files.
    copy("safetensors", "actor_2x16_tanh_n3.safetensors", "tests/policy/fixtures/actor_2x16_tanh_n3.safetensors")
    w = lambda o, i: ([o, i], [0.01 * ((k % 5) - 2) for k in range(o * i)])
    b = lambda o: ([o], [0.0] * o)
    one_layer = {"layers.0.weight": w(4, 3), "layers.0.bias": b(4)}
    put("safetensors", "tiny_f32.safetensors", safetensors(one_layer, tiny_policy_metadata(SMALL_LAYOUT)))
    put("safetensors", "tiny_f64.safetensors", safetensors(one_layer, tiny_policy_metadata(SMALL_LAYOUT), "F64"))
    put("safetensors", "tiny_f16.safetensors", safetensors(one_layer, tiny_policy_metadata(SMALL_LAYOUT, activation="tanh"), "F16"))
    put("safetensors", "tiny_bf16.safetensors", safetensors(one_layer, tiny_policy_metadata(SMALL_LAYOUT), "BF16", pad=False))
    two = {"layers.0.weight": w(5, 3), "layers.0.bias": b(5), "layers.1.weight": w(4, 5), "layers.1.bias": b(4)}
    put("safetensors", "two_layers_physics.safetensors",
        safetensors(two, tiny_policy_metadata(SMALL_LAYOUT, hidden=[5], physics=PHYSICS)))
    put("safetensors", "no_metadata.safetensors", safetensors(one_layer, None))
    put("safetensors", "header_only.safetensors", struct.pack("<Q", 2) + b"{}")
    put("safetensors", "truncated.safetensors", safetensors(one_layer, None)[:40])

    # Weights metadata (the target stores non-string values as their JSON text).
    put("weights_metadata", "fixture_n3.json", {
        "format": "formbench-policy/1", "n_agents": "3", "activation": "tanh", "u_range": "0.5",
        "hidden_sizes": "[16, 16]", "obs_layout": PAPER_LAYOUT, "physics": PHYSICS})
    put("weights_metadata", "small.json", {"format": "formbench-policy/1", "n_agents": "2",
                                           "activation": "relu", "u_range": "1", "hidden_sizes": [4],
                                           "obs_layout": SMALL_LAYOUT})
    put("weights_metadata", "rich.json", {"format": "formbench-policy/1", "n_agents": "2",
                                          "activation": "tanh", "u_range": "2", "hidden_sizes": [],
                                          "obs_layout": RICH_LAYOUT, "physics": {"substeps": 3, "rk4": True}})
    put("weights_metadata", "defaults.json", {"format": "formbench-policy/1", "n_agents": "1", "activation": "relu"})
    put("weights_metadata", "bad_n.json", {"format": "formbench-policy/1", "n_agents": "3abc"})

    # Observation layouts.
    put("obs_layout", "paper.json", PAPER_LAYOUT)
    put("obs_layout", "small.json", SMALL_LAYOUT)
    put("obs_layout", "rich.json", RICH_LAYOUT)
    put("obs_layout", "empty.json", {"fields": []})
    put("obs_layout", "bad_rays.json", {"fields": [{"field": "lidar", "rays": -1, "range": 0.35}]})

    # Gains of scripted:load-feedback.
    with open(os.path.join(ROOT, "policy/results/tune_load_feedback.json")) as f:
        tune = json.load(f)
    put("gains", "round1.json", tune["rounds"][0]["gains"])
    put("gains", "round_last.json", tune["rounds"][-1]["gains"])
    put("gains", "empty.json", {})
    put("gains", "one.json", {"k_com": 2.5})

    # study.json, run records, summaries, tolerances.
    copy("study", "table3.json", "results/table3/study.json")
    copy("study", "table4.json", "results/table4/study.json")
    copy("summary", "ci.json", "results/ci/summary.json")
    with open(os.path.join(ROOT, "results/ci/summary.json")) as f:
        s = json.load(f)
    s["metrics"] = s["metrics"][:2]
    put("summary", "two_cells.json", s)
    copy("tolerances", "ci.json", "bench/ci/tolerances.json")
    put("tolerances", "cell.json", {"default": {"abs": 0.1, "rel": 0.0},
                                    "metrics": {"random/table4/N=3/l1_mean": {"abs": 1, "rel": 0.5}}})
    put("tolerances", "empty.json", {})

    # Trajectories of `render trajectory`.
    put("trajectory", "two.json", {"trajectories": [[[0, 0], [0.1, 0.1], [0.2, 0.3]], [[0.5, -0.5]]]})
    put("trajectory", "empty_path.json", {"trajectories": [[], [[1, 1], [1, 1]]]})
    put("trajectory", "none.json", {"trajectories": []})

    # `formbench simulate` case files (policy/include/formbench/policy/vmas_case.h).
    put("simulate", "two_agents.json", {
        "name": "two", "note": "seed", "n": 2, "radius": 0.05, "steps": 3,
        "starts": [[0, 0], [0.08, 0]], "headings": [0, 3.14],
        "circles": [[0.3, 0.1, 0.1]], "boxes": [[-0.3, 0.2, 0.2, 0.1, 0.4]],
        "actions": [[[0.5, 0.1], [0.5, -0.1]], [[1, 0], [0, 1]], [[-0.2, 0.3], [0.9, 0]]],
        "lidar_rays": 4, "lidar_range": 0.35, "physics": PHYSICS})
    put("simulate", "defaults.json", {"n": 1, "steps": 1, "starts": [[0.5, 0.5]], "headings": [0],
                                      "actions": [[[0.3, 0.2]]]})
    put("simulate", "still.json", {"n": 3, "steps": 0, "starts": [[0, 0], [0, 0], [0.9, 0.9]],
                                   "headings": [0, 0, 1], "actions": [], "circles": [], "boxes": []})
    put("simulate", "arena_edge.json", {"n": 1, "steps": 2, "radius": 0.2, "starts": [[0.99, -0.99]],
                                        "headings": [-1], "actions": [[[5, 5]], [[-5, -5]]],
                                        "boxes": [[0.9, -0.9, 0.05, 0.05, 0]], "physics": {"substeps": 4}})


if __name__ == "__main__":
    main()
