# client/render/: the cameras' math (fight_camera, no GL: the editor's picking
# and its tests use it), and fight_render: the window, its OpenGL 3.3 core
# context and input queue (win), the layer over GL (r_gl), the 3D view
# (r_scene), skinning on the GPU (r_skin) and offscreen targets (r_target).
# No file outside this folder and ui/ calls GL.
add_library(fight_camera STATIC cam.c)
target_include_directories(fight_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_camera PUBLIC fight_sim)

add_library(fight_render STATIC r_gl.c r_scene.c r_skin.c r_target.c win.c)
target_link_libraries(fight_render PUBLIC fight_camera fight_skin fight_assets PkgConfig::FIGHT_GLFW
                      PkgConfig::FIGHT_STB
                      PkgConfig::FIGHT_EPOXY ${CMAKE_DL_LIBS})
