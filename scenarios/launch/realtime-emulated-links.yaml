# scenarios/launch/realtime.yaml with the WAMS links emulated in the transport path
# (../qos/participant-emulated-links.xml): the delays are wall-clock time on the wire, and
# the actuators command from the newest sample each link has delivered. Best-effort links
# (wams-h100ms-best-effort.xml): over reliable ones, the heartbeats and repairs doubled the
# traffic and the path added 5 to 15 ms to every delay here, which took the VSC-Risk gain
# past its delay margin in some runs.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 10
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h100ms-best-effort.xml}
launch: {mode: realtime, fail_safe: hold_last, command_deadline_s: 0.5,
         scheduling: {policy: fifo, priority: 10},
         participant: ../qos/participant-emulated-links.xml}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
