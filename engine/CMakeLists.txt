# Engine libraries, one per module; dependencies point one way (core first).
# The recogniser (io, perception, saliency, relevance, hammer, pipeline) and
# task and session come before the simulator and see nothing of it; the
# scenario bridge stands above both.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(perception)
add_subdirectory(saliency)
add_subdirectory(relevance)
add_subdirectory(hammer)
add_subdirectory(task)
add_subdirectory(pipeline)
add_subdirectory(session)
add_subdirectory(consensus)
add_subdirectory(sim)
add_subdirectory(scenario_bridge)
add_subdirectory(robot)
add_subdirectory(eval)
