# Notebook test: every notebooks/*.ipynb executed headless (jupyter nbconvert --execute) on
# tiny runs the test makes; ctest reports SKIP (77) when Jupyter, h5py or matplotlib is missing.
add_test(NAME "notebooks: execute"
         COMMAND ${GOUGE_FIGURES_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_notebooks.py
                 $<TARGET_FILE:gouge> ${CMAKE_CURRENT_BINARY_DIR}/test-execute)
set_tests_properties("notebooks: execute" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
