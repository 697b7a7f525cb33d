// The GLSL sources of shaders/, compiled into the library at build time (embed_shaders.cmake), so
// the renderer works wherever the binary runs from.
#pragma once

namespace autocage::render {

/// The source of shaders/NAME.glsl ("surface.vert", ...), or nullptr if there is none.
const char* find_shader(const char* name);

}  // namespace autocage::render
