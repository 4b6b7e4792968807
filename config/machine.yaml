# The machine the simulator and the controller both take (a ROS 2 params file: `ros2 launch xt28
# xt28.launch.py machine:=FILE`, `--ros-args --params-file FILE`, `xt28 run --params-file FILE`).
/**:
  ros__parameters:
    params_file: ""   # a machine parameter YAML ('': the shipped xt28.yaml; `xt28 urdf` draws it)
    overrides: [""]   # KEY=VALUE machine parameter overrides, e.g. "tire.radius_m=0.8" ('': none)
