# scenarios/launch/realtime.yaml with the WAMS links emulated in the transport path
# (../qos/participant-emulated-links.xml): the delays are wall-clock time on the wire, and
# the actuators command from the newest sample each link has delivered. The 0.06 s links:
# what UDP and a loaded machine add to each delay (2 to 15 ms here) took the VSC-Risk gain
# past its 0.1 s design range in runs here.
case: ../cases/ieee68.yaml
plant: {model: 6th, exciters: paper}
horizon_s: 10
step_s: 0.01
seed: 1
gain: ../gains/vsc-risk.csv
channel: {qos: ../qos/wams-h60ms.xml}
launch: {mode: realtime, fail_safe: hold_last, command_deadline_s: 0.5,
         participant: ../qos/participant-emulated-links.xml}
disturbances:
  - {type: fault, bus: 29, start_s: 0.1, clear_s: 0.15, reactance_pu: 0.0001}
