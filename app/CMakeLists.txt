add_executable(heed
  main.cc
  commands.cc
  simulate_command.cc
)
target_compile_definitions(heed PRIVATE HEED_RESOURCE_DIR="${HEED_RESOURCE_DIR}")
target_link_libraries(heed PRIVATE heed_sim heed_render ${OpenCV_LIBS})
