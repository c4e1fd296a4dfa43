"""A real two-node Ray cluster on 127.0.0.1: one env runner per node, both sample."""

from __future__ import annotations

from pathlib import Path

from baselines_testing import tiny_args


def test_two_nodes_each_sample_with_one_env_runner(tmp_path: Path) -> None:
    import ray
    from ray.cluster_utils import Cluster

    from baselines.train import run

    ray.shutdown()  # the local Ray of the other tests, if any
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    try:
        cluster.add_node(num_cpus=1)
        cluster.wait_for_nodes()
        assert cluster.address.startswith("127.0.0.1:")
        args = tiny_args(
            tmp_path / "run",
            engine="rllib",
            address=cluster.address,
            num_env_runners=2,
            timesteps=300,
        )
        results = run(args)
        assert ray.get_runtime_context().gcs_address == cluster.address  # joined, not local
        nodes = results["versions"]["sampling_nodes"]
        alive = {node["NodeID"] for node in ray.nodes() if node["Alive"]}
        assert len(nodes) == 2 and set(nodes) == alive, (nodes, alive)
        # Each runner has one of the two arenas: half of each 150-step rollout.
        assert sorted(nodes.values()) == [150, 150]
        assert results["agent_steps"] == 300 and results["status"] == "done"
    finally:
        ray.shutdown()
        cluster.shutdown()
