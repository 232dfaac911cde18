# VSC-Risk-offline (../vsc-risk-offline.yaml: the paper's statistics, frozen at the start gain)
# at the risk tolerance c = 0.2 Rc(VSC), the risk-tolerance sweep's level; all else as
# vsc-risk-c0.2.yaml, its gain-following twin.
design: vsc-risk-offline-c0.2
case: ../../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}
initial_gain: ../../gains/lqr-structured-vsc.csv
risk:
  c: 2.456e-07
  lambda_max: 1.0e9
  statistics: {max_delay_s: 0.1, loss: 0.0, runs: 16, kept_per_run: 64, offline: true}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
