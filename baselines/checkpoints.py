"""Checkpoints of a run: the PPO model, the reward normaliser and the protocol's state.

Layout of a run directory::

    DIR/config.json                  the run's arguments
    DIR/checkpoints/step_<T>/        model.zip, vecnormalize.pkl, state.json
    DIR/checkpoints/latest           name of the newest checkpoint folder
    DIR/model.zip, DIR/vecnormalize.pkl   the final model

The run's arguments also travel inside ``model.zip`` (attribute ``baselines_config``), so a
model file alone says what it was trained on.
"""

from __future__ import annotations

import pickle
import zipfile
from pathlib import Path
from typing import Any

from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from baselines.policies import resolve_device
from baselines.ppo import SplitUpdatePPO
from baselines.results import read_json, write_json


class CheckpointError(RuntimeError):
    """A checkpoint that cannot be read, or that does not fit the env it is used with."""


def save_checkpoint(
    run_dir: Path, model: PPO, normalizer: VecNormalize | None, state: dict[str, Any]
) -> Path:
    """Write a checkpoint at the model's current step and mark it the latest."""
    folder = checkpoint_folder(run_dir, model.num_timesteps)
    model.save(folder / "model.zip")
    if normalizer is not None:
        normalizer.save(str(folder / "vecnormalize.pkl"))
    return mark_latest(run_dir, folder, state)


def checkpoint_folder(run_dir: Path, step: int) -> Path:
    """``run_dir/checkpoints/step_<step>``, created (either engine's checkpoints)."""
    folder = run_dir / "checkpoints" / f"step_{step}"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def mark_latest(run_dir: Path, folder: Path, state: dict[str, Any]) -> Path:
    """Write the protocol's ``state.json`` into a written checkpoint ``folder`` and make it the
    run's latest (``checkpoints/latest``); return the folder."""
    write_json(folder / "state.json", state)
    (run_dir / "checkpoints" / "latest").write_text(folder.name + "\n")
    return folder


def latest_checkpoint(run_dir: Path) -> Path | None:
    """The newest checkpoint folder of a run, or ``None``."""
    marker = run_dir / "checkpoints" / "latest"
    if not marker.exists():
        return None
    folder = run_dir / "checkpoints" / marker.read_text().strip()
    if not (folder / "model.zip").exists():
        raise CheckpointError(
            f"{marker} names {folder.name}, which has no model.zip; delete {marker} to restart "
            f"from the previous checkpoint, or start the run afresh in another --out"
        )
    return folder


def resolve_model_path(path: str | Path) -> Path:
    """A model zip from a path to the zip, a checkpoint folder or a run directory."""
    path = Path(path)
    if path.is_dir():
        for candidate in (path / "model.zip",):
            if candidate.exists():
                return candidate
        folder = latest_checkpoint(path)
        if folder is not None:
            return folder / "model.zip"
        raise CheckpointError(
            f"{path} holds no model.zip and no checkpoints/latest; pass a run directory of "
            f"python -m baselines.train, one of its checkpoint folders, or a model .zip"
        )
    if not path.exists():
        raise CheckpointError(f"checkpoint {path} does not exist")
    return path


def load_model(path: str | Path, env: VecEnv | None = None, device: str = "auto") -> PPO:
    """Load a PPO model onto ``device`` (a checkpoint saved on either device loads on either),
    turning every way a file can be wrong into a :class:`CheckpointError`.

    With ``env``, its observation and action spaces must equal the model's.
    """
    path = resolve_model_path(path)
    where = resolve_device(device)
    if not zipfile.is_zipfile(path):
        raise CheckpointError(
            f"{path} is not a stable-baselines3 checkpoint (not a zip archive: the file is "
            f"corrupt or something else); use a model.zip written by python -m baselines.train"
        )
    try:
        model = SplitUpdatePPO.load(path, device=where)
    except Exception as err:  # SB3 raises many kinds for a damaged archive
        raise CheckpointError(
            f"{path} could not be loaded as a PPO model ({type(err).__name__}: {err}); the file "
            f"is damaged or from an incompatible version; retrain or use another checkpoint"
        ) from err
    if env is not None:
        check_spaces(model, env, path)
    return model


def check_spaces(model: PPO, env: VecEnv, path: Path | str) -> None:
    """Raise :class:`CheckpointError` if ``env`` does not fit ``model``."""
    for what in ("observation_space", "action_space"):
        ours, theirs = getattr(model, what), getattr(env, what)
        if ours != theirs:
            trained = getattr(model, "baselines_config", None)
            hint = (
                f"it was trained with task={trained['task']}, agents={trained['agents']}, "
                f"repr={trained['repr']}, arch={trained['arch']}"
                if isinstance(trained, dict)
                else "its training arguments are unknown"
            )
            raise CheckpointError(
                f"{path} does not fit this env: the model's {what} is {_short(ours)} but the "
                f"env's is {_short(theirs)}; {hint}. Evaluate it with those arguments"
            )


def _short(space: Any) -> str:
    subspaces = getattr(space, "spaces", None)
    if isinstance(subspaces, dict):
        inner = ", ".join(f"{k}={_short(v)}" for k, v in subspaces.items())
        return f"Dict({inner})"
    text = str(space)
    return text if len(text) < 100 else f"{type(space).__name__} of shape {space.shape}"


def load_normalizer(folder: Path, venv: VecEnv) -> VecNormalize:
    """The reward normaliser saved in ``folder`` around ``venv``."""
    path = folder / "vecnormalize.pkl"
    try:
        return VecNormalize.load(str(path), venv)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ValueError) as err:
        raise CheckpointError(
            f"{path} could not be loaded ({type(err).__name__}: {err}); the checkpoint is "
            f"incomplete: resume from another one or start afresh"
        ) from err


def load_state(folder: Path) -> dict[str, Any]:
    """The protocol's state saved with a checkpoint."""
    path = folder / "state.json"
    try:
        return read_json(path)
    except (OSError, ValueError) as err:
        raise CheckpointError(
            f"{path} could not be read ({err}); the checkpoint is incomplete: resume from "
            f"another one or start afresh"
        ) from err
