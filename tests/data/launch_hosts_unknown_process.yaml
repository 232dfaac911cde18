# Bad input for wadc launch: a host runs an agent the case does not have (area-6).
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
launch:
  hosts:
    - {name: grid, address: 10.0.0.1, processes: [grid_sim, vsc-V1, vsc-V2, vsc-V3]}
    - {name: areas, address: 10.0.0.2, processes: [area-1, area-2, area-3, area-4, area-5, area-6]}
