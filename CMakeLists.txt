cmake_minimum_required(VERSION 3.25)
project(smplsynth VERSION 0.1.0 DESCRIPTION "Synthetic SMPL data for 3D pose transfer" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(SMPLSYNTH_NATIVE "Compile everything with -march=native (not portable)" OFF)
option(SMPLSYNTH_TESTS "Build the tests" ON)
option(SMPLSYNTH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SMPLSYNTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SMPLSYNTH_MPI "generate under mpirun: ranks share the shards (Open MPI; docs/scale-out.md)" OFF)
option(SMPLSYNTH_WERROR "Make a warning in smplsynth's own code an error (CI does; users need not)" OFF)
option(SMPLSYNTH_UNITY "Compile the command and the tests as a few large units (docs/building.md)" ON)
option(SMPLSYNTH_CCACHE "Compile through ccache when it is installed" ON)

# The Python extension module (src/python/, docs/python.md), on when pybind11 is installed (Debian
# pybind11-dev). Not in sanitizer builds: an extension built with ASan can only be imported by a
# python started with the ASan runtime preloaded (LD_PRELOAD), under which the interpreter's own
# allocations make LeakSanitizer's report useless; the Python tests check leaks by RSS instead.
# For Debian's interpreter (/usr/bin/python3, which has python3-numpy and python3-torch), not
# whichever python3 comes first on PATH (a pyenv shim, a venv); -DPython_EXECUTABLE=... chooses.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.10 CONFIG QUIET)
if(pybind11_FOUND AND Python_FOUND AND NOT SMPLSYNTH_SANITIZE AND NOT SMPLSYNTH_FUZZ)
  set(SMPLSYNTH_PYTHON_DEFAULT ON)
else()
  set(SMPLSYNTH_PYTHON_DEFAULT OFF)
endif()
option(SMPLSYNTH_PYTHON "Build the Python module `import smplsynth` (pybind11; docs/python.md)"
       ${SMPLSYNTH_PYTHON_DEFAULT})
if(SMPLSYNTH_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python_FOUND)
    message(FATAL_ERROR "SMPLSYNTH_PYTHON needs pybind11 and Python's headers (Debian: pybind11-dev, python3-dev)")
  endif()
  # The module libraries are linked into the extension, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# ccache, with paths taken relative to the source tree, so that clones of the repository (CI makes
# a fresh one each run) and build folders of the same flags share their objects.
if(SMPLSYNTH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(SMPLSYNTH_CCACHE_PROGRAM ccache)
  if(SMPLSYNTH_CCACHE_PROGRAM)
    # With -g, ccache also hashes the working directory, because the objects' debug information
    # names it; relative names (-fdebug-prefix-map) make that unnecessary (CCACHE_NOHASHDIR).
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        CCACHE_NOHASHDIR=1 ${SMPLSYNTH_CCACHE_PROGRAM})
    add_compile_options(-fdebug-prefix-map=${PROJECT_SOURCE_DIR}=.)
  endif()
endif()

# Third-party headers come in through imported targets, whose include folders are system folders
# (-isystem): their warnings are theirs. Everything compiled here is ours.
add_compile_options(-Wall -Wextra -Wpedantic)
if(SMPLSYNTH_WERROR)
  add_compile_options(-Werror)
endif()
if(SMPLSYNTH_NATIVE)
  add_compile_options(-march=native)
endif()
if(SMPLSYNTH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # target_clones (ifunc resolvers) run before the sanitizer runtime is ready.
  add_compile_definitions(SMPLSYNTH_NO_CLONES)
  # GCC's manual: sanitizers raise the rate of false -Wmaybe-uninitialized warnings (here inside
  # OpenMesh's PropertyT::push_back), and it advises against -Werror with them. The release build
  # keeps the warning, and is the one CI builds with -Werror.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Debian's libzip CMake config also wants the zip tools binaries; pkg-config needs only the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# FindHDF5 wants the C language enabled; Debian's hdf5.pc (the serial library) does not.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5>=1.10)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CLI11 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(PNG REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# Debian's OpenEXR/Imath CMake configs reference Python bindings that are not installed; the .pc
# files name only the libraries.
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR>=3.1)
find_package(embree 3.13 REQUIRED CONFIG)

# --- the library: one target per module, each linking only the modules below it -----------------
# docs/design.md draws the layers. A module's public headers are include/smplsynth/<module>/; the
# build gives each module an include root of its own (build/module-headers/<module>/smplsynth/
# <module>, a link to that folder), and a target sees only the roots of the modules it links, so
# an include of a module above or beside it fails to compile (tests/layering checks that). Private
# headers sit beside their sources and are included by a path relative to the including file.
function(smplsynth_module name)
  cmake_parse_arguments(PARSE_ARGV 1 MODULE "" "" "SOURCES;BELOW;PUBLIC;PRIVATE")
  set(root ${PROJECT_BINARY_DIR}/module-headers/${name})
  file(MAKE_DIRECTORY ${root}/smplsynth)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/smplsynth/${name} ${root}/smplsynth/${name} SYMBOLIC)
  add_library(smplsynth_${name} STATIC ${MODULE_SOURCES})
  list(TRANSFORM MODULE_BELOW PREPEND smplsynth_)
  target_include_directories(smplsynth_${name} PUBLIC ${root})
  target_link_libraries(smplsynth_${name} PUBLIC ${MODULE_BELOW} ${MODULE_PUBLIC} PRIVATE ${MODULE_PRIVATE})
endfunction()

smplsynth_module(core
  SOURCES src/core/data_files.cpp src/core/error.cpp src/core/mersenne_twister.cpp
          src/core/progress.cpp src/core/random.cpp src/core/serial_worker.cpp src/core/sha256.cpp src/core/suggest.cpp
          src/core/threading.cpp src/core/utf8.cpp src/core/version.cpp src/core/printable.cpp
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE OpenSSL::Crypto)
smplsynth_module(io BELOW core
  SOURCES src/io/base64.cpp src/io/file.cpp src/io/hdf5.cpp src/io/hdf5_format.cpp src/io/hdf5_guards.cpp
          src/io/exr_file.cpp src/io/gltf_file.cpp src/io/mesh_file.cpp src/io/report_html.cpp
          src/io/mesh_reader.cpp src/io/obj_reader.cpp src/io/off_reader.cpp src/io/ply_reader.cpp
          src/io/ndarray.cpp src/io/npy.cpp src/io/obj_text.cpp src/io/npz.cpp
          src/io/numpy_pickle.cpp src/io/pickle.cpp src/io/state_dict.cpp
          src/io/torch_checkpoint.cpp src/io/zip_archive.cpp
  PRIVATE PkgConfig::LIBZIP PkgConfig::HDF5 OpenMeshCore PkgConfig::OPENEXR nlohmann_json::nlohmann_json)
smplsynth_module(body BELOW io core
  SOURCES src/body/blend_basis.cpp src/body/bone_heat.cpp src/body/checked_mesh.cpp
          src/body/default_animal.cpp src/body/default_body.cpp src/body/family.cpp
          src/body/fit_jacobian.cpp src/body/fit_model.cpp src/body/forward.cpp
          src/body/full_pose.cpp src/body/linear_blend_skinning.cpp src/body/mesh_topology.cpp
          src/body/model.cpp src/body/model_file.cpp src/body/model_topology.cpp
          src/body/random_model.cpp src/body/reference_forward.cpp src/body/regress_joints.cpp
          src/body/rotation.cpp src/body/smal_data.cpp
          src/body/self_intersection.cpp src/body/skinned_body.cpp src/body/skinning.cpp
          src/body/triangle_bvh.cpp src/body/vertex_normals.cpp
          src/body/vertex_parts.cpp src/body/synth/animal_plan.cpp src/body/synth/body_plan.cpp
          src/body/synth/isosurface.cpp src/body/synth/remesh.cpp src/body/synth/rig.cpp
          src/body/synth/synthesis.cpp
  PRIVATE OpenMeshCore OpenMeshTools)
smplsynth_module(ranges BELOW body io core
  SOURCES src/ranges/anatomy.cpp src/ranges/clamp.cpp src/ranges/diff.cpp
          src/ranges/motion_file.cpp src/ranges/plausibility.cpp src/ranges/released_sampler.cpp
          src/ranges/sampler.cpp src/ranges/shipped.cpp src/ranges/table.cpp src/ranges/table_file.cpp
  PRIVATE tomlplusplus::tomlplusplus)
smplsynth_module(dataset BELOW ranges body io core
  SOURCES src/dataset/assemble.cpp src/dataset/generate.cpp src/dataset/generate_pieces.cpp
          src/dataset/index_file.cpp src/dataset/manifest.cpp src/dataset/mesh_tree.cpp
          src/dataset/id_set.cpp src/dataset/piece_records.cpp src/dataset/plan.cpp
          src/dataset/plan_json.cpp src/dataset/plan_request.cpp src/dataset/protocol.cpp
          src/dataset/samples.cpp
          src/dataset/schema.cpp src/dataset/shard_range.cpp src/dataset/shard_reader.cpp
          src/dataset/shard_writer.cpp src/dataset/triplet.cpp src/dataset/verify.cpp
  PRIVATE nlohmann_json::nlohmann_json)
smplsynth_module(transfer BELOW dataset body io core
  SOURCES src/transfer/check.cpp src/transfer/check_page.cpp src/transfer/check_report.cpp src/transfer/dataset_transfer.cpp
          src/transfer/identity_details.cpp src/transfer/metrics.cpp src/transfer/norm_passes.cpp
          src/transfer/npt_network.cpp src/transfer/npt_weights.cpp src/transfer/packed_gemm.cpp
          src/transfer/skeleton_transfer.cpp src/transfer/weights_file.cpp
  PRIVATE nlohmann_json::nlohmann_json)
smplsynth_module(render BELOW body io core
  SOURCES src/render/camera.cpp src/render/embree_scene.cpp src/render/error_map.cpp
          src/render/font_6x13.cpp src/render/image.cpp
          src/render/layout.cpp src/render/mesh_sheet.cpp src/render/pass_file.cpp
          src/render/passes.cpp src/render/png.cpp
          src/render/rasterizer.cpp src/render/shade.cpp src/render/text.cpp
          src/render/transfer_sheet.cpp src/render/vertex_colours.cpp
  PRIVATE PNG::PNG embree)
set(SMPLSYNTH_MODULES core io body ranges dataset transfer render)
# Everything, for the examples, the tools and the tests.
add_library(smplsynth INTERFACE)
target_link_libraries(smplsynth INTERFACE smplsynth_transfer smplsynth_render)

# The users of core/simd.hpp pass 64-byte vectors to its always-inlined helpers; GCC's note about
# the vector ABI (which only matters across compilation units) is noise there.
set_source_files_properties(src/body/blend_basis.cpp src/body/skinning.cpp
                            src/transfer/norm_passes.cpp src/transfer/npt_network.cpp
                            src/transfer/packed_gemm.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
set_source_files_properties(src/core/version.cpp PROPERTIES COMPILE_DEFINITIONS
  SMPLSYNTH_VERSION="${PROJECT_VERSION}")
# The sampler's draws must round the same everywhere (sampler.hpp): no fused multiply-add.
set_source_files_properties(src/ranges/sampler.cpp src/ranges/released_sampler.cpp
                            src/core/mersenne_twister.cpp src/body/reference_forward.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# --- the command ------------------------------------------------------------------------------
add_library(smplsynth_cli STATIC
  src/cli/app.cpp
  src/cli/bench_generate.cpp
  src/cli/bench_lbs.cpp
  src/cli/bench_render.cpp
  src/cli/bench_skeleton.cpp
  src/cli/bench_transfer.cpp
  src/cli/body_params.cpp
  src/cli/check.cpp
  src/cli/export.cpp
  src/cli/forward.cpp
  src/cli/generate.cpp
  src/cli/gltf_export.cpp
  src/cli/manifest.cpp
  src/cli/mpi_job.cpp
  src/cli/verify.cpp
  src/cli/model_convert.cpp
  src/cli/model_info.cpp
  src/cli/mesh_inputs.cpp
  src/cli/plan_flags.cpp
  src/cli/model_random.cpp src/cli/model_synth.cpp
  src/cli/ranges_clamp.cpp
  src/cli/ranges_for_model.cpp
  src/cli/ranges_diff.cpp
  src/cli/ranges_sample.cpp
  src/cli/ranges_validate.cpp
  src/cli/render.cpp
  src/cli/scene_views.cpp
  src/cli/transfer.cpp
  src/cli/weights_convert.cpp
  src/cli/weights_info.cpp
  src/cli/standard_output.cpp
  src/cli/check_viewer.cpp
  src/cli/viewer_files.cpp
  src/cli/glb_player.cpp
)
target_link_libraries(smplsynth_cli PUBLIC smplsynth_transfer smplsynth_render CLI11::CLI11
                      PRIVATE nlohmann_json::nlohmann_json)
# Every subcommand file instantiates much the same CLI11 templates, and optimising those took most
# of each file's 12 s: two units of 13 files compile 5x faster than the 26 files one by one.
if(SMPLSYNTH_UNITY)
  set_target_properties(smplsynth_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 13)
  # Alone in every build, so that the units are the same with and without MPI.
  set_source_files_properties(src/cli/mpi_job.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
# MPI stays behind src/cli/mpi_job.cpp, the one file that includes mpi.h: only it gets MPI's headers
# (every other object is compiled exactly as in the default build), and the command links MPI.
if(SMPLSYNTH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(smplsynth_cli PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
  # MPI's headers as system headers (their warnings are theirs), and only its C API: Open MPI's
  # deprecated C++ bindings do not compile cleanly under -Wextra.
  set(SMPLSYNTH_MPI_INCLUDES)
  foreach(dir IN LISTS MPI_CXX_INCLUDE_DIRS)
    list(APPEND SMPLSYNTH_MPI_INCLUDES -isystem ${dir})
  endforeach()
  set_source_files_properties(src/cli/mpi_job.cpp PROPERTIES
    COMPILE_DEFINITIONS "SMPLSYNTH_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1"
    COMPILE_OPTIONS "${SMPLSYNTH_MPI_INCLUDES}")
endif()

add_executable(smplsynth-cli src/cli/main.cpp)
set_target_properties(smplsynth-cli PROPERTIES OUTPUT_NAME smplsynth)
target_link_libraries(smplsynth-cli PRIVATE smplsynth_cli)

# --- the default body and animal: made by the tool itself at build time (docs/default-body.md,
# docs/default-animal.md) ---------------------------------------------------------------------------
include(GNUInstallDirs)
set(SMPLSYNTH_DEFAULT_BODY ${PROJECT_BINARY_DIR}/share/smplsynth/default_body.npz)
set(SMPLSYNTH_DEFAULT_ANIMAL ${PROJECT_BINARY_DIR}/share/smplsynth/default_animal.npz)
file(GLOB SMPLSYNTH_SYNTH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/body/synth/*)
# A sanitizer build synthesises them 9x slower (97 s against 11 s for the body); CI's gives it the
# release build's files instead (SMPLSYNTH_DEFAULT_BODY_FROM, SMPLSYNTH_DEFAULT_ANIMAL_FROM), and
# the tests DefaultBody.SynthesisIsDeterministic... and DefaultAnimal.SynthesisIsDeterministic...
# still synthesise them under the sanitizers and compare the two bit for bit.
set(SMPLSYNTH_DEFAULT_BODY_FROM "" CACHE FILEPATH
    "Take the default body from this file (made by another build of the same sources) instead of synthesising it")
set(SMPLSYNTH_DEFAULT_ANIMAL_FROM "" CACHE FILEPATH
    "Take the default animal from this file (made by another build of the same sources) instead of synthesising it")
# OUTPUT made by `smplsynth model synth ARGN...` (WHAT, made by src/body/SOURCE), or copied from
# FROM when that is set.
function(smplsynth_synthesised_model output from what source)
  if(from)
    add_custom_command(
      OUTPUT ${output}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/smplsynth
      COMMAND ${CMAKE_COMMAND} -E copy ${from} ${output}
      DEPENDS ${from}
      COMMENT "Copying the ${what} from ${from}"
      VERBATIM)
  else()
    add_custom_command(
      OUTPUT ${output}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/smplsynth
      COMMAND smplsynth-cli model synth --quiet ${ARGN} --out ${output}
      DEPENDS ${SMPLSYNTH_SYNTH_SOURCES} ${PROJECT_SOURCE_DIR}/src/body/${source}
              ${PROJECT_SOURCE_DIR}/src/body/model_file.cpp ${PROJECT_SOURCE_DIR}/src/cli/model_synth.cpp
      COMMENT "Synthesising the ${what}"
      VERBATIM)
  endif()
endfunction()
smplsynth_synthesised_model(${SMPLSYNTH_DEFAULT_BODY} "${SMPLSYNTH_DEFAULT_BODY_FROM}"
                            "default body" default_body.cpp)
smplsynth_synthesised_model(${SMPLSYNTH_DEFAULT_ANIMAL} "${SMPLSYNTH_DEFAULT_ANIMAL_FROM}"
                            "default animal" default_animal.cpp --animal)
# The shipped range tables, beside the executable as they are once installed.
# The shipped range tables and the follow-up papers' published test lists (protocols/), beside the
# executable as they are once installed.
file(GLOB SMPLSYNTH_RANGE_TABLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ranges/*.toml
     ${PROJECT_SOURCE_DIR}/protocols/*_list)
set(SMPLSYNTH_BUILT_TABLES)
foreach(table ${SMPLSYNTH_RANGE_TABLES})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${table})
  set(built ${PROJECT_BINARY_DIR}/share/smplsynth/${name})
  add_custom_command(OUTPUT ${built} COMMAND ${CMAKE_COMMAND} -E copy ${table} ${built}
                     DEPENDS ${table} VERBATIM)
  list(APPEND SMPLSYNTH_BUILT_TABLES ${built})
endforeach()
add_custom_target(range_tables ALL DEPENDS ${SMPLSYNTH_BUILT_TABLES})
# The 3D viewer of `check --report`'s page (docs/transfer.md) and of `export --viewer`'s pages
# (docs/render.md): three.js's plain scripts from
# Debian's libjs-three (r111, MIT; ES modules do not load from file:// pages), the page's own
# viewer.js and a README naming the version and licence, beside the executable in
# share/smplsynth/viewer as once installed. Without the package the folder is not made, and check
# writes its page without the viewer, saying so.
set(SMPLSYNTH_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "three.js as libjs-three installs it")
set(SMPLSYNTH_VIEWER_DIR ${PROJECT_BINARY_DIR}/share/smplsynth/viewer)
set(SMPLSYNTH_THREE_FILES three.min.js examples/js/loaders/GLTFLoader.js
    examples/js/controls/OrbitControls.js)
set(SMPLSYNTH_VIEWER_FILES)
foreach(file ${SMPLSYNTH_THREE_FILES})
  if(EXISTS ${SMPLSYNTH_THREE_JS_DIR}/${file})
    get_filename_component(name ${file} NAME)
    add_custom_command(OUTPUT ${SMPLSYNTH_VIEWER_DIR}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy ${SMPLSYNTH_THREE_JS_DIR}/${file} ${SMPLSYNTH_VIEWER_DIR}/${name}
                       DEPENDS ${SMPLSYNTH_THREE_JS_DIR}/${file} VERBATIM)
    list(APPEND SMPLSYNTH_VIEWER_FILES ${SMPLSYNTH_VIEWER_DIR}/${name})
  endif()
endforeach()
list(LENGTH SMPLSYNTH_VIEWER_FILES SMPLSYNTH_THREE_FOUND)
if(SMPLSYNTH_THREE_FOUND EQUAL 3)
  file(READ ${SMPLSYNTH_THREE_JS_DIR}/three.min.js SMPLSYNTH_THREE_TEXT LIMIT 2000000)
  string(REGEX MATCH "REVISION=\"([0-9]+)\"" SMPLSYNTH_THREE_MATCH "${SMPLSYNTH_THREE_TEXT}")
  set(SMPLSYNTH_THREE_REVISION ${CMAKE_MATCH_1})
  unset(SMPLSYNTH_THREE_TEXT)
  configure_file(src/transfer/viewer/README.in ${SMPLSYNTH_VIEWER_DIR}/README @ONLY)
  # The pages' own scripts: viewer.js (check's report), player.js (export --viewer's pages).
  foreach(script viewer.js player.js)
    add_custom_command(OUTPUT ${SMPLSYNTH_VIEWER_DIR}/${script}
                       COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/src/transfer/viewer/${script}
                               ${SMPLSYNTH_VIEWER_DIR}/${script}
                       DEPENDS ${PROJECT_SOURCE_DIR}/src/transfer/viewer/${script} VERBATIM)
    list(APPEND SMPLSYNTH_VIEWER_FILES ${SMPLSYNTH_VIEWER_DIR}/${script})
  endforeach()
  add_custom_target(report_viewer ALL DEPENDS ${SMPLSYNTH_VIEWER_FILES})
  install(DIRECTORY ${SMPLSYNTH_VIEWER_DIR} DESTINATION ${CMAKE_INSTALL_DATADIR}/smplsynth)
else()
  message(STATUS "three.js not found in ${SMPLSYNTH_THREE_JS_DIR} (Debian: libjs-three): check reports will have no 3D viewer")
  add_custom_target(report_viewer)
endif()
if(SMPLSYNTH_FUZZ)
  add_custom_target(default_body DEPENDS ${SMPLSYNTH_DEFAULT_BODY})  # fuzzers do not need them
  add_custom_target(default_animal DEPENDS ${SMPLSYNTH_DEFAULT_ANIMAL})
else()
  add_custom_target(default_body ALL DEPENDS ${SMPLSYNTH_DEFAULT_BODY})
  add_custom_target(default_animal ALL DEPENDS ${SMPLSYNTH_DEFAULT_ANIMAL})
endif()

install(TARGETS smplsynth-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${SMPLSYNTH_DEFAULT_BODY} ${SMPLSYNTH_DEFAULT_ANIMAL}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/smplsynth)
install(DIRECTORY ranges/ DESTINATION ${CMAKE_INSTALL_DATADIR}/smplsynth/ranges)
install(DIRECTORY protocols/ DESTINATION ${CMAKE_INSTALL_DATADIR}/smplsynth/protocols)

if(NOT SMPLSYNTH_FUZZ)
  add_subdirectory(examples)
endif()
if(SMPLSYNTH_PYTHON)
  add_subdirectory(src/python)
endif()

# --- tests ------------------------------------------------------------------------------------
if(SMPLSYNTH_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/layering)
  add_subdirectory(tools/pictures)
endif()
# The libFuzzer targets (SMPLSYNTH_FUZZ), or with the tests their corpus replays.
if(SMPLSYNTH_FUZZ OR SMPLSYNTH_TESTS)
  add_subdirectory(tests/fuzz)
endif()
