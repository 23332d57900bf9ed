add_library(fixedpoint INTERFACE)
add_library(stewart::fixedpoint ALIAS fixedpoint)
target_include_directories(fixedpoint INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fixedpoint INTERFACE cxx_std_17)
