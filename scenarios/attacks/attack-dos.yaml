# Denial of service: every packet of area 2's PMU streams lost from 0.2 s to 5 s, the
# swing after the fault; receivers hold the last state they had.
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
  - {type: denial_of_service, generator: G10, start_s: 0.2, end_s: 5}
  - {type: denial_of_service, generator: G11, start_s: 0.2, end_s: 5}
  - {type: denial_of_service, generator: G12, start_s: 0.2, end_s: 5}
  - {type: denial_of_service, generator: G13, start_s: 0.2, end_s: 5}
