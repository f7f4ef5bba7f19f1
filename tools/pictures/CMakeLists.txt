# Pictures for docs/: built with the tests (it shares their Table 5 pose sampler), not installed.
add_executable(default_body_pictures default_body_pictures.cpp)
target_link_libraries(default_body_pictures PRIVATE smplsynth smplsynth_npt_table5)
