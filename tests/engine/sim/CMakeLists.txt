heed_add_test(scenario_loader_test SOURCES scenario_loader_test.cc LIBS heed_sim)
heed_add_test(demonstrator_test SOURCES demonstrator_test.cc LIBS heed_sim)
heed_add_test(desk_renderer_test SOURCES desk_renderer_test.cc LIBS heed_render apriltag::apriltag ${OpenCV_LIBS})
heed_add_test(render_scene_test SOURCES render_scene_test.cc LIBS heed_render)
