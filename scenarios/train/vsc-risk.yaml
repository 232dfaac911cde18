# The risk-constrained VSC-Risk design of Table II: SGDmax with the mean-variance risk
# constraint Rc(K) <= c, the max-oracle lambda in {0, Lambda} (paper eqs. 10-12).
# The statistics of xi' (W, M3, m4) come from the delay-induced perturbation of eq. 7 over
# rollouts with delays U[0, 0.1 s] per SG under the risk-neutral VSC design, as the paper's
# offline analysis; they are saved in the run's statistics/ and reused on resume.
# c: Rc of the risk-neutral VSC design is 8.66e-7 here (wadc evaluate with these
# statistics), of which m4 - 4 tr((WQ)^2), which no gain changes, is 0.66. The
# paper's c = 0.5 against its risk-neutral 0.84 (a ratio of 0.6) would lie below that floor;
# c = 0.8 x 8.66e-7 asks the design to cut the part a gain can change by more than half.
# Lambda = 1e6 makes Lambda (Rc - c) comparable to R0 (our Rc is ~1e-6 where the paper's ~1).
design: vsc-risk
case: ../cases/ieee68.yaml
vscs: true
window_s: 20
step_s: 0.01
disturbance: {impulse_amplitude_pu: 1.0, initial_states: 1}
weights: {q: [1, 1, 1, 1], r: 1}
initial_gain: ../gains/vsc.csv
risk:
  c: 6.93e-7
  lambda_max: 1.0e6
  statistics: {gain: ../gains/vsc.csv, max_delay_s: 0.1, loss: 0.0, runs: 50}
sgdmax: {radius: 0.1, samples: 100, step: 1.0e-4, iterations: 15000, estimator: baseline,
         seed: 1, checkpoint_every: 100}
