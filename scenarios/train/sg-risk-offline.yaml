# The paper's own formulation of the SG-Risk design (Section III, after eq. 10): the statistics
# of the delay-induced perturbation xi' (W, M3, m4) are computed once, offline, at the start
# gain (the projected LQR gain) through the same channel model as sg-risk.yaml, and frozen
# for the whole training; Rc then moves with K only through A_K. Everything else is
# sg-risk.yaml's: the same c (0.6 Rc of the risk-neutral twin sg.yaml by its own statistics),
# start, weights and optimizer. Its Rc by its own statistics (what `wadc evaluate` prints)
# is not the Rc it was trained on: K.json holds both.
design: sg-risk-offline
case: ../cases/ieee68.yaml
vscs: false
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
initial_gain: ../gains/lqr-structured-sg.csv
risk:
  c: 7.458e-07
  lambda_max: 1.0e9
  statistics: {max_delay_s: 0.1, loss: 0.0, runs: 16, kept_per_run: 64, offline: true}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
