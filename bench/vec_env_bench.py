#!/usr/bin/env python3
"""VecEnv throughput against the C++ loop (issue 12), side by side in one process.

    nice -n 10 env PYTHONPATH=build/python /usr/bin/python3 bench/vec_env_bench.py \
        --env E3 --n 5 --num-envs 150 --steps 200 --repeats 5

For each controller, the same num_envs scenes (generate_scene(env, n, seed + e)) are generated
and rolled out for --steps steps without stopping at success, once each per repeat, the order alternating:
  C++ loop : formbench.run_episodes(...) -- policy::run_episodes, the loop of `formbench eval`
             (observations, one batched controller call, physics, loads, rewards per step)
  VecEnv   : a Python loop  obs = env.reset(); for t: obs, ... = env.step(policy.act(obs, t))
Both do the same work per step; the ratio is the cost of driving the replica from Python.
Reported: environment steps per second (num_envs * steps / wall time), median over repeats, and
the ratio VecEnv / C++ loop. The final positions of both loops must agree exactly (checked).
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

import formbench as fb

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpp_loop(args, policy, steps):
    t0 = time.perf_counter()
    scenes = [fb.generate_scene(args.env, args.n, args.seed + e) for e in range(args.num_envs)]
    res = fb.run_episodes(scenes, policy, max_steps=steps, stop_at_success=False)
    return time.perf_counter() - t0, np.stack([r["final_positions"] for r in res])


def vec_env_loop(args, policy, steps):
    t0 = time.perf_counter()
    env = fb.VecEnv(env=args.env, n=args.n, num_envs=args.num_envs, seed=args.seed,
                    max_steps=steps, stop_at_success=False, auto_reset=False, layout=policy)
    obs = env.obs  # construction generated the scenes (as reset() would)
    policy.reset([args.seed + e for e in range(args.num_envs)], args.n)
    for t in range(steps):
        obs, rewards, terminated, truncated, info = env.step(policy.act(obs, t))
    return time.perf_counter() - t0, info["positions"].copy()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--env", default="E3")
    ap.add_argument("--n", type=int, default=5)
    ap.add_argument("--num-envs", type=int, default=150)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--policies", default="tests/policy/fixtures/actor_3x512_relu_n5.safetensors,"
                                          "scripted:load-feedback")
    args = ap.parse_args()
    print(f"# {args.env}, N = {args.n}, {args.num_envs} environments x {args.steps} steps, "
          f"median of {args.repeats} alternating repeats (scene generation included in both)")
    print("| controller | C++ loop (env steps/s) | VecEnv from Python (env steps/s) | ratio |")
    print("| --- | ---: | ---: | ---: |")
    ok = True
    for spec in args.policies.split(","):
        path = spec if spec.startswith("scripted:") else os.path.join(ROOT, spec)
        policy = fb.Policy(path)
        if policy.team_size not in (0, args.n):
            continue
        cpp, py = [], []
        for k in range(args.repeats):
            # Alternate which loop goes first, so neither profits from a warm cache or a quiet
            # moment of a shared machine more often.
            if k % 2 == 0:
                t_cpp, pos_cpp = cpp_loop(args, policy, args.steps)
                t_py, pos_py = vec_env_loop(args, policy, args.steps)
            else:
                t_py, pos_py = vec_env_loop(args, policy, args.steps)
                t_cpp, pos_cpp = cpp_loop(args, policy, args.steps)
            cpp.append(t_cpp)
            py.append(t_py)
            ok = ok and np.array_equal(pos_cpp, pos_py)
        work = args.num_envs * args.steps
        r_cpp, r_py = work / statistics.median(cpp), work / statistics.median(py)
        name = spec if spec.startswith("scripted:") else os.path.basename(spec)
        print(f"| {name} | {r_cpp:,.0f} | {r_py:,.0f} | {100 * r_py / r_cpp:.1f} % |")
    print(f"# final positions identical in both loops: {'yes' if ok else 'NO'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
