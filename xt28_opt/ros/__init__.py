"""ROS 2 side of xt28_opt: nodes that wrap its pure core; rclpy is imported here only."""
