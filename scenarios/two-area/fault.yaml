# Kundur's two-area system (../cases/two-area.yaml): a three-phase fault at bus 8, midway on
# the tie, cleared after 50 ms, on the 6th-order plant with the paper's first-order
# exciters, under the structured LQR gain lqr-structured-sg.csv (made by `wadc lqr
# ../cases/two-area.yaml --r 100 --sg-only --structured`). Open loop the inter-area mode
# (0.55 Hz) grows with these exciters (`wadc modes ../cases/two-area.yaml`).
case: ../cases/two-area.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 20
step_s: 0.01
seed: 1
gain: lqr-structured-sg.csv
disturbances:
  - {type: fault, bus: 8, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
