add_subdirectory(view)    # herd_view: the viewer's web server and live feed, and its page
add_subdirectory(export)  # the MCAP writer (node, @mcap/core) and its node modules
# Everything of the user's command but main(): the unit tests (tests/cli) reach its parts.
add_library(herd_cli STATIC supervisor.cpp commands.cpp run_validate.cpp run_choices.cpp run_acquire.cpp
                            run_children.cpp run_external.cpp run_monitor.cpp run_finish.cpp sweep.cpp sweep_spec.cpp
                            sweep_cells.cpp sweep_overrides.cpp generate.cpp
                            fault_scheduler.cpp run_participant.cpp paths.cpp in_process.cpp domain_lock.cpp keys.cpp
                            view/view_command.cpp export/export_command.cpp)
target_include_directories(herd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(herd_cli PUBLIC herd_dds herd_view)
add_executable(herd main.cpp)
target_link_libraries(herd PRIVATE herd_cli)
# The plot script travels beside the binaries, like the profiles: build/share/herd/.
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_run.py ${CMAKE_BINARY_DIR}/share/herd/plot_run.py COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py ${CMAKE_BINARY_DIR}/share/herd/plot_sweep.py COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/scripts/sweep_stats.py ${CMAKE_BINARY_DIR}/share/herd/sweep_stats.py COPYONLY)
