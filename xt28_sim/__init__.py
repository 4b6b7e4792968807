"""xt28_sim: the XT28 pybullet plant, terrains, tyre models, sensors and runner; run bags.

The core (`runner.RunSession`, `Simulator`) is pure Python on pybullet; `ros/` is the
ROS side: `sim_node`, `recorder_node`, `bag_player`, `graph_launcher`, and `node_main` and
`parameters`, which every xt28 node uses. Guide: docs/simulator.md.
"""
