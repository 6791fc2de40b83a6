# The constraint mathematics of the paper's section II and appendix. Depends on Eigen only.
file(GLOB STEADYHAND_CONSTRAINTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(steadyhand_constraints STATIC ${STEADYHAND_CONSTRAINTS_SOURCES})
add_library(steadyhand::constraints ALIAS steadyhand_constraints)
target_include_directories(steadyhand_constraints PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(steadyhand_constraints PUBLIC Eigen3::Eigen PRIVATE steadyhand_flags)
