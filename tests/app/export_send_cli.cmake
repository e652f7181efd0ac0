# `heed export` writes a task script that `heed send` reads, and `heed send`
# exits with the failure class's own status (docs/robot-link.md): 3 for an
# unreachable robot, 2 for a task file that does not read.
function(run expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "expected exit ${expected_rc}, got ${rc}: ${ARGN}\n${out}${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

file(MAKE_DIRECTORY ${OUT})
run(0 ${HEED} export ${DATA}/recognition-task1.json --out ${OUT}/task.json --text ${OUT}/task.txt
    --scenario ${DATA}/task1-shifted.json --approved-by ctest)
file(READ ${OUT}/task.txt text)
if(NOT text MATCHES "# approved: ctest [0-9T:Z-]+\nmoveUp\\(1\\)\nmoveLeft\\(1\\)\n")
  message(FATAL_ERROR "unexpected text task script:\n${text}")
endif()
# Port 1 on loopback: nobody listens there.
run(3 ${HEED} send ${OUT}/task.json --robot ws://127.0.0.1:1 --attempts 1)
if(NOT last_output MATCHES "robot unreachable at ws://127.0.0.1:1")
  message(FATAL_ERROR "no unreachable message: ${last_output}")
endif()
run(2 ${HEED} send ${OUT}/missing.json --robot ws://127.0.0.1:1)
run(2 ${HEED} send ${OUT}/task.json --robot http://127.0.0.1:1)
run(2 ${HEED} simon-sim --fault explode)
run(1 ${HEED} export ${DATA}/task1-shifted.json --out ${OUT}/bad.json --scenario ${DATA}/task1-shifted.json)
if(NOT last_output MATCHES "task1-shifted.json: actions: expected an array of recognised actions")
  message(FATAL_ERROR "no refusal naming the path: ${last_output}")
endif()
