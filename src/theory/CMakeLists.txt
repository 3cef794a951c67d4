# Owned by the theory module (issue 4). Placeholder until it lands.
add_library(shaker_theory INTERFACE)
target_include_directories(shaker_theory INTERFACE ${PROJECT_SOURCE_DIR}/include)
