# The no-WADC baseline of the paper's training figure: K = 0, nothing to train. Its costs
# come from `wadc evaluate` of the zero gain this writes (K.csv); the open loop of this
# system is unstable (the 20 s window keeps its cost finite).
design: no-wadc
case: ../cases/ieee68.yaml
vscs: false
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}  # R = 100 I: docs/training-format.md, "Weights"
sgdmax: {iterations: 0}
