"""The Ray RLlib engine: ``python -m baselines.train --engine rllib`` (and ``baselines.reproduce``).

The same run as the SB3 engine's, on Ray: the same :class:`~baselines.config.TrainArgs`, the
same representations (``baselines.envs.make_vmpe_vec_env``), the same networks
(``baselines.networks``), one policy shared by every agent, and the same evaluation protocol
through ``baselines.evaluation`` on the same evaluation episodes (``EVAL_SEED``). It writes the
same ``results.json`` and ``evaluations.csv`` (with ``config.engine == "rllib"``), so
``baselines.report`` and the tables take runs of either engine.

Sampling runs in ``--num-env-runners`` Ray processes (0: in the driver), which a cluster
(``--address``) spreads over its nodes; the PPO update and the evaluations run in the driver.
How ``PPOConfig`` maps to RLlib's settings, and what differs: docs/rllib.md.

Run directory, besides the records: ``checkpoints/step_<T>/`` (``algorithm/``, RLlib's
checkpoint that ``--resume`` restores, and ``state.json``, the protocol's state),
``checkpoints/latest``, and the final ``policy.pt`` (the shared module's weights, what
``python -m baselines.evaluate`` loads).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch

from baselines.checkpoints import checkpoint_folder, mark_latest
from baselines.config import TrainArgs, available_cores, check_args, to_dict
from baselines.envs import make_vmpe_vec_env
from baselines.protocol import ProtocolBook
from baselines.results import read_json

MISSING_EXTRA = (
    "--engine rllib needs Ray RLlib, the extra rllib, which this Python cannot import ({err}); "
    "make its venv with `bash scripts/setup.sh --rllib` and run the command with "
    "`.venv-rllib/bin/python`, or `pip install 'vmpe[rllib]'` in a venv of its own (Ray pins "
    "gymnasium 1.2.2)"
)


class MissingExtraError(ValueError):
    """``--engine rllib`` in a Python without Ray RLlib (the extra ``rllib``)."""


def require_rllib() -> None:
    """Raise :class:`MissingExtraError` (one line, naming the extra) if Ray RLlib is absent."""
    try:
        import ray.rllib  # noqa: F401
    except ImportError as err:
        raise MissingExtraError(MISSING_EXTRA.format(err=err)) from err


def start_ray(args: TrainArgs) -> None:
    """Join ``args.address``, or start a Ray on this machine; nothing if Ray is already up.

    Ray's processes take one torch thread each (``OMP_NUM_THREADS=1``): sampling and updates
    otherwise fight over the cores. A local Ray gets at least one CPU per env runner. On a
    cluster, ``vmpe``, ``wrappers`` and ``baselines`` go to the nodes as Ray ``py_modules``.
    """
    import ray

    if ray.is_initialized():
        return
    runtime_env: dict[str, Any] = {"env_vars": {"OMP_NUM_THREADS": "1"}}
    if not args.address:
        ray.init(
            address="local",
            num_cpus=max(available_cores(), args.num_env_runners),
            include_dashboard=False,
            runtime_env=runtime_env,
            log_to_driver=False,
        )
        return
    import baselines
    import vmpe
    import wrappers

    # The driver's code of this package travels with the job, so every node runs the commit
    # that the driver runs (the nodes still need the dependencies: bash scripts/setup.sh --rllib).
    runtime_env["py_modules"] = [vmpe, wrappers, baselines]
    try:
        ray.init(address=args.address, runtime_env=runtime_env, log_to_driver=False)
    except (ConnectionError, RuntimeError, TimeoutError) as err:
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise ValueError(
            f"--address {args.address}: could not join a Ray cluster there ({first}). Start "
            f"one with `ray start --head` (and give this machine the cluster's token: "
            f"RAY_AUTH_TOKEN or ~/.ray/auth_token), or leave --address out for a local Ray"
        ) from err


class RLlibProtocol(ProtocolBook):
    """The evaluation protocol's book of an RLlib run (``baselines.protocol.ProtocolBook``, as
    the SB3 engine keeps it, so ``baselines.train.write_results`` writes both alike)."""

    def __init__(self, args: TrainArgs, eval_env: Any, state: dict[str, Any] | None) -> None:
        import ray

        self.eval_env = eval_env
        self.open_book(args, state)
        self.versions["ray"] = ray.__version__
        self.num_timesteps = int((state or {}).get("num_timesteps", 0))

    def evaluate(self, policy: Any) -> dict[str, Any]:
        """The evaluations of ``policy`` now (both passes, or the sampled one where
        ``args.eval_deterministic`` is off), on one torch thread, recorded."""
        torch.set_num_threads(1)
        return self.record_evaluation(policy)


def latest(run_dir: Path) -> Path | None:
    """The newest RLlib checkpoint folder of a run, or ``None``."""
    marker = run_dir / "checkpoints" / "latest"
    if not marker.exists():
        return None
    folder = run_dir / "checkpoints" / marker.read_text().strip()
    if not (folder / "algorithm").is_dir() or not (folder / "state.json").exists():
        from baselines.checkpoints import CheckpointError

        raise CheckpointError(
            f"{marker} names {folder.name}, which is not an RLlib checkpoint of this engine "
            f"(algorithm/ and state.json); delete {marker} to restart the run, or use another "
            f"--out"
        )
    return folder


def save(run_dir: Path, algo: Any, protocol: RLlibProtocol) -> Path:
    """An RLlib checkpoint of the run at its current step, marked the latest."""
    folder = checkpoint_folder(run_dir, protocol.num_timesteps)
    algo.save_to_path(str((folder / "algorithm").resolve()))
    return mark_latest(run_dir, folder, protocol.state())


def save_policy(path: Path, args: TrainArgs, module: Any) -> None:
    """The shared module's weights and what rebuilds it (``baselines.rllib_engine.load_policy``)."""
    torch.save(
        {
            "config": to_dict(args),
            "observation_space": module.observation_space,
            "action_space": module.action_space,
            "state_dict": module.state_dict(),
        },
        path,
    )


def load_policy(path: str | Path) -> tuple[Any, TrainArgs]:
    """A ``policy.pt`` of this engine as an SB3-like policy (``predict``) and its arguments."""
    require_rllib()
    from baselines import rllib_glue as glue
    from baselines.config import from_dict

    saved = torch.load(path, weights_only=False)
    args = from_dict(saved["config"])
    module = glue.module_spec(args, saved["observation_space"], saved["action_space"]).build()
    module.load_state_dict(saved["state_dict"])
    module.eval()
    return glue.ModulePolicy(module, saved["config"]), args


def sampled_agent_steps(result: dict[str, Any], env_config: dict[str, Any], n: int) -> int:
    """Agent-steps sampled over the run, from an RLlib training result (env-steps of every
    runner's env, each ``arenas * N`` agent-steps)."""
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, NUM_ENV_STEPS_SAMPLED_LIFETIME

    env_steps = result[ENV_RUNNER_RESULTS][NUM_ENV_STEPS_SAMPLED_LIFETIME]
    return int(env_steps) * int(env_config["arenas"]) * n


def run(args: TrainArgs, resume: bool = False) -> dict[str, Any]:
    """Train with RLlib, evaluate by the protocol, checkpoint, and write the records."""
    require_rllib()
    from baselines import rllib_glue as glue
    from baselines.train import prepare_run_dir, update_cores, write_results

    check_args(args)
    if args.num_env_runners > args.ppo.num_arenas:
        raise ValueError(
            f"--num-env-runners {args.num_env_runners} is more than the rollout's "
            f"{args.ppo.num_arenas} arenas (PPOConfig.num_arenas), and every runner needs one; "
            f"use at most {args.ppo.num_arenas} runners (a divisor of it keeps the rollout's "
            f"size), or more arenas (--ppo num_arenas=..., another experiment)"
        )
    if args.device == "cuda":
        raise ValueError(
            "--device cuda: the RLlib engine updates on the driver's CPU (one local learner); "
            "use --device auto or cpu with --engine rllib, or the SB3 engine on a GPU"
        )
    torch.set_num_threads(1)
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    run_dir = prepare_run_dir(args, resume)
    folder = latest(run_dir) if resume else None
    start_ray(args)
    env_config = {"args": to_dict(args), "arenas": glue.arenas_per_runner(args)}
    algo = glue.rllib_config(args, env_config).build_algo()
    state = None
    if folder is not None:
        algo.restore_from_path(str((folder / "algorithm").resolve()))
        state = read_json(folder / "state.json")
    eval_env = make_vmpe_vec_env(num_arenas=args.eval_episodes, **args.env_kwargs())
    protocol = RLlibProtocol(args, eval_env, state)
    spec = glue.module_spec(args, eval_env.observation_space, eval_env.action_space)
    policy = glue.ModulePolicy(spec.build())
    total = args.total_timesteps()
    # RLlib's learner updates whole minibatches: every update core for the CNN, one otherwise
    threads = update_cores(args) if args.threads or args.arch == "cnn" else 1
    try:
        while protocol.num_timesteps < total:
            torch.set_num_threads(threads)
            result = algo.train()
            protocol.num_timesteps = sampled_agent_steps(result, env_config, args.agents)
            if protocol.episodes() >= protocol.next_eval:
                protocol.evaluate(policy.follow(algo))
                protocol.next_eval += protocol.eval_every
                if len(protocol.evaluations) % protocol.checkpoint_every == 0:
                    save(run_dir, algo, protocol)
                write_results(run_dir, args, protocol, status="running")
            limit = args.max_minutes
            if limit and protocol.wall_time() > 60.0 * limit:
                protocol.stopped_by_time = True
                break
        policy.follow(algo)
        last = protocol.evaluations[-1]["agent_steps"] if protocol.evaluations else -1
        if last != protocol.num_timesteps:
            protocol.evaluate(policy)  # the run ends between two scheduled evaluations
        save(run_dir, algo, protocol)
        # Where sampling ran (node ids): a run's provenance, like the machine in versions.
        protocol.versions["sampling_nodes"] = glue.sampling_nodes(algo)
        save_policy(run_dir / "policy.pt", args, policy.module)
        status = "stopped at --max-minutes" if protocol.stopped_by_time else "done"
        return write_results(run_dir, args, protocol, status=status)
    finally:
        algo.stop()
        eval_env.close()
