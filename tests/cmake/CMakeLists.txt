# The build's own shape (architecture.md, "Dependencies point one way"): the
# recogniser's link closure holds neither the simulator nor the renderer,
# and every engine file includes only modules its target links.
add_test(NAME link_closure
  COMMAND ${CMAKE_COMMAND} -DLINK_GRAPH=${CMAKE_BINARY_DIR}/link_graph.cmake -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_closure_test.cmake)
