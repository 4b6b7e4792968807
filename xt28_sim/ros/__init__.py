"""ROS 2 side of xt28_sim: its nodes, the bag player, the graph launcher, and the `main()` and
parameter helpers every xt28 node uses; rclpy is imported here only."""
