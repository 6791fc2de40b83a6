# The renderer: a Scene (plain data) drawn through OpenGL 3.3 in an SDL2 window or off-screen
# (OSMesa), PNG images, frame sequences, and the box plots. Knows nothing of the session.
# Neither -lGL nor -lOSMesa is linked: both export the gl* symbols, and with both in one binary the
# direct calls were seen to bind to a no-op dispatch. Every GL function goes through glad, fed by
# SDL_GL_GetProcAddress (SDL dlopens libGL itself for the window) or by OSMesaGetProcAddress
# (libOSMesa is dlopen'ed RTLD_LOCAL at run time by the off-screen context, osmesa_context.cpp).
steadyhand_library(render
  PUBLIC steadyhand::constraints steadyhand::base PkgConfig::SDL2
  PRIVATE $<BUILD_INTERFACE:steadyhand_glad> PkgConfig::SDL2_TTF PkgConfig::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(steadyhand_render PRIVATE STEADYHAND_FONT_DIR="/usr/share/fonts/truetype/dejavu")
