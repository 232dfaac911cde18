# VSC-Risk-offline-h0.2: vsc-risk-h0.2.yaml in the paper's formulation, the statistics at
# delays U[0, 0.2 s] taken once at the start gain and frozen. The same c.
design: vsc-risk-offline-h0.2
case: ../../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}
initial_gain: ../../gains/lqr-structured-vsc.csv
risk:
  c: 3.701e-06
  lambda_max: 1.0e9
  statistics: {max_delay_s: 0.2, loss: 0.0, runs: 16, kept_per_run: 64, offline: true}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
