# scenarios/launch/equivalence.yaml over 1 s, recorded (launch.record): tests/record_checks.py
# replays the recording to fresh agents and compares their commands with the recorded ones.
case: ../../scenarios/cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 1
step_s: 0.01
seed: 1
gain: ../../scenarios/gains/vsc.csv
channel: {qos: ../../scenarios/qos/wams-h100ms-loss5.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 2.0, startup_timeout_s: 30,
         processes: {area_agents: 5, vsc_agents: 3}, record: true}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
