# Runs `runout bench` on the tiny slab and checks the JSON it prints.
execute_process(COMMAND ${RUNOUT} bench --data ${DATA} --steps 2000 --threads 2
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "runout bench failed (${rc}): ${out}")
endif()
foreach(key particles steps seconds particle_steps_per_second threads peak_memory_bytes
            anon_memory_bytes baseline_anon_memory_bytes
            max_x_start max_x_end)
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
