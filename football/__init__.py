"""GFootball (Google Research Football) for vmpe's wrappers and baselines.

A PettingZoo ParallelEnv adapter that speaks vmpe's task interface (one shared RGB image, a
palette, ground truth in ``infos[agent]["objects"]``, each agent's own colour on the player it
controls now), so that ``wrappers.SemanticTrackletWrapper`` and the baselines need no special
case. Needs gfootball, built by ``bash scripts/setup_football.sh`` (its own venv,
``.venv-football``); importing this package does not import gfootball, making an env does::

    import football
    from wrappers import SemanticTrackletWrapper

    env = football.parallel_env("academy_3_vs_1_with_keeper", N=3)
    tracklets = SemanticTrackletWrapper(env)

``wrappers`` never imports this package nor gfootball.
"""

from football.gfootball_v0 import (
    ACTION_NAMES,
    GFOOTBALL_VERSION,
    SCENARIOS,
    FootballParallelEnv,
    env,
    parallel_env,
    raw_env,
    team_role_distance,
)

__all__ = [
    "ACTION_NAMES",
    "GFOOTBALL_VERSION",
    "SCENARIOS",
    "FootballParallelEnv",
    "env",
    "parallel_env",
    "raw_env",
    "team_role_distance",
]
