# afc_set_warnings(TARGET): the project's warning set, applied to afc's own targets only, so
# that third-party headers (included as SYSTEM) do not fail a -Werror build.
function(afc_set_warnings target)
  get_target_property(kind ${target} TYPE)
  set(scope PRIVATE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} ${scope} -Wall -Wextra -Wpedantic -Wshadow)
  if(AFC_WARNINGS_AS_ERRORS)
    target_compile_options(${target} ${scope} -Werror)
  endif()
endfunction()
