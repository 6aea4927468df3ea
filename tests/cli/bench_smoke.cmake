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
