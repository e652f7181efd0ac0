heed_add_test(camera_model_test SOURCES camera_model_test.cc LIBS heed_core ${OpenCV_LIBS})
