# The layering rules of docs/architecture.md, checked on the #include lines of every source and
# header (run by ctest as `layering`; cmake -DROOT=<source dir> -P cmake/check_layers.cmake).
# CMake's PRIVATE links keep a library from linking upwards; this check also catches what links
# cannot see: the folders inside basso_cam (gcode/ and simulate/ never include strategy/) and
# headers reached through an include path without a link.
cmake_minimum_required(VERSION 3.25)
if(NOT ROOT)
  message(FATAL_ERROR "give -DROOT=<basso source dir>")
endif()

set(failures "")
# check(<folders> <forbidden include regex> <why>)
function(check folders forbidden why)
  foreach(folder ${folders})
    file(GLOB_RECURSE files "${ROOT}/${folder}/*.h" "${ROOT}/${folder}/*.cpp")
    foreach(file ${files})
      file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
      foreach(line ${lines})
        if(line MATCHES "${forbidden}")
          file(RELATIVE_PATH rel "${ROOT}" "${file}")
          string(STRIP "${line}" line)
          list(APPEND failures "${rel}: ${line} (${why})")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

set(above_base "basso/(core|cam|protocol|sim|pipeline|server|cli)/")
check("base" "${above_base}" "base uses only the standard library")
check("core" "basso/(cam|protocol|sim|pipeline|server|cli)/" "core uses only base")
check("cam" "basso/(protocol|sim|pipeline|server|cli)/" "cam uses only base and core")
check("cam/src/gcode;cam/src/simulate;cam/include/basso/cam/gcode;cam/include/basso/cam/simulate"
      "(basso/cam/strategy/|\"strategy/|basso/cam/job_spec\\.h)" "G-code and simulation never include strategies")
check("protocol/src;protocol/include" "basso/(core|cam|sim|pipeline|server|cli)/" "protocol uses only base")
check("protocol/sim" "basso/(pipeline|server|cli)/" "sim uses protocol, cam, core and base")
check("pipeline" "basso/(protocol|sim|server|cli)/" "pipeline uses base, core and cam")
check("server" "basso/cli/" "bassod links no CLI code")
check("cli" "basso/server/" "basso never includes the daemon's headers")

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "layering: includes against docs/architecture.md:\n  ${text}")
endif()
message(STATUS "layering: every include follows docs/architecture.md")
