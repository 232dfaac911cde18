# The risk-neutral VSC design of Table II, converged: min R0 over gains on the WAMS pattern
# of the case (the 16 SG exciters and the 3 VSCs as control nodes), by L-BFGS with the
# exact gradient of the infinite-horizon cost from the projected LQR start, to a gradient
# 1e-3 of its start's. Paper V-A: Q = R = I, dt = 0.01 s, a 20 s window, random impulses on
# every generator (N(0, 1) pu on every exciter reference for one step; the paper gives no
# size). The paper's SGDmax with ZOPG on the same problem: paper/vsc.yaml.
# The statistics (delays U[0, 0.1 s]) only report this design's own Rc.
design: vsc
case: ../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
initial_gain: ../gains/lqr-structured-vsc.csv
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 4000}
sgdmax: {seed: 1}
