"""xt28_control: sky-hook, ground-hook, EGH and L-EGH suspension controllers (pure Python cores).

`SuspensionController(strategy, gains)` plugs into the simulator's controller seam; the ROS 2
controller node wraps the same core. Control law, estimator and sign conventions:
docs/control.md.
"""
