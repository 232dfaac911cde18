# VSC-Risk trained with the statistics of its perturbation at delays U[0, 0.2 s] instead of
# 0.1 s (Section V's delay study goes past the designs' margins, 0.19-0.22 s: does a design
# that expects such delays do better there?). c = 0.6 Rc(VSC) at 0.2 s: Rc(VSC) = 6.168e-6
# by `wadc evaluate scenarios/cases/ieee68.yaml --gain scenarios/gains/vsc.csv
# --delay-max 0.2`. All else as ../vsc-risk.yaml. Its risk-neutral twin is VSC: the neutral
# cost sees no channel.
design: vsc-risk-h0.2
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
  statistics: {max_delay_s: 0.2, loss: 0.0, runs: 16, kept_per_run: 64}
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 400, refreshes: 3}
sgdmax: {seed: 1}
