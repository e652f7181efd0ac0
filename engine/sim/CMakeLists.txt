# Scenario loading and the simulated demonstrator (no GL).
add_library(heed_sim
  scenario.cc
  scene_events.cc
  scenario_loader.cc
  demonstrator.cc
  truth_writer.cc
)
heed_module_headers(heed_sim engine/sim)
target_link_libraries(heed_sim PUBLIC heed_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)

# The EGL offscreen renderer of the simulated desk.
add_library(heed_render
  egl_context.cc
  desk_renderer.cc
  render_scene.cc
  camera_effects.cc
  link_codec.cc
  webcam_rig.cc
)
heed_module_headers(heed_render engine/sim)
target_link_libraries(heed_render PUBLIC heed_sim ${OpenCV_LIBS} PRIVATE OpenGL::OpenGL OpenGL::EGL apriltag::apriltag apriltag::apriltag-utils)
target_compile_definitions(heed_render PRIVATE GL_GLEXT_PROTOTYPES)
# The H.264 link of a simulated IP camera: FFmpeg's encoder and decoder
# (libavcodec-dev, the FFmpeg Debian's OpenCV is built on).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAVCODEC REQUIRED IMPORTED_TARGET libavcodec libavutil)
target_link_libraries(heed_render PRIVATE PkgConfig::LIBAVCODEC)
