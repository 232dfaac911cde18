# wadc launch across two hosts: grid_sim and the VSC agents on one, the area agents on the
# other (addresses of documentation networks: this file is for bad-input tests, no run).
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
launch:
  hosts:
    - {name: grid, address: 192.0.2.1, processes: [grid_sim, vsc-V1, vsc-V2, vsc-V3]}
    - {name: areas, address: 192.0.2.2, processes: [area-1, area-2, area-3, area-4, area-5]}
