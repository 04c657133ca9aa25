#!/usr/bin/python3
"""Times one PPO minibatch step's GEMMs (forward + backward of the 3 x H actor on M*N rows and the
2 x H critic on M rows) through PyTorch autograd, one thread, for comparison with
`formbench train --benchmark` (the Eigen hand-written backward passes). Prints one JSON line."""
import argparse, json, time
import torch

p = argparse.ArgumentParser()
p.add_argument("--n", type=int, default=5)
p.add_argument("--hidden", type=int, default=512)
p.add_argument("--minibatch", type=int, default=1000)
p.add_argument("--reps", type=int, default=10)
a = p.parse_args()
torch.set_num_threads(1)
torch.manual_seed(0)
obs = 3 * a.n + 27
H = a.hidden
actor = torch.nn.Sequential(torch.nn.Linear(obs, H), torch.nn.ReLU(), torch.nn.Linear(H, H), torch.nn.ReLU(),
                            torch.nn.Linear(H, H), torch.nn.ReLU(), torch.nn.Linear(H, 4))
critic = torch.nn.Sequential(torch.nn.Linear(obs * a.n, H), torch.nn.ReLU(), torch.nn.Linear(H, H), torch.nn.ReLU(),
                             torch.nn.Linear(H, a.n))
xa = torch.randn(a.minibatch * a.n, obs)
xc = torch.randn(a.minibatch, obs * a.n)
def step():
    la = actor(xa).square().mean()
    lc = critic(xc).square().mean()
    (la + lc).backward()
step()
t0 = time.perf_counter()
for _ in range(a.reps):
    step()
dt = (time.perf_counter() - t0) / a.reps
macs = a.minibatch * a.n * (obs * H + 2 * H * H + H * 4) + a.minibatch * (obs * a.n * H + H * H + H * a.n)
flop = 6 * macs  # forward 2, backward 4 (input and weight gradients)
print(json.dumps({"n": a.n, "hidden": H, "minibatch": a.minibatch, "seconds_per_minibatch": dt,
                  "gflops": flop / dt / 1e9, "blas": torch.__config__.show().count("openblas") > 0,
                  "torch": torch.__version__}))
