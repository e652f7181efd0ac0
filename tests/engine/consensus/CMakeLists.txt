# Tests of engine/consensus: the alignment and the vote on hand-made
# sequences, the readers and the JSON (no rendering).
heed_add_test(heed_consensus_test
  SOURCES action_alignment_test.cc consensus_test.cc consensus_io_test.cc
  LIBS heed_consensus)
# End to end: three simulated repetitions of task 1 recognised from their
# pixels (a few minutes of CPU), one of them wrong on its own.
heed_add_test(heed_consensus_end_to_end_test
  SOURCES consensus_end_to_end_test.cc
  LIBS heed_consensus heed_pipeline heed_scenario_bridge heed_sim)
