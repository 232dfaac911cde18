# Bad input for wadc launch: rejected before any process starts (tests/CMakeLists.txt).
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
gain: ../../scenarios/gains/vsc.csv
channel: {qos: qos/not_xml.xml}
