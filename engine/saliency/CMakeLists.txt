# heed_saliency: dense optical flow and the Itti-Koch motion channel
# (paper, section III-A).
add_library(heed_saliency
  motion_saliency.cc
)
heed_module_headers(heed_saliency engine/saliency)
target_link_libraries(heed_saliency PUBLIC heed_core ${OpenCV_LIBS})
