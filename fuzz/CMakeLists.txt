# libFuzzer targets, one per reader (fuzz_<name>.cc), run by scripts/fuzz with the seed corpus
# fuzz/corpus/<name>. Built by the fuzz preset (clang-14, ASan + UBSan, everything compiled
# with -fsanitize=fuzzer-no-link so that libFuzzer sees coverage of the library too).
set(ecgrasp_fuzz_targets camera_json camera_yaml object_json scene_json params_json plans_json
                         urdf png pcd pipeline)
foreach(name ${ecgrasp_fuzz_targets})
  add_executable(fuzz_${name} fuzz_${name}.cc)
  ecgrasp_set_warnings(fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE ecgrasp::ecgrasp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
