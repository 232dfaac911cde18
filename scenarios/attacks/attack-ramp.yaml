# False data: G13's reported speed drifts up by 0.1 rad/s a second from 1 s to 10 s.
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
  - {type: false_data, kind: ramp, generator: G13, start_s: 1, end_s: 10, rate_per_s: [0, 0.1, 0, 0]}
