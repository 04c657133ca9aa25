"""Scene sets of a study and formations files: results from any simulator (issue 12).

``formbench scenes --table4 --out DIR`` writes the exact scenes of a Table IV study (``--table3``
those of Table III), one scene file per run plus ``DIR/scenes.json``. Run them in any simulator,
collect the final formations with :func:`formation_entry`, write them with
:func:`write_formations`, and let ``formbench table4 --methods file:PATH`` (or ``formbench
table3 --policy file:PATH``) score and tabulate them beside the built-in methods.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Iterable, List, Optional, Sequence

from ._core import InputError, Scene

SCENES_FORMAT = "formbench-scenes/1"
FORMATIONS_FORMAT = "formbench-formations/1"


@dataclass(frozen=True)
class StudyScene:
    """One run of a study: its key (env, n, run), seeds, step limit and scene."""

    study: str
    env: str
    n: int
    run: int
    scene_seed: int
    study_seed: int
    max_steps: int
    path: str
    scene: Scene


def read_scene_set(directory: str) -> List[StudyScene]:
    """The runs of a scene set written by ``formbench scenes``, in the study's plan order."""
    index_path = os.path.join(directory, "scenes.json")
    try:
        with open(index_path, encoding="utf-8") as f:
            index = json.load(f)
    except OSError as e:
        raise InputError(f"{index_path}: cannot open file ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{index_path}: malformed JSON: {e}") from None
    if not isinstance(index, dict) or index.get("format") != SCENES_FORMAT:
        raise InputError(f"{index_path}: not a formbench scene set ({SCENES_FORMAT})")
    out = []
    for entry in index["runs"]:
        path = os.path.join(directory, entry["file"])
        scene = Scene.read(path)
        if scene.seed != entry["scene_seed"]:
            raise InputError(f"{path}: scene seed {scene.seed} differs from scenes.json's "
                             f"{entry['scene_seed']}")
        out.append(StudyScene(study=entry["study"], env=entry["env"], n=entry["n"],
                              run=entry["run"], scene_seed=entry["scene_seed"],
                              study_seed=entry["study_seed"], max_steps=entry["max_steps"],
                              path=path, scene=scene))
    return out


def formation_entry(run: StudyScene, formation: Sequence[Sequence[float]],
                    success_step: Optional[int] = None, steps: Optional[int] = None,
                    trajectory: Optional[Sequence[Sequence[Sequence[float]]]] = None) -> dict:
    """One run's entry of a formations file: final positions (robot order) and, for rollouts,
    the first successful step (None when never) and the steps simulated (table3 needs them);
    trajectory, optional, is one path [[x, y], ...] per robot."""
    e = {"env": run.env, "n": run.n, "run": run.run, "scene_seed": run.scene_seed,
         "formation": [[float(x), float(y)] for x, y in formation]}
    if steps is not None:
        e["steps"] = int(steps)
        e["success_step"] = None if success_step is None else int(success_step)
    elif success_step is not None:
        raise ValueError("success_step needs steps")
    if trajectory is not None:
        e["trajectory"] = [[[float(x), float(y)] for x, y in path] for path in trajectory]
    return e


def write_formations(path: str, entries: Iterable[dict], simulator: str = "") -> None:
    """Writes a formations file for ``--methods file:PATH`` (atomically)."""
    doc = {"format": FORMATIONS_FORMAT, "simulator": simulator, "runs": list(entries)}
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(doc, f, allow_nan=False)
        f.write("\n")
    os.replace(tmp, path)
