"""xt28_opt: NSGA-II optimisation of the XT28's suspensions and the seed paper's whole study.

Pure Python cores (no rclpy). The generic optimiser: `optimizer` (NSGA-II with checkpoints,
`checkpoint`), `evaluators` (this process, workers, Dask), `study_table`, `benchmarks` (ZDT1).
Above it, `study/`: `design_space` (what may change), `evaluation` (one recorded run, its
objectives and constraints), `study` (fronts, verification, Table 1), `config`, `report`,
`bag_budget`. `ros/` (`optimizer_node`, `graph_evaluator`) is the ROS side. Guide:
docs/optimiser.md.
"""
