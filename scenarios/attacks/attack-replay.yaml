# False data: area 2's PMU streams replay what they sent 1 s earlier (the swing after the
# fault) from 1.2 s to 6 s, with current time stamps.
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
  - {type: false_data, kind: replay, generator: G10, start_s: 1.2, end_s: 6, lag_s: 1}
  - {type: false_data, kind: replay, generator: G11, start_s: 1.2, end_s: 6, lag_s: 1}
  - {type: false_data, kind: replay, generator: G12, start_s: 1.2, end_s: 6, lag_s: 1}
  - {type: false_data, kind: replay, generator: G13, start_s: 1.2, end_s: 6, lag_s: 1}
