# The risk-neutral SG design on Kundur's two-area system (../cases/two-area.yaml): min R0
# over gains on the case's WAMS pattern (both areas talk: the full pattern), by L-BFGS with
# the exact gradient, from the structured LQR gain lqr-structured-sg.csv. The weights,
# window and disturbance of the 68-bus designs (../train/sg.yaml).
design: sg
case: ../cases/two-area.yaml
vscs: false
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 100}
initial_gain: lqr-structured-sg.csv
optimizer: lbfgs
lbfgs: {relative_gradient: 1.0e-3, max_iterations: 4000}
sgdmax: {seed: 1}
