# `heed simulate --video` writes the two cameras as video files that
# `heed recognize video:L,R` reads; two files of different lengths are named
# when opened, and the shorter one ending is an error naming it, with what
# was recognised up to there kept in OUT, marked "ended_early".
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
run(0 ${HEED} simulate ${SCENARIO} --video --frames 90 --out ${OUT}/long)
foreach(f left.avi right.avi times.csv truth.json)
  if(NOT EXISTS ${OUT}/long/${f})
    message(FATAL_ERROR "heed simulate --video wrote no ${f}")
  endif()
endforeach()
if(EXISTS ${OUT}/long/left)
  message(FATAL_ERROR "heed simulate --video also wrote image folders")
endif()
run(0 ${HEED} simulate ${SCENARIO} --video --frames 60 --out ${OUT}/short)

# The whole recording: every frame read, no warning.
run(0 ${HEED} recognize video:${OUT}/long/left.avi,${OUT}/long/right.avi --scenario ${SCENARIO}
    --json ${OUT}/whole.json --quiet)
file(READ ${OUT}/whole.json whole)
string(JSON frames GET "${whole}" frames)
if(NOT frames EQUAL 90)
  message(FATAL_ERROR "the whole recording gave ${frames} frames, not 90")
endif()
string(JSON warnings LENGTH "${whole}" warnings)
if(NOT warnings EQUAL 0)
  message(FATAL_ERROR "the whole recording gave warnings: ${whole}")
endif()
string(JSON ended ERROR_VARIABLE no_key GET "${whole}" ended_early)
if(NOT no_key)
  message(FATAL_ERROR "a whole recording is marked ended_early: ${ended}")
endif()

# The right camera's file cut short: named at open and at its end; exit 1;
# the 60 frames read are kept.
run(1 ${HEED} recognize video:${OUT}/long/left.avi,${OUT}/short/right.avi --scenario ${SCENARIO}
    --json ${OUT}/cut.json --quiet)
expect_in("${last_output}" "warning: right video ${OUT}/short/right.avi has 60 frames and left video ${OUT}/long/left.avi 90")
expect_in("${last_output}" "right video ${OUT}/short/right.avi: ends at frame 60")
expect_in("${last_output}" "is in ${OUT}/cut.json, marked \"ended_early\"")
file(READ ${OUT}/cut.json cut)
string(JSON frames GET "${cut}" frames)
if(NOT frames EQUAL 60)
  message(FATAL_ERROR "the cut recording kept ${frames} frames, not 60")
endif()
string(JSON ended GET "${cut}" ended_early)
expect_in("${ended}" "short/right.avi: ends at frame 60")
