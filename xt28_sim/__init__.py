"""xt28_sim: the XT28 pybullet plant, terrains, tyre models, sensors and runner; run bags.

The core (`runner.RunSession`, `Simulator`) is pure Python on pybullet; `sim_node`,
`recorder_node`, `replay_node` and `ros_graph` are the ROS side. Guide: docs/simulator.md.
"""
