vl_test(model_test
  SOURCES model_test.cc compression_test.cc model_index_test.cc catalogue_test.cc
  LIBS vl_model vl_geo)

vl_benchmark(catalogue_benchmark
  SOURCES catalogue_benchmark.cc
  LIBS vl_model vl_geo)

vl_benchmark(model_index_benchmark
  SOURCES model_index_benchmark.cc
  LIBS vl_model PkgConfig::FLANN)

# libFuzzer target for the .vlm loader (clang only). The loader's source is
# compiled into the fuzzer itself so that it carries coverage instrumentation.
if(VL_BUILD_FUZZERS)
  add_executable(model_loader_fuzzer model_loader_fuzzer.cc
                 ${PROJECT_SOURCE_DIR}/localizer/model/model.cc)
  target_compile_options(model_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(model_loader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(model_loader_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(model_loader_fuzzer PRIVATE vl_base Eigen3::Eigen)
  # Its seed corpus: small valid models (./vl.sh fuzz writes and uses it).
  add_executable(model_fuzz_seeds model_fuzz_seeds.cc)
  target_include_directories(model_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(model_fuzz_seeds PRIVATE vl_model)
endif()
