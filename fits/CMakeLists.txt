# gouge_fits: power-law, collapse, χ-fit, P(x), hysteresis fits and the sweep report
# (docs/fits.md). Headers in include/gouge/fits/; HDF5 and report files in io/.
file(GLOB fits_sources CONFIGURE_DEPENDS src/*.cpp io/*.cpp)
add_library(gouge_fits STATIC ${fits_sources})
target_include_directories(gouge_fits PUBLIC include)
target_link_libraries(gouge_fits PUBLIC gouge_support)
target_link_libraries(gouge_fits PUBLIC gouge_theory GSL::gsl Eigen3::Eigen HDF5::HDF5 fmt::fmt nlohmann_json::nlohmann_json
                      tomlplusplus::tomlplusplus)
# The report calls fits/scripts/report_plots.py from this source tree for its PNGs.
target_compile_definitions(gouge_fits PRIVATE GOUGE_FITS_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
