# The run's PMUs as IEEE C37.118.2 streams (docs/c37118.md): equivalence.yaml's 9 processes
# in lockstep over 2 s, plus pmu_gateway serving one station per SG on two TCP ports of
# the loopback, one in float and one in 16-bit integer format (tests/c37118_checks.py
# decodes them with tshark).
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 2
step_s: 0.01
seed: 1
gain: ../gains/vsc.csv
channel: {qos: ../qos/wams-h100ms-loss5.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 2.0, startup_timeout_s: 30}
c37118:
  address: 127.0.0.1
  voltage_base_kv: 345
  streams:
    - {port: 47120, format: float, idcode: 1}
    - {port: 47121, format: int16, idcode: 2}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
