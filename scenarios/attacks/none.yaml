# The cyber-perturbation experiments' baseline (tools/attack_report.py): the paper's fault
# at bus 29 under the VSC-Risk design over the 0.1 s WAMS links, no attack. Each
# attack-*.yaml is this scenario with one attack; the receivers check every remote sample
# (sample_checks: a state deviation beyond what a machine in synchronism shows, delta
# rad, omega rad/s electrical, E' pu, Efd pu), refuse what fails and hold the last good one.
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
