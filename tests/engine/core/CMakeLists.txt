heed_add_test(camera_model_test SOURCES camera_model_test.cc LIBS heed_core ${OpenCV_LIBS})
heed_add_test(atomic_file_test SOURCES atomic_file_test.cc LIBS heed_core Threads::Threads)
heed_add_test(worker_thread_test SOURCES worker_thread_test.cc LIBS heed_core)
