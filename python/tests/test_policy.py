"""Policies, evaluation and the VecEnv from Python: PyTorch fixtures, the CLI and the C++ loop."""

import json
import os
import threading

import numpy as np
import pytest

import formbench as fb


def fixture(fixtures, name):
    return os.path.join(fixtures, name)


def test_act_matches_pytorch_fixture(fixtures):
    # tests/policy/fixtures/make_fixtures.py recorded PyTorch's actions for these observations.
    ref = json.load(open(fixture(fixtures, "actor_2x16_tanh_n3.json")))
    pol = fb.Policy(fixture(fixtures, "actor_2x16_tanh_n3.safetensors"))
    assert pol.team_size == 3 and pol.metadata["activation"] == "tanh"
    obs = np.array(ref["obs"], dtype=np.float32)
    act = pol.act(obs)
    assert act.shape == (len(obs), 2) and act.dtype == np.float32
    np.testing.assert_allclose(act, np.array(ref["actions"]), atol=1e-5)
    # Batched [envs, agents, dim] gives the same rows.
    batched = pol.act(obs.reshape(-1, 3, obs.shape[1]))
    np.testing.assert_array_equal(batched.reshape(-1, 2), act)


def test_act_matches_cli(cli, fixtures, write_json):
    ref = json.load(open(fixture(fixtures, "actor_3x512_relu_n5.json")))
    weights = fixture(fixtures, "actor_3x512_relu_n5.safetensors")
    path = write_json("obs.json", {"obs": ref["obs"]})
    c = cli.json("act", "--policy", weights, "--obs", path)
    p = fb.Policy(weights).act(np.array(ref["obs"], dtype=np.float32))
    assert p.tolist() == c["actions"]


def test_policy_errors_are_the_clis(cli, tmp_path, write_json):
    missing = str(tmp_path / "nope.safetensors")
    message = cli.error("act", "--policy", missing, "--obs", write_json("o.json", {"obs": [[0]]}))
    with pytest.raises(ValueError) as e:
        fb.Policy(missing)
    assert str(e.value) == message
    with pytest.raises(ValueError, match="unknown scripted controller"):
        fb.Policy("scripted:nope")


@pytest.mark.parametrize("spec", ["scripted:load-feedback", "actor_2x16_tanh_n3.safetensors"])
def test_evaluate_matches_cli(cli, fixtures, spec):
    if not spec.startswith("scripted:"):
        spec = fixture(fixtures, spec)
    c = cli.json("eval", "--policy", spec, "--env", "E3", "--n", 3, "--runs", 6, "--seed", 2,
                 "--max-steps", 120, "--jobs", 2)
    p = fb.evaluate(spec, "E3", 3, runs=6, seed=2, max_steps=120, jobs=1)
    for k in ("sr", "mes", "mean_return", "collisions_per_episode", "physics", "controller"):
        assert p[k] == c[k], k
    for pe, ce in zip(p["episodes"], c["episodes"]):
        assert pe["trajectory_hash"] == ce["trajectory_hash"]
        assert pe["final_positions"].tolist() == ce["final_positions"]


def run_vec_env(policy, env, n, num_envs, seed, max_steps):
    venv = fb.VecEnv(env=env, n=n, num_envs=num_envs, seed=seed, max_steps=max_steps,
                     auto_reset=False, layout=policy)
    obs = venv.reset()
    policy.reset([seed + e for e in range(num_envs)], n)
    step = 0
    while not (venv.terminated | venv.truncated).all():
        obs, rewards, terminated, truncated, info = venv.step(policy.act(obs, step))
        step += 1
    return venv


@pytest.mark.parametrize("spec", ["scripted:load-feedback", "actor_2x16_tanh_n3.safetensors"])
def test_vec_env_reproduces_the_cpp_loop(fixtures, spec):
    if not spec.startswith("scripted:"):
        spec = fixture(fixtures, spec)
    n, num_envs, seed, max_steps = 3, 8, 5, 150
    scenes = [fb.generate_scene("E4", n, seed + e) for e in range(num_envs)]
    ref = fb.run_episodes(scenes, fb.Policy(spec), max_steps=max_steps)
    venv = run_vec_env(fb.Policy(spec), "E4", n, num_envs, seed, max_steps)
    info = venv.info
    for e, r in enumerate(ref):
        assert venv.frozen(e)
        assert info["final_seed"][e] == r["seed"]
        assert info["final_steps"][e] == r["steps"]
        assert info["final_success_step"][e] == r["success_step"]
        assert info["final_return"][e] == r["return"]  # bit for bit: same terms, same order
        np.testing.assert_array_equal(info["final_positions"][e], r["final_positions"])
    assert any(r["success"] for r in ref) or spec.endswith(".safetensors")


def test_vec_env_buffers_are_views_and_shapes(fixtures):
    venv = fb.VecEnv(env="E3", n=5, num_envs=150, seed=0)
    obs = venv.reset()
    assert obs.shape == (150, 5, 3 * 5 + 27) and obs.dtype == np.float32
    assert not obs.flags.writeable and not obs.flags.owndata
    actions = np.zeros((150, 5, 2), dtype=np.float32)
    obs2, rewards, terminated, truncated, info = venv.step(actions)
    assert obs2 is obs  # the same view, updated in place: no copy per step
    assert rewards.shape == (150, 5) and rewards.dtype == np.float32
    assert terminated.shape == (150,) and terminated.dtype == np.bool_
    assert info["loads"].shape == (150, 5) and info["positions"].shape == (150, 5, 2)
    assert (info["steps"] == 1).all()
    # Rewards are the paper's per-agent terms: S_load is in every agent's reward.
    np.testing.assert_allclose(rewards.mean(axis=1), info["episode_return"], rtol=1e-6, atol=1e-6)
    # The views outlive the environment.
    del venv
    assert np.isfinite(obs).all()
    # Scenes are the CLI's (formbench eval --seed 0 run e).
    venv = fb.VecEnv(env="E3", n=5, num_envs=3, seed=7)
    assert venv.scene(2).to_dict() == fb.generate_scene("E3", 5, 9).to_dict()
    np.testing.assert_array_equal(venv.info["positions"][1], fb.generate_scene("E3", 5, 8).starts)


def test_vec_env_auto_reset_uses_fresh_seeds():
    venv = fb.VecEnv(env="E1", n=3, num_envs=4, seed=100, max_steps=3)
    venv.reset()
    zeros = np.zeros((4, 3, 2), dtype=np.float32)
    for _ in range(2):
        _, _, _, truncated, info = venv.step(zeros)
        assert not truncated.any()
    _, _, terminated, truncated, info = venv.step(zeros)
    assert truncated.all() and not terminated.any()
    assert info["final_seed"].tolist() == [100, 101, 102, 103]
    assert info["episode_seed"].tolist() == [104, 105, 106, 107]
    assert (info["steps"] == 0).all() and (info["final_steps"] == 3).all()
    np.testing.assert_array_equal(info["positions"][0], fb.generate_scene("E1", 3, 104).starts)


def test_vec_env_bad_input():
    venv = fb.VecEnv(env="E2", n=3, num_envs=2, seed=0)
    with pytest.raises(ValueError, match=r"actions: expected shape \(2, 3, 2\)"):
        venv.step(np.zeros((2, 3)))
    bad = np.zeros((2, 3, 2))
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match=r"actions\[1, 2\] is not finite"):
        venv.step(bad)
    with pytest.raises(ValueError, match="physics.dt is out of range"):
        fb.VecEnv(env="E2", n=3, num_envs=2, physics={"dt": -1})
    with pytest.raises(ValueError, match="unknown physics setting 'dtt'"):
        fb.VecEnv(env="E2", n=3, num_envs=2, physics={"dtt": 1})
    with pytest.raises(ValueError, match="env must be one of E1..E5"):
        fb.VecEnv(env="table4", n=3, num_envs=2)
    with pytest.raises(ValueError, match="unknown key 'r_win'"):
        fb.VecEnv(env="E2", n=3, num_envs=2, rewards={"r_win": 1})


def test_physics_settings_change_the_dynamics():
    defaults = fb.physics_defaults()
    assert defaults["dt"] == 0.1 and defaults["drag"] == 0.25
    a = fb.VecEnv(env="E1", n=3, num_envs=2, seed=1)
    b = fb.VecEnv(env="E1", n=3, num_envs=2, seed=1, physics={"dt": 0.05, "rk4": False})
    assert b.physics["dt"] == 0.05 and not b.physics["rk4"]
    act = np.full((2, 3, 2), 0.5, dtype=np.float32)
    a.step(act)
    b.step(act)
    assert not np.array_equal(a.info["positions"], b.info["positions"])


def test_step_releases_the_gil():
    # Two environments stepped from two threads at once finish with the same numbers as one
    # after the other (the GIL is released inside step, so they genuinely overlap).
    def run(out):
        venv = fb.VecEnv(env="E3", n=5, num_envs=40, seed=3, max_steps=50)
        act = np.full((40, 5, 2), 0.3, dtype=np.float32)
        for _ in range(50):
            venv.step(act)
        out.append(venv.info["final_return"].copy())
    serial, parallel = [], []
    run(serial)
    threads = [threading.Thread(target=run, args=(parallel,)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for p in parallel:
        np.testing.assert_array_equal(p, serial[0])


@pytest.mark.parametrize("physics", [{"diff_drive": "vmas<=1.4.1"}, {"broad_phase_skip": True},
                                     {"substeps": 2, "drag": 0.3}])
def test_vec_env_physics_options_match_the_cpp_loop(physics):
    # The physics settings of SPEC §5, including the VMAS options (old DiffDrive, broad-phase
    # skip), reach both loops alike.
    assert set(physics) <= set(fb.physics_defaults())
    n, num_envs, seed, steps = 3, 6, 11, 80
    pol = fb.Policy("scripted:load-feedback")
    scenes = [fb.generate_scene("E3", n, seed + e) for e in range(num_envs)]
    ref = fb.run_episodes(scenes, pol, max_steps=steps, physics=physics)
    default = fb.run_episodes(scenes, pol, max_steps=steps)
    venv = fb.VecEnv(env="E3", n=n, num_envs=num_envs, seed=seed, max_steps=steps,
                     auto_reset=False, physics=physics)
    for k, v in physics.items():
        assert venv.physics[k] == v
    pol.reset([seed + e for e in range(num_envs)], n)
    t = 0
    while not (venv.terminated | venv.truncated).all():
        venv.step(pol.act(venv.obs, t))
        t += 1
    for e, r in enumerate(ref):
        np.testing.assert_array_equal(venv.info["final_positions"][e], r["final_positions"])
        assert venv.info["final_return"][e] == r["return"]
    if "broad_phase_skip" not in physics:  # the skip changes forces only near box corners
        assert any(a["trajectory_hash"] != b["trajectory_hash"] for a, b in zip(ref, default))
