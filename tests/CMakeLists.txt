include(GoogleTest)
include(MhmTests)
# tests/unit/<library> mirrors the source folders; the other folders are the
# areas run against real processes (integration, faults, compose, network,
# dashboard) or the simulator (sim). Each owns its CMakeLists. A folder
# listed here and missing fails the configure, and so does a test file
# missing from its folder: a test is never dropped silently. tests/README.md
# says how test targets are named.
# The store's tests (restart, audit) need only mhm_store and SQLite, which
# every build has.
foreach(dir unit/config unit/core unit/sim unit/store sim)
  add_subdirectory(${dir})
endforeach()
if(MHM_WITH_DDS)
  # The wire types come with the DDS build.
  foreach(dir support unit/wire unit/manager_dds unit/agents unit/clients unit/dashboard integration faults compose dashboard network)
    add_subdirectory(${dir})
  endforeach()
endif()
