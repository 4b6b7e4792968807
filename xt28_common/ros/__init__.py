"""What every xt28 node is made with: the topic contract in rclpy's terms, parameter declaration
and validation, the guarded lifecycle node and the entry point's run loop."""
