find_package(GTest REQUIRED)
include(GoogleTest)

# Table 5 poses, shared by the tests and tools/pictures (no GoogleTest in it).
add_library(smplsynth_npt_table5 STATIC support/npt_table5.cpp)
target_include_directories(smplsynth_npt_table5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smplsynth_npt_table5 PUBLIC smplsynth)

add_library(smplsynth_test_support STATIC support/test_data.cpp support/test_meshes.cpp support/tiny_datasets.cpp
  support/weights_files.cpp support/hostile_hdf5.cpp support/gltf_reader.cpp
  support/model_checks.cpp
  support/official_model_files.cpp support/png_reader.cpp)
# The tests may look inside a module: its private headers are found from src/.
target_include_directories(smplsynth_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(smplsynth_test_support PUBLIC
  SMPLSYNTH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(smplsynth_test_support PUBLIC smplsynth smplsynth_npt_table5 GTest::gtest
                      nlohmann_json::nlohmann_json)
# hostile_hdf5.cpp makes what io::hdf5 never writes (external links and storage), with HDF5 itself.
target_link_libraries(smplsynth_test_support PRIVATE PkgConfig::HDF5)
# png_reader.cpp reads pictures back with libpng's own reader, not the one smplsynth writes with.
target_link_libraries(smplsynth_test_support PRIVATE PNG::PNG)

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
  unit/io/exr_file_test.cpp
  unit/io/mesh_file_test.cpp
  unit/io/torch_checkpoint_test.cpp
  unit/body/rotation_test.cpp
  unit/body/model_file_test.cpp
  unit/body/model_test.cpp
  unit/body/default_body_test.cpp
  unit/body/forward_test.cpp
  unit/body/linear_blend_skinning_test.cpp
  unit/body/model_topology_test.cpp
  unit/body/checked_mesh_test.cpp
  unit/body/mesh_topology_test.cpp
  unit/body/self_intersection_test.cpp
  unit/body/vertex_parts_test.cpp
  unit/ranges/anatomy_test.cpp
  unit/ranges/clamp_test.cpp
  unit/ranges/diff_test.cpp
  unit/ranges/plausibility_test.cpp
  unit/ranges/sampler_test.cpp
  unit/ranges/table_file_test.cpp
  unit/dataset/manifest_test.cpp
  unit/dataset/plan_test.cpp
  unit/dataset/shard_range_test.cpp
  unit/dataset/triplet_test.cpp
  unit/transfer/check_methods_test.cpp
  unit/transfer/check_test.cpp
  unit/transfer/dataset_transfer_test.cpp
  unit/transfer/identity_details_test.cpp
  unit/transfer/metrics_test.cpp
  unit/transfer/norm_passes_test.cpp
  unit/transfer/npt_network_test.cpp
  unit/transfer/npt_weights_test.cpp
  unit/transfer/packed_gemm_test.cpp
  unit/transfer/skeleton_transfer_test.cpp
  unit/transfer/weights_file_test.cpp
  unit/render/camera_test.cpp
  unit/render/error_map_test.cpp
  unit/render/passes_test.cpp
  unit/render/png_test.cpp
  unit/render/rasterizer_test.cpp
  unit/render/shade_test.cpp
  unit/render/vertex_colours_test.cpp
  cli/check_cli_test.cpp
  cli/cli_test.cpp
  cli/export_cli_test.cpp
  cli/generate_crash_test.cpp
  cli/generate_test.cpp
  cli/job_array_test.cpp
  cli/json_summary_test.cpp
  cli/plan_flags_test.cpp
  cli/ranges_cli_test.cpp
  cli/ranges_sample_clamp_test.cpp
  cli/render_cli_test.cpp
  cli/transfer_cli_test.cpp
  cli/weights_cli_test.cpp
  unit/core/mersenne_twister_test.cpp
  unit/body/reference_forward_test.cpp
  unit/ranges/released_sampler_test.cpp
  unit/dataset/protocol_test.cpp
  unit/io/mesh_readers_test.cpp
  unit/io/hdf5_sources_test.cpp
  unit/dataset/index_file_test.cpp
  unit/core/threading_test.cpp
  unit/io/hdf5_format_test.cpp
  cli/standard_output_test.cpp
  unit/core/printable_test.cpp
  cli/export_gltf_cli_test.cpp
  unit/body/bone_heat_test.cpp
  unit/body/triangle_bvh_test.cpp
  unit/io/report_html_test.cpp
  unit/body/fit_model_test.cpp
  unit/body/family_test.cpp
  unit/ranges/family_tables_test.cpp
  unit/ranges/motion_file_test.cpp
  unit/body/default_animal_test.cpp
  unit/body/family_files_test.cpp
  cli/family_cli_test.cpp
  unit/render/text_test.cpp
  unit/render/image_test.cpp
  unit/render/transfer_sheet_test.cpp
  unit/body/smal_data_test.cpp
  cli/animal_cli_test.cpp
  unit/io/base64_test.cpp
  unit/io/gltf_file_test.cpp
  unit/transfer/check_page_test.cpp
)
target_link_libraries(smplsynth_tests PRIVATE smplsynth_test_support smplsynth_cli PNG::PNG GTest::gtest_main)
# Units of 8 test files: GoogleTest's and our headers are parsed, and their templates optimised,
# once per unit instead of once per file.
if(SMPLSYNTH_UNITY)
  set_target_properties(smplsynth_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
target_compile_definitions(smplsynth_tests PRIVATE SMPLSYNTH_BINARY="$<TARGET_FILE:smplsynth-cli>")
target_link_libraries(smplsynth_tests PRIVATE OpenMeshCore PkgConfig::OPENEXR nlohmann_json::nlohmann_json)
# Reading colours back instantiates OpenMesh's PropertyT<Vec3uc>::push_back, for which GCC 12
# reports a false -Wmaybe-uninitialized inside OpenMesh's and libstdc++'s headers (it is
# OpenMesh's code inlined here, so -isystem does not hide it). The file compiles on its own.
set_source_files_properties(cli/export_cli_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The tests read the built default body and animal and range tables and run the built binary.
add_dependencies(smplsynth_tests default_body default_animal range_tables smplsynth-cli report_viewer)
gtest_discover_tests(smplsynth_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# generate's output read by h5py and checked against an independent numpy forward pass, plus the
# PyTorch Dataset of examples/torch_dataset.py (Debian python3-h5py, python3-numpy, python3-torch).
add_test(NAME generated_dataset_h5py
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_generated_dataset.py
                 $<TARGET_FILE:smplsynth-cli> ${PROJECT_BINARY_DIR}/share/smplsynth/default_body.npz)
set_tests_properties(generated_dataset_h5py PROPERTIES TIMEOUT 300 COST 200)

# generate --preset npt-released against a Python re-run of the NPT authors' generator (OBJ bytes).
add_test(NAME npt_released_vs_authors
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_npt_released.py
                 $<TARGET_FILE:smplsynth-cli>)
set_tests_properties(npt_released_vs_authors PROPERTIES TIMEOUT 300 COST 300)

# The two trainers' tests (tools/npt) test Python code; their few calls of the command are
# covered under the sanitizers by the command's own tests, so they run in the plain builds only
# (under ASan they took 6 of CI's CPU-minutes: docs/building.md).
if(NOT SMPLSYNTH_SANITIZE)
# tools/npt/train.py: 2-step runs on a tiny dataset, resume, and `smplsynth check` on its checkpoint.
add_test(NAME train_py_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_train.py
                 $<TARGET_FILE:smplsynth-cli>)
# The longest tests start first (COST), so that none of them runs alone at the end of `ctest -j`.
set_tests_properties(train_py_smoke PROPERTIES TIMEOUT 300 COST 1000)

# tools/npt/train_gpu.py on the CPU: its PyTorch LBS against `smplsynth forward`, the plan export,
# a tiny training run, resume, the wall-clock budget, and `smplsynth check` on its weights.
add_test(NAME gpu_path_py
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_gpu_path.py
                 $<TARGET_FILE:smplsynth-cli>)
set_tests_properties(gpu_path_py PROPERTIES TIMEOUT 300 COST 900)
endif()

# `import smplsynth` (src/python/) under pytest (Debian python3-pytest), checked against the command
# of the same build tree; absent where the module is not built (sanitizer builds: CMakeLists.txt).
if(SMPLSYNTH_PYTHON)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -rfE -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/module)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 COST 300 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SMPLSYNTH_BINARY=$<TARGET_FILE:smplsynth-cli>;PYTHONDONTWRITEBYTECODE=1")
endif()

# The allocation ladder: a small flow of every command and the module's calls under shrinking
# address-space limits (docs/reliability.md); each rung succeeds as without a limit or says out
# of memory. Needs the module, so absent where it is not built.
if(SMPLSYNTH_PYTHON)
  add_test(NAME allocation_ladder
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_allocation_ladder.py
                   $<TARGET_FILE:smplsynth-cli> ${PROJECT_BINARY_DIR}/python
                   ${PROJECT_SOURCE_DIR}/weights/npt-default-body.pt)
  set_tests_properties(allocation_ladder PROPERTIES TIMEOUT 600 COST 800)
endif()

# examples/read_shard on a small shuffled dataset, through dataset.h5 and through one shard.
set(SMPLSYNTH_EXAMPLE_DATA ${CMAKE_CURRENT_BINARY_DIR}/example_dataset)
add_test(NAME example_dataset_generate
         COMMAND smplsynth-cli generate --out ${SMPLSYNTH_EXAMPLE_DATA} --force --quiet
                 --identities 4 --poses 6 --triplets 5 --shard-size 3 --shuffle-vertices)
set_tests_properties(example_dataset_generate PROPERTIES FIXTURES_SETUP example_dataset)
add_test(NAME example_read_shard_index
         COMMAND read_shard ${SMPLSYNTH_EXAMPLE_DATA}/dataset.h5 train 4)
add_test(NAME example_read_shard_file
         COMMAND read_shard ${SMPLSYNTH_EXAMPLE_DATA}/train/shard-00001.h5 1)
set_tests_properties(example_read_shard_index example_read_shard_file PROPERTIES
                     FIXTURES_REQUIRED example_dataset
                     PASS_REGULAR_EXPRESSION "faces rebuilt for the identity/target order")

# generate under mpirun: only in a build with -DSMPLSYNTH_MPI=ON (tools/dev.sh test builds the
# mpi preset for these alone: ctest -L mpi).
if(SMPLSYNTH_MPI)
  add_executable(smplsynth_mpi_tests cli/mpi_generate_test.cpp)
  target_link_libraries(smplsynth_mpi_tests PRIVATE smplsynth_test_support GTest::gtest_main)
  target_compile_definitions(smplsynth_mpi_tests PRIVATE
    SMPLSYNTH_BINARY="$<TARGET_FILE:smplsynth-cli>" SMPLSYNTH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(smplsynth_mpi_tests default_body range_tables smplsynth-cli)
  gtest_discover_tests(smplsynth_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS mpi)
endif()

# export --format gltf|glb checked by the Khronos glTF Validator (npm gltf-validator, installed
# globally by tools/dev.sh; the test fails, saying so, where it is not): zero errors in an animation of
# the default body and in one of the tiny model, whose pose correctives are morph targets.
set(SMPLSYNTH_GLTF_DIR ${CMAKE_CURRENT_BINARY_DIR}/gltf_export)
add_test(NAME gltf_export_files
         COMMAND ${CMAKE_COMMAND} -E env SMPLSYNTH=$<TARGET_FILE:smplsynth-cli>
                 OUT=${SMPLSYNTH_GLTF_DIR} DATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                 /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/gltf/export_files.sh)
set_tests_properties(gltf_export_files PROPERTIES FIXTURES_SETUP gltf_export)
find_program(SMPLSYNTH_NODE node)
find_program(SMPLSYNTH_NPM npm)
if(SMPLSYNTH_NODE AND SMPLSYNTH_NPM)
  execute_process(COMMAND ${SMPLSYNTH_NPM} root -g OUTPUT_VARIABLE SMPLSYNTH_NODE_MODULES
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  add_test(NAME gltf_validator
           COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${SMPLSYNTH_NODE_MODULES}
                   ${SMPLSYNTH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.js
                   ${SMPLSYNTH_GLTF_DIR}/walk.glb ${SMPLSYNTH_GLTF_DIR}/walk.gltf
                   ${SMPLSYNTH_GLTF_DIR}/tiny.glb)
  set_tests_properties(gltf_validator PROPERTIES FIXTURES_REQUIRED gltf_export)
else()
  add_test(NAME gltf_validator COMMAND /bin/sh -c
           "echo 'node and npm are not installed, so neither is the glTF Validator: tools/dev.sh test installs them'; exit 1")
endif()

# check --report's web page in headless Chromium over the DevTools protocol (Debian chromium and
# python3-websocket; skipped, saying so, where either is missing or three.js was not built in):
# it loads from file:// without errors or other requests, its 3D viewer draws and switches
# entries, and its tables hold check.json's numbers.
add_test(NAME check_page_browser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_check_page.py
                 $<TARGET_FILE:smplsynth-cli> ${CMAKE_CURRENT_SOURCE_DIR}/data/transfer/small_original.zip.pt)
set_tests_properties(check_page_browser PROPERTIES TIMEOUT 120 COST 100 SKIP_RETURN_CODE 77)

# export --format glb --viewer's page in headless Chromium (the same tools as check_page_browser,
# skipped likewise): it loads from file:// without errors or other requests, draws the skinned
# body, plays its animation and stops on pause.
add_test(NAME export_player_browser
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/python/test_export_player.py
                 $<TARGET_FILE:smplsynth-cli> ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_forward_ref.npz)
set_tests_properties(export_player_browser PROPERTIES TIMEOUT 60 COST 20 SKIP_RETURN_CODE 77)
