add_executable(herd-sheepdog main.cpp)
target_link_libraries(herd-sheepdog PRIVATE herd_agent)
