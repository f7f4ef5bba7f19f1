# The module layers are a build rule (docs/design.md): a module's sources see the public headers
# of the modules it links and no others. Each probe is one source file compiled as if it were part
# of a module; `layering_probes` builds them one by one and expects exactly the forbidden ones to
# fail, for want of the header.
set(SMPLSYNTH_LAYER_PROBES
  # module   header it includes                        expected
  "core      smplsynth/io/file.hpp                     refused"
  "io        smplsynth/body/model.hpp                  refused"
  "body      smplsynth/ranges/table.hpp                refused"
  "ranges    smplsynth/dataset/plan.hpp                refused"
  "dataset   smplsynth/transfer/npt_network.hpp        refused"
  "dataset   smplsynth/render/camera.hpp               refused"
  "render    smplsynth/dataset/triplet.hpp             refused"
  "render    smplsynth/transfer/metrics.hpp            refused"
  "transfer  smplsynth/render/png.hpp                  refused"
  "transfer  smplsynth/dataset/triplet.hpp             compiles"
  "render    smplsynth/body/vertex_normals.hpp         compiles"
  "io        smplsynth/core/matrix.hpp                 compiles")
set(probes)
set(index 0)
foreach(probe IN LISTS SMPLSYNTH_LAYER_PROBES)
  string(REGEX REPLACE " +" ";" fields "${probe}")
  list(GET fields 0 module)
  list(GET fields 1 header)
  list(GET fields 2 expected)
  set(name layering_probe_${index}_${module})
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\nint ${name}();\n")
  add_library(${name} OBJECT EXCLUDE_FROM_ALL ${source})
  target_link_libraries(${name} PRIVATE smplsynth_${module})
  list(APPEND probes "${name}|${module}|${header}|${expected}")
  math(EXPR index "${index} + 1")
endforeach()

add_test(NAME layering_probes
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} "-DPROBES=${probes}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build_probes.cmake)
# The probes run the build tool in the build folder: nothing else may build there meanwhile.
set_tests_properties(layering_probes PROPERTIES RUN_SERIAL ON TIMEOUT 300)

# Library messages name fields, not the command line's flags (core/error.hpp).
add_test(NAME library_messages_name_fields
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/messages_name_fields.py ${PROJECT_SOURCE_DIR})
