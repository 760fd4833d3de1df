# Header-only math helpers (rotations, Eigen config glue).
add_library(cs_math INTERFACE)
target_include_directories(cs_math INTERFACE ${COUNTERSWARM_SRC_ROOT})
target_link_libraries(cs_math INTERFACE cs_common Eigen3::Eigen)
