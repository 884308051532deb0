include(GoogleTest)
include(MhmTests)
# One folder per area; each owns its CMakeLists. A folder listed here and
# missing fails the configure: a test is never dropped silently.
# The store's tests (restart, audit) need only mhm_store and SQLite, which
# every build has.
foreach(dir unit/config unit/core unit/sim unit/store sim)
  add_subdirectory(${dir})
endforeach()
if(MHM_WITH_DDS)
  # The wire types come with the DDS build.
  foreach(dir unit/wire unit/agents unit/clients unit/dashboard integration faults compose dashboard network)
    add_subdirectory(${dir})
  endforeach()
endif()
