# The realtime time mode: grid_sim's loop is paced by the wall clock at the 10 ms step; each
# actuator commands from the freshest states it holds (a link's state of step s is usable
# from step s + h_i, the link profile's delay), once its samples are in or half a step has
# passed; grid_sim applies each node's freshest command at the tick. Reports: the loop's
# tick lateness and the commands' age (grid_sim.json), per link the ages of the states used
# and the PMU-to-actuator latency (the agents' reports). grid_sim and the agents run under
# SCHED_FIFO (launch.scheduling) where the system allows, so that a frame's receiver runs when
# it arrives: PMU-to-actuator p99 1.1-1.4 ms against 1.6-2.0 ms without, on 2 cores
# (bench/launch_bench.py); refused (no root, CAP_SYS_NICE or rtprio limit), they say so and run as is.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 10
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms.xml}
launch: {mode: realtime, fail_safe: hold_last, command_deadline_s: 0.5,
         scheduling: {policy: fifo, priority: 10}}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
