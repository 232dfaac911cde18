# A launch that trains before it runs (docs/architecture.md: the trainer collects rollouts from the
# running system): 4 lockstep rollouts over DDS of the linear plant under the risk-neutral
# VSC gain, each from a random exciter impulse, through these links (delays U[0, 0.1 s]);
# the statistics of xi' from their trajectories; 50 SGDmax iterations of the VSC-Risk
# design from there with 2 trainer workers; then this scenario's run with the trained
# gain. Results: train/ (rollouts, statistics-over-dds, the trainer's run), and the run's.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 20
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 2.0}
train: {scenario: ../train/paper/vsc-risk.yaml, statistics_runs: 4, iterations: 50, workers: 2}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
