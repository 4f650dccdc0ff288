# herd_core: the algorithms, with no DDS header. Unit-tested on its own.
add_library(herd_core STATIC
  src/geometry.cpp
  src/formation.cpp
  src/grid_map.cpp
  src/planner.cpp
  src/laws.cpp
  src/sheepdog_controller.cpp
  src/sheep_controller.cpp
  src/strategy_registry.cpp
  src/routed_field.cpp
  src/routed_geometry.cpp
  src/routed_route.cpp
  src/routed_strategy.cpp
  src/world_model.cpp
  src/metrics.cpp
  src/scenario.cpp
  src/plan_json.cpp
  src/local_run.cpp
  src/deadline.cpp
  src/link_stats.cpp
  src/fault_plan.cpp
  src/file_keys.cpp
  src/loss_model.cpp
  src/sim_network.cpp
  src/fault_schedule.cpp
  src/run_recorder.cpp
  src/run_files.cpp
  src/checkpoint.cpp
  src/formation_builder.cpp
  src/generator.cpp
  src/generator_cluttered.cpp
  src/file_io.cpp
  src/state_digest.cpp
  src/tick_engine.cpp
  src/tick_engine_sim.cpp
  src/run_summary.cpp
  src/command_ledger.cpp
)
target_include_directories(herd_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
set_target_properties(herd_core PROPERTIES EXPORT_NAME core)
target_link_libraries(herd_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
