# afc_set_unity_build(TARGET): with AFC_UNITY_BUILD, TARGET's sources are compiled in batches of
# AFC_UNITY_BATCH_SIZE, each batch one translation unit, so that the headers (GoogleTest, Eigen,
# the runtime's schemes) are parsed, and their templates instantiated and optimised, once per
# batch instead of once per file. That is what a cold build spends most of its time on.
function(afc_set_unity_build target)
  if(AFC_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${AFC_UNITY_BATCH_SIZE})
  endif()
endfunction()
