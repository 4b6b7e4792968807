"""xt28_opt: NSGA-II optimisation of the XT28's suspensions and the seed paper's whole study.

Pure Python cores (no rclpy): `design_space` (what may change), `evaluation` (one recorded run,
its objectives and constraints), `optimizer` (NSGA-II with checkpoints), `evaluators` (workers and
Dask), `study` (fronts, verification, Table 1), `report`; `ros/` (`optimizer_node`,
`graph_evaluator`) is the ROS side. Guide: docs/optimiser.md.
"""
