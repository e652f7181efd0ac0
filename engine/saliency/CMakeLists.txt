# heed_saliency: dense optical flow and the Itti-Koch motion channel
# (paper, section III-A).
add_library(heed_saliency
  motion_saliency.cc
)
target_link_libraries(heed_saliency PUBLIC heed_core ${OpenCV_LIBS})
