# Bad input for wadc launch: links emulated in the transport need realtime; rejected before
# any process starts (tests/CMakeLists.txt).
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
channel: {qos: ../../scenarios/qos/wams-h60ms.xml}
launch: {mode: lockstep, participant: ../../scenarios/qos/participant-emulated-links.xml}
