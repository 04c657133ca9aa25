"""Formations made outside formbench: robots on a ring around the CoM, clipped into the
footprint. Usage: ring_formation.py SCENES_DIR OUT.json"""
import math
import sys

import formbench as fb

scenes_dir, out = sys.argv[1], sys.argv[2]
entries = []
for run in fb.read_scene_set(scenes_dir):
    s = run.scene
    r = 1.2 * s.agent_radius / math.sin(math.pi / s.n) if s.n > 1 else 0.0
    ring = [(s.com[0] + r * math.cos(2 * math.pi * k / s.n),
             s.com[1] + r * math.sin(2 * math.pi * k / s.n)) for k in range(s.n)]
    formation = [s.footprint.closest_point(p) for p in ring]
    score = fb.score_formation(s, formation)  # the harness's scorer, from Python
    print(f"N={run.n} run {run.run}: S_load {score['s_load']:.3f}, "
          f"L1 to the closest optimal formation {score['l1_cost']:.3f}")
    entries.append(fb.formation_entry(run, formation))
fb.write_formations(out, entries, simulator="ring around the CoM")
