# One run of the graph: the simulator (its run options, docs/usage.md), the recorder and the
# metrics node. `ros2 launch xt28 xt28.launch.py run:=FILE` or `xt28 run --params-file FILE`.
xt28_sim:
  ros__parameters:
    terrain: track
    speed_m_s: 0.5
    duration_s: 30.0
    suspension: active
    mode: lockstep
    controller: l_egh        # 'none': no controller in the loop
    autostart: true          # start once the recorder, the metrics node and the controller are there
    expected_subscribers: ["seat/imu=2", "truth/wheel_loads=2", "arms/joint_states=2"]
xt28_recorder:
  ros__parameters:
    bag: ""                  # '': bags/<UTC time>-<suspension>-recorded
    suspension: active
    commanded: true
    lockstep: true
xt28_metrics:
  ros__parameters:
    exposure_hours: 8.0
