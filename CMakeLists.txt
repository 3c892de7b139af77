cmake_minimum_required(VERSION 3.25)
project(volray VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VOLRAY_BUILD_TESTS "Build the tests" ON)
option(VOLRAY_PYTHON "Build the Python module (needs pybind11 and the Python headers)" ON)
# The libraries are linked into the Python module too (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# --- dependencies (Debian bookworm packages; tools/setup.sh installs them) -------------
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Readers only: VTK's rendering is never linked.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOCore IOImage IOXML IOLegacy
             IOMINC)
# vtk-dicom (Debian's libvtk-dicom-dev): VTK's own vtkDICOMImageReader is too limited.
find_package(DICOM 0.8 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)  # to check .nii.gz headers before VTK reads them
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# Through pkg-config: Debian's OpenImageIO CMake config also demands its command-line tools
# and Python bindings (OpenImageIO::iconvert, PyImath) and fails without them.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# The viewer: GLFW for the window, Dear ImGui (Debian's libimgui-dev, with its GLFW and
# OpenGL3 backends in the library) for the panels.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# Warnings on everywhere for our code; third-party headers are included as SYSTEM.
add_library(volray_warnings INTERFACE)
target_compile_options(volray_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-missing-field-initializers)

# Embeds text files (shaders, presets) in a library as a map path -> text.
function(volray_embed target function base)
  file(GLOB_RECURSE files CONFIGURE_DEPENDS ${ARGN})
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp")
  string(REPLACE ";" "|" file_list "${files}")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} "-DOUT=${out}" "-DBASE=${base}" "-DFUNCTION=${function}"
            "-DFILES=${file_list}" -P "${PROJECT_SOURCE_DIR}/tools/dev/embed_files.cmake"
    DEPENDS ${files} "${PROJECT_SOURCE_DIR}/tools/dev/embed_files.cmake"
    COMMENT "Embedding ${function}" VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()

# --- core: plain C++ (glm, nlohmann-json); no GL, no VTK -------------------------------
add_library(volray_core STATIC
  src/core/volume.cpp src/core/resample.cpp src/core/transfer_function.cpp src/core/camera.cpp
  src/core/scene.cpp src/core/json_fields.cpp src/core/preintegration.cpp
  src/core/tf_formats.cpp src/core/reference.cpp src/core/file_write.cpp src/core/frame.cpp
  src/core/scene_patch.cpp src/core/batch.cpp src/core/bricks.cpp src/core/cropping.cpp
  src/core/accuracy.cpp src/core/lighting.cpp src/core/sweep.cpp src/core/labels.cpp src/core/segmentation.cpp src/core/reference_layers.cpp
  src/core/scene_volumes.cpp
  src/core/layers.cpp src/core/annotations.cpp src/core/figure.cpp src/core/slice.cpp src/core/color_spaces.cpp)
target_include_directories(volray_core PUBLIC src)
target_compile_definitions(volray_core PUBLIC GLM_ENABLE_EXPERIMENTAL)
find_package(Threads REQUIRED)
target_link_libraries(volray_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE volray_warnings)
volray_embed(volray_core embeddedPresets "${PROJECT_SOURCE_DIR}/data"
             "${PROJECT_SOURCE_DIR}/data/presets/*.json")

# --- io: the only code that includes VTK and OpenImageIO headers -----------------------
add_library(volray_io STATIC src/io/volume_reader.cpp src/io/volume/guards.cpp
  src/io/volume/vtk_bridge.cpp src/io/volume/vti.cpp src/io/volume/legacy_vtk.cpp
  src/io/volume/nifti.cpp src/io/volume/voxel_stream.cpp src/io/volume/metaimage.cpp src/io/volume/nrrd.cpp src/io/volume/raw.cpp
  src/io/volume/dicom.cpp src/io/volume/dicom_objects.cpp src/io/volume/minc.cpp src/io/image_io.cpp src/io/image_compare.cpp
  src/io/plot.cpp src/io/movie.cpp src/io/annotate.cpp src/io/scene_volumes.cpp src/io/slice_image.cpp)
target_link_libraries(volray_io PUBLIC volray_core
                      PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOCore VTK::IOImage
                              VTK::IOXML VTK::IOLegacy VTK::IOMINC VTK::DICOM PkgConfig::OIIO
                              ZLIB::ZLIB
                              volray_warnings)

# --- gl: contexts, the glad loader (committed, tools/dev/regenerate_glad.sh), objects -------
add_library(volray_glad STATIC src/gl/glad/src/gl.c)
target_include_directories(volray_glad SYSTEM PUBLIC src/gl/glad/include)

add_library(volray_gl STATIC src/gl/context.cpp src/gl/shader_source.cpp)
target_link_libraries(volray_gl PUBLIC volray_core volray_glad
                      PRIVATE PkgConfig::OSMESA PkgConfig::EGL volray_warnings)

# --- render: shader variants and the ray caster ----------------------------------------
add_library(volray_render STATIC src/render/shader_variant.cpp src/render/raycaster.cpp
  src/render/volume_upload.cpp src/render/layer_upload.cpp
  src/render/gpu_plan.cpp src/render/derived_textures.cpp src/render/uniforms.cpp
  src/render/lighting.cpp src/render/sample_cost.cpp src/render/render_target.cpp)
target_link_libraries(volray_render PUBLIC volray_gl PRIVATE volray_warnings)
volray_embed(volray_render embeddedShaders "${PROJECT_SOURCE_DIR}/shaders"
             "${PROJECT_SOURCE_DIR}/shaders/*.glsl" "${PROJECT_SOURCE_DIR}/shaders/*.vert"
             "${PROJECT_SOURCE_DIR}/shaders/*.frag" "${PROJECT_SOURCE_DIR}/shaders/*.comp")

# --- gl: the viewer's window context (the only code that includes GLFW) --------------
add_library(volray_window STATIC src/gl/window.cpp)
target_link_libraries(volray_window PUBLIC volray_gl PRIVATE PkgConfig::GLFW volray_warnings)

# --- app/view: the viewer's model (plain C++, unit-tested) and its window and panels ---
add_library(volray_view_model STATIC src/app/view/tf_edit.cpp src/app/view/camera_control.cpp
  src/app/view/viewer_model.cpp src/app/view/recent_files.cpp src/app/view/input_replay.cpp
  src/app/view/slice_views.cpp)
target_link_libraries(volray_view_model PUBLIC volray_core PRIVATE volray_warnings)

# --- app: the volray command -----------------------------------------------------------
add_executable(volray src/app/main.cpp src/app/render_command.cpp src/app/info_command.cpp
  src/app/compare_command.cpp src/app/tf_command.cpp src/app/scene_flags.cpp
  src/app/reference_command.cpp src/app/bench_command.cpp src/app/batch_command.cpp
  src/app/batch_workers.cpp src/app/batch_movies.cpp src/app/batch_render.cpp
  src/app/slice_command.cpp
  src/app/view_command.cpp src/app/view/viewer.cpp src/app/view/viewer_actions.cpp
  src/app/view/tf_editor_panel.cpp
  src/app/view/settings_panel.cpp src/app/view/volumes_panel.cpp src/app/view/slice_panel.cpp)
target_link_libraries(volray PRIVATE volray_io volray_render volray_window volray_view_model
                      PkgConfig::IMGUI PkgConfig::GLFW CLI11::CLI11 volray_warnings)

# --- python: the module volray._volray, beside the package's Python files ---------------
# In the build tree build/python/volray/ is an importable package (the tests' PYTHONPATH);
# `pip install .` (pyproject.toml, scikit-build-core) builds this same project and installs
# the module and the volray program into the package.
if(VOLRAY_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python_Development.Module_FOUND AND pybind11_FOUND)
    pybind11_add_module(volray_python MODULE NO_EXTRAS src/python/module.cpp)
    set_target_properties(volray_python PROPERTIES OUTPUT_NAME _volray
                          LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/volray)
    target_link_libraries(volray_python PRIVATE volray_render volray_io volray_warnings)
    file(GLOB VOLRAY_PY_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/volray/*)
    # Copied on every build (copy_if_different: cheap), so an edit of the package shows.
    add_custom_target(volray_python_files ALL
                      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/python/volray
                      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VOLRAY_PY_FILES}
                              ${PROJECT_BINARY_DIR}/python/volray/)
    add_dependencies(volray_python volray_python_files)
    file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/python/volray/_cli_path.py
         CONTENT "CLI = \"$<TARGET_FILE:volray>\"\n")
    add_dependencies(volray_python volray)
    if(SKBUILD)
      install(TARGETS volray_python LIBRARY DESTINATION volray)
      install(TARGETS volray RUNTIME DESTINATION volray/bin)
    endif()
  else()
    message(STATUS "volray: pybind11 or the Python headers are missing: no Python module")
  endif()
endif()

if(VOLRAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The libFuzzer target for the readers' guards (clang only): tools/dev/fuzz.sh.
option(VOLRAY_FUZZ "Build the fuzz targets (needs clang)" OFF)
if(VOLRAY_FUZZ)
  add_executable(volray_fuzz_volume_reader tests/fuzz/volume_reader_fuzz.cpp)
  target_compile_options(volray_fuzz_volume_reader PRIVATE -fsanitize=fuzzer,address)
  target_link_options(volray_fuzz_volume_reader PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(volray_fuzz_volume_reader PRIVATE volray_io)
  target_compile_options(volray_io PRIVATE -fsanitize=fuzzer-no-link,address)
  target_compile_options(volray_core PRIVATE -fsanitize=fuzzer-no-link,address)
endif()
