# `heed consensus` on hand-made recognitions (issue 27): three of task 1,
# one with an extra move, one with a place read against the other
# neighbour; the consensus is task 1 with 2 of 3 on that place; two that
# disagree give a question; a recognition of another desk's blocks, an
# empty one and a file that is not a recognition are refused naming the
# file; `heed export` of the consensus writes each step's agreement.
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)

# One recognition in `heed recognize --json`'s form, from "name:args" items.
function(recognition path)
  set(actions "")
  set(frame 10)
  foreach(item ${ARGN})
    string(REPLACE ":" ";" parts "${item}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    math(EXPR end "${frame} + 20")
    if(NOT actions STREQUAL "")
      string(APPEND actions ",")
    endif()
    string(APPEND actions "{\"name\":\"${name}\",\"args\":[${args}],\"begin\":${frame},\"end\":${end},\"lead\":${frame},"
                          "\"confidence\":50,\"conf_ratio\":1.5,\"runner_up\":\"\",\"margin\":50,\"implied\":false}")
    math(EXPR frame "${frame} + 30")
  endforeach()
  file(WRITE ${path} "{\"script\":[],\"actions\":[${actions}],\"registered\":[],\"registrations\":[],\"frames\":${frame},\"questions\":[]}\n")
endfunction()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(task1 moveUp:1 moveLeft:1 moveDown:1 placeRightOf:1,4 moveUp:4 moveRight:4 moveDown:4 placeRightOf:4,1)
recognition(${OUT}/r1.json ${task1})
recognition(${OUT}/r2.json moveUp:1 moveLeft:1 moveRight:1 moveLeft:1 moveDown:1 placeRightOf:1,4
                           moveUp:4 moveRight:4 moveDown:4 placeRightOf:4,1)
recognition(${OUT}/r3.json moveUp:1 moveLeft:1 moveDown:1 placeLeftOf:1,3 moveUp:4 moveRight:4 moveDown:4 placeRightOf:4,1)

run(0 ${HEED} consensus ${OUT}/r1.json ${OUT}/r2.json ${OUT}/r3.json --json ${OUT}/c.json --text ${OUT}/c.txt)
file(READ ${OUT}/c.txt text)
if(NOT text MATCHES "  4  placeRightOf\\(1,4\\)    2 of 3   \\(demonstration 3: placeLeftOf\\(1,3\\)\\)\n"
   OR NOT text MATCHES "  1  moveUp\\(1\\)            3 of 3\n" OR text MATCHES "question")
  message(FATAL_ERROR "unexpected consensus text:\n${text}")
endif()
file(READ ${OUT}/c.json json)
string(JSON format GET "${json}" format)
string(JSON script GET "${json}" script)
string(JSON agreement GET "${json}" steps 3 agreement)
string(JSON of GET "${json}" steps 3 of)
string(JSON steps LENGTH "${json}" steps)
string(JSON questions LENGTH "${json}" questions)
string(JSON outvoted LENGTH "${json}" outvoted)
if(NOT format STREQUAL "heed-consensus/1" OR NOT steps EQUAL 8 OR NOT agreement EQUAL 2 OR NOT of EQUAL 3
   OR NOT questions EQUAL 0 OR NOT outvoted EQUAL 2)
  message(FATAL_ERROR "unexpected consensus JSON:\n${json}")
endif()
if(NOT script MATCHES "\"moveUp\\(1\\)\",[ \n]*\"moveLeft\\(1\\)\",[ \n]*\"moveDown\\(1\\)\",[ \n]*\"placeRightOf\\(1,4\\)\"")
  message(FATAL_ERROR "unexpected consensus script: ${script}")
endif()

# The task script of the consensus carries each step's agreement.
run(0 ${HEED} export ${OUT}/c.json --out ${OUT}/task.json --scenario ${DATA}/task1-shifted.json --approved-by ctest)
file(READ ${OUT}/task.json task)
string(JSON agree GET "${task}" steps 3 agreement agree)
string(JSON agree_of GET "${task}" steps 3 agreement of)
string(JSON first GET "${task}" steps 0 agreement agree)
if(NOT agree EQUAL 2 OR NOT agree_of EQUAL 3 OR NOT first EQUAL 3)
  message(FATAL_ERROR "the exported task does not carry the agreement:\n${task}")
endif()

# Two that disagree on the place: a question there, never a silent pick.
run(0 ${HEED} consensus ${OUT}/r1.json ${OUT}/r3.json --text ${OUT}/two.txt)
file(READ ${OUT}/two.txt text)
if(NOT text MATCHES "question \\(split\\), step 4: [^\n]*; readings: placeRightOf\\(1,4\\) \\(1\\) placeLeftOf\\(1,3\\) \\(1\\)")
  message(FATAL_ERROR "no question where two demonstrations disagree:\n${text}")
endif()

# Refusals, each naming the file.
recognition(${OUT}/other-desk.json moveUp:7 moveRight:7 moveDown:7 placeRightOf:7,8)
run(1 ${HEED} consensus ${OUT}/r1.json ${OUT}/r2.json ${OUT}/other-desk.json --json ${OUT}/never.json)
if(NOT last_output MATCHES "other-desk.json: names blocks 7,8, of which 0 appear")
  message(FATAL_ERROR "a recognition of another desk's blocks was not refused by name: ${last_output}")
endif()
file(WRITE ${OUT}/empty.json "{\"script\":[],\"actions\":[],\"registered\":[],\"frames\":300,\"questions\":[]}\n")
run(1 ${HEED} consensus ${OUT}/r1.json ${OUT}/empty.json)
if(NOT last_output MATCHES "empty.json: no recognised step")
  message(FATAL_ERROR "an empty recognition was not refused by name: ${last_output}")
endif()
run(1 ${HEED} consensus ${OUT}/r1.json ${DATA}/task1-shifted.json)
if(NOT last_output MATCHES "task1-shifted.json: actions: expected an array of recognised actions")
  message(FATAL_ERROR "a file that is not a recognition was not refused by name: ${last_output}")
endif()
run(1 ${HEED} consensus ${OUT}/r1.json ${OUT})
if(NOT last_output MATCHES "neither a review")
  message(FATAL_ERROR "a plain folder was not refused: ${last_output}")
endif()
run(2 ${HEED} consensus ${OUT}/r1.json)
run(2 ${HEED} consensus ${OUT}/r1.json ${OUT}/r1.json)
if(EXISTS ${OUT}/never.json)
  message(FATAL_ERROR "a refused consensus wrote its output")
endif()
