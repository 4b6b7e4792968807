"""ROS 2 side of xt28_control: nodes that wrap its pure core; rclpy is imported here only."""
