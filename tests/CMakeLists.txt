include(GoogleTest)
include(MhmTests)
# One folder per area; each owns its CMakeLists.
# The store's tests (restart, audit) need only mhm_store and SQLite, which
# every build has.
foreach(dir unit/config unit/core unit/sim unit/store sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(MHM_WITH_DDS)
  # The wire types come with the DDS build.
  foreach(dir unit/wire unit/agents unit/clients integration faults compose)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()
