"""xt28_sim: the XT28 pybullet plant, terrains, tyre models and runner (issue 3)."""
