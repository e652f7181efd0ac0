# Tests of engine/saliency.
heed_add_test(motion_saliency_test SOURCES motion_saliency_test.cc LIBS heed_saliency ${OpenCV_LIBS})
