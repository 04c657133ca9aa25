#!/usr/bin/python3
"""PyTorch side of formbench_policy_bench: agent-steps/s of a 3-hidden-layer ReLU actor
(deterministic action u_range * tanh(loc)) on a batch of rows, for hidden sizes 512 and 1024.
Prints one JSON object {"3x512": rate, "3x1024": rate, "torch": version, "threads": T}."""
import argparse
import json
import time

import torch


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rows", type=int, default=3000)
    p.add_argument("--in", dest="n_in", type=int, default=87)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=2.0)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    out = {"torch": torch.__version__, "threads": torch.get_num_threads()}
    x = torch.rand(a.rows, a.n_in) * 2 - 1
    for hidden in (512, 1024):
        torch.manual_seed(0)
        net = torch.nn.Sequential(torch.nn.Linear(a.n_in, hidden), torch.nn.ReLU(),
                                  torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                                  torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                                  torch.nn.Linear(hidden, 4))
        with torch.inference_mode():
            torch.tanh(net(x)[:, :2])
            reps, t0 = 0, time.perf_counter()
            while True:
                torch.tanh(net(x)[:, :2])
                reps += 1
                if time.perf_counter() - t0 >= a.seconds:
                    break
            out["3x%d" % hidden] = reps * a.rows / (time.perf_counter() - t0)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
