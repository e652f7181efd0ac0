# Tests of engine/io.
heed_add_test(calibration_test SOURCES calibration_test.cc LIBS heed_io)
heed_add_test(frame_source_test SOURCES frame_source_test.cc LIBS heed_io)
