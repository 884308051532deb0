# Warnings are errors on our own code; generated DDS code is compiled
# without this target so fastddsgen's output cannot break the build.
add_library(mhm_warnings INTERFACE)
target_compile_options(mhm_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Wunused -Woverloaded-virtual -Wnull-dereference -Werror)

# mhm_target(NAME) applies the project's warnings to one of our targets.
function(mhm_target name)
  target_link_libraries(${name} PRIVATE mhm_warnings)
endfunction()
