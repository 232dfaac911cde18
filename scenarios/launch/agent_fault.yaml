# A process dies mid-run: kill area_agent --area 3 (G14's PMU and exciter) while this runs,
# and grid_sim holds G14's last input (fail-safe hold_last) after command_deadline_s, the
# other actuators stop waiting for G14's PMU after half of it, and the run goes on. Start the
# agent again by hand (README, "Processes by hand") and it joins at the current step with
# the current policy. tests/fault_checks.py does exactly this. Over UDP only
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
