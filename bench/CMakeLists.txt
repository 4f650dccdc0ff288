# Benchmarks (run them with scripts/bench.sh).
# herd-pingpong: the bare Fast DDS round trip between two processes, through herd_dds and the
# project's QoS profiles; the floor the world's per-tick round trip is compared against.
add_executable(herd-pingpong pingpong.cpp)
target_link_libraries(herd-pingpong PRIVATE herd_dds)
