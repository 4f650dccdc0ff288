# herd_world: the world process's parts (DDS inbox, command gate, run guard, state publisher, the
# tick loop around herd_core's tick engine), unit-tested in tests/world; herd-world is its main().
add_library(herd_world STATIC
  world_app.cpp world_tick.cpp world_agents.cpp world_checkpoint.cpp world_summary.cpp
  world_sim.cpp world_plan.cpp latency_book.cpp inbox.cpp command_gate.cpp run_guard.cpp state_publisher.cpp)
target_include_directories(herd_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(herd_world PUBLIC herd_dds)
add_executable(herd-world main.cpp)
target_link_libraries(herd-world PRIVATE herd_world)
