# CTest driver (tests/CMakeLists.txt, test "package"): `cmake --install` the build into a temporary
# prefix, copy that tree elsewhere (the install must not depend on where it was put), then
#  1. the copied `meridian` bakes and renders with no MERIDIAN_* variable set: shaders and data
#     come from <prefix>/share/meridian;
#  2. tests/consumer configures against the copied prefix with find_package(Meridian CONFIG).
# Arguments: -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= -DGENERATOR= -DCXX=
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run.cmake: -D${v}= missing")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(installed ${WORK_DIR}/installed)
set(prefix ${WORK_DIR}/copied)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${installed})
file(COPY ${installed}/ DESTINATION ${prefix})
file(REMOVE_RECURSE ${installed})

foreach(f bin/meridian lib/libmeridian_mbake_c.so share/meridian/shaders/lighting.frag.spv
          share/meridian/data/weather/clear.json lib/cmake/Meridian/MeridianConfig.cmake
          lib/cmake/Meridian/MeridianConfigVersion.cmake lib/cmake/Meridian/MeridianTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# 1. The copied program, without the variables that point into a build tree.
set(env ${CMAKE_COMMAND} -E env --unset=MERIDIAN_SHADER_DIR --unset=MERIDIAN_DATA_DIR
    --unset=MERIDIAN_BIN)
run(${env} ${prefix}/bin/meridian bake --scene town --size 48 --spacing 4 --threads 2 --quiet
    --out ${WORK_DIR}/town.mbake)
# A preset that exists only in the copied tree: found only if the program looks in
# <exe>/../share/meridian/data (the source tree, its last fallback, does not have it).
configure_file(${prefix}/share/meridian/data/weather/clear.json
  ${prefix}/share/meridian/data/weather/installed_only.json COPYONLY)
run(${env} ${prefix}/bin/meridian render --bake ${WORK_DIR}/town.mbake --time 9.5
    --weather installed_only --resolution 64x36 --validation --out ${WORK_DIR}/frame.png)
if(NOT EXISTS ${WORK_DIR}/frame.png)
  message(FATAL_ERROR "render wrote no frame.png")
endif()

# 2. An engine's build against the copied prefix.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix} -DEXPECTED_PREFIX=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)

# 3. The engine's reader gives what `meridian probe` gives: at a probe's own column and ground
# height the interpolation weights are that probe's alone (bilinear 1, height fade 1, confidence
# 1), so the sampled irradiance for a normal is the probe's reconstruction (main program: glm and
# probes::probeAtHour; engine: minivec.h and mbake::Sampler). mbake_sample compares to 1e-5.
execute_process(COMMAND ${env} ${prefix}/bin/meridian probe --bake ${WORK_DIR}/town.mbake
                --at 0,0,1 --time 10.25 --normal 0.3,-0.2,0.9 --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE probe ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "meridian probe failed (${rc}): ${err}")
endif()
foreach(i 0 1 2)
  string(JSON p${i} GET "${probe}" position ${i})
  string(JSON e${i} GET "${probe}" normal_irradiance ${i})
endforeach()
run(${WORK_DIR}/consumer/mbake_sample ${WORK_DIR}/town.mbake ${p0} ${p1} ${p2} 10.25 0.3 -0.2 0.9
    ${e0} ${e1} ${e2})
# 4. The same through the C API from C (tests/consumer/sample_c.c), which also checks the info,
# the sector listing, de-normalization and that each error message names its input.
run(${WORK_DIR}/consumer/mbake_sample_c ${WORK_DIR}/town.mbake ${p0} ${p1} ${p2} 10.25 0.3 -0.2
    0.9 ${e0} ${e1} ${e2})
