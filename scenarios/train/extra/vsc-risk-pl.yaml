# VSC-Risk-PL (Section V-D): VSC-Risk trained with packet losses in the statistics of the
# perturbation (each PMU packet lost with p = 5 % per link and step, held by the receiver)
# on top of the delays U[0, 0.1 s]; c = 0.6 Rc(VSC) with the same losses: 1.245e-6 by
# `wadc evaluate scenarios/cases/ieee68.yaml --gain scenarios/gains/vsc.csv --loss 0.05`.
# Its risk-neutral twin VSC-PL is the shipped VSC gain: the neutral cost has no channel.
design: vsc-risk-pl
case: ../../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}
initial_gain: ../../gains/lqr-structured-vsc.csv
risk:
  c: 7.470e-07
  lambda_max: 1.0e9
  statistics: {max_delay_s: 0.1, loss: 0.05, runs: 16, kept_per_run: 64}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
