# Bad input for wadc launch: the case has 5 areas, the scenario asks for 4 area agents.
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
launch: {processes: {area_agents: 4, vsc_agents: 3}}
