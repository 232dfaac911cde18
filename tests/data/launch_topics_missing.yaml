# Bad input for wadc launch: a topics file without a profile a process needs; rejected
# before any process starts (tests/CMakeLists.txt).
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
launch: {topics: qos/topics_no_command_writer.xml}
