# gouge_theory: see docs/ and the headers in include/gouge/theory/.
file(GLOB theory_sources CONFIGURE_DEPENDS src/*.cpp io/*.cpp)
add_library(gouge_theory STATIC ${theory_sources})
target_include_directories(gouge_theory PUBLIC include)
target_link_libraries(gouge_theory PUBLIC gouge_support)
target_link_libraries(gouge_theory PUBLIC GSL::gsl Boost::headers HDF5::HDF5 fmt::fmt tomlplusplus::tomlplusplus)
