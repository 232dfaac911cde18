# The distributed run equals the in-process one. `wadc launch` runs it as 9 processes over
# DDS in lockstep (grid_sim, 5 area agents, 3 VSC agents); `wadc simulate` runs it in one
# process. Both write trajectory.csv into their run folders: with the same seed they agree
# to the last digit (tests/launch_checks.py compares them).
# A 50 ms three-phase fault at bus 29, the trained VSC design, delays h_i ~ U[0, 0.1 s] per
# SG link and 5 % packet loss with hold-last (paper V-B, V-D), from the link profiles.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 20
step_s: 0.01
seed: 1
gain: ../gains/vsc.csv
channel: {qos: ../qos/wams-h100ms-loss5.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 2.0, startup_timeout_s: 30,
         processes: {area_agents: 5, vsc_agents: 3}}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
