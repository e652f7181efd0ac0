heed_add_test(devset_test SOURCES devset_test.cc LIBS heed_eval heed_sim)
heed_add_test(score_test SOURCES score_test.cc LIBS heed_eval)
heed_add_test(evaluator_test SOURCES evaluator_test.cc LIBS heed_eval)
heed_add_test(novel_devset_test SOURCES novel_devset_test.cc LIBS heed_eval heed_sim)
