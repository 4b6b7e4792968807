"""ROS 2 side of xt28_sim: the simulator and recorder nodes, the bag player and the graph
launcher; rclpy is imported here only."""
