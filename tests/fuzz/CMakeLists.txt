# libFuzzer targets (tools/fuzz.sh). Configure a dedicated build directory with clang,
# -DADSX_FUZZ=ON -DADSX_SANITIZE=ON and CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link, so
# the libraries are instrumented for coverage and only these executables get libFuzzer's
# main (-fsanitize=fuzzer). ASan and UBSan come from ADSX_SANITIZE via adsx_config.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADSX_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT ADSX_SANITIZE)
  message(WARNING "ADSX_FUZZ without ADSX_SANITIZE: the fuzzers see crashes only, not ASan/UBSan reports")
endif()

function(adsx_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} adsx_config)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

adsx_add_fuzzer(fuzz_scene_loader adsx_scene)
adsx_add_fuzzer(fuzz_image_checks adsx_compare adsx_image)
adsx_add_fuzzer(fuzz_any_image adsx_image)
