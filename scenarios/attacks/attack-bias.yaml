# False data: G13's PMU stream (area 2, seen by every area) reports its speed 0.3 rad/s
# (0.05 Hz) high from 1 s to 10 s, a bias within what the checks let pass.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 15
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms.xml}
sample_checks: {max_abs: [3.2, 10.0, 1.0, 10.0]}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
attacks:
  - {type: false_data, kind: bias, generator: G13, start_s: 1, end_s: 10, bias: [0, 0.3, 0, 0]}
