# IEEE C37.118.2 frames: encoding, parsing, a byte stream cut into frames. No DDS, no
# sockets: the gateway process (pmu_gateway/) puts them on TCP, the tests and the fuzz
# target use them alone.
add_library(wadc_c37118 STATIC frames.cpp frame_stream.cpp)
target_include_directories(wadc_c37118 PUBLIC ${PROJECT_SOURCE_DIR})
