"""Test-wide set-up: ROS traffic stays private to this run (own domain, localhost discovery)."""

import os

# Before anything imports rclpy: a domain of our own and no discovery beyond this machine.
os.environ["ROS_DOMAIN_ID"] = str(1 + os.getpid() % 100)
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
