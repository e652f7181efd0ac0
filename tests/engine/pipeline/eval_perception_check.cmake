# Reads the report eval_shared_examples wrote and requires each scenario's
# perception against the simulator's truth (engine/eval/perception_error.h):
# the blocks nobody touches within MAX_UNTOUCHED_MEDIAN_MM at the median, and
# a current estimate in at least MIN_CURRENT of the block-frames. Fails when
# the report has no perception, or perception drifted.
#   cmake -DREPORT=... -DMAX_UNTOUCHED_MEDIAN_MM=2 -DMIN_CURRENT=0.9 -P eval_perception_check.cmake
file(READ "${REPORT}" report)
string(JSON count LENGTH "${report}" scenarios)
if(count EQUAL 0)
  message(FATAL_ERROR "${REPORT}: no scenarios")
endif()
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${report}" scenarios ${i} name)
  string(JSON median ERROR_VARIABLE missing GET "${report}" scenarios ${i} perception untouched median_mm)
  if(missing)
    message(FATAL_ERROR "${REPORT}: ${name} has no perception.untouched.median_mm (${missing})")
  endif()
  string(JSON samples GET "${report}" scenarios ${i} perception untouched samples)
  string(JSON all_samples GET "${report}" scenarios ${i} perception all samples)
  string(JSON current GET "${report}" scenarios ${i} perception current_fraction)
  message(STATUS "${name}: untouched median ${median} mm over ${samples} block-frames, current ${current}")
  # A task may touch every block: then only the estimates' share is checked.
  if(all_samples EQUAL 0 OR (samples GREATER 0 AND median GREATER MAX_UNTOUCHED_MEDIAN_MM)
     OR current LESS MIN_CURRENT)
    message(FATAL_ERROR "${name}: untouched median ${median} mm (at most ${MAX_UNTOUCHED_MEDIAN_MM}) over "
                        "${samples} block-frames, current ${current} (at least ${MIN_CURRENT})")
  endif()
endforeach()
