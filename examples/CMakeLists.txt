# Small programs a user copies from; built so that they keep compiling against the public API.
add_executable(read_shard read_shard.cpp)
target_link_libraries(read_shard PRIVATE smplsynth)
