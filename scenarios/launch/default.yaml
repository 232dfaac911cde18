# The main job's experiment (README, scripts/main-job.sh): the IEEE 68-bus case as 9 DDS
# processes in lockstep, the 6th-order plant, a 50 ms three-phase fault at bus 29, the
# shipped VSC-Risk gain, delays h_i ~ U[0, 0.1 s] per SG link from the link profiles.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 20
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 2.0}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
