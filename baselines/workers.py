"""``ShardedVecEnv``: a batch of arenas split over worker processes that step in parallel.

A rollout step's env work (physics, rendering, and the representation: detection, tracking,
graphs) is single-threaded Python and numpy, and a PPO rollout runs the policy on one thread, so
the other cores idle during rollouts. Each worker holds a contiguous block of the arenas as its
own VecEnv (a *shard*) and steps it while the others step theirs.

Seeding keeps the arenas those of one process: shard ``s``, holding arenas ``o_s, o_s + 1, ...``,
is seeded with ``seed + o_s``, so its arena ``b`` gets ``seed + o_s + b``, the seed of arena
``o_s + b`` of the unsharded env. The sharded env thus gives bit for bit the observations,
rewards and dones of the unsharded one (tested), and a training run does not depend on the
number of workers.
"""

from __future__ import annotations

import multiprocessing as mp
import pickle
import traceback
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

ShardFactory = Callable[[int], VecEnv]
"""Makes a shard: ``arenas -> VecEnv`` of ``arenas * slots_per_arena`` slots, unseeded."""


def check_workers(who: str, workers: object, num_arenas: int) -> int:
    """``workers`` as an int in ``1 .. num_arenas``, or a ``TypeError``/``ValueError`` saying so."""
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)):
        raise TypeError(f"{who}: workers must be an int in 1..{num_arenas}, got {workers!r}")
    if not 1 <= int(workers) <= num_arenas:
        raise ValueError(
            f"{who}: workers must be an int in 1..{num_arenas} (at most one per arena), "
            f"got {workers!r}"
        )
    return int(workers)


class WorkerError(RuntimeError):
    """A worker's failure: its traceback, the cause of the exception raised in the caller."""


def _picklable(err: Exception) -> tuple[Exception, str]:
    """``err`` (or a ``WorkerError`` with its text, if it does not pickle) and its traceback."""
    trace = traceback.format_exc()
    try:
        pickle.loads(pickle.dumps(err))
    except Exception:
        err = WorkerError(f"{type(err).__name__}: {err}")
    return err, trace


def _serve(remote: Connection, parent: Connection, make_shard: ShardFactory, arenas: int) -> None:
    """A worker's loop: build the shard, then answer ``(command, data)`` until ``close``."""
    parent.close()
    env: VecEnv | None = None
    try:
        env = make_shard(arenas)
        remote.send(("ok", (env.observation_space, env.action_space, env.num_envs)))
        while True:
            command, data = remote.recv()
            if command == "close":
                break
            try:
                if command == "step":
                    env.step_async(data)
                    answer = env.step_wait()
                elif command == "reset":
                    answer = env.reset()
                elif command == "seed":
                    answer = env.seed(data)
                else:  # get_attr, set_attr, env_method, env_is_wrapped: the VecEnv's own
                    args, kwargs = data
                    answer = getattr(env, command)(*args, **kwargs)
                remote.send(("ok", answer))
            except Exception as err:  # the caller raises it, with the worker's traceback
                remote.send(("error", _picklable(err)))
    except Exception as err:
        remote.send(("error", _picklable(err)))
    except KeyboardInterrupt:
        pass
    finally:
        if env is not None:
            env.close()
        remote.close()


class ShardedVecEnv(VecEnv):
    """``num_arenas`` arenas over ``workers`` processes, as one VecEnv of all their slots.

    Slots keep the unsharded order (arena-major). Each worker builds its shard with
    ``make_shard(arenas)`` (picklable: workers start by ``forkserver`` where the platform has
    it, else ``spawn``, as SB3's ``SubprocVecEnv``; so, as there, a script that makes one needs
    ``if __name__ == "__main__":``); shards hold the arenas in blocks as even as possible, the
    first ones one arena more. A worker's exception is raised
    here as it was raised there (a bad action is the same ``ValueError``), from a
    :class:`WorkerError` with the worker's traceback.

    Args:
        make_shard: ``arenas -> VecEnv``, e.g. a ``functools.partial`` of
            ``baselines.envs.make_vmpe_vec_env`` without ``seed``.
        num_arenas: arenas in all.
        workers: processes, ``1 .. num_arenas``.
    """

    def __init__(self, make_shard: ShardFactory, num_arenas: int, workers: int) -> None:
        who = type(self).__name__
        if isinstance(num_arenas, bool) or not isinstance(num_arenas, (int, np.integer)):
            raise TypeError(f"{who}: num_arenas must be a positive int, got {num_arenas!r}")
        if num_arenas < 1:
            raise ValueError(f"{who}: num_arenas must be a positive int, got {num_arenas!r}")
        workers = check_workers(who, workers, int(num_arenas))
        self.num_arenas = int(num_arenas)
        self.arenas = [
            self.num_arenas // workers + (s < self.num_arenas % workers) for s in range(workers)
        ]
        self.offsets = np.concatenate(([0], np.cumsum(self.arenas)[:-1])).tolist()
        # Not fork: a child forked from a process with threads (torch's, pytest-xdist's) can
        # inherit a lock another thread held, and hang (seen in the test suite). The
        # forkserver's server has no threads; it imports the shard's module once, so a worker
        # starts in about a second instead of importing torch and SB3 itself.
        if "forkserver" in mp.get_all_start_methods():
            ctx = mp.get_context("forkserver")
            ctx.set_forkserver_preload([getattr(make_shard, "func", make_shard).__module__])
        else:
            ctx = mp.get_context("spawn")
        self._remotes: list[Connection] = []
        self._processes: list[Any] = []
        self.closed = False
        for arenas in self.arenas:
            remote, work_remote = ctx.Pipe()
            process = ctx.Process(
                target=_serve, args=(work_remote, remote, make_shard, arenas), daemon=True
            )
            process.start()
            work_remote.close()
            self._remotes.append(remote)
            self._processes.append(process)
        answers = self._gather(range(workers))
        obs_space, act_space, slots = answers[0]
        self.num_agents = slots // self.arenas[0]
        self._bounds = (self.num_agents * np.cumsum(self.arenas)[:-1]).tolist()
        super().__init__(self.num_agents * self.num_arenas, obs_space, act_space)

    # --------------------------------------------------------------------------- messages
    def _gather(self, shards: Sequence[int] | range) -> list[Any]:
        """Every shard's answer; the first worker's exception is raised here, from a
        ``WorkerError`` that holds its traceback (all answers are read first)."""
        answers = []
        error: tuple[int, Any] | None = None
        for s in shards:
            try:
                status, answer = self._remotes[s].recv()
            except EOFError:
                self._processes[s].join(timeout=5)
                code = self._processes[s].exitcode
                status, answer = "error", (WorkerError(f"exited with code {code}"), "")
            if status == "error" and error is None:
                error = (s, answer)
            answers.append(answer)
        if error is not None:
            s, (err, trace) = error
            raise err from WorkerError(f"{type(self).__name__} worker {s}:\n{trace}")
        return answers

    def _call_all(self, command: str, data: Sequence[Any]) -> list[Any]:
        for remote, item in zip(self._remotes, data, strict=True):
            remote.send((command, item))
        return self._gather(range(len(self._remotes)))

    def _local(self, indices: Any) -> list[tuple[int, list[int]]]:
        """``(shard, its slot indices)`` for each shard that holds one of ``indices``."""
        slots = list(range(self.num_envs)) if indices is None else indices
        slots = [slots] if isinstance(slots, (int, np.integer)) else list(slots)
        out: dict[int, list[int]] = {}
        for i in slots:
            s = int(np.searchsorted(self._bounds, int(i), side="right"))
            out.setdefault(s, []).append(int(i) - self.num_agents * self.offsets[s])
        return sorted(out.items())

    # ---------------------------------------------------------------------------- VecEnv
    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seed shard ``s`` with ``seed + offset_s``: arena ``b`` gets ``seed + b``."""
        shard_seeds = [None if seed is None else seed + o for o in self.offsets]
        return [s for seeds in self._call_all("seed", shard_seeds) for s in seeds]

    def reset(self) -> Any:
        return _concat(self._call_all("reset", [None] * len(self._remotes)))

    def step_async(self, actions: np.ndarray) -> None:
        parts = np.split(np.asarray(actions), self._bounds)
        for remote, part in zip(self._remotes, parts, strict=True):
            remote.send(("step", part))

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        answers = self._gather(range(len(self._remotes)))
        obs, rewards, dones, infos = zip(*answers, strict=True)
        return (
            _concat(obs),
            np.concatenate(rewards),
            np.concatenate(dones),
            [info for part in infos for info in part],
        )

    def close(self) -> None:
        if self.closed:
            return
        for remote in self._remotes:
            try:
                remote.send(("close", None))
            except (BrokenPipeError, EOFError):
                pass
        for process in self._processes:
            process.join(timeout=30)
            if process.is_alive():
                process.terminate()
        self.closed = True

    def _by_shard(self, command: str, indices: Any, *args: Any, **kwargs: Any) -> list[Any]:
        """``command`` of the shards that hold ``indices``, with their own slot indices."""
        parts = self._local(indices)
        for s, local in parts:
            self._remotes[s].send((command, (args, {**kwargs, "indices": local})))
        answers = self._gather([s for s, _ in parts])
        return [value for answer in answers if answer is not None for value in answer]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return self._by_shard("get_attr", indices, attr_name)

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        self._by_shard("set_attr", indices, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        return self._by_shard("env_method", indices, method_name, *method_args, **method_kwargs)

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return self._by_shard("env_is_wrapped", indices, wrapper_class)


def _concat(parts: Sequence[Any]) -> Any:
    """The shards' observations as one batch (arrays, or dicts of arrays)."""
    if isinstance(parts[0], dict):
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return np.concatenate(parts)
