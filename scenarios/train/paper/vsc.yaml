# The risk-neutral VSC design by the paper's method (the converged one: ../vsc.yaml): SGDmax without the risk constraint (lambda = 0),
# the 16 SG exciters and the 3 VSCs as control nodes, on the WAMS pattern of the case.
# Paper V-A: Q = R = I, dt = 0.01 s, a 20 s window, random impulses on every generator,
# r = 0.1, M = 100, eta = 1e-4, J = 15000. Start: the LQR optimum projected onto the WAMS
# pattern (stabilizing; the open loop is not, see the README). Impulses of N(0, 1) pu on
# every exciter reference for one step (the paper gives no size; with 1 pu the paper's
# eta = 1e-4 moves K by O(1) over J iterations, with 0.1 pu it would barely move it).
design: vsc
case: ../../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
initial_gain: ../../gains/lqr-structured-vsc.csv
sgdmax: {radius: 0.1, samples: 100, step: 1.0e-4, iterations: 15000, estimator: baseline,
         seed: 1, checkpoint_every: 100}
