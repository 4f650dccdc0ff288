add_executable(herd-sheep main.cpp)
target_link_libraries(herd-sheep PRIVATE herd_agent)
