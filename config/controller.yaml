# The suspension controller (controller_node; every parameter: docs/interfaces.md). Its clock in
# a lockstep co-simulation: sim time (/clock), answering each sensor step at once, a watchdog of
# 1.5 control periods of sim time and an arrival timeout that lets the simulator pause.
xt28_controller:
  ros__parameters:
    strategy: l_egh          # egh, l_egh, skyhook, groundhook, passive
    suspension: active       # the suspension it commands: semi_active or active
    rate_hz: 250.0           # the simulator's control rate (2 ms steps, 2 per control period)
    use_sim_time: true
    lockstep: true
    watchdog_s: 0.006        # 1.5 control periods of sim time
    arrival_timeout_s: 10.0
