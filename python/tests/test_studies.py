"""`formbench scenes` and the `file:PATH` method: formations from another simulator, scored and
tabulated like built-in methods; mismatched files refused with exit 2."""

import csv
import json
import os

import numpy as np
import pytest

import formbench as fb


def read_rows(directory):
    with open(os.path.join(directory, "runs.csv")) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def table4_scenes(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("scenes") / "t4"
    cli.run("scenes", "--table4", "--n", "3,5", "--runs", 3, "--seed", 5, "--out", out)
    return str(out)


def test_scene_set_is_the_studys(table4_scenes, cli):
    runs = fb.read_scene_set(table4_scenes)
    assert [(r.n, r.run) for r in runs] == [(n, k) for n in (3, 5) for k in range(3)]
    for r in runs:
        assert r.scene_seed == fb.derive_scene_seed(5, "table4", r.n, r.run)
        assert r.scene.to_dict() == fb.generate_scene("table4", r.n, r.scene_seed).to_dict()
    # Scene files are instances: the CLI solves them as they are.
    assert cli.json("optimal", "--instance", runs[0].path)["status"] == "optimal"


def test_scenes_refuses_existing_dir_and_bad_options(table4_scenes, cli, tmp_path):
    assert "already exists" in cli.error("scenes", "--table4", "--out", table4_scenes)
    assert "exactly one of" in cli.error("scenes", "--out", tmp_path / "x")
    cli.error("scenes", "--table3", "--envs", "E9", "--out", tmp_path / "y")
    assert not os.path.exists(tmp_path / "x") and not os.path.exists(tmp_path / "y")


def ccvt_entries(runs):
    """The formations the ccvt baseline makes in the study, computed through the package."""
    entries = []
    for r in runs:
        seed = fb.derive_method_seed(r.scene_seed, "ccvt")
        f = fb.baseline_formation("ccvt", r.scene, seed=seed)["targets"]
        entries.append(fb.formation_entry(r, f))
    return entries


def test_file_method_scores_like_the_builtin(table4_scenes, cli, tmp_path):
    path = str(tmp_path / "ccvt.json")
    fb.write_formations(path, ccvt_entries(fb.read_scene_set(table4_scenes)), simulator="pytest")
    out = tmp_path / "study"
    cli.run("table4", "--methods", f"ccvt,file:{path}", "--n", "3,5", "--runs", 3, "--seed", 5,
            "--out", out)
    rows = read_rows(out)
    builtin = [r for r in rows if r["method"] == "ccvt"]
    mine = [r for r in rows if r["method"] == f"file:{path}"]
    assert len(builtin) == len(mine) == 6
    for a, b in zip(builtin, mine):
        for k in ("n", "run", "scene_seed", "s_load", "success", "l1_cost", "l1_bound",
                  "solver_status", "max_load_diff"):
            assert a[k] == b[k], k
    summary = json.load(open(out / "summary.json"))
    assert f"file:{path}" in json.dumps(summary)


def write_variant(tmp_path, entries, name):
    path = str(tmp_path / name)
    fb.write_formations(path, entries)
    return path


@pytest.mark.parametrize("case", ["missing", "extra", "robots", "seed", "duplicate"])
def test_file_method_refuses_mismatches(table4_scenes, cli, tmp_path, case):
    entries = ccvt_entries(fb.read_scene_set(table4_scenes))
    if case == "missing":
        entries.pop(2)
        expect = "no formation for run (env table4, n 3, run 2)"
    elif case == "extra":
        e = dict(entries[0])
        e["run"] = 7
        entries.append(e)
        expect = "is not part of this table4 study (extra run)"
    elif case == "robots":
        entries[4]["formation"] = entries[4]["formation"][:-1]
        expect = "has 4 positions for N = 5"
    elif case == "seed":
        entries[0]["scene_seed"] += 1
        expect = "scene_seed"
    else:
        entries.append(dict(entries[1]))
        expect = "appears twice"
    path = write_variant(tmp_path, entries, f"{case}.json")
    out = tmp_path / "study"
    message = cli.error("table4", "--methods", f"ccvt,file:{path}", "--n", "3,5", "--runs", 3,
                        "--seed", 5, "--out", out)
    assert expect in message and path in message
    assert not os.path.exists(out)


def test_file_method_refuses_another_study_seed(table4_scenes, cli, tmp_path):
    path = write_variant(tmp_path, ccvt_entries(fb.read_scene_set(table4_scenes)), "f.json")
    message = cli.error("table4", "--methods", f"file:{path}", "--n", "3,5", "--runs", 3,
                        "--seed", 6, "--out", tmp_path / "s")
    assert "made for another --seed?" in message


def test_table3_with_success_steps(cli, tmp_path):
    out = tmp_path / "t3scenes"
    cli.run("scenes", "--table3", "--envs", "E1,E4", "--n", 3, "--runs", 3, "--seed", 2,
            "--max-steps", 200, "--out", out)
    runs = fb.read_scene_set(str(out))
    assert len(runs) == 6 and all(r.max_steps == 200 for r in runs)
    # Roll the scenes out in "another simulator": here the package's C++ loop.
    episodes = fb.run_episodes([r.scene for r in runs], fb.Policy("scripted:load-feedback"),
                               max_steps=200)
    entries = [fb.formation_entry(r, e["final_positions"],
                                  success_step=e["success_step"] if e["success"] else None,
                                  steps=e["steps"]) for r, e in zip(runs, episodes)]
    path = write_variant(tmp_path, entries, "rollouts.json")
    ref, mine = tmp_path / "ref", tmp_path / "mine"
    common = ["--envs", "E1,E4", "--n", 3, "--runs", 3, "--seed", 2, "--max-steps", 200]
    cli.run("table3", "--policy", "scripted:load-feedback", *common, "--out", ref)
    cli.run("table3", "--policy", f"file:{path}", *common, "--out", mine)
    for a, b in zip(read_rows(ref), read_rows(mine)):
        for k in ("env", "run", "scene_seed", "success", "s_load", "reached", "success_step",
                  "steps"):
            assert a[k] == b[k], k
    # Without steps, table3 refuses the file.
    bare = write_variant(tmp_path, [fb.formation_entry(r, e["final_positions"])
                                    for r, e in zip(runs, episodes)], "bare.json")
    message = cli.error("table3", "--policy", f"file:{bare}", *common, "--out", tmp_path / "x")
    assert "table3 needs" in message


def test_readme_worked_example(cli, tmp_path):
    """The README's example script is python/examples/ring_formation.py, and its commands work
    (at a smaller scale)."""
    import subprocess
    import sys
    from conftest import ROOT
    readme = open(os.path.join(ROOT, "README.md")).read()
    section = readme[readme.index("## Results from any simulator"):]
    block = section[section.index("```python\n") + len("```python\n"):]
    block = block[:block.index("```")]
    script = os.path.join(ROOT, "python", "examples", "ring_formation.py")
    text = open(script).read()
    body = text[text.index('"""', 3) + 4:]  # without the module docstring
    assert block.strip() == body.strip()
    scenes, ring, out = tmp_path / "s", tmp_path / "ring.json", tmp_path / "t"
    cli.run("scenes", "--table4", "--n", "3,5", "--runs", 2, "--seed", 1, "--out", scenes)
    env = dict(os.environ)
    p = subprocess.run([sys.executable, script, str(scenes), str(ring)], capture_output=True,
                       text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("S_load") == 4
    cli.run("table4", "--methods", f"random,file:{ring}", "--n", "3,5", "--runs", 2, "--seed", 1,
            "--out", out)
    table = open(out / "table.md").read()
    assert "ring.json" in table or "file" in table
