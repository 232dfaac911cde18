# scenarios/launch/realtime-emulated-links.yaml on two machines, 10.0.0.1 (grid_sim and the VSC
# agents) and 10.0.0.2 (the area agents): on each, with this build and these files at the
# same paths, `wadc launch scenarios/launch/two-hosts.yaml --host NAME --out RUN` (README).
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 10
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms-best-effort.xml}
launch: {mode: realtime, fail_safe: hold_last, command_deadline_s: 0.5,
         scheduling: {policy: fifo, priority: 10},
         participant: ../qos/participant-emulated-links.xml,
         hosts: [{name: grid, address: 10.0.0.1, processes: [grid_sim, vsc-V1, vsc-V2, vsc-V3]},
                 {name: areas, address: 10.0.0.2, processes: [area-1, area-2, area-3, area-4, area-5]}]}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
