add_library(heed_core
  atomic_file.cc
  camera_model.cc
  cpu_clock.cc
  worker_thread.cc
)
target_link_libraries(heed_core PUBLIC Eigen3::Eigen Threads::Threads)
