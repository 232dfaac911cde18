# The SG-Risk design by the paper's method: SGDmax with zero-order policy gradients
# (Algorithm 1) and its settings (r = 0.1, M = 100, eta = 1e-4, J = 15000), the max-oracle
# lambda in {0, Lambda} (eqs. 10-12), from the same start and with the same c as the converged
# design (../sg-risk.yaml). The risk's statistics follow every perturbed gain (the gap pool of
# the start's rollouts through delays U[0, 0.1 s]; each iteration draws one subsample of it
# for all its samples). Beyond the paper: the baseline estimator (L(K + rU) - L(K)).
design: sg-risk
case: ../../cases/ieee68.yaml
vscs: false
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
initial_gain: ../../gains/lqr-structured-sg.csv
risk:
  c: 7.458e-07
  lambda_max: 1.0e6
  statistics: {max_delay_s: 0.1, loss: 0.0, runs: 16, kept_per_run: 64, zopg_samples: 256}
sgdmax: {radius: 0.1, samples: 100, step: 1.0e-4, iterations: 15000, estimator: baseline,
         seed: 1, checkpoint_every: 100}
