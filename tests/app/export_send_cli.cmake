# `heed export` writes a task script that `heed send` reads, and `heed send`
# exits with the failure class's own status (docs/robot-link.md): 3 for an
# unreachable robot, 2 for a task file that does not read.
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)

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
# A teaching-station review folder (docs/review-folder.md): the journalled
# edits are replayed, a rejected step is left out, the desk comes from the
# reviewed scenario, and a review with a step still pending is refused.
set(review ${OUT}/review)
file(REMOVE_RECURSE ${review})
file(MAKE_DIRECTORY ${review})
file(COPY_FILE ${DATA}/recognition-task1.json ${review}/recognition.json)
file(WRITE ${review}/review.json
  "{\"format\":\"heed-review/1\",\"source\":\"${DATA}/task1-shifted.json\",\"name\":\"reviewed\",\"created\":\"2026-12-15T00:00:00Z\"}\n")
set(edits "")
foreach(step RANGE 1 6)
  string(APPEND edits "{\"kind\":\"confirm\",\"step\":${step}}\n")
endforeach()
file(WRITE ${review}/edits.jsonl "${edits}")
run(1 ${HEED} export ${review} --out ${OUT}/pending.json)
if(NOT last_output MATCHES "pending")
  message(FATAL_ERROR "a review with pending steps was not refused as such: ${last_output}")
endif()
file(APPEND ${review}/edits.jsonl "{\"kind\":\"confirm\",\"step\":7}\n{\"kind\":\"reject\",\"step\":8}\n")
run(0 ${HEED} export ${review} --out ${OUT}/reviewed.json --text ${OUT}/reviewed.txt --approved-by ctest)
file(READ ${OUT}/reviewed.txt text)
if(NOT text MATCHES "moveDown\\(4\\)\n$" OR text MATCHES "placeRightOf\\(4,1\\)")
  message(FATAL_ERROR "the reviewed task does not leave the rejected step out:\n${text}")
endif()
