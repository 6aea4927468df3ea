# Runs `runout bench` on the tiny slab and checks the JSON it prints.
execute_process(COMMAND ${RUNOUT} bench --data ${DATA} --steps 2000 --threads 2 --pause 0
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "runout bench failed (${rc}): ${out}")
endif()
foreach(key particles steps seconds particle_steps_per_second threads peak_memory_bytes
            anon_memory_bytes baseline_anon_memory_bytes
            max_x_start max_x_end pause_seconds)
  string(JSON v ERROR_VARIABLE err GET "${out}" ${key})
  if(err)
    message(FATAL_ERROR "key '${key}' missing from: ${out}")
  endif()
endforeach()
string(JSON n GET "${out}" particles)
string(JSON x0 GET "${out}" max_x_start)
string(JSON x1 GET "${out}" max_x_end)
if(NOT n EQUAL 30)
  message(FATAL_ERROR "expected 30 particles, got ${n}")
endif()
# 0.4 s on a 30 degree incline with mu = 0.3: a free block would move
# 0.5 g (sin 30 - 0.3 cos 30) t^2 = 0.19 m; the front must have moved downslope.
if(NOT x1 GREATER x0)
  message(FATAL_ERROR "front did not advance: ${x0} -> ${x1}")
endif()

# The pause before the timed steps (--pause) is untimed and runs no step: the same front, and
# a step loop timed well below the pause. 2000 steps of 30 disks take milliseconds (under
# ASan well below 0.1 s), so a 1 s pause inside the timing could not stay under 0.5 s.
execute_process(COMMAND ${RUNOUT} bench --data ${DATA} --steps 2000 --threads 2 --pause 1
                OUTPUT_VARIABLE out2 RESULT_VARIABLE rc2)
if(NOT rc2 EQUAL 0)
  message(FATAL_ERROR "runout bench --pause 1 failed (${rc2}): ${out2}")
endif()
string(JSON x1p GET "${out2}" max_x_end)
string(JSON secp GET "${out2}" seconds)
string(JSON pause GET "${out2}" pause_seconds)
if(NOT x1p STREQUAL x1)
  message(FATAL_ERROR "the pause changed the front: ${x1} without, ${x1p} with")
endif()
if(NOT pause EQUAL 1 OR secp GREATER 0.5)
  message(FATAL_ERROR "pause ${pause} s, step loop ${secp} s: the pause must be untimed")
endif()

# The step clock (--step-times): one start per timed step, in time order (seconds from the
# first), one build per list build (the first, the construction's, before step 0), and the
# same front.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${RUNOUT} bench --data ${DATA} --steps 2000 --threads 2 --pause 0
                        --step-times ${OUT}/steps.json
                OUTPUT_VARIABLE out3 RESULT_VARIABLE rc3)
if(NOT rc3 EQUAL 0)
  message(FATAL_ERROR "runout bench --step-times failed (${rc3}): ${out3}")
endif()
string(JSON x1s GET "${out3}" max_x_end)
if(NOT x1s STREQUAL x1)
  message(FATAL_ERROR "the step clock changed the front: ${x1} without, ${x1s} with")
endif()
file(READ ${OUT}/steps.json clock)
string(JSON nsteps GET "${clock}" steps)
string(JSON nstarts LENGTH "${clock}" step_start_s)
string(JSON nbuilds LENGTH "${clock}" build_start_s)
string(JSON rebuilds GET "${out3}" neighbor_rebuilds)
if(NOT nsteps EQUAL 2000 OR NOT nstarts EQUAL 2000 OR NOT nbuilds EQUAL rebuilds)
  message(FATAL_ERROR "step clock: ${nsteps} steps, ${nstarts} starts, ${nbuilds} builds "
                      "for 2000 steps and ${rebuilds} builds")
endif()
string(JSON first GET "${clock}" step_start_s 0)
string(JSON last GET "${clock}" step_start_s 1999)
string(JSON end GET "${clock}" end_s)
if(NOT first EQUAL 0 OR NOT last GREATER first OR end LESS last)
  message(FATAL_ERROR "step clock out of order: first ${first}, last ${last}, end ${end} s")
endif()

# A file in a folder that does not exist: refused before the run, with the path named.
execute_process(COMMAND ${RUNOUT} bench --data ${DATA} --steps 10 --pause 0
                        --step-times ${OUT}/no/such/steps.json
                ERROR_VARIABLE err4 RESULT_VARIABLE rc4)
if(rc4 EQUAL 0 OR NOT err4 MATCHES "no/such/steps.json" OR EXISTS ${OUT}/no)
  message(FATAL_ERROR "--step-times into a missing folder: exit ${rc4}, message '${err4}'")
endif()
