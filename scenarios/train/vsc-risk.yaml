# The risk-constrained VSC-Risk design of Table II, converged: min R0 s.t. Rc <= c over gains
# on the WAMS pattern of the case, from the same start and with the same budget as its
# risk-neutral twin (vsc.yaml). The risk's statistics follow the gain: W, M3 and m4 of the
# delay-induced perturbation xi' = -B K Delta (eq. 7) come, for every gain evaluated, from the
# gaps Delta of rollouts through sampled channels (delays U[0, 0.1 s] per SG) under a
# reference gain, rebuilt at the design until its own Rc (the pool `wadc evaluate` builds for
# it by default) meets c. The multiplier lambda is searched (KKT point), not bounded by Lambda.
# c = 0.6 Rc(VSC), the paper's ratio (0.5 against 0.84): Rc of the risk-neutral twin is
# 1.228e-6 (+- 5 %) by `wadc evaluate scenarios/cases/ieee68.yaml --gain ../gains/vsc.csv`.
design: vsc-risk
case: ../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
initial_gain: ../gains/lqr-structured-vsc.csv
risk:
  c: 7.369e-07
  lambda_max: 1.0e9
  statistics: {max_delay_s: 0.1, loss: 0.0, runs: 16, kept_per_run: 64}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
