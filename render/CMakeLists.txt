# render (issue 6): glTF characters drawn with OpenGL 3.3 core, offscreen through EGL (Mesa surfaceless) or
# in a GLFW window, by one drawing path. Knows nothing of BML: it draws dubravka::CharacterPose values.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
find_package(meshoptimizer REQUIRED)  # levels of detail for distant characters

# tinygltf and stb are header-only here (TINYGLTF_IMPLEMENTATION in src/tinygltf_impl.cpp); their folders are
# system includes so their warnings do not trip -Werror.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)

dubravka_module(dubravka_render
  SOURCES
    src/tinygltf_impl.cpp
    src/model.cpp
    src/model_prepare.cpp
    src/lod.cpp
    src/scene_target.cpp
    src/ground_footprint.cpp
    src/rig.cpp
    src/camera.cpp
    src/gl_program.cpp
    src/gl_texture.cpp
    src/character_gpu.cpp
    src/character_bounds.cpp
    src/lit_program.cpp
    src/character_pass.cpp
    src/shadow_pass.cpp
    src/background_pass.cpp
    src/fxaa_pass.cpp
    src/renderer.cpp
    src/quality.cpp
    src/context_egl.cpp
    src/context_glfw.cpp
    src/monitor_choice.cpp
    src/offscreen.cpp
    src/frame_writer.cpp
    src/image_compare.cpp
    src/visitor.cpp
    src/scene.cpp
    src/overlay.cpp
    src/timeline_strip.cpp
  PUBLIC_DEPS dubravka_core dubravka_opencv glm::glm
  PRIVATE_DEPS PkgConfig::EPOXY glfw nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
target_include_directories(dubravka_render SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
# tinygltf's own JSON parser is nlohmann's; keep its implementation out of the sanitizer's way of -Werror.
set_source_files_properties(src/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-Wno-error")

# Tools: the backdrop painter (writes assets/backdrops/dubrovnik.jpg).
add_executable(dubravka_paint_backdrop tools/paint_backdrop.cpp)
target_link_libraries(dubravka_paint_backdrop PRIVATE dubravka_opencv)
dubravka_target_defaults(dubravka_paint_backdrop)
