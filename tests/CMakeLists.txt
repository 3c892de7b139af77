find_package(GTest REQUIRED)
include(GoogleTest)

# Labels: unit (no GL), io (VTK/OpenImageIO files), gl (OSMesa renders), cli (the program).
function(volray_test name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main volray_warnings)
  target_compile_definitions(${name} PRIVATE VOLRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
                       ENVIRONMENT "VOLRAY_GOLDEN_OUT=${PROJECT_BINARY_DIR}/golden-diff")
endfunction()

volray_test(volray_unit_tests unit
  core/transfer_function_test.cpp core/scene_test.cpp core/scene_patch_test.cpp
  core/frame_test.cpp core/camera_test.cpp core/volume_test.cpp core/resample_test.cpp
  core/preintegration_test.cpp
  core/tf_formats_test.cpp core/reference_test.cpp core/accuracy_test.cpp core/lighting_test.cpp
  gl/shader_source_test.cpp render/shader_constants_test.cpp render/shader_variant_test.cpp
  render/gpu_plan_test.cpp core/sweep_test.cpp core/labels_test.cpp core/figure_test.cpp core/slice_test.cpp
  core/color_spaces_test.cpp)
target_link_libraries(volray_unit_tests PRIVATE volray_render)

volray_test(volray_view_model_tests unit app/view/tf_edit_test.cpp
  app/view/camera_control_test.cpp app/view/viewer_model_test.cpp app/view/recent_files_test.cpp
  app/view/input_replay_test.cpp app/view/slice_views_test.cpp)
target_link_libraries(volray_view_model_tests PRIVATE volray_view_model)

volray_test(volray_io_tests io io/volume_reader_test.cpp io/volume/vti_test.cpp
  io/volume/nifti_test.cpp io/volume/metaimage_test.cpp io/volume/legacy_vtk_test.cpp
  io/volume/nrrd_test.cpp io/volume/raw_test.cpp io/image_io_test.cpp
  io/image_compare_test.cpp io/volume/dicom_test.cpp io/volume/cranium_anatomy_test.cpp
  io/volume/others_files_test.cpp)
target_link_libraries(volray_io_tests PRIVATE volray_io ZLIB::ZLIB)

volray_test(volray_gl_tests gl gl/render_analytic_test.cpp gl/golden_test.cpp
  render/raycaster_resources_test.cpp render/shader_library_test.cpp
  render/empty_space_skipping_test.cpp render/max_error_test.cpp
  gl/classification_test.cpp gl/shading_blend_test.cpp gl/cropping_test.cpp
  gl/optical_models_test.cpp gl/masked_volume_test.cpp render/uniform_blocks_test.cpp
  gl/multi_volume_test.cpp)
target_link_libraries(volray_gl_tests PRIVATE volray_render volray_io)

volray_test(volray_cli_tests cli cli/cli_test.cpp cli/batch_test.cpp cli/write_test.cpp
  cli/movie_test.cpp cli/annotation_test.cpp cli/slice_cli_test.cpp)
target_link_libraries(volray_cli_tests PRIVATE volray_io)
target_compile_definitions(volray_cli_tests PRIVATE VOLRAY_EXE="$<TARGET_FILE:volray>")
add_dependencies(volray_cli_tests volray)

# The viewer driven by real X input on its own Xvfb (tests/view/viewer_x11_test.py): the
# real CT when fetched (tools/fetch_data.sh), else the committed phantom; 77 = skipped
# (the X tools missing, outside CI).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME viewer.x11_session
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/view/viewer_x11_test.py
                 $<TARGET_FILE:volray> ${PROJECT_BINARY_DIR}/viewer-test
                 ${PROJECT_SOURCE_DIR}/data/cranium_ct.vti
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/blob_phantom.vti)
set_tests_properties(viewer.x11_session PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 300)

# batch on a real scheduler (tests/cluster/cluster_test.py): a single-node Slurm of its own
# runs the README's sbatch script as an array, one task cancelled and resubmitted; then
# GNU parallel with one shard killed. 77 = skipped (no Slurm, munge or parallel, outside CI).
add_test(NAME cluster.slurm_and_parallel
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cluster/cluster_test.py
                 $<TARGET_FILE:volray> ${PROJECT_SOURCE_DIR}/tools/cluster/volray_array.sbatch
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/blob_phantom.vti
                 ${PROJECT_BINARY_DIR}/cluster-test)
set_tests_properties(cluster.slurm_and_parallel PROPERTIES LABELS cluster SKIP_RETURN_CODE 77
                     TIMEOUT 600)

# The Python module (tests/python, pytest): only when the build made it.
if(TARGET volray_python)
  add_test(NAME python.module
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.module PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# Benchmarks report figures; they are not tests and ctest does not run them.
find_package(benchmark REQUIRED)
add_executable(volray_bench bench/render_bench.cpp bench/preintegration_bench.cpp
  bench/bricks_bench.cpp
  bench/feature_bench.cpp bench/load_bench.cpp bench/sample_cost_bench.cpp bench/slice_bench.cpp)
target_include_directories(volray_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(volray_bench PRIVATE VOLRAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(volray_bench PRIVATE benchmark::benchmark volray_render volray_io
                      volray_warnings)

volray_test(volray_extremes_tests extremes extremes/extremes_test.cpp)
target_link_libraries(volray_extremes_tests PRIVATE volray_render volray_io)

# The adversarial suite: volray run as a hostile user runs it (tests/robustness/robustness.hpp).
volray_test(volray_robustness_tests robustness robustness/robustness_test.cpp
  robustness/cases_writes.cpp robustness/cases_declared_sizes.cpp
  robustness/cases_numbers.cpp robustness/cases_bounded_work.cpp
  robustness/cases_memory_safety.cpp robustness/cases_messages.cpp)
target_link_libraries(volray_robustness_tests PRIVATE volray_io ZLIB::ZLIB)
target_compile_definitions(volray_robustness_tests PRIVATE VOLRAY_EXE="$<TARGET_FILE:volray>")
add_dependencies(volray_robustness_tests volray)
