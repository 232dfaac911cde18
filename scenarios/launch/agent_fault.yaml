# A process dies mid-run: kill area_agent --area 3 (G14's PMU and exciter) while this runs.
# In strict lockstep (launch.lockstep, the default) grid_sim holds the clock at that step:
# its command writer's liveliness lease says the agent is down, and the run waits for the
# restart (up to restart_timeout_s). Start the agent again by hand (README, "Processes by
# hand"): it gets the current policy, grid_sim sends it the steps its channels hold again,
# and the run goes on to the trajectory of the undisturbed one. With `lockstep: deadline`
# grid_sim instead holds G14's last input (fail-safe hold_last) after command_deadline_s, the
# other actuators stop waiting for G14's PMU after half of it, the run goes on, and the
# restarted agent joins at the current step. tests/fault_checks.py does both. Over UDP only
# (../qos/participant-udp.xml): a SIGKILLed process can leave its shared-memory port locked.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 60
step_s: 0.01
seed: 1
gain: ../gains/vsc.csv
channel: {qos: ../qos/wams-h100ms.xml}
launch: {mode: lockstep, fail_safe: hold_last, command_deadline_s: 1.0,
         participant: ../qos/participant-udp.xml}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
