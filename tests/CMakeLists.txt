find_package(GTest REQUIRED)
include(GoogleTest)

# Table 5 poses, shared by the tests and tools/pictures (no GoogleTest in it).
add_library(smplsynth_npt_table5 STATIC support/npt_table5.cpp)
target_include_directories(smplsynth_npt_table5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smplsynth_npt_table5 PUBLIC smplsynth)

add_library(smplsynth_test_support STATIC support/test_data.cpp support/test_meshes.cpp
  support/weights_files.cpp)
target_include_directories(smplsynth_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(smplsynth_test_support PUBLIC
  SMPLSYNTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(smplsynth_test_support PUBLIC smplsynth smplsynth_npt_table5 GTest::gtest)

add_executable(smplsynth_tests
  unit/core/suggest_test.cpp
  unit/core/random_test.cpp
  unit/core/sha256_test.cpp
  unit/core/utf8_test.cpp
  unit/io/npy_test.cpp
  unit/io/hdf5_test.cpp
  unit/io/npz_test.cpp
  unit/io/pickle_test.cpp
  unit/io/numpy_pickle_test.cpp
  unit/io/mesh_file_test.cpp
  unit/io/torch_checkpoint_test.cpp
  unit/body/rotation_test.cpp
  unit/body/model_file_test.cpp
  unit/body/model_test.cpp
  unit/body/default_body_test.cpp
  unit/body/forward_test.cpp
  unit/body/mesh_topology_test.cpp
  unit/body/self_intersection_test.cpp
  unit/ranges/anatomy_test.cpp
  unit/ranges/clamp_test.cpp
  unit/ranges/diff_test.cpp
  unit/ranges/plausibility_test.cpp
  unit/ranges/sampler_test.cpp
  unit/ranges/table_file_test.cpp
  unit/transfer/dataset_transfer_test.cpp
  unit/transfer/metrics_test.cpp
  unit/transfer/norm_passes_test.cpp
  unit/transfer/npt_network_test.cpp
  unit/transfer/npt_weights_test.cpp
  unit/transfer/packed_gemm_test.cpp
  unit/transfer/weights_file_test.cpp
  unit/render/camera_test.cpp
  unit/render/png_test.cpp
  unit/render/rasterizer_test.cpp
  unit/render/shade_test.cpp
  cli/cli_test.cpp
  cli/ranges_cli_test.cpp
  cli/ranges_sample_clamp_test.cpp
  cli/transfer_cli_test.cpp
  cli/weights_cli_test.cpp
)
target_link_libraries(smplsynth_tests PRIVATE smplsynth_test_support smplsynth_cli PNG::PNG GTest::gtest_main)
add_dependencies(smplsynth_tests default_body)  # default_body_test reads the built model
gtest_discover_tests(smplsynth_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
