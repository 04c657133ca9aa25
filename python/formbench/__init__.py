"""formbench from Python: load-bearing robot formations (SPEC §9, issue 12).

The C++ toolkit's geometry, scenes, load model, exact MILP solver, baselines, the harness's
scorer, the policy runner and the VMAS replica as a batched NumPy environment, with the CLI's
numbers and messages: every formbench ``InputError`` arrives as :class:`InputError`, a
subclass of :class:`ValueError`, with the same one-line message that ``formbench`` prints after
``formbench: error:``.

Quick start::

    import formbench as fb
    scene = fb.generate_scene("table4", n=5, seed=1)          # = formbench scene --env table4
    loads = fb.evaluate_loads(scene.footprint, scene.com, scene.starts)
    best = fb.closest_balanced_formation(scene.to_instance())  # = formbench optimal
    env = fb.VecEnv(env="E3", n=5, num_envs=150, seed=0)
    obs = env.reset()                                          # [150, 5, 42] float32 view
    obs, rewards, terminated, truncated, info = env.step(actions)

Long calls (solvers, baselines, rollouts, VecEnv.step) release the GIL.
"""

from ._core import (  # noqa: F401  (re-exported API)
    Footprint,
    FormationResult,
    InputError,
    Instance,
    Obstacle,
    Policy,
    Scene,
    VecEnv,
    baseline_formation,
    baseline_methods,
    closest_balanced_formation,
    default_agent_radius,
    derive_method_seed,
    derive_scene_seed,
    euclidean_feasibility_problem,
    evaluate,
    evaluate_loads,
    exact_feasibility_violation,
    export_lp,
    export_mps,
    generate_scene,
    milp_settings_table,
    observation_layout_paper,
    physics_defaults,
    run_episodes,
    score_formation,
    scripted_controllers,
    success_threshold,
)
from .studies import (  # noqa: F401
    StudyScene,
    formation_entry,
    read_scene_set,
    write_formations,
)

InputError.__doc__ = ("Bad input (malformed file, invalid geometry, out-of-range option): a "
                      "ValueError whose message is the CLI's one line after 'formbench: error:'.")

__version__ = "0.1.0"

__all__ = [
    "Footprint",
    "FormationResult",
    "InputError",
    "Instance",
    "Obstacle",
    "Policy",
    "Scene",
    "StudyScene",
    "VecEnv",
    "baseline_formation",
    "baseline_methods",
    "closest_balanced_formation",
    "default_agent_radius",
    "derive_method_seed",
    "derive_scene_seed",
    "euclidean_feasibility_problem",
    "evaluate",
    "evaluate_loads",
    "exact_feasibility_violation",
    "export_lp",
    "export_mps",
    "formation_entry",
    "generate_scene",
    "milp_settings_table",
    "observation_layout_paper",
    "physics_defaults",
    "read_scene_set",
    "run_episodes",
    "score_formation",
    "scripted_controllers",
    "success_threshold",
    "write_formations",
]
